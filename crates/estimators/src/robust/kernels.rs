//! Robust kernels (M-estimator loss functions) for [`Irls`](super::Irls).
//!
//! An M-estimator (Huber 1964, 1981) minimises `Σ ρ(rᵢ / s)` instead of
//! `Σ rᵢ²`, for a loss `ρ` that grows slower than the square, a residual `rᵢ` and a
//! scale `s`. Iteratively reweighted least squares (Holland & Welsch 1977,
//! "Robust regression using iteratively reweighted least-squares", Comm. Stat.
//! A6(9)) solves it as a sequence of weighted least-squares fits with the weights
//! `w(u) = ρ′(u) / u`, which this module gives in closed form.
//!
//! | kernel | `ρ(u)` | `w(u)` | default `c` |
//! |---|---|---|---|
//! | [`Huber`](Kernel::Huber) | `u²/2` for `u ≤ c`, else `c(u − c/2)` | `min(1, c/u)` | 1.345 |
//! | [`Cauchy`](Kernel::Cauchy) | `(c²/2) ln(1 + (u/c)²)` | `1 / (1 + (u/c)²)` | 2.3849 |
//! | [`GemanMcClure`](Kernel::GemanMcClure) | `(u²/2) / (1 + (u/c)²)` | `1 / (1 + (u/c)²)²` | 2.5 |
//! | [`Tukey`](Kernel::Tukey) | `(c²/6)(1 − (1 − (u/c)²)³)` for `u < c`, else `c²/6` | `(1 − (u/c)²)²` for `u < c`, else 0 | 4.6851 |
//! | [`Welsch`](Kernel::Welsch) | `(c²/2)(1 − e^{−(u/c)²})` | `e^{−(u/c)²}` | 2.9846 |
//! | [`L1`](Kernel::L1) | `u` | `1 / max(u, ε)` | — |
//!
//! The default constants of Huber, Cauchy, Tukey and Welsch are the classical ones
//! giving 95 % asymptotic efficiency on one-dimensional Gaussian residuals
//! (Holland & Welsch 1977; Zhang 1997, "Parameter estimation techniques: a
//! tutorial", Image Vis. Comput. 15(1), Table 1); Open3D's `RobustKernel` has the
//! same weight formulas. Geman–McClure (Geman & McClure 1987) has no classical
//! constant; 2.5 keeps the weight of a one-scale residual at 0.74. A rigid fit's
//! residual is the norm of a 3-vector, larger than a 1-D residual of the same
//! per-axis noise (its median is 1.54 σ rather than 0.67 σ), so these constants
//! down-weight more of the good pairs than in one dimension: efficiency is lost,
//! not accuracy (the noise is symmetric, so the fit stays unbiased).
//!
//! The L1 weight is floored at [`L1_FLOOR`] (in scale units) so that a pair fitted
//! exactly does not divide by zero (Open3D's L1 weight does).

use serde::{Deserialize, Serialize};

/// The L1 weight is `1 / max(u, L1_FLOOR)`.
pub const L1_FLOOR: f64 = 1e-9;

/// A robust loss for [`Irls`](super::Irls); see the [module docs](self) for the
/// formulas.
///
/// ```
/// use framereg_estimators::robust::Kernel;
/// let kernel = Kernel::Cauchy;
/// let c = kernel.default_constant();
/// assert_eq!(kernel.weight(0.0, c), 1.0);
/// assert!((kernel.weight(c, c) - 0.5).abs() < 1e-15);
/// assert_eq!("gm".parse::<Kernel>()?, Kernel::GemanMcClure);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
#[non_exhaustive]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kernel {
    /// Huber (1964): quadratic near zero, linear beyond `c`; convex.
    Huber,
    /// Cauchy (Lorentzian): weight `1 / (1 + (u/c)²)`; the default.
    #[default]
    Cauchy,
    /// Geman–McClure (1987): redescending, weight `1 / (1 + (u/c)²)²`.
    #[serde(rename = "gm", alias = "geman-mcclure")]
    GemanMcClure,
    /// Tukey's biweight (Beaton & Tukey 1974): weight 0 beyond `c`.
    Tukey,
    /// Welsch (Dennis & Welsch 1978): weight `e^{−(u/c)²}`.
    Welsch,
    /// Least absolute deviations: the sum of distances (convex).
    L1,
}

impl Kernel {
    /// Every kernel, in the order of the module docs' table.
    pub const ALL: [Kernel; 6] = [
        Kernel::Huber,
        Kernel::Cauchy,
        Kernel::GemanMcClure,
        Kernel::Tukey,
        Kernel::Welsch,
        Kernel::L1,
    ];

