//! The fusion benches' work cell: a robot whose error grows with reach, and
//! registrations scattered about one transform.

use framereg_core::{Isometry3, Point3, PointPair, Vector3};
use nalgebra::Vector6;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Where the work cell's robot base sits in the world: 600, −450, 20 mm and
/// 45° about z.
///
/// # Example
///
/// ```
/// use framereg_bench::scenario::workcell_world_from_robot;
/// use framereg_core::Point3;
///
/// let base = workcell_world_from_robot() * Point3::origin();
/// assert_eq!((base.x, base.y, base.z), (600.0, -450.0, 20.0));
/// ```
pub fn workcell_world_from_robot() -> Isometry3 {
    Isometry3::new(
        Vector3::new(600.0, -450.0, 20.0),
        Vector3::z() * 45f64.to_radians(),
    )
}

/// Where the robot actually goes when told `commanded` (robot frame, mm): an
/// error that grows with the reach `r = |commanded| / 1000 mm` — a twist about
/// z of `0.006 r` per mm of the lever arm, a stretch of `0.004 r`, and a sag of
/// `6e-6 (x² + y²)` mm downwards (the same shape as the fusion crate's tests).
/// At a reach of 1 m the error is several millimetres: the smooth, position-
/// dependent error that local registrations and error fields model.
///
/// # Example
///
/// ```
/// use framereg_bench::scenario::reach_dependent_error;
/// use framereg_core::Point3;
///
/// assert_eq!(reach_dependent_error(&Point3::origin()), Point3::origin());
/// let far = Point3::new(1000.0, 0.0, 0.0);
/// assert!((reach_dependent_error(&far) - far).norm() > 5.0);
/// ```
pub fn reach_dependent_error(commanded: &Point3) -> Point3 {
    let r = commanded.coords.norm() / 1000.0;
    let along = Vector3::z().cross(&commanded.coords) * (0.006 * r);
    let sag = Vector3::new(
        0.0,
        0.0,
        -6e-6 * (commanded.x * commanded.x + commanded.y * commanded.y),
    );
    commanded + along + sag + commanded.coords * (0.004 * r)
}

/// `count` points uniform in the work volume, a 1 200 mm cube centred at
/// (700, 0, 400) mm in the robot frame, each drawn x, y, z from `rng`.
///
/// # Example
///
/// ```
/// use framereg_bench::scenario::workcell_points;
/// use rand::SeedableRng;
/// use rand_chacha::ChaCha8Rng;
///
/// let points = workcell_points(&mut ChaCha8Rng::seed_from_u64(9), 100);
/// assert!(points.iter().all(|p| (p.x - 700.0).abs() <= 600.0 && (p.z - 400.0).abs() <= 600.0));
/// ```
pub fn workcell_points<R: Rng + ?Sized>(rng: &mut R, count: usize) -> Vec<Point3> {
    (0..count)
        .map(|_| {
            Point3::new(
                700.0 + rng.random_range(-600.0..600.0),
                rng.random_range(-600.0..600.0),
                400.0 + rng.random_range(-600.0..600.0),
            )
        })
        .collect()
}

/// `count` pairs of the work cell: a commanded robot-frame point of
/// [`workcell_points`] and where the robot really went, in the world
/// ([`workcell_world_from_robot`] after [`reach_dependent_error`]), plus
/// uniform noise in ±0.1 mm per axis. From `ChaCha8Rng::seed_from_u64(seed)`:
/// all the points first, then the noise pair by pair.
///
/// # Example
///
/// ```
/// use framereg_bench::scenario::{reach_dependent_error, workcell_pairs, workcell_world_from_robot};
///
/// let pairs = workcell_pairs(1, 50);
/// let pair = pairs[0];
/// let exact = workcell_world_from_robot() * reach_dependent_error(&pair.source);
/// assert!((pair.target - exact).abs().max() <= 0.1);
/// ```
pub fn workcell_pairs(seed: u64, count: usize) -> Vec<PointPair> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let world_from_robot = workcell_world_from_robot();
    workcell_points(&mut rng, count)
        .into_iter()
        .map(|commanded| {
            let noise = Vector3::new(
                rng.random_range(-0.1..0.1),
                rng.random_range(-0.1..0.1),
                rng.random_range(-0.1..0.1),
            );
            PointPair::new(
                commanded,
                world_from_robot * reach_dependent_error(&commanded) + noise,
            )
        })
        .collect()
}

/// `count` tangent vectors `[ω, ν]` (rotation in radians, then translation in
/// mm), each component uniform: `ω` in ±`rotation_reach`, `ν` in
/// ±`translation_reach`, drawn in that order from
/// `ChaCha8Rng::seed_from_u64(seed)`. Applied through the SE(3) exponential to
/// one transform they give registrations scattered about it (the averaging
/// benches use ±0.01 rad, about 0.5°, and ±2 mm).
///
/// # Panics
///
/// If a reach is not positive and finite (a programming error: the range
/// would be empty).
///
/// # Example
///
/// ```
/// use framereg_bench::scenario::scattered_twists;
///
/// let twists = scattered_twists(100, 0.01, 2.0, 100);
/// assert_eq!(twists.len(), 100);
/// assert!(twists.iter().all(|xi| xi[0].abs() < 0.01 && xi[5].abs() < 2.0));
/// ```
pub fn scattered_twists(
    count: usize,
    rotation_reach: f64,
    translation_reach: f64,
    seed: u64,
) -> Vec<Vector6<f64>> {
    for reach in [rotation_reach, translation_reach] {
        assert!(
            reach.is_finite() && reach > 0.0,
            "a reach must be positive and finite, got {reach}"
        );
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            Vector6::from_fn(|i, _| {
                if i < 3 {
                    rng.random_range(-rotation_reach..rotation_reach)
                } else {
                    rng.random_range(-translation_reach..translation_reach)
                }
            })
        })
        .collect()
}
