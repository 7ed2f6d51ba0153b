//! Seeded random draws the error models share: standard normals (Box–Muller),
//! uniform points in a disc, uniform directions and small random rotations.
//!
//! Everything draws from a [`rand::Rng`]; the scenarios use
//! [`rand_chacha::ChaCha8Rng`] seeded with the scenario's seed, whose stream is
//! fixed by its specification, so a data set is the same bits on every platform.

use std::f64::consts::TAU;

use framereg_core::{UnitQuaternion, Vector3};
use rand::Rng;

/// One standard normal draw, by the Box–Muller transform (Box & Muller 1958):
/// `sqrt(-2 ln u1) cos(2π u2)`.
pub fn standard_normal<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    // 1 - u is in (0, 1], so the logarithm is finite.
    let u1 = 1.0 - rng.random::<f64>();
    let u2 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
}

/// A normal draw with mean 0 and standard deviation `std`.
pub fn normal<R: Rng + ?Sized>(rng: &mut R, std: f64) -> f64 {
    std * standard_normal(rng)
}

/// A uniform draw in `[low, high)`.
pub fn uniform<R: Rng + ?Sized>(rng: &mut R, low: f64, high: f64) -> f64 {
    low + (high - low) * rng.random::<f64>()
}

/// A 3-vector of independent normals with standard deviation `std` per axis.
pub fn normal_vector<R: Rng + ?Sized>(rng: &mut R, std: f64) -> Vector3 {
    Vector3::new(normal(rng, std), normal(rng, std), normal(rng, std))
}

/// A point uniform in the disc of radius `radius` in the XY plane, as
/// `(x, y)`: radius `R·sqrt(u)` (so that the density is uniform in area),
/// angle uniform.
pub fn uniform_in_disc<R: Rng + ?Sized>(rng: &mut R, radius: f64) -> (f64, f64) {
    let r = radius * rng.random::<f64>().sqrt();
    let angle = TAU * rng.random::<f64>();
    (r * angle.cos(), r * angle.sin())
}

/// A unit vector uniform on the sphere (normalised Gaussian; Muller 1959).
pub fn unit_vector<R: Rng + ?Sized>(rng: &mut R) -> Vector3 {
    loop {
        let v = normal_vector(rng, 1.0);
        let n = v.norm();
        if n > 1e-9 {
            return v / n;
        }
    }
}

/// A small random rotation: the exponential of a rotation vector with
/// independent normal components of `std_rad` each.
pub fn small_rotation<R: Rng + ?Sized>(rng: &mut R, std_rad: f64) -> UnitQuaternion {
    UnitQuaternion::from_scaled_axis(normal_vector(rng, std_rad))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn normals_have_unit_variance() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let n = 40_000;
        let draws: Vec<f64> = (0..n).map(|_| standard_normal(&mut rng)).collect();
        let mean = draws.iter().sum::<f64>() / n as f64;
        let var = draws.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        // Standard errors: 0.005 for the mean, 0.007 for the variance.
        assert!(mean.abs() < 0.025, "mean {mean}");
        assert!((var - 1.0).abs() < 0.035, "variance {var}");
        let beyond_2 = draws.iter().filter(|x| x.abs() > 2.0).count() as f64 / n as f64;
        assert!((beyond_2 - 0.0455).abs() < 0.006, "tail {beyond_2}");
    }

    #[test]
    fn disc_points_are_uniform_in_area() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let n = 20_000;
        let inner = (0..n)
            .filter(|_| {
                let (x, y) = uniform_in_disc(&mut rng, 2.0);
                assert!(x.hypot(y) <= 2.0);
                x.hypot(y) < 1.0
            })
            .count() as f64
            / n as f64;
        // The inner disc of half the radius holds a quarter of the area.
        assert!((inner - 0.25).abs() < 0.012, "{inner}");
    }
}
