//! Reference values from SciPy for `framereg_bench::stats`.
//!
//! Every literal below was computed by hand, once, with Python 3.11.7,
//! **SciPy 1.17.1 and NumPy 2.4.6** (`scipy.stats.ks_2samp`,
//! `scipy.stats.kstwo.sf`, `scipy.special.smirnov`, `np.mean`, `np.std`,
//! `np.median`, `np.percentile`, `scipy.stats.pearsonr`,
//! `scipy.stats.spearmanr`, `scipy.stats.rankdata`) and pasted here; the
//! tests need no Python. The large samples are generated on both sides by
//! the same IEEE-exact recipe (`golden` below: `((i + 1)·step) mod 1`,
//! scaled and shifted, optionally floored), so they are identical bit for
//! bit; the real-data sample is the 32 + 32 translation errors of
//! `ks_fr1_xyz_ORB_kf_mono_se3_vs_sim3.csv` (TUM fr1/xyz, ORB-SLAM
//! keyframes, SE(3) vs Sim(3) alignment), pasted.
//!
//! What agreed, and to how many digits (measured while writing these
//! tests, on these cases and on a few thousand random ones):
//!
//! - `ks_2samp` statistic, `statistic_location` and `statistic_sign`: bit
//!   for bit in every mode and alternative (`-0.0` included), on these
//!   cases and on 9639 random ones (ties, sizes 1–1000 whose steps 1/3,
//!   1/7, 1/10, … are not representable, samples up to 50 000): SciPy's
//!   float `fl(i/n_a) − fl(j/n_b)` in asymptotic mode, `fl(h/lcm)` where
//!   the exact p-value is attempted, its float `argmin`/`argmax` over
//!   sorted `a` ++ sorted `b` for the location and sign.
//! - `ks_2samp` mode actually used (exact, or asymptotic after a failed
//!   exact attempt) and `exact_fallback` (set exactly where SciPy warns):
//!   identical in every case tried, including the one-sided overflow
//!   boundary near `n_a + n_b ≈ 1030` and the two-sided equal-size case
//!   whose exact sum rounds above 1 (3000 vs 3000 below).
//! - exact two-sided p-values (equal and unequal sizes): bit for bit.
//! - exact one-sided p-values, equal sizes: bit for bit or 1 ulp.
//! - exact one-sided p-values, unequal sizes: 11–15 significant digits.
//!   Checked against exact rational arithmetic, ours are within 1e-15 and
//!   SciPy's are off by up to ~1e-11 (its `special.binom` for `k ≥ 20`
//!   goes through `lgamma`), so the tolerance here is 1e-10.
//! - asymptotic p-values: one-sided (Hodges) 15–16 digits (worst 2.3e-16
//!   relative); two-sided (`kstwo.sf`) 12–16 digits (worst 4.3e-13, from
//!   `kstwo.sf` itself, below).
//! - `kstwo.sf`: 15–16 digits where the survival function is computed
//!   directly (Ruben–Gambino, Smirnov sums, Pelz–Good), and 1e-16 absolute
//!   where it is `1 − CDF` (Durbin, Pomeranz); over a random sweep the
//!   worst relative difference was 1.2e-12, at `p ≈ 7e-4`, `n = 77`.
//! - `smirnov`: 15 digits (worst 3.6e-15 relative over a random sweep).
//! - `np.percentile` / `np.median`: bit for bit. `np.mean`, `np.std`:
//!   14–16 digits; where they differ more (large offset, small spread) ours
//!   is the exact value and NumPy's uncorrected two-pass is not.
//! - `pearsonr` / `spearmanr`: 15 digits; with a large common offset ours
//!   matched exact rational arithmetic where SciPy's was off by up to 6e-10.
//!
//! Deviations from SciPy, by design: non-finite input is an error (SciPy
//! propagates NaN / accepts ±∞); `ks_2samp` two-sided asymptotic with
//! `n_a = n_b = 1` uses `N = 1` where SciPy's `round(0.5) = 0` yields NaN.

use framereg_bench::stats::{
    Alternative, KS_MAX_AUTO_N, KsMode, Summary, ks_2samp, kstwo_sf, median, pearson, percentile,
    ranks, smirnov_sf, spearman,
};

/// Relative tolerances by method (see the header).
const EXACT_TWO_SIDED: f64 = 1e-15;
const EXACT_ONE_SIDED: f64 = 1e-14;
const EXACT_PATHS: f64 = 1e-10;
const ASYMP: f64 = 1e-12;

const G1: f64 = 0.6180339887498949;
const G2: f64 = 0.7548776662466927;
const G3: f64 = 0.5698402909980532;

/// `((i + 1)·step mod 1)·scale + shift` for `i < n`, floored if asked —
/// exactly `((i+1)*step % 1.0)*scale + shift` in Python.
#[derive(Debug, Clone, Copy)]
struct Golden {
    n: usize,
    step: f64,
    scale: f64,
    shift: f64,
    floor: bool,
}

impl Golden {
    fn generate(self) -> Vec<f64> {
        (0..self.n)
            .map(|i| {
                let x = ((i as f64 + 1.0) * self.step).fract() * self.scale + self.shift;
                if self.floor { x.floor() } else { x }
            })
            .collect()
    }
}

struct Case {
    name: &'static str,
    a: Golden,
    b: Golden,
    alternative: Alternative,
    mode: KsMode,
    statistic: f64,
    pvalue: f64,
    used: KsMode,
    tol: f64,
}

/// `got` and `want` have the same bits (so `-0.0` is not `0.0`).
fn assert_bits(what: &str, got: f64, want: f64) {
    assert!(
        got.to_bits() == want.to_bits(),
        "{what}: got {got:?}, SciPy {want:?} (not bit for bit)"
    );
}

fn assert_close(what: &str, got: f64, want: f64, rel_tol: f64) {
    let scale = got.abs().max(want.abs());
    let ok = got == want || (got - want).abs() <= rel_tol * scale;
    assert!(
        ok,
        "{what}: got {got:e}, SciPy {want:e} (rel tol {rel_tol:e})"
    );
}

