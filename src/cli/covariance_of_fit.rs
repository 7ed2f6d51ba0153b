//! The 6×6 covariance `register -o` writes into the registration file: the
//! first-order covariance of the fit (framereg-uncertainty) under isotropic noise
//! estimated from its residuals, `σ̂² = Σ wᵢ‖eᵢ‖²/(3N − 6)` per axis.

use framereg::core::{Registration, RegistrationFile};
use framereg::uncertainty::{NoiseModel, RegistrationCovariance};

/// Residuals below this fraction of the coordinates' size are rounding errors.
const ROUNDING_LEVEL: f64 = 1e-12;

/// The covariance of a rigid fit with redundancy (more than 3 fitted pairs), as
/// six rows of six, about the target frame's origin (framereg-fusion's
/// convention). Pairs of zero weight and the outliers of a robust method are left
/// out. `None` without redundancy, for a scaled fit, for residuals at rounding
/// level (σ̂ below 10⁻¹² of the points' extent: exact data, no evidence of the
/// noise, and a covariance of rounding errors would claim a certainty nobody
/// has), or when the covariance is not positive definite.
pub fn fit_covariance(
    registration: &Registration,
    pairs: &[framereg::core::PointPair],
    weights: Option<&[f64]>,
) -> Option<[[f64; 6]; 6]> {
    if registration.scale != 1.0 {
        return None;
    }
    let fitted: Vec<f64> = (0..pairs.len())
        .map(|i| {
            let weight = weights.map_or(1.0, |w| w[i]);
            let inlier = registration.inliers.as_ref().is_none_or(|mask| mask[i]);
            if inlier { weight } else { 0.0 }
        })
        .collect();
    if fitted.iter().filter(|&&w| w > 0.0).count() <= 3 {
        return None;
    }
    let transform = &registration.target_from_source;
    let noise = NoiseModel::from_residuals(pairs, Some(&fitted), transform).ok()?;
    let extent = pairs
        .iter()
        .map(|pair| pair.source.coords.amax().max(pair.target.coords.amax()))
        .fold(0.0, f64::max);
    if noise.sigma_per_axis()? <= ROUNDING_LEVEL * extent {
        return None;
    }
    let covariance = RegistrationCovariance::first_order(pairs, Some(&fitted), transform, &noise)
        .ok()?
        .covariance()
        .to_owned();
    let smallest = covariance.symmetric_eigenvalues().min();
    if smallest.is_nan() || smallest <= 0.0 {
        return None;
    }
    let mut rows = [[0.0; 6]; 6];
    for (i, row) in rows.iter_mut().enumerate() {
        for (j, value) in row.iter_mut().enumerate() {
            *value = covariance[(i, j)];
        }
    }
    Some(rows)
}

/// `file` with the fit's covariance when [`fit_covariance`] has one.
pub fn with_fit_covariance(
    file: RegistrationFile,
    registration: &Registration,
    pairs: &[framereg::core::PointPair],
    weights: Option<&[f64]>,
) -> RegistrationFile {
    match fit_covariance(registration, pairs, weights) {
        Some(covariance) => file.with_covariance(covariance),
        None => file,
    }
}
