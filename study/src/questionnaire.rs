//! The two questionnaires of the paper's study (Section VI-C): the NASA Task Load Index after
//! each trial and the System Usability Scale after each block, answered by a person who played
//! the study (`vfbench play`), scored as their authors define them.
//!
//! | questionnaire | answers | score |
//! |---|---|---|
//! | NASA-TLX, Hart & Staveland (1988), the paper's [36] | six subscales, each on the 21 marks of its line: 0, 1, …, 20 (shown as 0–100 in steps of 5) | raw TLX: the mean of the six marks (Hart 2006, "NASA-TLX; 20 years later"), on 0–20 |
//! | the same, weighted | and the 15 pairwise choices of the more important subscale | Σ wᵢ·rᵢ / 15, wᵢ the times subscale i was chosen (Hart & Staveland 1988) |
//! | SUS, Brooke (1996), the paper's [37] | ten statements, each 1 (strongly disagree) to 5 (strongly agree) | 2.5 · (Σ odd (rᵢ − 1) + Σ even (5 − rᵢ)), on 0–100 |
//!
//! The paper reports "Average TLX" of 4.7–6.5 (Table I); we take that for the raw TLX on the
//! marks' 0–20 scale (on 0–100 they would be workloads few people report), an inference the
//! paper does not state.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The TLX's six subscales, in the order of Hart & Staveland's rating sheet.
pub const TLX_SUBSCALES: [&str; 6] = ["mental demand", "physical demand", "temporal demand", "performance", "effort", "frustration"];
/// The TLX line's highest mark (21 marks, 0–20).
pub const TLX_MAX_MARK: u8 = 20;
/// The SUS's ten statements (Brooke 1996).
pub const SUS_ITEMS: [&str; 10] = [
    "I think that I would like to use this system frequently.",
    "I found the system unnecessarily complex.",
    "I thought the system was easy to use.",
    "I think that I would need the support of a technical person to be able to use this system.",
    "I found the various functions in this system were well integrated.",
    "I thought there was too much inconsistency in this system.",
    "I would imagine that most people would learn to use this system very quickly.",
    "I found the system very cumbersome to use.",
    "I felt very confident using the system.",
    "I needed to learn a lot of things before I could get going with this system.",
];

/// An answer outside what the questionnaire allows.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum AnswerError {
    /// A TLX mark outside 0–20.
    #[error("tlx[{index}] ({name}) is {value}: a mark is 0 to {TLX_MAX_MARK}")]
    TlxMark {
        /// The subscale's index.
        index: usize,
        /// Its name.
        name: &'static str,
        /// The mark given.
        value: u8,
    },
    /// A pairwise choice naming a subscale that is not one of the pair.
    #[error("tlx_pairs[{index}] is {value}: the pair is ({a}, {b})")]
    TlxPair {
        /// The pair's index.
        index: usize,
        /// The choice given.
        value: usize,
        /// The pair's subscales.
        a: usize,
        /// …
        b: usize,
    },
    /// A SUS answer outside 1–5.
    #[error("sus[{index}] is {value}: an answer is 1 (strongly disagree) to 5 (strongly agree)")]
    SusAnswer {
        /// The statement's index.
        index: usize,
        /// The answer given.
        value: u8,
    },
}

/// The 15 pairs of subscales in the weighting's order: (0, 1), (0, 2), …, (4, 5).
pub fn tlx_pairs() -> [(usize, usize); 15] {
    let mut pairs = [(0, 0); 15];
    let mut k = 0;
    for a in 0..6 {
        for b in a + 1..6 {
            pairs[k] = (a, b);
            k += 1;
        }
    }
    pairs
}

/// One TLX, as answered: the six marks and, if the person did the weighting, the subscale
/// chosen from each pair of [`tlx_pairs`].
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Tlx {
    /// The marks, 0–20, in [`TLX_SUBSCALES`]' order.
    pub marks: [u8; 6],
    /// The subscale chosen from each pair, or None without the weighting.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pairs: Option<[usize; 15]>,
}

impl Tlx {
    /// The answers, refused when a mark is over 20 or a choice is not one of its pair.
    pub fn new(marks: [u8; 6], pairs: Option<[usize; 15]>) -> Result<Tlx, AnswerError> {
        for (index, &value) in marks.iter().enumerate() {
            if value > TLX_MAX_MARK {
                return Err(AnswerError::TlxMark { index, name: TLX_SUBSCALES[index], value });
            }
        }
        if let Some(choices) = &pairs {
            for (index, (&value, (a, b))) in choices.iter().zip(tlx_pairs()).enumerate() {
                if value != a && value != b {
                    return Err(AnswerError::TlxPair { index, value, a, b });
                }
            }
        }
        Ok(Tlx { marks, pairs })
    }

    /// The raw TLX: the mean mark (0–20).
    pub fn raw(&self) -> f64 {
        self.marks.iter().map(|&m| f64::from(m)).sum::<f64>() / 6.0
    }

    /// The weights wᵢ: how often each subscale was chosen (they sum to 15).
    pub fn weights(&self) -> Option<[u32; 6]> {
        let choices = self.pairs?;
        let mut w = [0u32; 6];
        for c in choices {
            w[c] += 1;
        }
        Some(w)
    }