/// `scipy.stats.ks_2samp(a, b, alternative, method)` on generated samples.
const CASES: &[Case] = &[
    Case {
        name: "exact_equal_n_two-sided",
        a: Golden {
            n: 50,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 50,
            step: G2,
            scale: 1.0,
            shift: 0.15,
            floor: false,
        },
        alternative: Alternative::TwoSided,
        mode: KsMode::Auto,
        statistic: 0.18,
        pvalue: 0.3959398631708505,
        used: KsMode::Exact,
        tol: EXACT_TWO_SIDED,
    },
    Case {
        name: "exact_unequal_n_two-sided",
        a: Golden {
            n: 60,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 45,
            step: G3,
            scale: 1.1,
            shift: 0.1,
            floor: false,
        },
        alternative: Alternative::TwoSided,
        mode: KsMode::Auto,
        statistic: 0.24444444444444444,
        pvalue: 0.07994417161454703,
        used: KsMode::Exact,
        tol: EXACT_TWO_SIDED,
    },
    Case {
        name: "exact_unequal_n_1000_777_two-sided",
        a: Golden {
            n: 1000,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 777,
            step: G2,
            scale: 1.0,
            shift: 0.05,
            floor: false,
        },
        alternative: Alternative::TwoSided,
        mode: KsMode::Exact,
        statistic: 0.05254954954954955,
        pvalue: 0.17070413621667455,
        used: KsMode::Exact,
        tol: EXACT_TWO_SIDED,
    },
    Case {
        name: "exact_equal_n_one_sided_less",
        a: Golden {
            n: 100,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 100,
            step: G2,
            scale: 1.3,
            shift: -0.2,
            floor: false,
        },
        alternative: Alternative::Less,
        mode: KsMode::Auto,
        statistic: 0.16,
        pvalue: 0.07745073909762673,
        used: KsMode::Exact,
        tol: EXACT_ONE_SIDED,
    },
    Case {
        name: "exact_equal_n_one_sided_greater",
        a: Golden {
            n: 100,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 100,
            step: G2,
            scale: 1.3,
            shift: -0.2,
            floor: false,
        },
        alternative: Alternative::Greater,
        mode: KsMode::Auto,
        statistic: 0.08,
        pvalue: 0.5286203014039125,
        used: KsMode::Exact,
        tol: EXACT_ONE_SIDED,
    },
    Case {
        name: "exact_unequal_n_one_sided_less",
        a: Golden {
            n: 100,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 80,
            step: G3,
            scale: 1.25,
            shift: -0.1,
            floor: false,
        },
        alternative: Alternative::Less,
        mode: KsMode::Auto,
        statistic: 0.0875,
        pvalue: 0.4792352816706155,
        used: KsMode::Exact,
        tol: EXACT_PATHS,
    },
    Case {
        name: "exact_unequal_n_one_sided_greater",
        a: Golden {
            n: 100,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 80,
            step: G3,
            scale: 1.25,
            shift: -0.1,
            floor: false,
        },
        alternative: Alternative::Greater,
        mode: KsMode::Auto,
        statistic: 0.1375,
        pvalue: 0.17079745035490582,
        used: KsMode::Exact,
        tol: EXACT_PATHS,
    },
    Case {
        name: "exact_falls_back_700_701_two-sided",
        a: Golden {
            n: 700,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 701,
            step: G2,
            scale: 1.2,
            shift: -0.1,
            floor: false,
        },
        alternative: Alternative::TwoSided,
        mode: KsMode::Exact,
        statistic: 0.08416547788873038,
        pvalue: 0.012741862283943858,
        used: KsMode::Exact,
        tol: ASYMP,
    },
    Case {
        name: "exact_falls_back_700_701_less",
        a: Golden {
            n: 700,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 701,
            step: G2,
            scale: 1.2,
            shift: -0.1,
            floor: false,
        },
        alternative: Alternative::Less,
        mode: KsMode::Exact,
        statistic: 0.08416547788873038,
        pvalue: 0.006432678874534206,
        used: KsMode::Asymp,
        tol: ASYMP,
    },
    Case {
        name: "exact_falls_back_700_701_greater",
        a: Golden {
            n: 700,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 701,
            step: G2,
            scale: 1.2,
            shift: -0.1,
            floor: false,
        },
        alternative: Alternative::Greater,
        mode: KsMode::Exact,
        statistic: 0.08131037293662115,
        pvalue: 0.008981772087843893,
        used: KsMode::Asymp,
        tol: ASYMP,
    },
    Case {
        name: "asymp_20000_15000_two-sided",
        a: Golden {
            n: 20000,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 15000,
            step: G2,
            scale: 1.02,
            shift: -0.013,
            floor: false,
        },
        alternative: Alternative::TwoSided,
        mode: KsMode::Auto,
        statistic: 0.012816666666666667,
        pvalue: 0.11865916044800817,
        used: KsMode::Asymp,
        tol: ASYMP,
    },
    Case {
        name: "asymp_20000_15000_less",
        a: Golden {
            n: 20000,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 15000,
            step: G2,
            scale: 1.02,
            shift: -0.013,
            floor: false,
        },
        alternative: Alternative::Less,
        mode: KsMode::Auto,
        statistic: 0.012816666666666667,
        pvalue: 0.05911851558821739,
        used: KsMode::Asymp,
        tol: ASYMP,
    },
    Case {
        name: "asymp_20000_15000_greater",
        a: Golden {
            n: 20000,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 15000,
            step: G2,
            scale: 1.02,
            shift: -0.013,
            floor: false,
        },
        alternative: Alternative::Greater,
        mode: KsMode::Auto,
        statistic: 0.006933333333333347,
        pvalue: 0.43575315026716216,
        used: KsMode::Asymp,
        tol: ASYMP,
    },
    Case {
        name: "asymp_20000_20000_small_p_two-sided",
        a: Golden {
            n: 20000,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 20000,
            step: G3,
            scale: 1.0,
            shift: 0.03,
            floor: false,
        },
        alternative: Alternative::TwoSided,
        mode: KsMode::Auto,
        statistic: 0.03025,
        pvalue: 2.2013903414124665e-08,
        used: KsMode::Asymp,
        tol: ASYMP,
    },
    Case {
        name: "asymp_20000_20000_small_p_less",
        a: Golden {
            n: 20000,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 20000,
            step: G3,
            scale: 1.0,
            shift: 0.03,
            floor: false,
        },
        alternative: Alternative::Less,
        mode: KsMode::Auto,
        statistic: -0.0,
        pvalue: 1.0,
        used: KsMode::Asymp,
        tol: ASYMP,
    },
    Case {
        name: "asymp_20000_20000_small_p_greater",
        a: Golden {
            n: 20000,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 20000,
            step: G3,
            scale: 1.0,
            shift: 0.03,
            floor: false,
        },
        alternative: Alternative::Greater,
        mode: KsMode::Auto,
        statistic: 0.03025,
        pvalue: 1.0932782419000715e-08,
        used: KsMode::Asymp,
        tol: ASYMP,
    },
    Case {
        name: "asymp_requested_30_25_two-sided",
        a: Golden {
            n: 30,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 25,
            step: G2,
            scale: 1.4,
            shift: -0.1,
            floor: false,
        },
        alternative: Alternative::TwoSided,
        mode: KsMode::Asymp,
        statistic: 0.2466666666666667,
        pvalue: 0.30868869742397786,
        used: KsMode::Asymp,
        tol: ASYMP,
    },
    Case {
        name: "asymp_requested_30_25_less",
        a: Golden {
            n: 30,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 25,
            step: G2,
            scale: 1.4,
            shift: -0.1,
            floor: false,
        },
        alternative: Alternative::Less,
        mode: KsMode::Asymp,
        statistic: 0.20666666666666667,
        pvalue: 0.2553161940603839,
        used: KsMode::Asymp,
        tol: ASYMP,
    },
    Case {
        name: "asymp_requested_30_25_greater",
        a: Golden {
            n: 30,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 25,
            step: G2,
            scale: 1.4,
            shift: -0.1,
            floor: false,
        },
        alternative: Alternative::Greater,
        mode: KsMode::Asymp,
        statistic: 0.2466666666666667,
        pvalue: 0.1497802800252138,
        used: KsMode::Asymp,
        tol: ASYMP,
    },
    Case {
        name: "ties_exact_two-sided",
        a: Golden {
            n: 40,
            step: G1,
            scale: 6.0,
            shift: 0.0,
            floor: true,
        },
        b: Golden {
            n: 33,
            step: G2,
            scale: 7.0,
            shift: -0.6,
            floor: true,
        },
        alternative: Alternative::TwoSided,
        mode: KsMode::Exact,
        statistic: 0.12121212121212122,
        pvalue: 0.9125867410219265,
        used: KsMode::Exact,
        tol: EXACT_TWO_SIDED,
    },
    Case {
        name: "ties_exact_less",
        a: Golden {
            n: 40,
            step: G1,
            scale: 6.0,
            shift: 0.0,
            floor: true,
        },
        b: Golden {
            n: 33,
            step: G2,
            scale: 7.0,
            shift: -0.6,
            floor: true,
        },
        alternative: Alternative::Less,
        mode: KsMode::Exact,
        statistic: 0.12121212121212122,
        pvalue: 0.532579727976813,
        used: KsMode::Exact,
        tol: EXACT_PATHS,
    },
    Case {
        name: "ties_exact_greater",
        a: Golden {
            n: 40,
            step: G1,
            scale: 6.0,
            shift: 0.0,
            floor: true,
        },
        b: Golden {
            n: 33,
            step: G2,
            scale: 7.0,
            shift: -0.6,
            floor: true,
        },
        alternative: Alternative::Greater,
        mode: KsMode::Exact,
        statistic: 0.031818181818181815,
        pvalue: 0.9298048077079382,
        used: KsMode::Exact,
        tol: EXACT_PATHS,
    },
    Case {
        name: "ties_asymp_two-sided",
        a: Golden {
            n: 40,
            step: G1,
            scale: 6.0,
            shift: 0.0,
            floor: true,
        },
        b: Golden {
            n: 33,
            step: G2,
            scale: 7.0,
            shift: -0.6,
            floor: true,
        },
        alternative: Alternative::TwoSided,
        mode: KsMode::Asymp,
        statistic: 0.12121212121212122,
        pvalue: 0.9256207382786972,
        used: KsMode::Asymp,
        tol: ASYMP,
    },
    Case {
        name: "ties_asymp_less",
        a: Golden {
            n: 40,
            step: G1,
            scale: 6.0,
            shift: 0.0,
            floor: true,
        },
        b: Golden {
            n: 33,
            step: G2,
            scale: 7.0,
            shift: -0.6,
            floor: true,
        },
        alternative: Alternative::Less,
        mode: KsMode::Asymp,
        statistic: 0.12121212121212122,
        pvalue: 0.5227360815413454,
        used: KsMode::Asymp,
        tol: ASYMP,
    },
    Case {
        name: "ties_asymp_greater",
        a: Golden {
            n: 40,
            step: G1,
            scale: 6.0,
            shift: 0.0,
            floor: true,
        },
        b: Golden {
            n: 33,
            step: G2,
            scale: 7.0,
            shift: -0.6,
            floor: true,
        },
        alternative: Alternative::Greater,
        mode: KsMode::Asymp,
        statistic: 0.031818181818181746,
        pvalue: 0.9348082371604443,
        used: KsMode::Asymp,
        tol: ASYMP,
    },
    Case {
        name: "ties_equal_n_two-sided",
        a: Golden {
            n: 64,
            step: G1,
            scale: 5.0,
            shift: 0.0,
            floor: true,
        },
        b: Golden {
            n: 64,
            step: G3,
            scale: 5.0,
            shift: 0.3,
            floor: true,
        },
        alternative: Alternative::TwoSided,
        mode: KsMode::Auto,
        statistic: 0.09375,
        pvalue: 0.9439990378651473,
        used: KsMode::Exact,
        tol: EXACT_ONE_SIDED,
    },
    Case {
        name: "ties_equal_n_less",
        a: Golden {
            n: 64,
            step: G1,
            scale: 5.0,
            shift: 0.0,
            floor: true,
        },
        b: Golden {
            n: 64,
            step: G3,
            scale: 5.0,
            shift: 0.3,
            floor: true,
        },
        alternative: Alternative::Less,
        mode: KsMode::Auto,
        statistic: 0.0,
        pvalue: 1.0,
        used: KsMode::Exact,
        tol: EXACT_ONE_SIDED,
    },
    Case {
        name: "ties_equal_n_greater",
        a: Golden {
            n: 64,
            step: G1,
            scale: 5.0,
            shift: 0.0,
            floor: true,
        },
        b: Golden {
            n: 64,
            step: G3,
            scale: 5.0,
            shift: 0.3,
            floor: true,
        },
        alternative: Alternative::Greater,
        mode: KsMode::Auto,
        statistic: 0.09375,
        pvalue: 0.5718171434245795,
        used: KsMode::Exact,
        tol: EXACT_ONE_SIDED,
    },
    Case {
        name: "p_near_one_equal_n_falls_back_two-sided",
        a: Golden {
            n: 3000,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 3000,
            step: G2,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        alternative: Alternative::TwoSided,
        mode: KsMode::Auto,
        statistic: 0.0013333333333333333,
        pvalue: 1.0,
        used: KsMode::Asymp,
        tol: ASYMP,
    },
    Case {
        name: "p_near_one_unequal_n_two-sided",
        a: Golden {
            n: 2000,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 1999,
            step: G3,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        alternative: Alternative::TwoSided,
        mode: KsMode::Auto,
        statistic: 0.0017461230615307653,
        pvalue: 1.0,
        used: KsMode::Exact,
        tol: EXACT_TWO_SIDED,
    },
    Case {
        name: "p_near_one_one_sided_less",
        a: Golden {
            n: 500,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 500,
            step: G2,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        alternative: Alternative::Less,
        mode: KsMode::Auto,
        statistic: 0.006,
        pvalue: 0.982178593870847,
        used: KsMode::Exact,
        tol: EXACT_ONE_SIDED,
    },
    Case {
        name: "p_near_one_one_sided_greater",
        a: Golden {
            n: 500,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 500,
            step: G2,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        alternative: Alternative::Greater,
        mode: KsMode::Auto,
        statistic: 0.006,
        pvalue: 0.982178593870847,
        used: KsMode::Exact,
        tol: EXACT_ONE_SIDED,
    },
    Case {
        name: "p_near_1e-10_unequal_n_two-sided",
        a: Golden {
            n: 200,
            step: G1,
            scale: 1.0,
            shift: 0.0,
            floor: false,
        },
        b: Golden {
            n: 180,
            step: G2,
            scale: 1.0,
            shift: 0.35,
            floor: false,
        },
        alternative: Alternative::TwoSided,
        mode: KsMode::Auto,
        statistic: 0.3572222222222222,
        pvalue: 2.935587339234846e-11,
        used: KsMode::Exact,
        tol: EXACT_TWO_SIDED,
    },
];

#[test]
fn ks_2samp_matches_scipy_on_generated_samples() {
    for c in CASES {
        let (a, b) = (c.a.generate(), c.b.generate());
        let r = ks_2samp(&a, &b, c.alternative, c.mode).unwrap();
        assert_eq!(r.mode, c.used, "{}: mode", c.name);
        assert_eq!((r.n_a, r.n_b), (a.len(), b.len()));
        assert_eq!(r.alternative, c.alternative);
        // Bit for bit, -0.0 included (SciPy's `clip(-min cddiffs, 0, 1)`).
        assert_bits(&format!("{}: statistic", c.name), r.statistic, c.statistic);
        assert_close(&format!("{}: pvalue", c.name), r.pvalue, c.pvalue, c.tol);
        // SciPy warns exactly when an attempted exact p-value fell back.
        let attempted = c.mode == KsMode::Exact
            || (c.mode == KsMode::Auto && a.len().max(b.len()) <= KS_MAX_AUTO_N);
        assert_eq!(
            r.exact_fallback.is_some(),
            attempted && c.used == KsMode::Asymp,
            "{}: {:?}",
            c.name,
            r.exact_fallback
        );
    }
}

struct Tiny {
    a: &'static [f64],
    b: &'static [f64],
    alternative: Alternative,
    mode: KsMode,
    statistic: f64,
    pvalue: f64,
}

/// Tiny samples (n = 1, 2, 3), with and without ties, every mode.
const TINY: &[Tiny] = &[
    Tiny {
        a: &[1.0],
        b: &[2.0],
        alternative: Alternative::TwoSided,
        mode: KsMode::Exact,
        statistic: 1.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0],
        b: &[2.0],
        alternative: Alternative::Less,
        mode: KsMode::Exact,
        statistic: 0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0],
        b: &[2.0],
        alternative: Alternative::Less,
        mode: KsMode::Asymp,
        statistic: -0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0],
        b: &[2.0],
        alternative: Alternative::Greater,
        mode: KsMode::Exact,
        statistic: 1.0,
        pvalue: 0.5,
    },
    Tiny {
        a: &[1.0],
        b: &[2.0],
        alternative: Alternative::Greater,
        mode: KsMode::Asymp,
        statistic: 1.0,
        pvalue: 0.1353352832366127,
    },
    Tiny {
        a: &[2.0],
        b: &[1.0],
        alternative: Alternative::TwoSided,
        mode: KsMode::Exact,
        statistic: 1.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[2.0],
        b: &[1.0],
        alternative: Alternative::Less,
        mode: KsMode::Exact,
        statistic: 1.0,
        pvalue: 0.5,
    },
    Tiny {
        a: &[2.0],
        b: &[1.0],
        alternative: Alternative::Less,
        mode: KsMode::Asymp,
        statistic: 1.0,
        pvalue: 0.1353352832366127,
    },
    Tiny {
        a: &[2.0],
        b: &[1.0],
        alternative: Alternative::Greater,
        mode: KsMode::Exact,
        statistic: 0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[2.0],
        b: &[1.0],
        alternative: Alternative::Greater,
        mode: KsMode::Asymp,
        statistic: 0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0],
        b: &[1.0],
        alternative: Alternative::TwoSided,
        mode: KsMode::Exact,
        statistic: 0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0],
        b: &[1.0],
        alternative: Alternative::Less,
        mode: KsMode::Exact,
        statistic: 0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0],
        b: &[1.0],
        alternative: Alternative::Less,
        mode: KsMode::Asymp,
        statistic: -0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0],
        b: &[1.0],
        alternative: Alternative::Greater,
        mode: KsMode::Exact,
        statistic: 0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0],
        b: &[1.0],
        alternative: Alternative::Greater,
        mode: KsMode::Asymp,
        statistic: 0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0, 2.0],
        b: &[1.5],
        alternative: Alternative::TwoSided,
        mode: KsMode::Exact,
        statistic: 0.5,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0, 2.0],
        b: &[1.5],
        alternative: Alternative::TwoSided,
        mode: KsMode::Asymp,
        statistic: 0.5,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0, 2.0],
        b: &[1.5],
        alternative: Alternative::Less,
        mode: KsMode::Exact,
        statistic: 0.5,
        pvalue: 0.6666666666666666,
    },
    Tiny {
        a: &[1.0, 2.0],
        b: &[1.5],
        alternative: Alternative::Less,
        mode: KsMode::Asymp,
        statistic: 0.5,
        pvalue: 0.4594258240359266,
    },
    Tiny {
        a: &[1.0, 2.0],
        b: &[1.5],
        alternative: Alternative::Greater,
        mode: KsMode::Exact,
        statistic: 0.5,
        pvalue: 0.6666666666666666,
    },
    Tiny {
        a: &[1.0, 2.0],
        b: &[1.5],
        alternative: Alternative::Greater,
        mode: KsMode::Asymp,
        statistic: 0.5,
        pvalue: 0.4594258240359266,
    },
    Tiny {
        a: &[1.0, 2.0],
        b: &[3.0, 4.0],
        alternative: Alternative::TwoSided,
        mode: KsMode::Exact,
        statistic: 1.0,
        pvalue: 0.3333333333333333,
    },
    Tiny {
        a: &[1.0, 2.0],
        b: &[3.0, 4.0],
        alternative: Alternative::TwoSided,
        mode: KsMode::Asymp,
        statistic: 1.0,
        pvalue: 0.0,
    },
    Tiny {
        a: &[1.0, 2.0],
        b: &[3.0, 4.0],
        alternative: Alternative::Less,
        mode: KsMode::Exact,
        statistic: 0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0, 2.0],
        b: &[3.0, 4.0],
        alternative: Alternative::Less,
        mode: KsMode::Asymp,
        statistic: -0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0, 2.0],
        b: &[3.0, 4.0],
        alternative: Alternative::Greater,
        mode: KsMode::Exact,
        statistic: 1.0,
        pvalue: 0.16666666666666666,
    },
    Tiny {
        a: &[1.0, 2.0],
        b: &[3.0, 4.0],
        alternative: Alternative::Greater,
        mode: KsMode::Asymp,
        statistic: 1.0,
        pvalue: 0.049787068367863944,
    },
    Tiny {
        a: &[1.0, 2.0, 3.0],
        b: &[2.5, 3.5],
        alternative: Alternative::TwoSided,
        mode: KsMode::Exact,
        statistic: 0.6666666666666666,
        pvalue: 0.6,
    },
    Tiny {
        a: &[1.0, 2.0, 3.0],
        b: &[2.5, 3.5],
        alternative: Alternative::TwoSided,
        mode: KsMode::Asymp,
        statistic: 0.6666666666666666,
        pvalue: 0.6666666666666667,
    },
    Tiny {
        a: &[1.0, 2.0, 3.0],
        b: &[2.5, 3.5],
        alternative: Alternative::Less,
        mode: KsMode::Exact,
        statistic: 0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0, 2.0, 3.0],
        b: &[2.5, 3.5],
        alternative: Alternative::Less,
        mode: KsMode::Asymp,
        statistic: -0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0, 2.0, 3.0],
        b: &[2.5, 3.5],
        alternative: Alternative::Greater,
        mode: KsMode::Exact,
        statistic: 0.6666666666666666,
        pvalue: 0.3,
    },
    Tiny {
        a: &[1.0, 2.0, 3.0],
        b: &[2.5, 3.5],
        alternative: Alternative::Greater,
        mode: KsMode::Asymp,
        statistic: 0.6666666666666666,
        pvalue: 0.18472465962945284,
    },
    Tiny {
        a: &[0.1, 0.4, 0.2],
        b: &[0.3, 0.5, 0.6],
        alternative: Alternative::TwoSided,
        mode: KsMode::Exact,
        statistic: 0.6666666666666666,
        pvalue: 0.6,
    },
    Tiny {
        a: &[0.1, 0.4, 0.2],
        b: &[0.3, 0.5, 0.6],
        alternative: Alternative::TwoSided,
        mode: KsMode::Asymp,
        statistic: 0.6666666666666667,
        pvalue: 0.22222222222222213,
    },
    Tiny {
        a: &[0.1, 0.4, 0.2],
        b: &[0.3, 0.5, 0.6],
        alternative: Alternative::Less,
        mode: KsMode::Exact,
        statistic: 0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[0.1, 0.4, 0.2],
        b: &[0.3, 0.5, 0.6],
        alternative: Alternative::Less,
        mode: KsMode::Asymp,
        statistic: -0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[0.1, 0.4, 0.2],
        b: &[0.3, 0.5, 0.6],
        alternative: Alternative::Greater,
        mode: KsMode::Exact,
        statistic: 0.6666666666666666,
        pvalue: 0.30000000000000004,
    },
    Tiny {
        a: &[0.1, 0.4, 0.2],
        b: &[0.3, 0.5, 0.6],
        alternative: Alternative::Greater,
        mode: KsMode::Asymp,
        statistic: 0.6666666666666667,
        pvalue: 0.1353352832366127,
    },
    Tiny {
        a: &[1.0, 1.0, 2.0],
        b: &[1.0, 3.0, 3.0],
        alternative: Alternative::TwoSided,
        mode: KsMode::Exact,
        statistic: 0.6666666666666666,
        pvalue: 0.6,
    },
    Tiny {
        a: &[1.0, 1.0, 2.0],
        b: &[1.0, 3.0, 3.0],
        alternative: Alternative::TwoSided,
        mode: KsMode::Asymp,
        statistic: 0.6666666666666667,
        pvalue: 0.22222222222222213,
    },
    Tiny {
        a: &[1.0, 1.0, 2.0],
        b: &[1.0, 3.0, 3.0],
        alternative: Alternative::Less,
        mode: KsMode::Exact,
        statistic: 0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0, 1.0, 2.0],
        b: &[1.0, 3.0, 3.0],
        alternative: Alternative::Less,
        mode: KsMode::Asymp,
        statistic: -0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[1.0, 1.0, 2.0],
        b: &[1.0, 3.0, 3.0],
        alternative: Alternative::Greater,
        mode: KsMode::Exact,
        statistic: 0.6666666666666666,
        pvalue: 0.30000000000000004,
    },
    Tiny {
        a: &[1.0, 1.0, 2.0],
        b: &[1.0, 3.0, 3.0],
        alternative: Alternative::Greater,
        mode: KsMode::Asymp,
        statistic: 0.6666666666666667,
        pvalue: 0.1353352832366127,
    },
    Tiny {
        a: &[3.0, 1.0, 2.0],
        b: &[1.5, 2.5, 0.5],
        alternative: Alternative::TwoSided,
        mode: KsMode::Exact,
        statistic: 0.3333333333333333,
        pvalue: 1.0,
    },
    Tiny {
        a: &[3.0, 1.0, 2.0],
        b: &[1.5, 2.5, 0.5],
        alternative: Alternative::TwoSided,
        mode: KsMode::Asymp,
        statistic: 0.33333333333333337,
        pvalue: 0.9444444444444444,
    },
    Tiny {
        a: &[3.0, 1.0, 2.0],
        b: &[1.5, 2.5, 0.5],
        alternative: Alternative::Less,
        mode: KsMode::Exact,
        statistic: 0.3333333333333333,
        pvalue: 0.75,
    },
    Tiny {
        a: &[3.0, 1.0, 2.0],
        b: &[1.5, 2.5, 0.5],
        alternative: Alternative::Less,
        mode: KsMode::Asymp,
        statistic: 0.33333333333333337,
        pvalue: 0.513417119032592,
    },
    Tiny {
        a: &[3.0, 1.0, 2.0],
        b: &[1.5, 2.5, 0.5],
        alternative: Alternative::Greater,
        mode: KsMode::Exact,
        statistic: 0.0,
        pvalue: 1.0,
    },
    Tiny {
        a: &[3.0, 1.0, 2.0],
        b: &[1.5, 2.5, 0.5],
        alternative: Alternative::Greater,
        mode: KsMode::Asymp,
        statistic: 0.0,
        pvalue: 1.0,
    },
];

