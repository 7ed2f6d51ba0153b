//! The closed-form estimators' bench set: a noisy cube far from the origin.

use framereg_core::{Isometry3, Point3, PointPair, Translation3, UnitQuaternion, Vector3};
use rand::Rng;

/// `count` noisy pairs: source points uniform in a 1 000 mm cube centred at
/// (2000, −500, 300) mm, moved by a random rigid transform, with uniform noise
/// in ±0.1 mm on each target coordinate.
///
/// The transform comes first from `rng`: a rotation vector (axis × angle in
/// radians) uniform in ±1 per component, then a translation uniform in
/// ±2000 mm per component; then, pair by pair, the source's three coordinates
/// and the noise's three. Calling it again on the same `rng` draws a new
/// transform, as the benches do for sets of several sizes.
///
/// # Example
///
/// ```
/// use framereg_bench::scenario::noisy_cube;
/// use rand::SeedableRng;
/// use rand_chacha::ChaCha8Rng;
///
/// let mut rng = ChaCha8Rng::seed_from_u64(0x5EED_0001);
/// let pairs = noisy_cube(&mut rng, 32);
/// assert_eq!(pairs.len(), 32);
/// // Sources lie in the cube around (2000, -500, 300).
/// assert!(pairs.iter().all(|p| (p.source.x - 2000.0).abs() <= 500.0));
/// ```
pub fn noisy_cube<R: Rng + ?Sized>(rng: &mut R, count: usize) -> Vec<PointPair> {
    let axis = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
    let target_from_source = Isometry3::from_parts(
        Translation3::from(Vector3::from_fn(|_, _| rng.random_range(-2000.0..2000.0))),
        UnitQuaternion::from_scaled_axis(axis),
    );
    let center = Vector3::new(2000.0, -500.0, 300.0);
    (0..count)
        .map(|_| {
            let source =
                Point3::from(center + Vector3::from_fn(|_, _| rng.random_range(-500.0..500.0)));
            let noise = Vector3::from_fn(|_, _| rng.random_range(-0.1..0.1));
            PointPair::new(source, target_from_source * source + noise)
        })
        .collect()
}
