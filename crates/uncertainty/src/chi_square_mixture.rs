//! The distribution of a squared 3-D Gaussian error, `‖e‖² = Σₖ λₖ zₖ²`: a weighted
//! sum of three independent χ²₁ variables (`λₖ` the eigenvalues of the error's
//! covariance, `zₖ ~ N(0, 1)`), and its quantiles.
//!
//! Only when the three `λₖ` are equal is `‖e‖²/λ` a χ²₃ variable; a TRE covariance
//! is rarely isotropic, so a radius from the χ²₃ (or a Gaussian) quantile is wrong
//! by up to the ratio of the χ²₃ and χ²₁ quantiles (√(7.81/3.84) ≈ 1.43 at 95 %).
//!
//! # The CDF, exactly, as a smooth integral over the sphere
//! Write `z = r u` with `r² ~ χ²₃` independent of the direction `u`, uniform on the
//! unit sphere. Then `‖e‖² = r² h(u)` with `h(u) = Σₖ λₖ uₖ²`, and
//!
//! ```text
//! P(‖e‖² ≤ x) = E_u[ F₃(x / h(u)) ],   F₃(t) = P(χ²₃ ≤ t) = erf(√(t/2)) − √(2t/π) e^(−t/2)
//! ```
//!
//! (the same conditioning on the direction that Ruben (1962, "Probability content
//! of regions under spherical normal distributions, IV", Ann. Math. Statist. 33)
//! builds his series on). The integrand is smooth and even in every `uₖ`, so one
//! octant suffices; it is integrated by a Gauss–Legendre product rule in `cos θ`
//! and `φ`. For covariances whose eigenvalue ratio is below about 10⁴ the CDF is
//! exact to about 10⁻¹⁰; a zero eigenvalue (a degenerate direction) is exact too.
//! The quantile is found by Newton's method on the CDF (its density comes from
//! the same pass), safeguarded by the bracket `[λ_max χ²₁(p), λ_max χ²₃(p)]`,
//! which always holds it.

use std::sync::OnceLock;

use framereg_core::Matrix3;

use crate::error::UncertaintyError;

/// Gauss–Legendre nodes per angle of the sphere integral.
const NODES: usize = 32;

/// Bisection steps of the χ² quantiles (the bracket shrinks by 2⁻⁸⁰).
const BISECTION_STEPS: usize = 80;

/// The most steps of the safeguarded Newton iteration of the mixture quantile
/// (it typically stops after 4 to 6).
const NEWTON_STEPS: usize = 60;

/// `P(Σₖ λₖ zₖ² ≤ x)` for the non-negative `weights` `λ` and independent `zₖ ~ N(0, 1)`.
///
/// ```
/// use framereg_uncertainty::weighted_chi_square_cdf;
/// // Three equal weights: a scaled χ²₃, whose 95 % point is 7.8147.
/// let p = weighted_chi_square_cdf([2.0, 2.0, 2.0], 2.0 * 7.814727903251178);
/// assert!((p - 0.95).abs() < 1e-9);
/// ```
pub fn weighted_chi_square_cdf(weights: [f64; 3], x: f64) -> f64 {
    cdf_and_density(weights, x).0
}