#[test]
fn ks_2samp_matches_scipy_on_tiny_samples() {
    for t in TINY {
        let r = ks_2samp(t.a, t.b, t.alternative, t.mode).unwrap();
        let what = format!("{:?} vs {:?}, {} {}", t.a, t.b, t.alternative, t.mode);
        assert_eq!(r.mode, t.mode, "{what}");
        assert_bits(&format!("{what}: statistic"), r.statistic, t.statistic);
        assert_close(&format!("{what}: pvalue"), r.pvalue, t.pvalue, 1e-14);
    }
    // SciPy: NaN (N = round(0.5) = 0); here N = 1, so P(D₁ ≥ 1) = 0.
    let r = ks_2samp(&[1.0], &[2.0], Alternative::TwoSided, KsMode::Asymp).unwrap();
    assert_eq!((r.statistic, r.pvalue), (1.0, 0.0));
}

/// TUM fr1/xyz, ORB-SLAM monocular keyframes: per-pair translation error
/// (m) after an SE(3) alignment ...
const SE3: [f64; 32] = [
    0.012570414060786388,
    0.032733592399581936,
    0.03452178072403312,
    0.036835036234220055,
    0.014314554203521148,
    0.005640417727587571,
    0.019619713348677445,
    0.022512390685209653,
    0.02245663201460429,
    0.03589997958803429,
    0.04273479767682471,
    0.020221134825214343,
    0.021715033629721155,
    0.03570459205910257,
    0.026704658358351677,
    0.03023564657939477,
    0.01823402197721178,
    0.014765076753940433,
    0.01611628408195983,
    0.015983087839495334,
    0.02308992968728576,
    0.030644947605040967,
    0.01607537547546281,
    0.03361356863916767,
    0.02046652272417476,
    0.02038493279371562,
    0.02351730291753609,
    0.01638663134812902,
    0.024309003300310796,
    0.013391636255647562,
    0.011490012459208583,
    0.010256667622132827,
];

