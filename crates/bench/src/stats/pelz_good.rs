//! The Pelz–Good asymptotic series for the two-sided one-sample
//! Kolmogorov–Smirnov CDF `P(Dₙ ≤ d)` (private; used by
//! [`kstwo_sf`](super::kstwo_sf) for `n > 140` and small `n·d²`, as Simard &
//! L'Ecuyer (2011) prescribe).
//!
//! Li-Chien (1956) and Korolyuk (1960) expanded `P(Dₙ ≤ d) ≈ K₀(z) +
//! K₁(z)/√n + K₂(z)/n + K₃(z)/n^{3/2}` with `z = d√n`; Pelz & Good (1976)
//! transformed each `Kᵢ` with Jacobi's theta-function identity into a
//! series in `q = exp(−π²/(8z²))` that converges fast for small `z`. This
//! follows SciPy's `_kolmogn_PelzGood` (`scipy/stats/_ksstats.py`) term by
//! term, including its Horner evaluation over odd integers.
//!
//! References:
//! - Pelz, W. & Good, I. J. (1976), "Approximating the lower tail-areas of
//!   the Kolmogorov–Smirnov one-sample statistic", *J. R. Stat. Soc. B*
//!   38(2), 152–156.
//! - Simard, R. & L'Ecuyer, P. (2011), *J. Stat. Softw.* 39(11), §2.3.

use std::f64::consts::PI;

/// `exp` of anything below this is zero.
const MIN_LOG: f64 = -708.0;

/// `P(Dₙ ≤ d)` by the Pelz–Good series.
pub(crate) fn kolmogorov_cdf_pelz_good(n: u64, d: f64) -> f64 {
    if d <= 0.0 {
        return 0.0;
    }
    if d >= 1.0 {
        return 1.0;
    }
    let nf = n as f64;
    let z = nf.sqrt() * d;
    let (z2, z3, z4, z6) = (z.powf(2.0), z.powf(3.0), z.powf(4.0), z.powf(6.0));
    let pi2 = PI * PI;
    let pi4 = pi2 * pi2;
    let pi6 = pi4 * pi2;
    let sqrt2pi = (2.0 * PI).sqrt();

    let qlog = -pi2 / 8.0 / z2;
    if qlog < MIN_LOG {
        return 0.0;
    }
    let q = qlog.exp();

    // Coefficients of the terms in the sums for K₁, K₂ and K₃.
    let k1a = -z2;
    let k1b = pi2 / 4.0;
    let k2a = 6.0 * z6 + 2.0 * z4;
    let k2b = (2.0 * z4 - 5.0 * z2) * pi2 / 4.0;
    let k2c = pi4 * (1.0 - 2.0 * z2) / 16.0;
    let k3d = pi6 * (5.0 - 30.0 * z2) / 64.0;
    let k3c = pi4 * (-60.0 * z2 + 212.0 * z4) / 16.0;
    let k3b = pi2 * (135.0 * z4 - 96.0 * z6) / 4.0;
    let k3a = -30.0 * z6 - 90.0 * z.powf(8.0);

    // Horner scheme for Σ cₖ q^((2k−1)²), k = maxk … 1.
    let mut k0to3 = [0.0_f64; 4];
    let maxk = (16.0 * z / PI).ceil() as i64;
    for k in (1..=maxk).rev() {
        let m = (2 * k - 1) as f64;
        let (m2, m4, m6) = (m * m, m.powi(4), m.powi(6));
        let qpower = q.powf((8 * k) as f64);
        let coeffs = [
            1.0,
            k1a + k1b * m2,
            k2a + k2b * m2 + k2c * m4,
            k3a + k3b * m2 + k3c * m4 + k3d * m6,
        ];
        for (acc, c) in k0to3.iter_mut().zip(coeffs) {
            *acc = *acc * qpower + c;
        }
    }
    let denominators = [z, 6.0 * z4, 72.0 * z.powf(7.0), 6480.0 * z.powf(10.0)];
    for (acc, den) in k0to3.iter_mut().zip(denominators) {
        *acc = *acc * q * sqrt2pi / den;
    }

    // The remaining sums over all integers k (K₂ and K₃ only).
    let q = (-pi2 / 2.0 / z2).exp();
    let sqrt3z = 3.0_f64.sqrt() * z;
    let mut k2extra = 0.0;
    let mut k3extra = 0.0;
    for k in (1..=maxk).rev() {
        let kf = k as f64;
        let k2 = kf * kf;
        let qp = q.powf(k2);
        let kpi = PI * kf;
        k2extra += k2 * qp;
        k3extra += (sqrt3z + kpi) * (sqrt3z - kpi) * k2 * qp;
    }
    k0to3[2] += k2extra * (pi2 * sqrt2pi / (-36.0 * z3));
    k0to3[3] += k3extra * (pi2 * sqrt2pi / (216.0 * z6));

    let mut sum = 0.0;
    for (i, acc) in k0to3.iter().enumerate() {
        sum += acc / nf.powf(i as f64 / 2.0);
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::super::durbin::kolmogorov_cdf_durbin;
    use super::*;

    #[test]
    fn close_to_the_exact_value_for_large_n() {
        // The series is asymptotic; at n = 5000 its truncation error is a few 1e-9.
        let n = 5000_u64;
        for &d in &[0.008, 0.01, 0.012] {
            let p = kolmogorov_cdf_pelz_good(n, d);
            let q = kolmogorov_cdf_durbin(n, d);
            assert!((p - q).abs() < 1e-8, "d={d}: {p} vs {q}");
        }
    }
}