/// `P(Σ λₖ zₖ² ≤ x)` and its density at `x`, `E_u[f₃(x/h(u))/h(u)]`, in one pass
/// over the sphere rule.
fn cdf_and_density(weights: [f64; 3], x: f64) -> (f64, f64) {
    if x <= 0.0 {
        return (0.0, 0.0);
    }
    let [a, b, c] = weights.map(|w| w.max(0.0));
    if a + b + c == 0.0 {
        return (1.0, 0.0);
    }
    let rule = gauss_legendre_unit();
    let half_pi = std::f64::consts::FRAC_PI_2;
    let (mut cdf, mut density) = (0.0, 0.0);
    for (&node_phi, &weight_phi) in rule.nodes.iter().zip(&rule.weights) {
        let phi = half_pi * node_phi;
        let (sin_phi, cos_phi) = phi.sin_cos();
        let in_plane = a * cos_phi * cos_phi + b * sin_phi * sin_phi;
        let (mut inner_cdf, mut inner_density) = (0.0, 0.0);
        for (&cos_theta, &weight_theta) in rule.nodes.iter().zip(&rule.weights) {
            let h = (1.0 - cos_theta * cos_theta) * in_plane + c * cos_theta * cos_theta;
            if h > 0.0 {
                let t = x / h;
                inner_cdf += weight_theta * chi_square_3_cdf(t);
                inner_density += weight_theta * chi_square_3_density(t) / h;
            } else {
                inner_cdf += weight_theta;
            }
        }
        cdf += weight_phi * inner_cdf;
        density += weight_phi * inner_density;
    }
    // The mean over the octant, uniform in φ ∈ [0, π/2] and in cos θ ∈ [0, 1]
    // (Archimedes: the sphere's area is uniform in cos θ).
    (cdf.clamp(0.0, 1.0), density.max(0.0))
}

/// The `probability` quantile of `Σₖ λₖ zₖ²` (see [`weighted_chi_square_cdf`]).
///
/// # Errors
/// [`UncertaintyError::InvalidProbability`] outside (0, 1).
///
/// ```
/// use framereg_uncertainty::weighted_chi_square_quantile;
/// // One weight: a scaled χ²₁, whose 95 % point is 3.8415 (1.96²).
/// let x = weighted_chi_square_quantile([4.0, 0.0, 0.0], 0.95)?;
/// assert!((x - 4.0 * 3.841458820694124).abs() < 1e-6);
/// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
/// ```
pub fn weighted_chi_square_quantile(
    weights: [f64; 3],
    probability: f64,
) -> Result<f64, UncertaintyError> {
    if !(probability > 0.0 && probability < 1.0) {
        return Err(UncertaintyError::InvalidProbability { value: probability });
    }
    let largest = weights.iter().fold(0.0_f64, |m, &w| m.max(w));
    if largest == 0.0 {
        return Ok(0.0);
    }
    // Σ λₖ zₖ² lies between λ_max z₁² and λ_max χ²₃: so does its quantile.
    // Newton's method on the CDF, kept inside the shrinking bracket (a step that
    // leaves it bisects instead).
    let mut low = largest * chi_square_quantile(1, probability);
    let mut high = largest * chi_square_quantile(3, probability);
    let mut x = 0.5 * (low + high);
    for _ in 0..NEWTON_STEPS {
        let (cdf, density) = cdf_and_density(weights, x);
        if cdf < probability {
            low = x;
        } else {
            high = x;
        }
        let newton = if density > 0.0 {
            x - (cdf - probability) / density
        } else {
            f64::NAN
        };
        let next = if newton > low && newton < high {
            newton
        } else {
            0.5 * (low + high)
        };
        if (next - x).abs() <= 1e-13 * x || high - low <= 1e-13 * high {
            return Ok(next);
        }
        x = next;
    }
    Ok(x)
}

/// The radius that holds a zero-mean Gaussian 3-D error of `covariance` with
/// `probability`: the square root of the quantile of `‖e‖²`.
///
/// # Errors
/// [`UncertaintyError::InvalidProbability`] outside (0, 1).
///
/// ```
/// use framereg_core::Matrix3;
/// use framereg_uncertainty::radius_of;
/// let isotropic = Matrix3::identity() * 0.01; // σ = 0.1 per axis
/// let r = radius_of(&isotropic, 0.95)?;
/// assert!((r - 0.1 * 7.814727903251178_f64.sqrt()).abs() < 1e-9);
/// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
/// ```
pub fn radius_of(covariance: &Matrix3, probability: f64) -> Result<f64, UncertaintyError> {
    let symmetric = (covariance + covariance.transpose()) * 0.5;
    let eigenvalues = symmetric.symmetric_eigenvalues();
    let weights = [eigenvalues[0], eigenvalues[1], eigenvalues[2]].map(|l| l.max(0.0));
    Ok(weighted_chi_square_quantile(weights, probability)?.sqrt())
}