/// ... and after a Sim(3) alignment (the same 32 pairs).
const SIM3: [f64; 32] = [
    0.004271271788215642,
    0.006017487286464767,
    0.004854217836933705,
    0.010528220113695776,
    0.02792400173407602,
    0.014392824973522261,
    0.003242492752151862,
    0.0025070468222555347,
    0.009102086141412951,
    0.00867818204627704,
    0.017103312543723343,
    0.0074664148001592,
    0.014520050162236125,
    0.006327373919928686,
    0.011113011496541534,
    0.012241278823080043,
    0.002330352382602445,
    0.00433356946657165,
    0.012224309831005068,
    0.008712610058421793,
    0.004235196966423517,
    0.004022189133458173,
    0.008436352892806706,
    0.00835172571974351,
    0.005829545206400147,
    0.005702657814461229,
    0.010489341076092335,
    0.009297687690332292,
    0.010495762053122203,
    0.0034142196233227892,
    0.002956713589666031,
    0.001876848097027465,
];

#[test]
fn ks_2samp_matches_scipy_on_real_data() {
    // 32 vs 32, like the paper's 32 sites; p ≈ 7e-10.
    let cases = [
        (
            Alternative::TwoSided,
            KsMode::Auto,
            0.78125,
            6.779526451948669e-10,
            KsMode::Exact,
        ),
        (
            Alternative::TwoSided,
            KsMode::Asymp,
            0.78125,
            7.586254314796355e-11,
            KsMode::Asymp,
        ),
        (
            Alternative::Less,
            KsMode::Auto,
            0.78125,
            3.389763225974335e-10,
            KsMode::Exact,
        ),
        (
            Alternative::Less,
            KsMode::Asymp,
            0.78125,
            1.5079722038360346e-09,
            KsMode::Asymp,
        ),
        (Alternative::Greater, KsMode::Auto, 0.0, 1.0, KsMode::Exact),
        (Alternative::Greater, KsMode::Asymp, 0.0, 1.0, KsMode::Asymp),
    ];
    for (alt, mode, d, p, used) in cases {
        let r = ks_2samp(&SE3, &SIM3, alt, mode).unwrap();
        assert_eq!(r.mode, used);
        assert_eq!(r.statistic, d);
        assert_close(&format!("real {alt} {mode}"), r.pvalue, p, EXACT_TWO_SIDED);
    }
    // SE(3) errors are larger: F_se3 < F_sim3, the statistic sign is −1.
    let r = ks_2samp(&SE3, &SIM3, Alternative::TwoSided, KsMode::Auto).unwrap();
    assert_eq!(r.statistic_sign, -1);
    // Attained at a single point, so SciPy and we agree on where.
    assert_eq!(r.statistic_location, 0.012241278823080043);
}

