//! [`ElementWise`]: the paper's average, kept as the baseline.
//!
//! Marvel & Van Wyk (NIST) combine their registrations `Hₖ = [sₖRₖ, tₖ; 0ᵀ, 1]` by
//! the entry-wise mean
//!
//! ```text
//! H̄ = Σ ŵₖ Hₖ = [A, b; 0ᵀ, 1],   A = Σ ŵₖ sₖ Rₖ,   b = Σ ŵₖ tₖ
//! ```
//!
//! `A` is not a rotation: for inputs spread by θ about a common axis its
//! singular values shrink like `cos θ`-weighted means, so `det A < 1` and
//! `‖AᵀA − I‖_F > 0`, growing roughly with the square of the spread. Mapping a point
//! with `H̄` shrinks it towards the source origin, and `H̄⁻¹` is no longer
//! `[Aᵀ, −Aᵀb]`. This method reports that raw matrix ([`ElementWiseReport`], whose
//! [`AffineMap`] maps exactly as the paper does) and returns its nearest rigid
//! transform: `R = polar(A)` (see [`projection`](crate::projection)), `t = b`
//! — which is the chordal mean, reached the paper's way.

use framereg_core::metrics::orthogonality_defect;
use framereg_core::{Isometry3, Mapping, Matrix3, Matrix4, Point3, Translation3, Vector3};
use serde::{Deserialize, Serialize};

use super::prepared::{rotation_matrix, weight_scale};
use super::{Average, Averager, Prepared, Sample};
use crate::error::FusionError;
use crate::projection::nearest_rotation;
use crate::warning::Warning;

/// The paper's element-wise 4×4 mean and its nearest rigid transform.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementWise;

impl ElementWise {
    /// The registry name, `"elementwise"`.
    pub const NAME: &'static str = "elementwise";

    /// The element-wise mean.
    ///
    /// ```
    /// use framereg_core::{Isometry3, Vector3};
    /// use framereg_fusion::average::{Averager, ElementWise, Sample};
    /// let a = Sample::new(Isometry3::rotation(Vector3::z() * 0.2));
    /// let b = Sample::new(Isometry3::rotation(Vector3::z() * -0.2));
    /// let mean = ElementWise::new().average(&[a, b], None)?;
    /// let raw = mean.element_wise.unwrap();
    /// // The raw mean is shrunk: cos(0.2) on the x-y block.
    /// assert!((raw.determinant - 0.2f64.cos().powi(2)).abs() < 1e-15);
    /// assert!(raw.orthogonality_defect > 0.05);
    /// // Its nearest rigid transform is the identity.
    /// assert!(mean.target_from_source.rotation.angle() < 1e-15);
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn new() -> Self {
        Self
    }
}

/// The raw element-wise mean and how far it is from a rigid transform.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementWiseReport {
    /// `H̄ = Σ ŵₖ Hₖ`, the paper's averaged matrix.
    pub matrix: Matrix4,
    /// `‖AᵀA − I‖_F` of its linear block `A` (0 for a rotation; computed on `A/s̄`
    /// when the inputs carry a scale, `s̄` their geometric mean).
    pub orthogonality_defect: f64,
    /// `det A` (1 for a rotation; `s̄³` for scaled inputs).
    pub determinant: f64,
}

impl ElementWiseReport {
    /// The raw matrix as a [`Mapping`]: what the paper's averaged registration does
    /// to points and poses.
    pub fn mapping(&self) -> AffineMap {
        AffineMap::new(self.matrix)
    }
}

/// A general affine map `x ↦ A x + b` from a 4×4 matrix: the paper's averaged
/// registration as it is actually used (its linear part is not a rotation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AffineMap {
    /// `[A, b; 0ᵀ, 1]`.
    pub matrix: Matrix4,
}

impl AffineMap {
    /// The map of a homogeneous matrix (the bottom row is ignored).
    ///
    /// ```
    /// use framereg_core::{Mapping, Matrix4, Point3};
    /// use framereg_fusion::average::AffineMap;
    /// let map = AffineMap::new(Matrix4::new_scaling(2.0));
    /// assert_eq!(map.map_point(&Point3::new(1.0, 0.0, 0.0)), Point3::new(2.0, 0.0, 0.0));
    /// assert_eq!(map.inverse_map_point(&Point3::new(2.0, 0.0, 0.0)), Some(Point3::new(1.0, 0.0, 0.0)));
    /// ```
    pub fn new(matrix: Matrix4) -> Self {
        Self { matrix }
    }

