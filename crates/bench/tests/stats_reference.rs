//! Reference values from SciPy for `framereg_bench::stats`.
//!
//! Every reference value was computed by hand, once, with Python 3.11.7,
//! **SciPy 1.17.1 and NumPy 2.4.6** (`scipy.stats.ks_2samp`,
//! `scipy.stats.kstwo.sf`, `scipy.special.smirnov`, `np.mean`, `np.std`,
//! `np.median`, `np.percentile`, `scipy.stats.pearsonr`,
//! `scipy.stats.spearmanr`, `scipy.stats.rankdata`). The tables of them are
//! data files in `tests/data/` (CSV, a header line, `#` comments saying which
//! SciPy call each row is), read at compile time by the `reference_data`
//! module, each checked to have the number of rows it had when written; the
//! few values of the summary, correlation and fallback tests stay inline. The
//! tests need no Python. The large samples are generated on both sides by
//! the same IEEE-exact recipe (`Golden` below: `((i + 1)·step) mod 1`,
//! scaled and shifted, optionally floored), so they are identical bit for
//! bit; the real-data sample is the 32 + 32 translation errors of
//! `ks_fr1_xyz_ORB_kf_mono_se3_vs_sim3.csv` (TUM fr1/xyz, ORB-SLAM
//! keyframes, SE(3) vs Sim(3) alignment), in `tests/data/tum_fr1_xyz_errors.csv`.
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

#[macro_use]
mod reference_data;

use framereg_bench::stats::{
    Alternative, KS_MAX_AUTO_N, KsMode, KsResult, Summary, ks_2samp, kstwo_sf, median, pearson,
    percentile, ranks, smirnov_sf, spearman,
};
use reference_data::Row;

/// Relative tolerances by method (see the header).
const EXACT_TWO_SIDED: f64 = 1e-15;
const EXACT_ONE_SIDED: f64 = 1e-14;
const EXACT_PATHS: f64 = 1e-10;
const ASYMP: f64 = 1e-12;

/// The steps of the fallback test's generated samples (the tables in
/// `tests/data/` also use 0.5698402909980532).
const G1: f64 = 0.6180339887498949;
const G2: f64 = 0.7548776662466927;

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
    /// The recipe in the columns `{side}_n`, `{side}_step`, … of `row`.
    fn from_row(row: &Row, side: &str) -> Self {
        Self {
            n: row.get(&format!("{side}_n")),
            step: row.get(&format!("{side}_step")),
            scale: row.get(&format!("{side}_scale")),
            shift: row.get(&format!("{side}_shift")),
            floor: row.get(&format!("{side}_floor")),
        }
    }

    fn generate(self) -> Vec<f64> {
        (0..self.n)
            .map(|i| {
                let x = ((i as f64 + 1.0) * self.step).fract() * self.scale + self.shift;
                if self.floor { x.floor() } else { x }
            })
            .collect()
    }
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

#[test]
fn ks_2samp_matches_scipy_on_generated_samples() {
    let table = reference_table!("ks_generated.csv");
    for row in table.rows(33) {
        let name = format!("{} ({})", row.text("name"), row.place());
        let (a, b) = (
            Golden::from_row(row, "a").generate(),
            Golden::from_row(row, "b").generate(),
        );
        let alternative: Alternative = row.get("alternative");
        let mode: KsMode = row.get("mode");
        let used: KsMode = row.get("mode_used");
        let tol = tolerance_named(row.text("tolerance"), &name);
        let r = ks_2samp(&a, &b, alternative, mode).unwrap();
        assert_eq!(r.mode, used, "{name}: mode");
        assert_eq!((r.n_a, r.n_b), (a.len(), b.len()));
        assert_eq!(r.alternative, alternative);
        // Bit for bit, -0.0 included (SciPy's `clip(-min cddiffs, 0, 1)`).
        assert_bits(
            &format!("{name}: statistic"),
            r.statistic,
            row.get("statistic"),
        );
        assert_close(&format!("{name}: pvalue"), r.pvalue, row.get("pvalue"), tol);
        // SciPy warns exactly when an attempted exact p-value fell back.
        let attempted = mode == KsMode::Exact
            || (mode == KsMode::Auto && a.len().max(b.len()) <= KS_MAX_AUTO_N);
        assert_eq!(
            r.exact_fallback.is_some(),
            attempted && used == KsMode::Asymp,
            "{name}: {:?}",
            r.exact_fallback
        );
    }
}