/// One `scipy.stats.ks_2samp(a, b, alternative, method)` call and all it
/// returns: `(alternative, method, statistic, pvalue, statistic_location,
/// statistic_sign, method used)`, the last `Asymp` where SciPy's `auto`
/// chose it or it warned that the exact calculation was impossible.
type Call = (Alternative, KsMode, f64, f64, f64, i8, KsMode);

/// A name, the samples `a` and `b`, and the calls made on them.
type Calls<S> = (&'static str, S, S, &'static [Call]);

/// The p-value tolerance for a call (see the header).
fn pvalue_tol(used: KsMode, alternative: Alternative, equal_sizes: bool) -> f64 {
    match (used, alternative) {
        (KsMode::Asymp, _) => ASYMP,
        (_, Alternative::TwoSided) => EXACT_TWO_SIDED,
        _ if equal_sizes => EXACT_ONE_SIDED,
        _ => EXACT_PATHS,
    }
}

/// Runs `call` on `a`, `b` and checks the statistic, its location and sign
/// bit for bit, the mode used exactly, and the p-value to its tolerance.
fn check_call(what: &str, a: &[f64], b: &[f64], call: Call) -> framereg_bench::stats::KsResult {
    let (alternative, mode, statistic, pvalue, location, sign, used) = call;
    let what = format!("{what} ({} vs {}), {alternative} {mode}", a.len(), b.len());
    let r = ks_2samp(a, b, alternative, mode).unwrap();
    assert_eq!(r.mode, used, "{what}: mode used");
    assert_bits(&format!("{what}: statistic"), r.statistic, statistic);
    assert_bits(&format!("{what}: location"), r.statistic_location, location);
    assert_eq!(r.statistic_sign, sign, "{what}: sign");
    let tol = pvalue_tol(used, alternative, a.len() == b.len());
    assert_close(&format!("{what}: pvalue"), r.pvalue, pvalue, tol);
    r
}

