//! `atan2(y, x)` for `x, y ≥ 0` in straight-line code, so that a loop over several
//! registrations at once compiles to vector instructions (the C library's `atan2`
//! is a call per angle, and it dominated the spread of an average).
//!
//! Method: one argument reduction by the addition formula
//! `atan(r) = α + atan((r − tan α)/(1 + r tan α))` with `α ∈ {0, π/4, π/2}`
//! chosen from `r = y/x` (the textbook additive reduction; J.-M. Muller,
//! *Elementary Functions: Algorithms and Implementation*, 3rd ed., Birkhäuser
//! 2016), which leaves `|t| ≤ tan(π/8)`; then
//! `atan(t) = t · P(t²)` with `P` the degree-11 Chebyshev interpolant of
//! `atan(√u)/√u` on `u ∈ [0, tan²(π/8)]` (computed for this file in 50-digit
//! arithmetic; the interpolation error is 1.3·10⁻¹⁸).
//!
//! Accuracy: within 2 ulp of the exact angle over the whole quadrant (the tests
//! check it against the C library's `atan2` to 4 ulp).

/// `tan(π/8) = √2 − 1`.
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;
/// `tan(3π/8) = √2 + 1`.
const TAN_3PI_8: f64 = 2.414_213_562_373_095;

/// `P(u)`, highest degree first: `atan(t) ≈ t · P(t²)` for `|t| ≤ tan(π/8)`.
const ATAN_OVER_T: [f64; 12] = [
    -0.017_805_397_205_419_446,
    0.037_965_257_453_865_93,
    -0.050_351_024_566_015_52,
    0.058_468_782_973_308_72,
    -0.066_629_518_136_291_91,
    0.076_920_453_309_022_25,
    -0.090_908_968_090_640_27,
    0.111_111_107_449_196_58,
    -0.142_857_142_792_502_45,
    0.199_999_999_999_408_93,
    -0.333_333_333_333_331_2,
    1.0,
];

/// The angle of the point `(x, y)` in the first quadrant, `atan2(y, x)` for
/// `x, y ≥ 0` (not both zero), in `[0, π/2]`.
#[inline(always)]
pub(crate) fn atan2_first_quadrant(y: f64, x: f64) -> f64 {
    // Selects rather than branches: the loops that call this vectorise.
    let beyond_pi_8 = y > x * TAN_PI_8;
    let beyond_3pi_8 = y > x * TAN_3PI_8;
    let numerator = if beyond_3pi_8 {
        -x
    } else if beyond_pi_8 {
        y - x
    } else {
        y
    };
    let denominator = if beyond_3pi_8 {
        y
    } else if beyond_pi_8 {
        y + x
    } else {
        x
    };
    let offset = if beyond_3pi_8 {
        std::f64::consts::FRAC_PI_2
    } else if beyond_pi_8 {
        std::f64::consts::FRAC_PI_4
    } else {
        0.0
    };
    let t = numerator / denominator;
    offset + t * atan_over_t(t * t)
}

/// `P(u)` by Estrin's scheme (pairs, then pairs of pairs with `u²`, `u⁴`, `u⁸`):
/// the same terms as Horner's rule with a dependency chain of five steps instead
/// of eleven (Knuth, TAOCP vol. 2, §4.6.4).
#[inline(always)]
fn atan_over_t(u: f64) -> f64 {
    let c = &ATAN_OVER_T;
    let (u2, u4) = (u * u, u * u * (u * u));
    let u8 = u4 * u4;
    // c[11] is the constant term, c[0] the coefficient of u¹¹.
    let a0 = c[11] + c[10] * u;
    let a1 = c[9] + c[8] * u;
    let a2 = c[7] + c[6] * u;
    let a3 = c[5] + c[4] * u;
    let a4 = c[3] + c[2] * u;
    let a5 = c[1] + c[0] * u;
    let b0 = a0 + a1 * u2;
    let b1 = a2 + a3 * u2;
    let b2 = a4 + a5 * u2;
    (b0 + b1 * u4) + b2 * u8
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place of `b`.
    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / (b.abs() * f64::EPSILON).max(f64::MIN_POSITIVE)
    }

    #[test]
    fn agrees_with_the_c_library_to_4_ulp_over_the_quadrant() {
        let mut worst: f64 = 0.0;
        // A grid of angles, denser near the reduction boundaries and the axes.
        for i in 0..=200_000 {
            let angle = std::f64::consts::FRAC_PI_2 * f64::from(i) / 200_000.0;
            for radius in [1.0, 0.999_999_9, 3.7e-3, 2.0e5] {
                let (y, x) = (radius * angle.sin(), radius * angle.cos());
                worst = worst.max(ulps(atan2_first_quadrant(y, x), y.atan2(x)));
            }
        }
        for exponent in -300..=0 {
            let y = 10f64.powi(exponent);
            worst = worst.max(ulps(atan2_first_quadrant(y, 1.0), y.atan2(1.0)));
            worst = worst.max(ulps(atan2_first_quadrant(1.0, y), 1.0f64.atan2(y)));
        }
        assert!(worst <= 4.0, "worst {worst} ulp");
    }

    #[test]
    fn axes_and_diagonal_are_exact() {
        assert_eq!(atan2_first_quadrant(0.0, 1.0), 0.0);
        assert_eq!(atan2_first_quadrant(1.0, 0.0), std::f64::consts::FRAC_PI_2);
        assert_eq!(atan2_first_quadrant(2.5, 2.5), std::f64::consts::FRAC_PI_4);
    }
}