/// The relative p-value tolerance a table names (see the header).
fn tolerance_named(name: &str, row: &str) -> f64 {
    match name {
        "exact-two-sided" => EXACT_TWO_SIDED,
        "exact-one-sided" => EXACT_ONE_SIDED,
        "exact-paths" => EXACT_PATHS,
        "asymp" => ASYMP,
        other => panic!("{row}: unknown tolerance {other:?}"),
    }
}

#[test]
fn ks_2samp_matches_scipy_on_tiny_samples() {
    // Tiny samples (n = 1, 2, 3), with and without ties, every mode.
    let table = reference_table!("ks_tiny.csv");
    for row in table.rows(51) {
        let (a, b) = (row.values("a"), row.values("b"));
        let alternative: Alternative = row.get("alternative");
        let mode: KsMode = row.get("mode");
        let r = ks_2samp(&a, &b, alternative, mode).unwrap();
        let what = format!("{a:?} vs {b:?}, {alternative} {mode} ({})", row.place());
        assert_eq!(r.mode, mode, "{what}");
        assert_bits(
            &format!("{what}: statistic"),
            r.statistic,
            row.get("statistic"),
        );
        assert_close(
            &format!("{what}: pvalue"),
            r.pvalue,
            row.get("pvalue"),
            1e-14,
        );
    }
    // SciPy: NaN (N = round(0.5) = 0); here N = 1, so P(D₁ ≥ 1) = 0.
    let r = ks_2samp(&[1.0], &[2.0], Alternative::TwoSided, KsMode::Asymp).unwrap();
    assert_eq!((r.statistic, r.pvalue), (1.0, 0.0));
}

/// TUM fr1/xyz, ORB-SLAM monocular keyframes: per-pair translation error
/// (m) after an SE(3) alignment and after a Sim(3) alignment (the same 32
/// pairs), from `tests/data/tum_fr1_xyz_errors.csv`.
fn tum_errors() -> (Vec<f64>, Vec<f64>) {
    let table = reference_table!("tum_fr1_xyz_errors.csv");
    let rows = table.rows(32);
    (
        rows.iter().map(|row| row.get("se3")).collect(),
        rows.iter().map(|row| row.get("sim3")).collect(),
    )
}

#[test]
fn ks_2samp_matches_scipy_on_real_data() {
    let (se3, sim3) = tum_errors();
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
        let r = ks_2samp(&se3, &sim3, alt, mode).unwrap();
        assert_eq!(r.mode, used);
        assert_eq!(r.statistic, d);
        assert_close(&format!("real {alt} {mode}"), r.pvalue, p, EXACT_TWO_SIDED);
    }
    // SE(3) errors are larger: F_se3 < F_sim3, the statistic sign is −1.
    let r = ks_2samp(&se3, &sim3, Alternative::TwoSided, KsMode::Auto).unwrap();
    assert_eq!(r.statistic_sign, -1);
    // Attained at a single point, so SciPy and we agree on where.
    assert_eq!(r.statistic_location, 0.012241278823080043);
}