/// The statistic is SciPy's floating-point `cddiffs` extreme in asymptotic
/// mode (`0.35000000000000003`, `0.44999999999999996`: `fl(i/n_a) −
/// fl(j/n_b)`, scipy/stats/_stats_py.py `ks_2samp`) and `fl(h/lcm)` where
/// the exact p-value is computed (`_attempt_exact_2kssamp`); location and
/// sign follow SciPy's float `argmin` / `argmax` over sorted `a` ++ sorted
/// `b`. Sizes give steps of 1/3, 1/7, 1/10, 1/11, 1/13, 1/20, 1/30; values
/// on a 0.1 or integer grid, so with ties.
///
/// Every row: `scipy.stats.ks_2samp(X_A, X_B, alternative, method)` with
/// SciPy 1.17.1, the fields printed with `repr`.
#[test]
fn ks_2samp_statistic_is_scipys_float_bit_for_bit_on_small_samples() {
    use Alternative::{Greater, Less, TwoSided};
    use KsMode::{Asymp, Auto, Exact};
    // 20 vs 20, one decimal, ties; asymptotic D = 0.35000000000000003.
    const P35_A: [f64; 20] = [
        -0.4, -0.3, 0.4, -0.1, -0.2, -1.1, 0.0, -0.4, 1.2, 0.7, 0.0, 0.7, -0.3, 1.1, 0.0, 0.6,
        -1.3, 0.3, -1.7, -2.0,
    ];
    const P35_B: [f64; 20] = [
        0.3, -0.3, 0.8, 2.8, -0.2, 0.0, 0.8, 1.1, 0.4, 0.4, 1.3, 1.1, -0.4, 0.5, 0.6, -0.5, 0.9,
        -0.3, 1.6, 0.8,
    ];
    // 20 vs 20, one decimal, ties; asymptotic D = 0.44999999999999996.
    const P45_A: [f64; 20] = [
        0.6, -0.3, 0.5, -0.9, -0.4, -1.0, 1.1, 0.0, -0.7, -0.4, -0.2, 0.7, -1.6, -1.0, -0.4, 2.5,
        1.0, -0.1, 0.7, 2.1,
    ];
    const P45_B: [f64; 20] = [
        0.4, 0.2, 1.8, 1.1, 1.3, 0.1, 2.5, 2.3, 1.2, 1.3, -1.4, 1.2, 0.4, 1.0, 1.3, 0.3, -1.1, 1.0,
        -0.1, 0.3,
    ];
    // 10 vs 20 (steps 1/10 and 1/20).
    const TENTHS_A: [f64; 10] = [0.7, -0.1, -0.8, 0.9, 0.7, -0.6, 1.2, -0.3, -0.3, 0.1];
    const TENTHS_B: [f64; 20] = [
        -0.2, 0.2, 0.4, 2.1, 2.1, 0.3, 2.2, 0.6, 1.0, 1.5, 0.9, 3.0, 0.8, -0.6, 1.9, 0.2, 0.3,
        -2.4, 1.6, 1.4,
    ];
    // 3 vs 3: D+ = D- = 1/3 exactly, but in floats D- = 0.33333333333333337
    // exceeds D+ = 0.3333333333333333, so two-sided takes the negative side.
    const TIE_BREAK_A: [f64; 3] = [2.0, 4.0, 0.0];
    const TIE_BREAK_B: [f64; 3] = [2.0, 2.0, 3.0];
    // 3 vs 3: D- is reached at 1 (in b) and at 2 (in both); SciPy reports
    // 2, the first in sorted a ++ sorted b.
    const FIRST_IN_CONCAT_A: [f64; 3] = [5.0, 2.0, 4.0];
    const FIRST_IN_CONCAT_B: [f64; 3] = [2.0, 5.0, 1.0];
    // 7 vs 21, integer ties.
    const SEVENTHS_A: [f64; 7] = [1.0, 4.0, 0.0, 1.0, 1.0, 1.0, 5.0];
    const SEVENTHS_B: [f64; 21] = [
        5.0, 6.0, 6.0, 1.0, 1.0, 6.0, 1.0, 1.0, 2.0, 6.0, 3.0, 2.0, 2.0, 3.0, 4.0, 5.0, 4.0, 6.0,
        1.0, 3.0, 4.0,
    ];
    // 3 vs 7, integer ties.
    const THIRDS_A: [f64; 3] = [2.0, 0.0, 0.0];
    const THIRDS_B: [f64; 7] = [2.0, 1.0, 4.0, 3.0, 4.0, 3.0, 3.0];
    // 10 vs 30, one decimal.
    const THIRTIETHS_A: [f64; 10] = [-0.8, 0.9, -1.5, -0.5, 0.2, -0.7, -0.3, -0.2, 0.4, -0.4];
    const THIRTIETHS_B: [f64; 30] = [
        0.8, 0.6, 0.9, 0.7, 2.2, -0.2, 1.7, 0.1, -0.5, 1.7, 0.1, 0.1, -0.9, -1.6, 1.1, -0.7, 1.3,
        2.3, 0.4, -0.6, 0.9, 1.3, 0.2, 0.5, 1.8, 1.8, 1.2, -0.4, 0.4, 1.1,
    ];
    // 11 vs 13, one decimal.
    const ELEVENTHS_A: [f64; 11] = [-0.2, -0.6, -0.8, -0.6, -0.7, -0.5, 1.1, -0.8, 0.9, 0.4, 0.1];
    const ELEVENTHS_B: [f64; 13] = [
        -1.2, -0.9, 1.6, -0.3, 0.1, 0.3, 0.7, -0.6, -1.0, -0.5, -0.7, 0.4, -0.2,
    ];
    let cases: &[Calls<&[f64]>] = &[
        (
            "P35",
            &P35_A,
            &P35_B,
            &[
                (TwoSided, Auto, 0.35, 0.17453300569806826, 0.0, 1, Exact),
                (
                    TwoSided,
                    Asymp,
                    0.35000000000000003,
                    0.1339605462625002,
                    0.0,
                    1,
                    Asymp,
                ),
                (Less, Auto, 0.0, 1.0, 2.8, -1, Exact),
                (Less, Asymp, -0.0, 1.0, 2.8, -1, Asymp),
                (Greater, Auto, 0.35, 0.0872943481639134, 0.0, 1, Exact),
                (
                    Greater,
                    Asymp,
                    0.35000000000000003,
                    0.060810062625217896,
                    0.0,
                    1,
                    Asymp,
                ),
            ],
        ),
        (
            "P45",
            &P45_A,
            &P45_B,
            &[
                (TwoSided, Auto, 0.45, 0.0335416594061465, 0.0, 1, Exact),
                (
                    TwoSided,
                    Asymp,
                    0.44999999999999996,
                    0.022891810311718164,
                    0.0,
                    1,
                    Asymp,
                ),
                (Less, Auto, 0.05, 0.9523809523809523, -1.1, -1, Exact),
                (Less, Asymp, 0.05, 0.9048374180359595, -1.1, -1, Asymp),
                (Greater, Auto, 0.45, 0.016770835361540015, 0.0, 1, Exact),
                (
                    Greater,
                    Asymp,
                    0.44999999999999996,
                    0.011108996538242316,
                    0.0,
                    1,
                    Asymp,
                ),
            ],
        ),
        (
            "TENTHS",
            &TENTHS_A,
            &TENTHS_B,
            &[
                (TwoSided, Auto, 0.45, 0.12180862615645224, 0.1, 1, Exact),
                (
                    TwoSided,
                    Asymp,
                    0.44999999999999996,
                    0.08235918175945967,
                    0.1,
                    1,
                    Asymp,
                ),
                (Less, Auto, 0.05, 0.9523809523809523, -2.4, -1, Exact),
                (Less, Asymp, 0.05, 0.9251699970342019, -2.4, -1, Asymp),
                (Greater, Auto, 0.45, 0.06090631008172238, 0.1, 1, Exact),
                (
                    Greater,
                    Asymp,
                    0.44999999999999996,
                    0.04504920239355784,
                    0.1,
                    1,
                    Asymp,
                ),
            ],
        ),
        (
            "TIE_BREAK",
            &TIE_BREAK_A,
            &TIE_BREAK_B,
            &[
                (TwoSided, Auto, 0.3333333333333333, 1.0, 3.0, -1, Exact),
                (
                    TwoSided,
                    Asymp,
                    0.33333333333333337,
                    0.9444444444444444,
                    3.0,
                    -1,
                    Asymp,
                ),
                (Less, Auto, 0.3333333333333333, 0.75, 3.0, -1, Exact),
                (
                    Less,
                    Asymp,
                    0.33333333333333337,
                    0.513417119032592,
                    3.0,
                    -1,
                    Asymp,
                ),
                (Greater, Auto, 0.3333333333333333, 0.75, 0.0, 1, Exact),
                (
                    Greater,
                    Asymp,
                    0.3333333333333333,
                    0.5134171190325921,
                    0.0,
                    1,
                    Asymp,
                ),
            ],
        ),
        (
            "FIRST_IN_CONCAT",
            &FIRST_IN_CONCAT_A,
            &FIRST_IN_CONCAT_B,
            &[
                (TwoSided, Auto, 0.3333333333333333, 1.0, 2.0, -1, Exact),
                (
                    TwoSided,
                    Asymp,
                    0.3333333333333333,
                    0.9444444444444444,
                    2.0,
                    -1,
                    Asymp,
                ),
                (Less, Auto, 0.3333333333333333, 0.75, 2.0, -1, Exact),
                (
                    Less,
                    Asymp,
                    0.3333333333333333,
                    0.5134171190325921,
                    2.0,
                    -1,
                    Asymp,
                ),
                (Greater, Auto, 0.0, 1.0, 4.0, 1, Exact),
                (Greater, Asymp, 0.0, 1.0, 4.0, 1, Asymp),
            ],
        ),
        (
            "SEVENTHS",
            &SEVENTHS_A,
            &SEVENTHS_B,
            &[
                (
                    TwoSided,
                    Auto,
                    0.47619047619047616,
                    0.15838991925948445,
                    1.0,
                    1,
                    Exact,
                ),
                (
                    TwoSided,
                    Asymp,
                    0.4761904761904762,
                    0.14705670599233467,
                    1.0,
                    1,
                    Asymp,
                ),
                (Less, Auto, 0.0, 1.0, 6.0, -1, Exact),
                (Less, Asymp, -0.0, 1.0, 6.0, -1, Asymp),
                (
                    Greater,
                    Auto,
                    0.47619047619047616,
                    0.07919833789399007,
                    1.0,
                    1,
                    Exact,
                ),
                (
                    Greater,
                    Asymp,
                    0.4761904761904762,
                    0.06217652402211629,
                    1.0,
                    1,
                    Asymp,
                ),
            ],
        ),
        (
            "THIRDS",
            &THIRDS_A,
            &THIRDS_B,
            &[
                (
                    TwoSided,
                    Auto,
                    0.7142857142857143,
                    0.16666666666666666,
                    2.0,
                    1,
                    Exact,
                ),
                (
                    TwoSided,
                    Asymp,
                    0.7142857142857143,
                    0.16326530612244897,
                    2.0,
                    1,
                    Asymp,
                ),
                (Less, Auto, 0.0, 1.0, 4.0, -1, Exact),
                (Less, Asymp, -0.0, 1.0, 4.0, -1, Asymp),
                (
                    Greater,
                    Auto,
                    0.7142857142857143,
                    0.08333333333333333,
                    2.0,
                    1,
                    Exact,
                ),
                (
                    Greater,
                    Asymp,
                    0.7142857142857143,
                    0.06317132735251985,
                    2.0,
                    1,
                    Asymp,
                ),
            ],
        ),
        (
            "THIRTIETHS",
            &THIRTIETHS_A,
            &THIRTIETHS_B,
            &[
                (
                    TwoSided,
                    Auto,
                    0.4666666666666667,
                    0.06343562101077331,
                    0.4,
                    1,
                    Exact,
                ),
                (
                    TwoSided,
                    Asymp,
                    0.4666666666666667,
                    0.040671978645648754,
                    0.4,
                    1,
                    Asymp,
                ),
                (
                    Less,
                    Auto,
                    0.03333333333333333,
                    0.967741935483871,
                    -1.6,
                    -1,
                    Exact,
                ),
                (
                    Less,
                    Asymp,
                    0.03333333333333333,
                    0.9565287391030293,
                    -1.6,
                    -1,
                    Asymp,
                ),
                (
                    Greater,
                    Auto,
                    0.4666666666666667,
                    0.03171787067098163,
                    0.4,
                    1,
                    Exact,
                ),
                (
                    Greater,
                    Asymp,
                    0.4666666666666667,
                    0.025847133974796717,
                    0.4,
                    1,
                    Asymp,
                ),
            ],
        ),
        (
            "ELEVENTHS",
            &ELEVENTHS_A,
            &ELEVENTHS_B,
            &[
                (
                    TwoSided,
                    Auto,
                    0.23076923076923078,
                    0.8111046478087803,
                    -0.9,
                    -1,
                    Exact,
                ),
                (
                    TwoSided,
                    Asymp,
                    0.23076923076923078,
                    0.8426804116470589,
                    -0.9,
                    -1,
                    Asymp,
                ),
                (
                    Less,
                    Auto,
                    0.23076923076923078,
                    0.4395872193270901,
                    -0.9,
                    -1,
                    Exact,
                ),
                (
                    Less,
                    Asymp,
                    0.23076923076923078,
                    0.4235963173564391,
                    -0.9,
                    -1,
                    Asymp,
                ),
                (
                    Greater,
                    Auto,
                    0.08391608391608392,
                    0.8546806594491343,
                    -0.5,
                    1,
                    Exact,
                ),
                (
                    Greater,
                    Asymp,
                    0.08391608391608385,
                    0.8474688754783851,
                    -0.5,
                    1,
                    Asymp,
                ),
            ],
        ),
    ];

    for (name, a, b, calls) in cases {
        for &call in *calls {
            let r = check_call(name, a, b, call);
            assert_eq!(r.exact_fallback, None, "{name}");
        }
    }
}

