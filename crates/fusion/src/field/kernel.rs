//! Kernels: the covariance functions of the Gaussian process and the radial basis
//! functions of the thin-plate spline.
//!
//! Gaussian-process kernels (C. E. Rasmussen & C. K. I. Williams, *Gaussian
//! Processes for Machine Learning*, MIT Press 2006, Eqs. 4.9 and 4.17), for the
//! distance `r = ‖x − x'‖`, length scale `ℓ` and signal variance `σ_f²`:
//!
//! ```text
//! squared exponential   k(r) = σ_f² exp(−r²/2ℓ²)                        (C^∞ fields)
//! Matérn ν = 3/2        k(r) = σ_f² (1 + √3 r/ℓ) exp(−√3 r/ℓ)             (once differentiable)
//! Matérn ν = 5/2        k(r) = σ_f² (1 + √5 r/ℓ + 5r²/3ℓ²) exp(−√5 r/ℓ)   (twice differentiable)
//! ```
//!
//! Polyharmonic radial basis functions (J. Duchon, "Splines minimizing
//! rotation-invariant semi-norms in Sobolev spaces", 1977; G. Wahba, *Spline Models
//! for Observational Data*, SIAM 1990), each conditionally positive definite of
//! order 2, hence paired with a linear polynomial tail:
//!
//! ```text
//! thin plate (3-D)     φ(r) = −r          minimises the bending energy ∫ ‖∇²f‖² in R³
//! cubic                φ(r) = r³
//! thin plate (2-D)     φ(r) = r² ln r     the classical surface spline
//! ```
//!
//! (The sign of `−r` makes `φ` conditionally *positive* definite, so the smoothing
//! term `λ I` regularises rather than destabilises the system.)

use serde::{Deserialize, Serialize};

/// A Gaussian-process covariance function (stationary, isotropic).
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename_all = "kebab-case")]
pub enum KernelKind {
    /// `σ_f² exp(−r²/2ℓ²)`: infinitely smooth fields (the default).
    #[default]
    SquaredExponential,
    /// Matérn ν = 3/2: rougher fields, once differentiable.
    Matern32,
    /// Matérn ν = 5/2: twice differentiable; a common compromise.
    Matern52,
}

impl KernelKind {
    /// The correlation `k(r)/σ_f²` at squared distance `r2`, length scale `ℓ`.
    ///
    /// ```
    /// use framereg_fusion::field::KernelKind;
    /// for kind in [KernelKind::SquaredExponential, KernelKind::Matern32, KernelKind::Matern52] {
    ///     assert_eq!(kind.correlation(0.0, 2.0), 1.0);
    ///     assert!(kind.correlation(100.0, 2.0) < 0.01);
    /// }
    /// ```
    #[inline]
    pub fn correlation(self, r2: f64, length_scale: f64) -> f64 {
        match self {
            KernelKind::SquaredExponential => (-0.5 * r2 / (length_scale * length_scale)).exp(),
            KernelKind::Matern32 => {
                let a = 3f64.sqrt() * r2.sqrt() / length_scale;
                (1.0 + a) * (-a).exp()
            }
            KernelKind::Matern52 => {
                let a = 5f64.sqrt() * r2.sqrt() / length_scale;
                (1.0 + a + a * a / 3.0) * (-a).exp()
            }
        }
    }

    /// The registry-style name, e.g. `"squared-exponential"`.
    pub fn name(self) -> &'static str {
        match self {
            KernelKind::SquaredExponential => "squared-exponential",
            KernelKind::Matern32 => "matern32",
            KernelKind::Matern52 => "matern52",
        }
    }
}

/// A polyharmonic radial basis function for the thin-plate spline.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename_all = "kebab-case")]
pub enum Polyharmonic {
    /// `φ(r) = −r`, the thin-plate (biharmonic) spline of three dimensions (the
    /// default).
    #[default]
    ThinPlate,
    /// `φ(r) = r³`, smoother (the triharmonic spline of three dimensions).
    Cubic,
    /// `φ(r) = r² ln r`, the thin-plate spline of two dimensions.
    ThinPlateLog,
}

impl Polyharmonic {
    /// `φ` at squared distance `r2`.
    ///
    /// ```
    /// use framereg_fusion::field::Polyharmonic;
    /// assert_eq!(Polyharmonic::ThinPlate.phi(4.0), -2.0);
    /// assert_eq!(Polyharmonic::Cubic.phi(4.0), 8.0);
    /// assert_eq!(Polyharmonic::ThinPlateLog.phi(0.0), 0.0);
    /// ```
    #[inline]
    pub fn phi(self, r2: f64) -> f64 {
        match self {
            Polyharmonic::ThinPlate => -r2.sqrt(),
            Polyharmonic::Cubic => r2 * r2.sqrt(),
            Polyharmonic::ThinPlateLog => {
                if r2 > 0.0 {
                    0.5 * r2 * r2.ln()
                } else {
                    0.0
                }
            }
        }
    }
}
