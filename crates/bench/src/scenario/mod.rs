//! Seeded synthetic registration problems: the data sets that the benches,
//! the tests and the examples compare methods on (feature `scenario`, on by
//! default).
//!
//! Every generator is a pure function of its seed (or of the random number
//! generator it is handed, [`ChaCha8Rng`](rand_chacha::ChaCha8Rng) in all of
//! framereg's uses): the same call gives the same bits on every machine, so a
//! bench number or a test tolerance measured on one data set stays about that
//! data set. The draw order is part of each function's contract; changing it
//! changes every number measured on it, so a test of this crate pins a few
//! values of each.
//!
//! | scenario | function | where it is used |
//! |---|---|---|
//! | points in a 1 m cube 2 m from the origin, a random rigid motion, ±0.1 mm uniform noise | [`noisy_cube`] | `benches/estimators.rs` |
//! | a 1 m cube, 0.1 mm Gaussian noise, a fraction of gross outliers at shuffled indices (the robust issue's accuracy set) | [`Contaminated::shuffled`] | the robust-estimator tests, `examples/robust_outliers.rs` |
//! | the same, outliers first and without a minimum miss distance | [`Contaminated::leading`] | `benches/robust.rs` |
//! | a work cell whose robot errs more with reach, ±0.1 mm uniform noise | [`workcell_pairs`], [`workcell_points`], [`reach_dependent_error`], [`workcell_world_from_robot`] | `benches/fusion.rs` |
//! | small SE(3) perturbations `[ω, ν]` about a registration | [`scattered_twists`] | `benches/fusion.rs` (averaging) |
//!
//! Lengths are millimetres, angles radians.
//!
//! ```
//! use framereg_bench::scenario::Contaminated;
//! use framereg_core::Problem;
//!
//! let set = Contaminated::shuffled(1000, 0.3, 7);
//! assert_eq!(set.pairs.len(), 1000);
//! assert_eq!(set.outlier_count(), 300);
//! let problem: Problem<'_> = set.problem();
//! assert_eq!(problem.pairs().len(), 1000);
//! ```

mod contaminated;
mod cube;
mod gaussian;
mod workcell;

pub use contaminated::{CUBE_SIDE, Contaminated, GROSS_MISS, NOISE_SIGMA};
pub use cube::noisy_cube;
pub use gaussian::standard_normal_vector;
pub use workcell::{
    reach_dependent_error, scattered_twists, workcell_pairs, workcell_points,
    workcell_world_from_robot,
};