/// As above on large generated samples (`golden`, the same recipe in
/// Python), where `auto` is asymptotic (a sample above 10 000) or
/// `asymp` is asked for; `scipy.stats.ks_2samp(a, b, alternative, method)`
/// with SciPy 1.17.1. In the last case `auto` tries the exact one-sided
/// count, which overflows (3000 + 700 values): SciPy warns and, like us,
/// keeps the lattice value `fl(h/lcm)` = 0.021904761904761906 as the
/// statistic, where `asymp` gives the float difference
/// 0.021904761904761982.
#[test]
fn ks_2samp_statistic_is_scipys_float_bit_for_bit_on_large_samples() {
    use Alternative::{Greater, Less, TwoSided};
    use KsMode::{Asymp, Auto, Exact};
    let golden = |n, step, scale, shift, floor| {
        Golden {
            n,
            step,
            scale,
            shift,
            floor,
        }
        .generate()
    };
    let cases: [Calls<Vec<f64>>; 4] = [
        (
            "12000 vs 7 (steps 1/12000, 1/7)",
            golden(12000, G1, 1.0, 0.0, false),
            golden(7, G2, 1.0, 0.1, false),
            &[
                (
                    TwoSided,
                    Auto,
                    0.2218095238095238,
                    0.8140272231925381,
                    0.36462549575935554,
                    1,
                    Asymp,
                ),
                (
                    Less,
                    Auto,
                    0.12558333333333338,
                    0.7375372087938428,
                    0.8743883312334638,
                    -1,
                    Asymp,
                ),
                (
                    Greater,
                    Auto,
                    0.2218095238095238,
                    0.43328907180985266,
                    0.36462549575935554,
                    1,
                    Asymp,
                ),
            ],
        ),
        (
            "20000 vs 30 (steps 1/20000, 1/30)",
            golden(20000, G1, 1.0, 0.0, false),
            golden(30, G3, 1.0, 0.05, false),
            &[
                (
                    TwoSided,
                    Auto,
                    0.14525,
                    0.5054771509950535,
                    0.14520575266396918,
                    1,
                    Asymp,
                ),
                (Less, Auto, -0.0, 1.0, 1.0388820369863725, -1, Asymp),
                (
                    Greater,
                    Auto,
                    0.14525,
                    0.25642060894510477,
                    0.14520575266396918,
                    1,
                    Asymp,
                ),
            ],
        ),
        (
            "15000 vs 10000 on 50 levels (heavy ties)",
            golden(15000, G2, 50.0, 0.0, true),
            golden(10000, G3, 50.0, 0.3, true),
            &[
                (
                    TwoSided,
                    Auto,
                    0.006433333333333333,
                    0.9636544163200815,
                    5.0,
                    1,
                    Asymp,
                ),
                (Less, Auto, -0.0, 1.0, 50.0, -1, Asymp),
                (
                    Greater,
                    Auto,
                    0.006433333333333333,
                    0.6049207763075333,
                    5.0,
                    1,
                    Asymp,
                ),
            ],
        ),
        (
            "3000 vs 700 (steps 1/3000, 1/700)",
            golden(3000, G3, 1.0, 0.0, false),
            golden(700, G1, 1.0, 0.02, false),
            &[
                (
                    TwoSided,
                    Asymp,
                    0.021904761904761982,
                    0.9424682263653504,
                    0.5728432144996987,
                    1,
                    Asymp,
                ),
                (
                    TwoSided,
                    Auto,
                    0.021904761904761906,
                    0.9421043032740493,
                    0.5728432144996987,
                    1,
                    Exact,
                ),
                (Less, Asymp, -0.0, 1.0, 1.0188137587103836, -1, Asymp),
                (Less, Auto, 0.0, 1.0, 1.0188137587103836, -1, Exact),
                (
                    Greater,
                    Asymp,
                    0.021904761904761982,
                    0.5700536031136086,
                    0.5728432144996987,
                    1,
                    Asymp,
                ),
                (
                    Greater,
                    Auto,
                    0.021904761904761906,
                    0.5700536031136109,
                    0.5728432144996987,
                    1,
                    Asymp,
                ),
            ],
        ),
    ];
    for (name, a, b, calls) in &cases {
        for &call in *calls {
            check_call(name, a, b, call);
        }
    }
}

