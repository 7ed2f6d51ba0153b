//! The first-order covariance of the paper's 3-point registration (Marvel & Van
//! Wyk's NIST construction), by its analytic Jacobian with respect to the six
//! measured points.
//!
//! The derivation is on [`RegistrationCovariance::three_point`].

use framereg_core::{Isometry3, Matrix3, Point3, PointPair, Vector3};
use nalgebra::{Matrix6, Matrix6x3};

use crate::error::UncertaintyError;
use crate::noise::NoiseModel;
use crate::registration_covariance::{RegistrationCovariance, hat};

/// Triangles whose normal is shorter than this fraction of the product of its
/// edges (sine of the angle at p1) have no usable first-order covariance.
const SINE_FLOOR: f64 = 1e-9;

/// `G = ∂η/∂aₖ` for k = 1, 2, 3: how the frame built on `points` moves when each
/// point moves (6×3 each, rows `[θ; τ]`), or `None` for a degenerate triangle.
fn frame_jacobians(points: [Point3; 3]) -> Option<[Matrix6x3<f64>; 3]> {
    let [a1, a2, a3] = points;
    let v1 = a2 - a1;
    let v2 = a3 - a1;
    let normal = v1.cross(&v2);
    let (length, normal_length) = (v1.norm(), normal.norm());
    let finite = length.is_finite() && normal_length.is_finite();
    if !finite || length == 0.0 || normal_length <= SINE_FLOOR * length * v2.norm() {
        return None;
    }
    let x = v1 / length;
    let y = normal / normal_length;
    let z = x.cross(&y);
    let u = v2.cross(&z) / normal_length;
    let w = z.cross(&v1) / normal_length;
    let m1: Matrix3 = x * u.transpose() + (z * y.transpose() - y * z.transpose()) / length;
    let m2: Matrix3 = x * w.transpose();
    let rotation_blocks = [-m1 - m2, m1, m2];
    let origin = hat(&a1.coords);
    let mut jacobians = [Matrix6x3::zeros(); 3];
    for (k, (jacobian, theta)) in jacobians.iter_mut().zip(rotation_blocks).enumerate() {
        jacobian.fixed_view_mut::<3, 3>(0, 0).copy_from(&theta);
        let mut translation = origin * theta;
        if k == 0 {
            translation += Matrix3::identity();
        }
        jacobian
            .fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&translation);
    }
    Some(jacobians)
}

/// `Ad_T` for `[ω; ν]`: `[[R, 0], [[t]× R, R]]`.
fn adjoint(transform: &Isometry3) -> Matrix6<f64> {
    let rotation = *transform.rotation.to_rotation_matrix().matrix();
    let mut adjoint = Matrix6::zeros();
    adjoint.fixed_view_mut::<3, 3>(0, 0).copy_from(&rotation);
    adjoint.fixed_view_mut::<3, 3>(3, 3).copy_from(&rotation);
    adjoint
        .fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(hat(&transform.translation.vector) * rotation));
    adjoint
}

