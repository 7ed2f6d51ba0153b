//! [`IsotropicLayout`]: the predicted TRE of a layout of points under isotropic
//! noise in closed form, cheap enough to score millions of candidate layouts.
//!
//! With `σ² = FLE²/3` per axis on every point, the first-order covariance of
//! [`RegistrationCovariance`](crate::RegistrationCovariance) about the centroid
//! `c` separates: rotation `σ² (tr S · I − S)⁻¹` (`S = Σᵢ dᵢ dᵢᵀ`, `dᵢ = pᵢ − c`),
//! translation `σ²/N · I`, uncorrelated. At a target `y`, `r = y − c`:
//!
//! ```text
//! TRE²(y) = σ² (3/N + rᵀ A r),   A = tr M · I − M,   M = (tr S · I − S)⁻¹
//! ```
//!
//! (Fitzpatrick, West & Maurer 1998, Eq. 46, in matrix form). `TRE²` is a convex
//! quadratic in `y`, so its mean over a region needs only the region's mean and
//! covariance: `E[TRE²] = σ² (3/N + tr(A (C_R + (ȳ − c)(ȳ − c)ᵀ)))`.

use framereg_core::{Matrix3, Point3, Vector3};

/// A layout's closed-form isotropic TRE (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsotropicLayout {
    centroid: Vector3,
    quadratic: Matrix3,
    count: usize,
    variance_per_axis: f64,
}

/// The mean and covariance (population) of a region's points: what the mean
/// TRE² over the region needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegionMoments {
    /// The mean point.
    pub mean: Vector3,
    /// `(1/n) Σ (y − ȳ)(y − ȳ)ᵀ`.
    pub covariance: Matrix3,
}

impl RegionMoments {
    /// The moments of `points` (`None` when empty).
    ///
    /// ```
    /// use framereg_core::Point3;
    /// use framereg_uncertainty::RegionMoments;
    /// let moments = RegionMoments::of(&[Point3::new(0.0, 0.0, 0.0), Point3::new(2.0, 0.0, 0.0)]).unwrap();
    /// assert_eq!((moments.mean.x, moments.covariance[(0, 0)]), (1.0, 1.0));
    /// ```
    pub fn of(points: &[Point3]) -> Option<Self> {
        if points.is_empty() {
            return None;
        }
        let n = points.len() as f64;
        let mean = points.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / n;
        let covariance = points.iter().fold(Matrix3::zeros(), |s, p| {
            let d = p.coords - mean;
            s + d * d.transpose()
        }) / n;
        Some(Self { mean, covariance })
    }
}

impl IsotropicLayout {
    /// The layout of `points` under an FLE of `fle` (RMS 3-D error of one point).
    /// `None` for fewer than 3 points or points on a line (the rotation about it
    /// is free: the error is unbounded).
    ///
    /// ```
    /// use framereg_core::Point3;
    /// use framereg_uncertainty::IsotropicLayout;
    /// let triangle = [Point3::new(0.0, 0.0, 0.0), Point3::new(300.0, 0.0, 0.0), Point3::new(0.0, 300.0, 0.0)];
    /// let layout = IsotropicLayout::new(&triangle, 0.5).unwrap();
    /// assert!((layout.rms(&Point3::new(100.0, 100.0, 0.0)) - 0.5 / 3f64.sqrt()).abs() < 1e-12);
    /// assert!(IsotropicLayout::new(&triangle[..2], 0.5).is_none());
    /// ```
    pub fn new(points: &[Point3], fle: f64) -> Option<Self> {
        let n = points.len();
        if n < 3 {
            return None;
        }
        let centroid = points.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / n as f64;
        let scatter = points.iter().fold(Matrix3::zeros(), |s, p| {
            let d = p.coords - centroid;
            s + d * d.transpose()
        });
        let rotation_information = Matrix3::identity() * scatter.trace() - scatter;
        // Symmetric positive definite unless the points are on a line: its
        // determinant against the cube of its mean eigenvalue is the test (no
        // iterative eigen-solver: millions of layouts are scored).
        let mean_eigenvalue = rotation_information.trace() / 3.0;
        let determinant = rotation_information.determinant();
        if determinant.is_nan() || determinant <= 1e-12 * mean_eigenvalue.powi(3) {
            return None;
        }
        let inverse = adjugate(&rotation_information) / determinant;
        Some(Self {
            centroid,
            quadratic: Matrix3::identity() * inverse.trace() - inverse,
            count: n,
            variance_per_axis: fle * fle / 3.0,
        })
    }

    /// `TRE²` at `y`.
    pub fn mean_square(&self, y: &Point3) -> f64 {
        let (x, yy, z) = (
            y.x - self.centroid.x,
            y.y - self.centroid.y,
            y.z - self.centroid.z,
        );
        let a = &self.quadratic;
        // rᵀ A r for the symmetric A, written out (the hot loop of placement).
        let quadratic = a[(0, 0)] * x * x
            + a[(1, 1)] * yy * yy
            + a[(2, 2)] * z * z
            + 2.0 * (a[(0, 1)] * x * yy + a[(0, 2)] * x * z + a[(1, 2)] * yy * z);
        self.variance_per_axis * (3.0 / self.count as f64 + quadratic)
    }

    /// The RMS TRE at `y`.
    pub fn rms(&self, y: &Point3) -> f64 {
        self.mean_square(y).sqrt()
    }

    /// The mean of `TRE²` over a region of these moments.
    pub fn region_mean_square(&self, region: &RegionMoments) -> f64 {
        let offset = region.mean - self.centroid;
        let second_moment = region.covariance + offset * offset.transpose();
        self.variance_per_axis
            * (3.0 / self.count as f64 + (self.quadratic * second_moment).trace())
    }
}

/// The adjugate of a 3×3 matrix (`A⁻¹ = adj A / det A`).
fn adjugate(m: &Matrix3) -> Matrix3 {
    let c = |r0: usize, c0: usize, r1: usize, c1: usize| {
        m[(r0, c0)] * m[(r1, c1)] - m[(r0, c1)] * m[(r1, c0)]
    };
    Matrix3::new(
        c(1, 1, 2, 2),
        -c(0, 1, 2, 2),
        c(0, 1, 1, 2),
        -c(1, 0, 2, 2),
        c(0, 0, 2, 2),
        -c(0, 0, 1, 2),
        c(1, 0, 2, 1),
        -c(0, 0, 2, 1),
        c(0, 0, 1, 1),
    )
}