/// `KsResult::exact_fallback` is set exactly where SciPy 1.17.1 warns
/// (`warnings.catch_warnings(record=True)` around
/// `scipy.stats.ks_2samp(a, b, alternative, method)`), and the statistic
/// then is SciPy's: `fl(h/lcm)` after an unsuccessful exact attempt
/// ("ks_2samp: Exact calculation unsuccessful. Switching to
/// method=asymp."), the float difference when the sizes rule the attempt
/// out ("Exact ks_2samp calculation not possible with samples sizes 50000
/// and 49999. Switching to 'asymp'.").
#[test]
fn ks_2samp_exact_fallback_matches_scipys_warnings() {
    use Alternative::{Greater, Less, TwoSided};
    use KsMode::{Asymp, Auto, Exact};
    // a = range(700), b = [i + 0.25 for i in range(701)]: one-sided, the
    // path count C(1401, 700) overflows (SciPy warns for exact and auto).
    let a: Vec<f64> = (0..700).map(f64::from).collect();
    let b: Vec<f64> = (0..701).map(|i| f64::from(i) + 0.25).collect();
    for call in [
        (
            Greater,
            Exact,
            0.0028530670470756064,
            0.9914820357678736,
            699.0,
            1,
            Asymp,
        ),
        (
            Greater,
            Auto,
            0.0028530670470756064,
            0.9914820357678736,
            699.0,
            1,
            Asymp,
        ),
    ] {
        let r = check_call("700 vs 701", &a, &b, call);
        assert_eq!(
            r.exact_fallback.as_deref(),
            Some("the count of lattice paths C(1401, 700) overflows a double")
        );
    }
    for call in [
        (TwoSided, Exact, 0.0028530670470756064, 1.0, 699.0, 1, Exact),
        (Less, Exact, 0.0, 1.0, 700.25, -1, Exact),
        (
            Greater,
            Asymp,
            0.0028530670470755526,
            0.9914820357678739,
            699.0,
            1,
            Asymp,
        ),
    ] {
        let r = check_call("700 vs 701", &a, &b, call);
        assert_eq!(r.exact_fallback, None, "{call:?}");
    }

    // a = range(1000), b = a + 0.5: two-sided D = 1/1000, whose exact sum
    // rounds above 1 (SciPy warns).
    let a: Vec<f64> = (0..1000).map(f64::from).collect();
    let b: Vec<f64> = a.iter().map(|x| x + 0.5).collect();
    let r = check_call(
        "1000 vs 1000",
        &a,
        &b,
        (TwoSided, Exact, 0.001, 1.0, 9.0, 1, Asymp),
    );
    let reason = r.exact_fallback.unwrap();
    assert!(
        reason.starts_with("the exact probability rounds to 1.0000000000000"),
        "{reason}"
    );
    assert!(reason.ends_with(", outside [0, 1]"), "{reason}");
    for call in [
        (TwoSided, Asymp, 0.0010000000000000009, 1.0, 9.0, 1, Asymp),
        (Greater, Exact, 0.001, 0.999000999000999, 9.0, 1, Exact),
    ] {
        let r = check_call("1000 vs 1000", &a, &b, call);
        assert_eq!(r.exact_fallback, None, "{call:?}");
    }

    // 50000 vs 49999: lcm ≥ 2³¹ − 1, no exact attempt (SciPy warns).
    let a = Golden {
        n: 50_000,
        step: G1,
        scale: 1.0,
        shift: 0.0,
        floor: false,
    }
    .generate();
    let b = Golden {
        n: 49_999,
        step: G2,
        scale: 1.0,
        shift: 0.01,
        floor: false,
    }
    .generate();
    for call in [
        (
            TwoSided,
            Exact,
            0.010065069301386065,
            0.01253898029225043,
            0.7565753975295593,
            1,
            Asymp,
        ),
        (Less, Exact, -0.0, 1.0, 1.0099842551333131, -1, Asymp),
        (
            Greater,
            Exact,
            0.010065069301386065,
            0.006249240238147496,
            0.7565753975295593,
            1,
            Asymp,
        ),
    ] {
        let r = check_call("50000 vs 49999", &a, &b, call);
        assert_eq!(
            r.exact_fallback.as_deref(),
            Some(
                "lcm(50000, 49999) = 2499950000 is too large (the exact method needs it below 2^31 - 1)"
            )
        );
    }
    let r = check_call(
        "50000 vs 49999",
        &a,
        &b,
        (
            TwoSided,
            Asymp,
            0.010065069301386065,
            0.01253898029225043,
            0.7565753975295593,
            1,
            Asymp,
        ),
    );
    assert_eq!(r.exact_fallback, None);
}

#[test]
fn summary_matches_numpy_on_real_data() {
    // (data, mean, std ddof=0, std ddof=1, median, rms, min, max, p95)
    let rows = [
        (
            &SE3,
            0.022598292987352657,
            0.008937923999144289,
            0.009080939864075002,
            0.021090778176947957,
            0.024301632277621017,
            0.005640417727587571,
            0.04273479767682471,
            0.036320755078817886,
        ),
        (
            &SIM3,
            0.00821869858881662,
            0.0052540328819240464,
            0.005338102746140246,
            0.007909070259951356,
            0.00975458189868512,
            0.001876848097027465,
            0.02792400173407602,
            0.01568251823390537,
        ),
    ];
    for (x, mean, std0, std1, med, rms, min, max, p95) in rows {
        let s = Summary::of(x).unwrap();
        assert_eq!(s.n, 32);
        assert_close("mean", s.mean, mean, 1e-15);
        assert_close("std ddof=0", s.std_population, std0, 1e-14);
        assert_close("std ddof=1", s.std_sample.unwrap(), std1, 1e-14);
        assert_close("rms", s.rms, rms, 1e-15);
        // Order statistics: bit for bit.
        assert_eq!((s.median, s.min, s.max, s.p95), (med, min, max, p95));
        assert_eq!(median(x).unwrap(), med);
    }
    // np.percentile(SE3, q) and np.percentile(SIM3, q)
    let se3_q = [
        (0.0, 0.005640417727587571),
        (12.5, 0.013288983481289915),
        (50.0, 0.021090778176947957),
        (90.0, 0.03558631092559563),
        (99.9, 0.042551905072104),
        (100.0, 0.04273479767682471),
    ];
    let sim3_q = [
        (0.0, 0.001876848097027465),
        (12.5, 0.0032067703568411333),
        (50.0, 0.007909070259951356),
        (90.0, 0.014177670358478044),
        (99.9, 0.027588560369175136),
        (100.0, 0.02792400173407602),
    ];
    for (q, want) in se3_q {
        assert_eq!(percentile(&SE3, q).unwrap(), want, "SE3 q={q}");
    }
    for (q, want) in sim3_q {
        assert_eq!(percentile(&SIM3, q).unwrap(), want, "SIM3 q={q}");
    }
}

#[test]
fn correlation_matches_scipy_on_real_data() {
    assert_close(
        "pearsonr",
        pearson(&SE3, &SIM3).unwrap(),
        0.0921423460748891,
        1e-14,
    );
    assert_close(
        "spearmanr",
        spearman(&SE3, &SIM3).unwrap(),
        0.2412023460410557,
        1e-14,
    );
    // With ties: floor(100·SE3) and floor(300·SIM3).
    let a: Vec<f64> = SE3.iter().map(|x| (x * 100.0).floor()).collect();
    let b: Vec<f64> = SIM3.iter().map(|x| (x * 300.0).floor()).collect();
    assert_close(
        "spearmanr ties",
        spearman(&a, &b).unwrap(),
        0.1581704253223705,
        1e-14,
    );
    assert_close(
        "pearsonr ties",
        pearson(&a, &b).unwrap(),
        0.07834054986837988,
        1e-14,
    );
    // scipy.stats.rankdata(a) ("average")
    let want = [
        7.5, 27.5, 27.5, 27.5, 7.5, 1.0, 7.5, 18.5, 18.5, 27.5, 32.0, 18.5, 18.5, 27.5, 18.5, 27.5,
        7.5, 7.5, 7.5, 7.5, 18.5, 27.5, 7.5, 27.5, 18.5, 18.5, 18.5, 7.5, 18.5, 7.5, 7.5, 7.5,
    ];
    assert_eq!(ranks(&a), want);
}

#[test]
fn kstwo_sf_matches_scipy_in_every_region() {
    // (n, d, scipy.stats.kstwo.sf(d, n)); see the region table of kstwo_sf.
    let cases: [(u64, f64, f64); 17] = [
        (1, 0.75, 0.5),
        (5, 0.15, 0.9988),
        (10, 0.6, 0.0005681672000000003),
        (20, 0.1, 0.976255094592155),
        (50, 0.2, 0.03143877776953241),
        (100, 0.25, 5.408871776434847e-06),
        (140, 0.05, 0.8576480297656114),
        (1000, 0.01, 0.9999496745370611),
        (1000, 0.02, 0.8108971656895577),
        (5000, 0.0042, 0.9999912550260008),
        (10000, 0.03, 2.9761211950626197e-08),
        (10000, 0.2, 0.0),
        (200000, 0.002, 0.39995085369038097),
        (150, 0.0066, 1.0),
        (400, 0.998, 0.0),
        (10000, 0.0345, 8.915609310932374e-11),
        (3, 0.5, 0.3333333333333333),
    ];
    for (n, d, want) in cases {
        let got = kstwo_sf(n, d).unwrap();
        // Absolute 1e-16 where SciPy and we compute 1 − CDF, else relative.
        let ok = got == want || (got - want).abs() <= 1e-14 * want.max(1e-2);
        assert!(ok, "kstwo.sf({d}, {n}): got {got:e}, SciPy {want:e}");
    }
}

#[test]
fn smirnov_sf_matches_scipy() {
    // (n, d, scipy.special.smirnov(n, d))
    let cases: [(u64, f64, f64); 11] = [
        (1, 0.3, 0.7),
        (2, 0.7, 0.09000000000000002),
        (5, 0.3, 0.34282),
        (10, 0.05, 0.9224335892010742),
        (100, 0.1, 0.1265906584562817),
        (1000, 0.05, 0.006506037390545166),
        (100000, 0.005, 0.006715412488899804),
        (2000000, 0.001, 0.018303432023617325),
        (50, 0.99, 1.0000000000000444e-100),
        (7, 0.31, 0.21459935318001955),
        (20000, 0.03, 2.258165019335496e-16),
    ];
    for (n, d, want) in cases {
        assert_close(
            &format!("smirnov({n}, {d})"),
            smirnov_sf(n, d).unwrap(),
            want,
            1e-14,
        );
    }
}
