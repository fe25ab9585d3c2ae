//! Finding the target among the board's connectors before the far look: a serial,
//! self-terminating search.
//!
//! Telling the person's connector from its neighbours (the same housing, a label or a damaged
//! neighbour apart) needs a look at each: a conjunction search, which is serial and
//! self-terminating (Treisman & Gelade 1980; Wolfe 1998, "What can 1 million trials tell us
//! about visual search?"). Each connector inspected costs one fixation (the participant's
//! `fixation_s`, Rayner 1998), and in a random order the target is the k-th inspected with k
//! uniform on 1..=n, so the mean is (n + 1)/2 fixations.
//!
//! Assumption: one fixation per connector (the connectors are large in the scene view, so
//! none needs a second look), and no memory of the board from earlier trials (each trial's
//! search starts afresh, as after the paper's switch of target).

use rand::Rng;

/// How many connectors the person inspects until they find the target among `n_items`
/// (uniform on 1..=n; 0 for an empty board).
pub fn fixations_to_find(rng: &mut impl Rng, n_items: usize) -> u32 {
    if n_items == 0 {
        return 0;
    }
    rng.random_range(1..=n_items as u32)
}

/// The search's duration (s) of `fixations` fixations of `fixation_s` each.
pub fn search_time_s(fixations: u32, fixation_s: f64) -> f64 {
    f64::from(fixations) * fixation_s.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn the_target_is_found_after_one_to_n_fixations_with_the_serial_mean() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let n = 6;
        let draws: Vec<u32> = (0..20_000).map(|_| fixations_to_find(&mut rng, n)).collect();
        assert!(draws.iter().all(|&k| (1..=6).contains(&k)));
        for k in 1..=6 {
            assert!(draws.contains(&k), "never {k}");
        }
        // Mean (n + 1)/2 = 3.5; its SD over 20000 draws is √(35/12)/√20000 ≈ 0.012.
        let mean = draws.iter().map(|&k| f64::from(k)).sum::<f64>() / draws.len() as f64;
        assert!((mean - 3.5).abs() < 0.05, "{mean}");
        assert_eq!(fixations_to_find(&mut rng, 0), 0);
        assert!((search_time_s(3, 0.25) - 0.75).abs() < 1e-12);
    }
}
