//! Every random stream of vfbench and the one function that seeds it.
//!
//! A trial is its configuration plus two seeds: the participant's (the person, the same across a
//! study) and the trial's own (that person's moment-to-moment noise and the camera's). A study
//! derives both from its study seed along a path of indices with SplitMix64; inside a trial each
//! stream gets its generator seed from [`stream_seed`]. The salts below are those every
//! committed result was computed with: changing one changes every number.

/// The calibration population's study seed (`vfbench calibrate`). The default study's seed is
/// 1; a study may not use this one (`StudyConfig::validate`).
pub const CALIBRATION_SEED: u64 = 20_241_126;

/// The independent random streams.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stream {
    /// The participant's parameters (hand stiffness, delays, perception, criterion): seeded by the
    /// participant seed.
    Participant,
    /// The operator's noise in one trial (the looks' errors, sub-movement errors, tremor phases).
    Operator,
    /// The camera sensor's noise (`camera.rs`).
    Camera,
    /// A demonstration's start pose (`demos.rs`).
    DemoStart,
    /// The camera noise of one view of the detector evaluation (`detector_eval.rs`).
    DetectorEval,
    /// Corrupted detections: missed frames and phantom connectors (`perception.rs`,
    /// `TrialSettings::corruption`); drawn from only when a rate is above zero.
    Corruption,
    /// What the person reads from the console's views: the constant errors of a trial, then
    /// each look's jitter (`console.rs`); drawn from only with `PerceptionMode::ConsoleViews`.
    Eyes,
    /// A randomised start's offset (`TrialSettings::start_spread_m`); drawn from only when the
    /// spread is above zero.
    Start,
    /// The communication link's jitter and loss (`link.rs`); drawn from only over a link.
    Link,
}

/// The generator seed of `stream` for a trial seed (the participant seed for
/// [`Stream::Participant`]).
pub fn stream_seed(seed: u64, stream: Stream) -> u64 {
    match stream {
        Stream::Participant => seed,
        // The 64-bit golden ratio, as in SplitMix64's increment.
        Stream::Operator => seed.wrapping_mul(0x9E37_79B9_7F4A_7C15),
        Stream::Camera => seed ^ 0xC0FFEE,
        Stream::DemoStart => seed ^ 0xDE30,
        Stream::DetectorEval => seed,
        Stream::Corruption => seed ^ 0x0BAD_F00D,
        Stream::Eyes => seed ^ 0xE7E5_0FA5,
        Stream::Start => seed ^ 0x57A2_7000,
        Stream::Link => seed ^ 0x11AC_0DE5,
    }
}

/// A ChaCha8 generator for `stream`.
pub fn rng(seed: u64, stream: Stream) -> rand_chacha::ChaCha8Rng {
    use rand::SeedableRng;
    rand_chacha::ChaCha8Rng::seed_from_u64(stream_seed(seed, stream))
}

/// A seed derived from `seed` along a path of indices: SplitMix64's finaliser (Steele, Lea &
/// Flood 2014) folded over the path. A study uses `[participant]` for a participant seed and
/// `[participant, condition code, run]` for a trial seed.
pub fn derive_seed(seed: u64, path: &[u64]) -> u64 {
    let mix = |mut z: u64| {
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    path.iter().fold(mix(seed), |h, &v| mix(h ^ mix(v)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_of_one_seed_differ_and_paths_do_not_collide() {
        let s = 42;
        let all = [
            Stream::Participant,
            Stream::Operator,
            Stream::Camera,
            Stream::DemoStart,
            Stream::Corruption,
            Stream::Eyes,
            Stream::Start,
            Stream::Link,
        ]
        .map(|k| stream_seed(s, k));
        // (DetectorEval shares the identity with Participant: they never meet in one run.)
        for i in 0..all.len() {
            for j in i + 1..all.len() {
                assert_ne!(all[i], all[j]);
            }
        }
        assert_ne!(derive_seed(1, &[1, 2]), derive_seed(1, &[2, 1]));
        assert_ne!(derive_seed(1, &[1]), derive_seed(2, &[1]));
    }

    #[test]
    fn splitmix_matches_its_published_first_output() {
        // SplitMix64 seeded with 0 first returns 0xE220A8397B1DCDAF (the reference C code of
        // Vigna's xorshift page); derive_seed with an empty path is that first output.
        assert_eq!(derive_seed(0, &[]), 0xE220_A839_7B1D_CDAF);
    }
}
