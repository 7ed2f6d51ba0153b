//! Standard normal draws by the Box–Muller transform.

use framereg_core::Vector3;
use rand::Rng;

/// A standard normal 3-vector: each coordinate, in the order x, y, z, from two
/// uniform draws `u ∈ [ε, 1)` and `v ∈ [0, 1)` as `√(−2 ln u) · cos(2πv)`
/// (Box & Muller 1958, "A note on the generation of random normal deviates",
/// Ann. Math. Statist. 29(2), the cosine half only). Six draws in all; `u`
/// starts at `f64::EPSILON` so that `ln u` is finite.
///
/// # Example
///
/// ```
/// use framereg_bench::scenario::standard_normal_vector;
/// use rand::SeedableRng;
/// use rand_chacha::ChaCha8Rng;
///
/// let mut rng = ChaCha8Rng::seed_from_u64(1);
/// let draws: Vec<_> = (0..2000).map(|_| standard_normal_vector(&mut rng)).collect();
/// let mean_x = draws.iter().map(|v| v.x).sum::<f64>() / 2000.0;
/// let variance_x = draws.iter().map(|v| v.x * v.x).sum::<f64>() / 2000.0;
/// assert!(mean_x.abs() < 0.1 && (variance_x - 1.0).abs() < 0.1);
/// ```
pub fn standard_normal_vector<R: Rng + ?Sized>(rng: &mut R) -> Vector3 {
    let mut normal = || {
        let u: f64 = rng.random_range(f64::EPSILON..1.0);
        let v: f64 = rng.random_range(0.0..1.0);
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    };
    Vector3::new(normal(), normal(), normal())
}