    /// The weighted TLX Σ wᵢ·rᵢ / 15 (0–20), with the weighting.
    pub fn weighted(&self) -> Option<f64> {
        let w = self.weights()?;
        Some(w.iter().zip(self.marks).map(|(&w, m)| f64::from(w) * f64::from(m)).sum::<f64>() / 15.0)
    }
}

/// One SUS, as answered: ten answers 1–5 in [`SUS_ITEMS`]' order.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Sus {
    /// The answers.
    pub answers: [u8; 10],
}

impl Sus {
    /// The answers, refused when one is outside 1–5.
    pub fn new(answers: [u8; 10]) -> Result<Sus, AnswerError> {
        for (index, &value) in answers.iter().enumerate() {
            if !(1..=5).contains(&value) {
                return Err(AnswerError::SusAnswer { index, value });
            }
        }
        Ok(Sus { answers })
    }

    /// Brooke's score: 2.5 · (Σ odd statements (r − 1) + Σ even statements (5 − r)), 0–100.
    pub fn score(&self) -> f64 {
        let contributions: u32 =
            self.answers.iter().enumerate().map(|(i, &r)| if i % 2 == 0 { u32::from(r) - 1 } else { 5 - u32::from(r) }).sum();
        2.5 * f64::from(contributions)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sus_scores_brookes_anchors_and_a_worked_example() {
        // Every statement agreed with the best way: 100; the worst way: 0; all neutral: 50.
        assert_eq!(Sus::new([5, 1, 5, 1, 5, 1, 5, 1, 5, 1]).unwrap().score(), 100.0);
        assert_eq!(Sus::new([1, 5, 1, 5, 1, 5, 1, 5, 1, 5]).unwrap().score(), 0.0);
        assert_eq!(Sus::new([3; 10]).unwrap().score(), 50.0);
        // By hand: odd (4−1)+(5−1)+(4−1)+(3−1)+(4−1) = 15, even (5−2)+(5−1)+(5−2)+(5−1)+(5−3) = 16,
        // 2.5 · 31 = 77.5.
        assert_eq!(Sus::new([4, 2, 5, 1, 4, 2, 3, 1, 4, 3]).unwrap().score(), 77.5);
    }

    #[test]
    fn sus_matches_scores_people_computed_by_hand_elsewhere() {
        // Answers and the SUS scores a project's team computed by hand from them, Brooke's way
        // (github.com/jkru3/financial-portfolio-rebalancer, trade-dashboard/docs/evaluation.md,
        // its tests 1, 3, 4, 5 and 8): reference values from outside this code.
        let scored: [([u8; 10], f64); 5] = [
            ([2, 1, 4, 1, 4, 3, 4, 2, 3, 3], 67.5),
            ([1, 2, 3, 1, 3, 1, 3, 3, 3, 2], 60.0),
            ([4, 1, 4, 2, 5, 2, 5, 2, 5, 2], 85.0),
            ([1, 4, 2, 3, 4, 3, 3, 3, 4, 3], 45.0),
            ([3, 1, 3, 2, 4, 1, 4, 3, 4, 3], 70.0),
        ];
        for (answers, score) in scored {
            assert_eq!(Sus::new(answers).unwrap().score(), score, "{answers:?}");
        }
    }

    #[test]
    fn tlx_raw_and_weighted_match_hand_sums() {
        let marks = [14, 2, 10, 6, 12, 4];
        assert!((Tlx::new(marks, None).unwrap().raw() - 48.0 / 6.0).abs() < 1e-12);
        // Choose the lower-numbered subscale of every pair: weights 5, 4, 3, 2, 1, 0.
        let pairs = tlx_pairs().map(|(a, _)| a);
        let tlx = Tlx::new(marks, Some(pairs)).unwrap();
        assert_eq!(tlx.weights(), Some([5, 4, 3, 2, 1, 0]));
        // (5·14 + 4·2 + 3·10 + 2·6 + 1·12 + 0·4) / 15 = 132 / 15.
        assert!((tlx.weighted().unwrap() - 132.0 / 15.0).abs() < 1e-12);
        assert_eq!(tlx_pairs().len(), 15);
        assert_eq!(tlx_pairs()[14], (4, 5));
    }

    #[test]
    fn answers_outside_the_scales_are_refused_by_item() {
        assert_eq!(Tlx::new([0, 0, 21, 0, 0, 0], None), Err(AnswerError::TlxMark { index: 2, name: "temporal demand", value: 21 }));
        let mut pairs = tlx_pairs().map(|(a, _)| a);
        pairs[3] = 5;
        assert_eq!(Tlx::new([0; 6], Some(pairs)), Err(AnswerError::TlxPair { index: 3, value: 5, a: 0, b: 4 }));
        assert_eq!(Sus::new([3, 3, 3, 0, 3, 3, 3, 3, 3, 3]), Err(AnswerError::SusAnswer { index: 3, value: 0 }));
        assert!(Sus::new([6; 10]).unwrap_err().to_string().contains("1 (strongly disagree) to 5"));
    }
}