    /// The name the registry and the command line use (`huber`, `cauchy`, `gm`,
    /// `tukey`, `welsch`, `l1`).
    pub const fn name(self) -> &'static str {
        match self {
            Kernel::Huber => "huber",
            Kernel::Cauchy => "cauchy",
            Kernel::GemanMcClure => "gm",
            Kernel::Tukey => "tukey",
            Kernel::Welsch => "welsch",
            Kernel::L1 => "l1",
        }
    }

    /// The default tuning constant `c` (in scale units; unused by L1, which
    /// returns 1).
    pub const fn default_constant(self) -> f64 {
        match self {
            Kernel::Huber => 1.345,
            Kernel::Cauchy => 2.3849,
            Kernel::GemanMcClure => 2.5,
            Kernel::Tukey => 4.6851,
            Kernel::Welsch => 2.9846,
            Kernel::L1 => 1.0,
        }
    }

    /// Whether the loss is convex (one minimum: IRLS converges to it from anywhere).
    pub const fn is_convex(self) -> bool {
        matches!(self, Kernel::Huber | Kernel::L1)
    }

    /// The IRLS weight `w(u) = ρ′(u)/u` of a residual of `u ≥ 0` scale units with
    /// tuning constant `c > 0`.
    ///
    /// ```
    /// use framereg_estimators::robust::Kernel;
    /// assert_eq!(Kernel::Huber.weight(2.69, 1.345), 0.5);
    /// assert_eq!(Kernel::Tukey.weight(5.0, 4.6851), 0.0);
    /// assert_eq!(Kernel::L1.weight(4.0, 1.0), 0.25);
    /// ```
    #[inline]
    pub fn weight(self, u: f64, c: f64) -> f64 {
        let x = u / c;
        match self {
            Kernel::Huber => {
                if u <= c {
                    1.0
                } else {
                    c / u
                }
            }
            Kernel::Cauchy => 1.0 / (1.0 + x * x),
            Kernel::GemanMcClure => {
                let d = 1.0 + x * x;
                1.0 / (d * d)
            }
            Kernel::Tukey => {
                if x < 1.0 {
                    let d = 1.0 - x * x;
                    d * d
                } else {
                    0.0
                }
            }
            Kernel::Welsch => (-(x * x)).exp(),
            Kernel::L1 => 1.0 / u.max(L1_FLOOR),
        }
    }

    /// The loss `ρ(u)` (with `ρ(0) = 0` and `ρ′(u) = u w(u)`).
    ///
    /// ```
    /// use framereg_estimators::robust::Kernel;
    /// for kernel in Kernel::ALL {
    ///     let c = kernel.default_constant();
    ///     let (u, h) = (1.7, 1e-6);
    ///     let slope = (kernel.loss(u + h, c) - kernel.loss(u - h, c)) / (2.0 * h);
    ///     assert!((slope - u * kernel.weight(u, c)).abs() < 1e-6, "{kernel:?}");
    /// }
    /// ```
    #[inline]
    pub fn loss(self, u: f64, c: f64) -> f64 {
        let x = u / c;
        match self {
            Kernel::Huber => {
                if u <= c {
                    0.5 * u * u
                } else {
                    c * (u - 0.5 * c)
                }
            }
            Kernel::Cauchy => 0.5 * c * c * (x * x).ln_1p(),
            Kernel::GemanMcClure => 0.5 * u * u / (1.0 + x * x),
            Kernel::Tukey => {
                if x < 1.0 {
                    let d = 1.0 - x * x;
                    c * c / 6.0 * (1.0 - d * d * d)
                } else {
                    c * c / 6.0
                }
            }
            Kernel::Welsch => 0.5 * c * c * (-(-(x * x)).exp_m1()),
            Kernel::L1 => u,
        }
    }
}

impl std::fmt::Display for Kernel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Kernel {
    type Err = framereg_core::RegistrationError;

    /// Parses a kernel name, ignoring ASCII case (`geman-mcclure` is accepted for
    /// `gm`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let wanted = s.trim().to_ascii_lowercase();
        if wanted == "geman-mcclure" {
            return Ok(Kernel::GemanMcClure);
        }
        Kernel::ALL
            .into_iter()
            .find(|k| k.name() == wanted)
            .ok_or_else(|| {
                framereg_core::RegistrationError::invalid_parameter(
                    "kernel",
                    format!("unknown kernel `{s}`; choose huber, cauchy, gm, tukey, welsch or l1"),
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Golden weights at r = 0.98, c = 1 (the point Open3D's `RobustKernel` test
    /// uses), from the closed forms.
    #[test]
    fn golden_weights() {
        let u = 0.98;
        assert!((Kernel::Huber.weight(u, 1.0) - 1.0).abs() < 1e-15);
        assert!((Kernel::Cauchy.weight(u, 1.0) - 1.0 / (1.0 + 0.9604)).abs() < 1e-15);
        assert!((Kernel::Tukey.weight(u, 1.0) - (1.0 - 0.9604f64).powi(2)).abs() < 1e-15);
        assert!((Kernel::L1.weight(u, 1.0) - 1.0 / 0.98).abs() < 1e-15);
        assert!((Kernel::GemanMcClure.weight(u, 1.0) - 1.0 / 1.9604f64.powi(2)).abs() < 1e-15);
        assert!((Kernel::Welsch.weight(u, 1.0) - (-0.9604f64).exp()).abs() < 1e-15);
    }

    #[test]
    fn weights_are_in_unit_range_and_decrease() {
        for kernel in Kernel::ALL.into_iter().filter(|k| *k != Kernel::L1) {
            let c = kernel.default_constant();
            let mut previous = 1.0;
            for step in 0..200 {
                let w = kernel.weight(step as f64 * 0.05, c);
                assert!((0.0..=1.0).contains(&w) && w <= previous, "{kernel:?}");
                previous = w;
            }
        }
    }
}
