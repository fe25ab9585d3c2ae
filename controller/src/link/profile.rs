//! Named links: the round-trip delays of the missions and relays that space teleoperation has
//! flown or planned, split evenly into the two directions. The figures are the published ones
//! as issue 38 of this project gathers them; jitter and loss are not given by these sources and
//! are 0 here (set them beside a profile).
//!
//! | profile | round trip | source |
//! |---|---:|---|
//! | `ideal` | 0 | the channel with nothing in it (the same numbers as the undelayed coupling) |
//! | `ground` | 20 ms | a ground network between an operator and a robot on the same continent (our assumption, a lower anchor) |
//! | `geo-relay` | 0.6 s | a geostationary relay, ≈ 0.5–0.7 s round trip |
//! | `analog-1` | 0.8 s | ESA's Analog-1 (2019): force feedback from the ISS to a rover on Earth at ≈ 800 ms on average |
//! | `tdrss` | 1.0 s | a path through NASA's Tracking and Data Relay Satellite System, approaching 1 s |
//! | `rotex` | 7.0 s | ROTEX (Hirzinger et al., 1993): teleoperation from the ground with up to ≈ 7 s, with predictive displays |

use super::channel::ChannelParams;

/// A named link (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkProfile {
    /// No delay.
    Ideal,
    /// 20 ms round trip.
    Ground,
    /// 0.6 s round trip.
    GeoRelay,
    /// 0.8 s round trip.
    Analog1,
    /// 1.0 s round trip.
    Tdrss,
    /// 7.0 s round trip.
    Rotex,
}

impl LinkProfile {
    /// Every profile, shortest delay first.
    pub const ALL: [LinkProfile; 6] =
        [LinkProfile::Ideal, LinkProfile::Ground, LinkProfile::GeoRelay, LinkProfile::Analog1, LinkProfile::Tdrss, LinkProfile::Rotex];

    /// Its name in configurations.
    pub fn name(self) -> &'static str {
        match self {
            LinkProfile::Ideal => "ideal",
            LinkProfile::Ground => "ground",
            LinkProfile::GeoRelay => "geo-relay",
            LinkProfile::Analog1 => "analog-1",
            LinkProfile::Tdrss => "tdrss",
            LinkProfile::Rotex => "rotex",
        }
    }

    /// The profile of a name.
    pub fn from_name(name: &str) -> Option<LinkProfile> {
        LinkProfile::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The round-trip delay (s).
    pub fn round_trip_s(self) -> f64 {
        match self {
            LinkProfile::Ideal => 0.0,
            LinkProfile::Ground => 0.02,
            LinkProfile::GeoRelay => 0.6,
            LinkProfile::Analog1 => 0.8,
            LinkProfile::Tdrss => 1.0,
            LinkProfile::Rotex => 7.0,
        }
    }

    /// One direction: half the round trip, no jitter, no loss, a packet every millisecond.
    pub fn one_way(self) -> ChannelParams {
        ChannelParams { delay_s: self.round_trip_s() / 2.0, ..ChannelParams::IDEAL }
    }
}
