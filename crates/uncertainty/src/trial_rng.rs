//! One random stream per trial: the bits of a sampling run depend on the seed and
//! the trial's index only, never on which thread ran it or in what order.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The generator of trial `trial` of a run seeded with `seed`: ChaCha8 keyed by
/// the seed, on the stream numbered by the trial (ChaCha's 64-bit stream id gives
/// 2⁶⁴ independent streams per key).
pub(crate) fn trial_rng(seed: u64, trial: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(trial as u64);
    rng
}