/// `P(χ²₃ ≤ t)`.
fn chi_square_3_cdf(t: f64) -> f64 {
    regularized_lower_gamma(1.5, 0.5 * t)
}

/// The χ²₃ density, `√t e^(−t/2) / √(2π)`.
fn chi_square_3_density(t: f64) -> f64 {
    (t.sqrt() * (-0.5 * t).exp()) / (2.0 * std::f64::consts::PI).sqrt()
}

/// `P(χ²_dof ≤ x)`, `dof` = 1, 2 or 3.
fn chi_square_cdf(dof: u32, x: f64) -> f64 {
    regularized_lower_gamma(0.5 * f64::from(dof), 0.5 * x)
}

/// The `probability` quantile of χ²_dof by bisection on its CDF (monotone).
pub(crate) fn chi_square_quantile(dof: u32, probability: f64) -> f64 {
    let (mut low, mut high) = (0.0, 1.0);
    while chi_square_cdf(dof, high) < probability {
        high *= 2.0;
    }
    for _ in 0..BISECTION_STEPS {
        let middle = 0.5 * (low + high);
        if chi_square_cdf(dof, middle) < probability {
            low = middle;
        } else {
            high = middle;
        }
    }
    0.5 * (low + high)
}

/// The regularized lower incomplete gamma function `P(a, x)` for `a` = ½, 1, 3/2,
/// by its power series (Abramowitz & Stegun 6.5.29) for `x < a + 40`, and by the
/// continued fraction of `Q(a, x)` (A&S 6.5.31, Lentz's evaluation) beyond.
fn regularized_lower_gamma(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let log_prefactor = a * x.ln() - x - ln_gamma_half_integer(a);
    if x < a + 1.0 {
        // P(a, x) = x^a e^-x / Γ(a + 1) Σₙ xⁿ / ((a+1)…(a+n)).
        let mut term = 1.0 / a;
        let mut sum = term;
        let mut n = 1.0;
        while term > sum * 1e-17 {
            term *= x / (a + n);
            sum += term;
            n += 1.0;
        }
        (log_prefactor.exp() * sum).min(1.0)
    } else {
        // Q(a, x) = x^a e^-x · 1/(x + 1 − a − 1·(1−a)/(x + 3 − a − …)).
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut fraction = d;
        for i in 1..500 {
            let i = f64::from(i);
            let an = -i * (i - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let delta = d * c;
            fraction *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        (1.0 - log_prefactor.exp() * fraction).max(0.0)
    }
}

/// `ln Γ(a)` for `a` a positive multiple of ½ (exact recurrences from Γ(½) = √π
/// and Γ(1) = 1).
fn ln_gamma_half_integer(a: f64) -> f64 {
    let mut value = if (a.fract() - 0.5).abs() < 1e-12 {
        0.5 * std::f64::consts::PI.ln()
    } else {
        0.0
    };
    let mut z = if (a.fract() - 0.5).abs() < 1e-12 {
        0.5
    } else {
        1.0
    };
    while z < a - 1e-12 {
        value += z.ln();
        z += 1.0;
    }
    value
}

/// Gauss–Legendre nodes and weights on [0, 1].
struct Rule {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

/// The [`NODES`]-point Gauss–Legendre rule on [0, 1], the weights summing to 1,
/// computed once by Newton's method on the three-term Legendre recurrence.
fn gauss_legendre_unit() -> &'static Rule {
    static RULE: OnceLock<Rule> = OnceLock::new();
    RULE.get_or_init(|| {
        let n = NODES;
        let mut nodes = Vec::with_capacity(n);
        let mut weights = Vec::with_capacity(n);
        for i in 0..n {
            // Tricomi's first guess of the i-th root on [−1, 1].
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut derivative = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let k = k as f64;
                    let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                derivative = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let step = p1 / derivative;
                x -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            let weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
            nodes.push(0.5 * (x + 1.0));
            weights.push(weight);
        }
        // On [−1, 1] the weights sum to 2; scaled to sum to 1 each sum is a mean.
        let scale: f64 = weights.iter().sum();
        for w in &mut weights {
            *w /= scale;
        }
        Rule { nodes, weights }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chi_square_quantiles_match_tables() {
        // NIST/SEMATECH tables of the χ² distribution.
        assert!((chi_square_quantile(1, 0.95) - 3.841458820694124).abs() < 1e-9);
        assert!((chi_square_quantile(2, 0.95) - 5.991464547107979).abs() < 1e-9);
        assert!((chi_square_quantile(3, 0.95) - 7.814727903251178).abs() < 1e-9);
        assert!((chi_square_quantile(3, 0.999) - 16.26623619623813).abs() < 1e-8);
    }

    #[test]
    fn mixture_reduces_to_chi_square_with_one_two_or_three_equal_weights() {
        let cases = [
            ([3.0, 0.0, 0.0], 3.841458820694124),
            ([0.0, 3.0, 3.0], 5.991464547107979),
            ([3.0, 3.0, 3.0], 7.814727903251178),
        ];
        for (weights, chi) in cases {
            let quantile = weighted_chi_square_quantile(weights, 0.95).unwrap();
            assert!(
                (quantile - 3.0 * chi).abs() < 1e-8 * chi,
                "{weights:?}: {quantile} vs {}",
                3.0 * chi
            );
        }
    }

    #[test]
    fn mixture_cdf_matches_a_sampled_distribution() {
        // P(1·z1² + 0.2·z2² + 0.05·z3² <= 2) by a deterministic quasi-grid of
        // normal quantiles would be heavy; the two-term closed form instead:
        // P(a z1² + b z2² <= x) = (1/2π)∫ (1 − exp(−x / (2(a cos²ψ + b sin²ψ)))) dψ.
        let (a, b, x) = (1.0, 0.2, 2.0);
        let steps = 20_000;
        let exact: f64 = (0..steps)
            .map(|i| {
                let psi = std::f64::consts::TAU * (i as f64 + 0.5) / steps as f64;
                let h = a * psi.cos().powi(2) + b * psi.sin().powi(2);
                1.0 - (-x / (2.0 * h)).exp()
            })
            .sum::<f64>()
            / steps as f64;
        let cdf = weighted_chi_square_cdf([a, b, 0.0], x);
        assert!((cdf - exact).abs() < 1e-9, "{cdf} vs {exact}");
    }

    #[test]
    fn mixture_cdf_is_accurate_for_anisotropic_weights() {
        // The two-term closed form at the 95 % point, for eigenvalue ratios up to 10⁴.
        for ratio in [1.0, 5.0, 100.0, 1e4] {
            let (a, b) = (1.0, 1.0 / ratio);
            let x = weighted_chi_square_quantile([a, b, 0.0], 0.95).unwrap();
            let steps = 200_000;
            let exact: f64 = (0..steps)
                .map(|i| {
                    let psi = std::f64::consts::TAU * (i as f64 + 0.5) / steps as f64;
                    let h = a * psi.cos().powi(2) + b * psi.sin().powi(2);
                    1.0 - (-x / (2.0 * h)).exp()
                })
                .sum::<f64>()
                / steps as f64;
            assert!((exact - 0.95).abs() < 1e-6, "ratio {ratio}: {exact}");
        }
    }

    #[test]
    fn bad_probabilities_are_refused() {
        for p in [0.0, 1.0, -0.5, f64::NAN] {
            assert!(matches!(
                weighted_chi_square_quantile([1.0, 1.0, 1.0], p),
                Err(UncertaintyError::InvalidProbability { .. })
            ));
        }
    }
}
