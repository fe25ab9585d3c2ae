//! Packet loss: the Gilbert–Elliott channel (Gilbert 1960; Elliott 1963), a two-state Markov
//! chain drawn once per packet, Good → Bad with probability p and Bad → Good with r, losing a
//! packet with probability h_G in Good and h_B in Bad.
//!
//! | quantity | formula | method |
//! |---|---|---|
//! | stationary P(Bad) | π_B = p / (p + r) | [`GilbertElliott::stationary_bad`] |
//! | mean loss rate | π_G h_G + π_B h_B | [`GilbertElliott::mean_loss_rate`] |
//! | mean burst (time in Bad) | 1 / r packets | [`GilbertElliott::mean_bad_run`] |
//!
//! Bernoulli loss with rate q is the case h_G = h_B = q ([`GilbertElliott::bernoulli`]).

use super::rng::SplitMix64;
use crate::error::ControllerError;

/// The Gilbert–Elliott parameters (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GilbertElliott {
    /// p: P(Good → Bad) per packet.
    pub good_to_bad: f64,
    /// r: P(Bad → Good) per packet.
    pub bad_to_good: f64,
    /// h_G: P(loss) in Good.
    pub loss_in_good: f64,
    /// h_B: P(loss) in Bad.
    pub loss_in_bad: f64,
}

impl GilbertElliott {
    /// No loss.
    pub const NONE: GilbertElliott = GilbertElliott { good_to_bad: 0.0, bad_to_good: 1.0, loss_in_good: 0.0, loss_in_bad: 0.0 };

    /// Independent losses at rate `rate`.
    pub fn bernoulli(rate: f64) -> GilbertElliott {
        GilbertElliott { good_to_bad: 0.0, bad_to_good: 1.0, loss_in_good: rate, loss_in_bad: rate }
    }

    /// Bursts: every packet of a Bad run lost, none in Good, with the given mean loss rate and
    /// mean burst length (packets): r = 1 / burst, p = r · rate / (1 − rate).
    pub fn bursts(rate: f64, mean_burst_packets: f64) -> GilbertElliott {
        let r = 1.0 / mean_burst_packets;
        GilbertElliott { good_to_bad: r * rate / (1.0 - rate), bad_to_good: r, loss_in_good: 0.0, loss_in_bad: 1.0 }
    }

    /// π_B = p / (p + r).
    pub fn stationary_bad(&self) -> f64 {
        let sum = self.good_to_bad + self.bad_to_good;
        if sum > 0.0 {
            self.good_to_bad / sum
        } else {
            0.0
        }
    }

    /// π_G h_G + π_B h_B.
    pub fn mean_loss_rate(&self) -> f64 {
        let bad = self.stationary_bad();
        (1.0 - bad) * self.loss_in_good + bad * self.loss_in_bad
    }

    /// 1 / r.
    pub fn mean_bad_run(&self) -> f64 {
        1.0 / self.bad_to_good
    }

    /// Every probability in [0, 1] and r > 0 (a Bad state that can be left).
    pub fn validate(&self) -> Result<(), ControllerError> {
        let probabilities = [self.good_to_bad, self.bad_to_good, self.loss_in_good, self.loss_in_bad];
        if probabilities.iter().any(|p| !(0.0..=1.0).contains(p)) || self.bad_to_good <= 0.0 {
            return Err(ControllerError::InvalidParameter {
                name: "link loss",
                reason: format!("probabilities must be within [0, 1] and P(Bad → Good) > 0, got {self:?}"),
            });
        }
        Ok(())
    }
}

/// The chain's state while packets are sent.
#[derive(Debug, Clone, Copy)]
pub struct LossState {
    params: GilbertElliott,
    bad: bool,
}

impl LossState {
    /// Starts in Good.
    pub fn new(params: GilbertElliott) -> LossState {
        LossState { params, bad: false }
    }

    /// One packet: the state moves, then the packet is lost or not.
    pub fn lose_next(&mut self, rng: &mut SplitMix64) -> bool {
        let flip = if self.bad { self.params.bad_to_good } else { self.params.good_to_bad };
        if rng.uniform() < flip {
            self.bad = !self.bad;
        }
        let h = if self.bad { self.params.loss_in_bad } else { self.params.loss_in_good };
        rng.uniform() < h
    }
}