/// One `scipy.stats.ks_2samp(a, b, alternative, method)` call and all it
/// returns: `(alternative, method, statistic, pvalue, statistic_location,
/// statistic_sign, method used)`, the last `Asymp` where SciPy's `auto`
/// chose it or it warned that the exact calculation was impossible.
type Call = (Alternative, KsMode, f64, f64, f64, i8, KsMode);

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
fn check_call(what: &str, a: &[f64], b: &[f64], call: Call) -> KsResult {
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

/// One row of `ks_small_calls.csv` or `ks_large_calls.csv` as a [`Call`].
fn call_of(row: &Row) -> Call {
    (
        row.get("alternative"),
        row.get("mode"),
        row.get("statistic"),
        row.get("pvalue"),
        row.get("location"),
        row.get("sign"),
        row.get("mode_used"),
    )
}

/// The statistic is SciPy's floating-point `cddiffs` extreme in asymptotic
/// mode (`0.35000000000000003`, `0.44999999999999996`: `fl(i/n_a) −
/// fl(j/n_b)`, scipy/stats/_stats_py.py `ks_2samp`) and `fl(h/lcm)` where
/// the exact p-value is computed (`_attempt_exact_2kssamp`); location and
/// sign follow SciPy's float `argmin` / `argmax` over sorted `a` ++ sorted
/// `b`. Sizes give steps of 1/3, 1/7, 1/10, 1/11, 1/13, 1/20, 1/30; values
/// on a 0.1 or integer grid, so with ties (`tests/data/ks_small_samples.csv`
/// says what each sample tests).
///
/// Every row of `ks_small_calls.csv`: `scipy.stats.ks_2samp(X_A, X_B,
/// alternative, method)` with SciPy 1.17.1, the fields printed with `repr`.
#[test]
fn ks_2samp_statistic_is_scipys_float_bit_for_bit_on_small_samples() {
    let samples = reference_table!("ks_small_samples.csv");
    let samples: Vec<(&str, Vec<f64>, Vec<f64>)> = samples
        .rows(9)
        .iter()
        .map(|row| (row.text("name"), row.values("a"), row.values("b")))
        .collect();
    let calls = reference_table!("ks_small_calls.csv");
    let mut checked = vec![0; samples.len()];
    for row in calls.rows(54) {
        let name = row.text("name");
        let index = samples
            .iter()
            .position(|(sample, _, _)| *sample == name)
            .unwrap_or_else(|| panic!("{}: no sample {name:?}", row.place()));
        let (_, a, b) = &samples[index];
        let r = check_call(&format!("{name} ({})", row.place()), a, b, call_of(row));
        assert_eq!(r.exact_fallback, None, "{name}");
        checked[index] += 1;
    }
    assert!(checked.iter().all(|&count| count == 6), "{checked:?}");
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
    let samples = reference_table!("ks_large_samples.csv");
    let samples: Vec<(&str, Vec<f64>, Vec<f64>)> = samples
        .rows(4)
        .iter()
        .map(|row| {
            (
                row.text("name"),
                Golden::from_row(row, "a").generate(),
                Golden::from_row(row, "b").generate(),
            )
        })
        .collect();
    let calls = reference_table!("ks_large_calls.csv");
    let mut checked = vec![0; samples.len()];
    for row in calls.rows(15) {
        let name = row.text("name");
        let index = samples
            .iter()
            .position(|(sample, _, _)| *sample == name)
            .unwrap_or_else(|| panic!("{}: no sample {name:?}", row.place()));
        let (_, a, b) = &samples[index];
        check_call(&format!("{name} ({})", row.place()), a, b, call_of(row));
        checked[index] += 1;
    }
    assert_eq!(checked, [3, 3, 3, 6]);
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
    let (se3, sim3) = tum_errors();
    // (data, mean, std ddof=0, std ddof=1, median, rms, min, max, p95)
    let rows = [
        (
            &se3,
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
            &sim3,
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
        assert_eq!(percentile(&se3, q).unwrap(), want, "SE3 q={q}");
    }
    for (q, want) in sim3_q {
        assert_eq!(percentile(&sim3, q).unwrap(), want, "SIM3 q={q}");
    }
}

#[test]
fn correlation_matches_scipy_on_real_data() {
    let (se3, sim3) = tum_errors();
    assert_close(
        "pearsonr",
        pearson(&se3, &sim3).unwrap(),
        0.0921423460748891,
        1e-14,
    );
    assert_close(
        "spearmanr",
        spearman(&se3, &sim3).unwrap(),
        0.2412023460410557,
        1e-14,
    );
    // With ties: floor(100·SE3) and floor(300·SIM3).
    let a: Vec<f64> = se3.iter().map(|x| (x * 100.0).floor()).collect();
    let b: Vec<f64> = sim3.iter().map(|x| (x * 300.0).floor()).collect();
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
    // `tests/data/kstwo_sf.csv`: (n, d, scipy.stats.kstwo.sf(d, n)) in every
    // region of the table of kstwo_sf.
    let table = reference_table!("kstwo_sf.csv");
    let cases = table.rows(17).iter().map(|row| {
        (
            row.get::<u64>("n"),
            row.get::<f64>("d"),
            row.get::<f64>("sf"),
        )
    });
    for (n, d, want) in cases {
        let got = kstwo_sf(n, d).unwrap();
        // Absolute 1e-16 where SciPy and we compute 1 − CDF, else relative.
        let ok = got == want || (got - want).abs() <= 1e-14 * want.max(1e-2);
        assert!(ok, "kstwo.sf({d}, {n}): got {got:e}, SciPy {want:e}");
    }
}

#[test]
fn smirnov_sf_matches_scipy() {
    // `tests/data/smirnov_sf.csv`: (n, d, scipy.special.smirnov(n, d)).
    let table = reference_table!("smirnov_sf.csv");
    let cases = table.rows(11).iter().map(|row| {
        (
            row.get::<u64>("n"),
            row.get::<f64>("d"),
            row.get::<f64>("sf"),
        )
    });
    for (n, d, want) in cases {
        assert_close(
            &format!("smirnov({n}, {d})"),
            smirnov_sf(n, d).unwrap(),
            want,
            1e-14,
        );
    }
}
