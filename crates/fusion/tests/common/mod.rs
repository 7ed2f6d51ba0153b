//! A synthetic work cell with a smooth, nonlinear robot error that grows with the
//! distance from the robot's origin (as the paper's R1 does), shared by the
//! integration tests.
#![allow(dead_code)]

use framereg_core::{Isometry3, Point3, PointPair, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Side of the cubic work volume, mm.
pub const SIDE: f64 = 1200.0;
/// Centre of the work volume in the robot frame, mm.
pub const CENTER: [f64; 3] = [700.0, 0.0, 400.0];

/// The robot's real base in the world: 45° about z, shifted (the paper's R2 layout).
pub fn world_from_robot() -> Isometry3 {
    Isometry3::new(
        Vector3::new(600.0, -450.0, 20.0),
        Vector3::z() * 45f64.to_radians(),
    )
}

/// Where the robot really is when it reports `p` (robot frame, mm): a twist about
/// the base axis growing with reach, a gravity sag growing with the horizontal
/// reach squared, and a radial stretch growing with the distance. About 2 mm at
/// 400 mm from the origin and 15–20 mm at 1.2–1.4 m.
pub fn actual(p: &Point3) -> Point3 {
    let l = 1000.0;
    let r = p.coords.norm();
    let twist = 0.006 * r / l;
    let along = Vector3::z().cross(&p.coords) * twist;
    let sag = Vector3::new(0.0, 0.0, -6.0 * (p.x * p.x + p.y * p.y) / (l * l));
    let stretch = p.coords * (0.004 * r / l);
    p + along + sag + stretch
}

/// The world position of a reported robot point, noiseless.
pub fn truth(p: &Point3) -> Point3 {
    world_from_robot() * actual(p)
}

/// `n` points uniform in the work volume.
pub fn volume_points(rng: &mut ChaCha8Rng, n: usize) -> Vec<Point3> {
    let half = SIDE / 2.0;
    (0..n)
        .map(|_| {
            Point3::new(
                CENTER[0] + rng.random_range(-half..half),
                CENTER[1] + rng.random_range(-half..half),
                CENTER[2] + rng.random_range(-half..half),
            )
        })
        .collect()
}

/// Registration pairs: reported robot points and their world positions measured
/// with Gaussian-like noise of `sigma` mm per axis (sum of uniforms).
pub fn registration_pairs(seed: u64, n: usize, sigma: f64) -> Vec<PointPair> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let points = volume_points(&mut rng, n);
    points
        .iter()
        .map(|p| {
            let noise = Vector3::from_fn(|_, _| {
                // Irwin–Hall(12) − 6 has unit variance.
                ((0..12).map(|_| rng.random::<f64>()).sum::<f64>() - 6.0) * sigma
            });
            PointPair::new(*p, truth(p) + noise)
        })
        .collect()
}

/// Held-out robot points.
pub fn held_out(seed: u64, n: usize) -> Vec<Point3> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    volume_points(&mut rng, n)
}

/// Mean distance between a model's answers and the truth over `points`.
pub fn mean_error(points: &[Point3], map: impl Fn(&Point3) -> Point3) -> f64 {
    points
        .iter()
        .map(|p| (map(p) - truth(p)).norm())
        .sum::<f64>()
        / points.len() as f64
}

/// A wrapper over an estimator that counts the calls of its two paths. Made by
/// [`through_estimate`](Self::through_estimate), its cheap `fit` is the inner
/// method's rich `estimate`: run through it, every inner call of a composite
/// method takes the old, rich path (the same transform, the same refusals),
/// which the cheap path must match. Made by [`counting`](Self::counting), it
/// passes `fit` on to the inner `fit`.
#[derive(Debug)]
pub struct WrappedEstimator<'a> {
    pub inner: &'a dyn framereg_core::Estimator,
    pub rich: bool,
    pub fits: std::sync::atomic::AtomicUsize,
    pub estimates: std::sync::atomic::AtomicUsize,
}

impl<'a> WrappedEstimator<'a> {
    pub fn through_estimate(inner: &'a dyn framereg_core::Estimator) -> Self {
        Self {
            inner,
            rich: true,
            fits: Default::default(),
            estimates: Default::default(),
        }
    }

    pub fn counting(inner: &'a dyn framereg_core::Estimator) -> Self {
        Self {
            rich: false,
            ..Self::through_estimate(inner)
        }
    }
}

impl framereg_core::Estimator for WrappedEstimator<'_> {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn min_pairs(&self) -> usize {
        self.inner.min_pairs()
    }
    fn estimates_scale(&self) -> bool {
        self.inner.estimates_scale()
    }
    fn prefit_policy(&self) -> framereg_core::PrefitPolicy {
        self.inner.prefit_policy()
    }
    fn unit_free(&self) -> bool {
        self.inner.unit_free()
    }
    fn fit(
        &self,
        problem: &framereg_core::Problem<'_>,
    ) -> Result<framereg_core::Fit, framereg_core::RegistrationError> {
        self.fits.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        if !self.rich {
            return self.inner.fit(problem);
        }
        let registration = self.inner.estimate(problem)?;
        let mut fit = framereg_core::Fit::new(registration.target_from_source, registration.scale)
            .with_report(registration.report.clone());
        if let Some(mask) = registration.inliers {
            fit = fit.with_inliers(mask);
        }
        Ok(fit)
    }
    fn estimate(
        &self,
        problem: &framereg_core::Problem<'_>,
    ) -> Result<framereg_core::Registration, framereg_core::RegistrationError> {
        self.estimates
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        framereg_core::estimate_by_fit(self, problem)
    }
}