impl RegistrationCovariance {
    /// The first-order covariance of the paper's 3-point registration
    /// `target_from_source`, built on the pairs `triple` (`[p1, p2, p3]`, as
    /// `framereg_estimators::TripleChoice::select` chooses them) under `noise`
    /// (the Jacobian is derived below). The linearisation is about the noise-free points `(pᵢ, T̂ pᵢ)`, as
    /// [`MonteCarlo`](crate::MonteCarlo) draws. A pair's weight only scales an
    /// isotropic model's noise (`σ²/w`), as in the Monte Carlo.
    ///
    /// # The construction
    /// In each frame the three points `a₁, a₂, a₃` (p1, p2, p3 of the paper) give a
    /// frame `H = (R_O, a₁)` with `R_O = [x y z]`, `x = v₁/‖v₁‖`, `y = n/‖n‖`,
    /// `z = x × y`, `v₁ = a₂ − a₁`, `v₂ = a₃ − a₁`, `n = v₁ × v₂` (Eqs 1–7, see
    /// `framereg_estimators::three_point`). The registration is
    /// `T = H_N H_R⁻¹` (Eq. 11): `H_N` on the target points, `H_R` on the source ones.
    ///
    /// # Its Jacobian
    /// Perturb the points by `δaₖ`. The frame moves by a small left perturbation
    /// `η = [θ; τ]` in the points' own frame, `H' = Exp(η) H`, with `θ = α x + β y + γ z`:
    ///
    /// - `δx = θ × x = γ y − β z`, and `δx` is `v₁`'s change across itself over `‖v₁‖`:
    ///   `γ = y·δv₁/‖v₁‖`, `β = −z·δv₁/‖v₁‖`;
    /// - `δy = θ × y = α z − γ x`, and `δy` is `n`'s change across itself over `‖n‖`
    ///   with `δn = δv₁ × v₂ + v₁ × δv₂`, so `α = z·δn/‖n‖ = (δv₁·(v₂ × z) + δv₂·(z × v₁))/‖n‖`;
    /// - the origin `a₁` moves to `a₁ + θ × a₁ + τ`, so `τ = δa₁ + [a₁]× θ`.
    ///
    /// With `δv₁ = δa₂ − δa₁`, `δv₂ = δa₃ − δa₁`:
    /// `∂θ/∂a₂ = M₁ = x uᵀ + (z yᵀ − y zᵀ)/‖v₁‖` (`u = (v₂ × z)/‖n‖`),
    /// `∂θ/∂a₃ = M₂ = x wᵀ` (`w = (z × v₁)/‖n‖`), `∂θ/∂a₁ = −M₁ − M₂`.
    ///
    /// Then `T' = Exp(η_N) H_N H_R⁻¹ Exp(−η_R) = Exp(η_N) Exp(−Ad_T η_R) T`, so the
    /// registration's left perturbation in the target frame (the convention of
    /// [`RegistrationCovariance`]) is, to first order,
    ///
    /// ```text
    /// ξ = η_N − Ad_T η_R,   Ad_T = [[R, 0], [[t]× R, R]],
    /// Σ_ξ = Σₖ G_N,ₖ Σ_dst,ₖ G_N,ₖᵀ + Ad_T G_R,ₖ Σ_src,ₖ G_R,ₖᵀ Ad_Tᵀ
    /// ```
    ///
    /// with `G_·,ₖ = ∂η/∂aₖ` (6×3) and the per-point covariances of the three pairs
    /// used. This is the classic first-order (delta-method) propagation of
    /// covariance through a function, `Σ_out = J Σ_in Jᵀ` (e.g. JCGM 100:2008, the
    /// GUM, §5.1, in matrix form; Hartley & Zisserman, *Multiple View Geometry*, 2nd
    /// ed., §5.2.1); the Jacobian above is derived here from the construction. The
    /// pairs beyond the three do not enter the fit, so their noise does not enter
    /// its covariance.
    ///
    /// # Errors
    /// [`UncertaintyError::NoiseLength`] when the per-point covariances are not one
    /// per pair; [`UncertaintyError::Degenerate`] when an index is out of range or
    /// repeated, a used pair has weight 0, or the triangle is collinear.
    ///
    /// ```
    /// use framereg_core::{Isometry3, Point3, PointPair};
    /// use framereg_uncertainty::{NoiseModel, RegistrationCovariance};
    /// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [300.0, 0.0, 0.0], [0.0, 300.0, 0.0]]
    ///     .map(|p| PointPair::from_arrays(p, p))
    ///     .to_vec();
    /// let noise = NoiseModel::from_fle(0.5)?;
    /// let covariance =
    ///     RegistrationCovariance::three_point(&pairs, None, &Isometry3::identity(), &noise, [0, 1, 2])?;
    /// // The method maps p1 exactly: its error there is p1's own, the FLE.
    /// let at_p1 = covariance.target_error(&Point3::origin())?;
    /// assert!((at_p1.rms - 0.5).abs() < 1e-12);
    /// // Far from the triangle the error grows.
    /// let middle = covariance.target_rms(&Point3::new(100.0, 100.0, 0.0));
    /// let far = covariance.target_rms(&Point3::new(100.0, 100.0, 600.0));
    /// assert!(far > 2.0 * middle);
    /// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
    /// ```
    pub fn three_point(
        pairs: &[PointPair],
        weights: Option<&[f64]>,
        target_from_source: &Isometry3,
        noise: &NoiseModel,
        triple: [usize; 3],
    ) -> Result<Self, UncertaintyError> {
        noise.check_length(pairs.len())?;
        let distinct = triple[0] != triple[1] && triple[0] != triple[2] && triple[1] != triple[2];
        if !distinct || triple.iter().any(|&i| i >= pairs.len()) {
            return Err(UncertaintyError::Degenerate);
        }
        let weight = |i: usize| weights.map_or(1.0, |w| w[i]);
        if triple
            .iter()
            .any(|&i| weight(i).is_nan() || weight(i) <= 0.0)
        {
            return Err(UncertaintyError::Degenerate);
        }
        let source = triple.map(|i| pairs[i].source);
        let target = source.map(|p| target_from_source * p);
        let source_jacobians = frame_jacobians(source).ok_or(UncertaintyError::Degenerate)?;
        let target_jacobians = frame_jacobians(target).ok_or(UncertaintyError::Degenerate)?;
        let adjoint = adjoint(target_from_source);
        let mut covariance = Matrix6::zeros();
        for (k, &index) in triple.iter().enumerate() {
            let point = noise.point_covariance(index, weight(index));
            let target_part = target_jacobians[k];
            let source_part = adjoint * source_jacobians[k];
            covariance += target_part * point.target * target_part.transpose();
            covariance += source_part * point.source * source_part.transpose();
        }
        let covariance = (covariance + covariance.transpose()) * 0.5;
        if !covariance.iter().all(|c| c.is_finite()) {
            return Err(UncertaintyError::Degenerate);
        }
        let centroid = target
            .iter()
            .fold(Vector3::zeros(), |sum, p| sum + p.coords)
            / 3.0;
        Ok(Self::from_parts(*target_from_source, covariance, centroid))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The analytic frame Jacobian against central differences of the frame
    /// itself (the columns of `R_O` and the origin).
    #[test]
    fn the_frame_jacobian_matches_finite_differences() {
        let points = [
            Point3::new(12.0, -40.0, 7.0),
            Point3::new(310.0, 20.0, -15.0),
            Point3::new(-30.0, 260.0, 40.0),
        ];
        let frame = |points: [Point3; 3]| {
            let v1 = points[1] - points[0];
            let normal = v1.cross(&(points[2] - points[0]));
            let x = v1.normalize();
            let y = normal.normalize();
            (
                Matrix3::from_columns(&[x, y, x.cross(&y)]),
                points[0].coords,
            )
        };
        let (axes, origin) = frame(points);
        let jacobians = frame_jacobians(points).unwrap();
        let step = 1e-4;
        for k in 0..3 {
            for axis in 0..3 {
                let moved = |sign: f64| {
                    let mut moved = points;
                    moved[k][axis] += sign * step;
                    frame(moved)
                };
                let ((plus_axes, plus_origin), (minus_axes, minus_origin)) =
                    (moved(1.0), moved(-1.0));
                let axes_rate = (plus_axes - minus_axes) / (2.0 * step);
                let origin_rate = (plus_origin - minus_origin) / (2.0 * step);
                let theta = jacobians[k].fixed_view::<3, 1>(0, axis).into_owned();
                let tau = jacobians[k].fixed_view::<3, 1>(3, axis).into_owned();
                // δR = [θ]× R and δo = θ × o + τ.
                let predicted_axes = hat(&theta) * axes;
                let predicted_origin = theta.cross(&origin) + tau;
                assert!(
                    (axes_rate - predicted_axes).norm() < 1e-8,
                    "k {k} axis {axis}"
                );
                assert!(
                    (origin_rate - predicted_origin).norm() < 1e-6,
                    "k {k} axis {axis}"
                );
            }
        }
    }

    #[test]
    fn a_collinear_or_badly_indexed_triple_is_refused() {
        let pairs: Vec<PointPair> = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
        ]
        .map(|p| PointPair::from_arrays(p, p))
        .to_vec();
        let noise = NoiseModel::from_fle(0.1).unwrap();
        let identity = Isometry3::identity();
        let fit =
            |triple| RegistrationCovariance::three_point(&pairs, None, &identity, &noise, triple);
        assert!(matches!(fit([0, 1, 2]), Err(UncertaintyError::Degenerate)));
        assert!(matches!(fit([0, 1, 1]), Err(UncertaintyError::Degenerate)));
        assert!(matches!(fit([0, 1, 9]), Err(UncertaintyError::Degenerate)));
        assert!(fit([0, 1, 3]).is_ok());
        let zero_weight = [1.0, 0.0, 1.0, 1.0];
        assert!(matches!(
            RegistrationCovariance::three_point(
                &pairs,
                Some(&zero_weight),
                &identity,
                &noise,
                [0, 1, 3]
            ),
            Err(UncertaintyError::Degenerate)
        ));
    }
}
