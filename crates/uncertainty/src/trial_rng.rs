//! One random stream per trial: the bits of a sampling run depend on the seed and
//! the trial's index only, never on which thread ran it or in what order.
//!
//! The generator is xoshiro256++ (D. Blackman & S. Vigna, "Scrambled linear
//! pseudorandom number generators", ACM TOMS 47(4), 2021), its 256-bit state
//! filled by SplitMix64 (G. Steele, D. Lea & C. Flood, "Fast splittable
//! pseudorandom number generators", OOPSLA 2014) from `seed` and the trial's
//! index: four multiplications to start a trial, where a ChaCha stream costs a
//! block of rounds. Written here from the papers' definitions.

use rand::RngCore;

/// SplitMix64's increment, the golden ratio in 64 bits.
const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// The xoshiro256++ generator of one trial.
#[derive(Debug, Clone)]
pub(crate) struct TrialRng {
    state: [u64; 4],
}

/// One SplitMix64 output from `state`, advancing it.
fn split_mix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(GOLDEN_GAMMA);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The generator of trial `trial` of a run seeded with `seed`.
pub(crate) fn trial_rng(seed: u64, trial: usize) -> TrialRng {
    // Trial k starts SplitMix64 at a point of its own: the seed mixed once,
    // plus k times the increment of a whole 4-output block and a half, so no two
    // trials' SplitMix64 runs overlap.
    let mut start = seed;
    let base = split_mix(&mut start);
    let mut state_seed =
        base.wrapping_add((trial as u64).wrapping_mul(GOLDEN_GAMMA.wrapping_mul(9)));
    let mut state = [0; 4];
    for word in &mut state {
        *word = split_mix(&mut state_seed);
    }
    if state == [0; 4] {
        state[0] = GOLDEN_GAMMA;
    }
    TrialRng { state }
}

impl RngCore for TrialRng {
    fn next_u32(&mut self) -> u32 {
        (self.next_u64() >> 32) as u32
    }

    fn next_u64(&mut self) -> u64 {
        let [s0, s1, s2, s3] = &mut self.state;
        let result = s0.wrapping_add(*s3).rotate_left(23).wrapping_add(*s0);
        let t = *s1 << 17;
        *s2 ^= *s0;
        *s3 ^= *s1;
        *s1 ^= *s2;
        *s0 ^= *s3;
        *s2 ^= t;
        *s3 = s3.rotate_left(45);
        result
    }

    fn fill_bytes(&mut self, destination: &mut [u8]) {
        for chunk in destination.chunks_mut(8) {
            let bytes = self.next_u64().to_le_bytes();
            chunk.copy_from_slice(&bytes[..chunk.len()]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trials_get_different_streams_and_a_seed_the_same_one() {
        let mut a = trial_rng(7, 0);
        let mut b = trial_rng(7, 1);
        let mut again = trial_rng(7, 0);
        let (x, y, z) = (a.next_u64(), b.next_u64(), again.next_u64());
        assert_ne!(x, y);
        assert_eq!(x, z);
        assert_ne!(trial_rng(8, 0).next_u64(), x);
    }

    #[test]
    fn outputs_look_uniform() {
        // The mean of 10⁵ uniform [0, 1) draws is 0.5 ± 0.0009 (one σ).
        let mut rng = trial_rng(1, 3);
        let n = 100_000;
        let mean = (0..n)
            .map(|_| (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
            .sum::<f64>()
            / n as f64;
        assert!((mean - 0.5).abs() < 0.005, "{mean}");
    }
}