    fn linear(&self) -> Matrix3 {
        self.matrix.fixed_view::<3, 3>(0, 0).into_owned()
    }

    fn offset(&self) -> Vector3 {
        self.matrix.fixed_view::<3, 1>(0, 3).into_owned()
    }
}

impl Mapping for AffineMap {
    fn map_point(&self, point_in_source: &Point3) -> Point3 {
        Point3::from(self.linear() * point_in_source.coords + self.offset())
    }

    /// The position is mapped by `A x + b`; the orientation by the nearest rotation
    /// of `A` (the paper applies `A` itself, which is not a rotation).
    fn map_pose(&self, pose_in_source: &Isometry3) -> Isometry3 {
        let position = self.map_point(&Point3::from(pose_in_source.translation.vector));
        let rotation = nearest_rotation(&self.linear()).map_or(pose_in_source.rotation, |p| {
            p.rotation * pose_in_source.rotation
        });
        Isometry3::from_parts(Translation3::from(position.coords), rotation)
    }

    fn inverse_map_point(&self, point_in_target: &Point3) -> Option<Point3> {
        let inverse = self.linear().try_inverse()?;
        Some(Point3::from(
            inverse * (point_in_target.coords - self.offset()),
        ))
    }

    fn inverse_map_pose(&self, pose_in_target: &Isometry3) -> Option<Isometry3> {
        let position = self.inverse_map_point(&Point3::from(pose_in_target.translation.vector))?;
        let rotation = nearest_rotation(&self.linear())?.rotation;
        Some(Isometry3::from_parts(
            Translation3::from(position.coords),
            rotation.inverse() * pose_in_target.rotation,
        ))
    }
}

impl Averager for ElementWise {
    fn name(&self) -> &str {
        Self::NAME
    }

    fn average(&self, samples: &[Sample], weights: Option<&[f64]>) -> Result<Average, FusionError> {
        let prepared = Prepared::new(samples, weights)?;
        let mut a = Matrix3::zeros();
        for ((t, s), w) in prepared
            .transforms
            .iter()
            .zip(&prepared.scales)
            .zip(&prepared.weights)
        {
            a += rotation_matrix(&t.rotation) * (s * w);
        }
        let b = prepared.mean_translation();
        let mut matrix = Matrix4::identity();
        matrix.fixed_view_mut::<3, 3>(0, 0).copy_from(&a);
        matrix.fixed_view_mut::<3, 1>(0, 3).copy_from(&b);

        let scale_norm = prepared.geometric_scale();
        let report = ElementWiseReport {
            matrix,
            orthogonality_defect: orthogonality_defect(&(a / scale_norm)),
            determinant: a.determinant(),
        };
        // Scales far from 1 (a subnormal 6.6e-315 made A subnormal and its
        // nearest scale negative; found by fuzzing) are brought near 1 by a power
        // of two `c` for the projection, and the scale divided by it: exactly A
        // when they already are near 1.
        let c = weight_scale(Some(&prepared.scales));
        let a_near_one = if c == 1.0 {
            a
        } else {
            let mut sum = Matrix3::zeros();
            for ((t, s), w) in prepared
                .transforms
                .iter()
                .zip(&prepared.scales)
                .zip(&prepared.weights)
            {
                sum += rotation_matrix(&t.rotation) * (s * c * w);
            }
            sum
        };
        let projection =
            nearest_rotation(&a_near_one).ok_or_else(|| FusionError::non_finite("mean", 0))?;
        // Nearest similarity in the Frobenius norm: s = tr(Rᵀ A)/3; rigid inputs stay rigid.
        let r = rotation_matrix(&projection.rotation);
        let scale = if prepared.all_rigid {
            1.0
        } else {
            (r.transpose() * a_near_one).trace() / 3.0 / c
        };
        if !scale.is_finite() || scale <= 0.0 {
            return Err(FusionError::Singular {
                what: "element-wise mean".into(),
                reason: format!(
                    "the mean of the scaled rotation matrices has no positive finite scale \
                     ({scale:e}): the inputs' rotations cancel"
                ),
            });
        }
        let mean = Isometry3::from_parts(Translation3::from(b), projection.rotation);
        let mut average = prepared.finish(Self::NAME, mean, scale, 0);
        if !projection.is_unique() {
            average.warnings.push(Warning::NonUniqueProjection {
                singular_values: projection.singular_values,
            });
        }
        average
            .extra
            .insert("orthogonality-defect".into(), report.orthogonality_defect);
        average
            .extra
            .insert("determinant".into(), report.determinant);
        average.element_wise = Some(report);
        Ok(average)
    }
}
