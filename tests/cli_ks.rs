//! End-to-end tests of `framereg ks` against SciPy: the statistic bit for bit
//! in every mode, and the warning when an exact p-value falls back to the
//! asymptotic one, and bad input named by file, line and column. Every test
//! runs the real binary in a scratch directory.
//!
//! Reference values: Python 3.11.7, SciPy 1.17.1,
//! `scipy.stats.ks_2samp(a, b, alternative=..., method=...)`, printed with
//! `repr` (warnings recorded with `warnings.catch_warnings(record=True)`).

use std::path::{Path, PathBuf};

mod common;
use common::{Scratch, assert_mentions, assert_success, f64_at, framereg, json, p, stderr, stdout};

/// 20 values on a 0.1 grid, with ties.
const P35_A: [f64; 20] = [
    -0.4, -0.3, 0.4, -0.1, -0.2, -1.1, 0.0, -0.4, 1.2, 0.7, 0.0, 0.7, -0.3, 1.1, 0.0, 0.6, -1.3,
    0.3, -1.7, -2.0,
];
/// Against [`P35_A`], D = 7/20: asymptotic 0.35000000000000003.
const P35_B: [f64; 20] = [
    0.3, -0.3, 0.8, 2.8, -0.2, 0.0, 0.8, 1.1, 0.4, 0.4, 1.3, 1.1, -0.4, 0.5, 0.6, -0.5, 0.9, -0.3,
    1.6, 0.8,
];
/// 10 values; against [`TENTHS_B`] (20 values), D = 9/20: asymptotic
/// 0.44999999999999996.
const TENTHS_A: [f64; 10] = [0.7, -0.1, -0.8, 0.9, 0.7, -0.6, 1.2, -0.3, -0.3, 0.1];
const TENTHS_B: [f64; 20] = [
    -0.2, 0.2, 0.4, 2.1, 2.1, 0.3, 2.2, 0.6, 1.0, 1.5, 0.9, 3.0, 0.8, -0.6, 1.9, 0.2, 0.3, -2.4,
    1.6, 1.4,
];

/// Writes `values` as a one-column CSV named `name`, each in its shortest
/// round-trip form.
fn column(scratch: &Scratch, name: &str, values: &[f64]) -> PathBuf {
    let mut text = String::from("error\n");
    for v in values {
        text.push_str(&format!("{v:?}\n"));
    }
    scratch.write(name, &text)
}

/// Runs `framereg ks a b --alternative .. --mode .. --json`.
fn ks_json(a: &Path, b: &Path, alternative: &str, mode: &str) -> std::process::Output {
    framereg(&[
        "ks",
        p(a),
        p(b),
        "--alternative",
        alternative,
        "--mode",
        mode,
        "--json",
    ])
}

#[test]
fn ks_json_statistic_is_scipys_float_bit_for_bit() {
    let scratch = Scratch::new("cli_ks", "bits");
    let (a, b) = (
        column(&scratch, "a.csv", &P35_A),
        column(&scratch, "b.csv", &P35_B),
    );
    let (c, d) = (
        column(&scratch, "c.csv", &TENTHS_A),
        column(&scratch, "d.csv", &TENTHS_B),
    );
    // (a, b, alternative, method, statistic as SciPy prints it, pvalue, mode)
    let cases = [
        (
            &a,
            &b,
            "two-sided",
            "asymp",
            "0.35000000000000003",
            0.1339605462625002,
            "asymp",
        ),
        (
            &a,
            &b,
            "greater",
            "asymp",
            "0.35000000000000003",
            0.060810062625217896,
            "asymp",
        ),
        (
            &a,
            &b,
            "two-sided",
            "auto",
            "0.35",
            0.17453300569806826,
            "exact",
        ),
        (
            &a,
            &b,
            "greater",
            "exact",
            "0.35",
            0.0872943481639134,
            "exact",
        ),
        // No negative difference: SciPy's clip(-0.0, 0, 1) keeps the sign.
        (&a, &b, "less", "asymp", "-0.0", 1.0, "asymp"),
        (&a, &b, "less", "exact", "0.0", 1.0, "exact"),
        (
            &c,
            &d,
            "two-sided",
            "asymp",
            "0.44999999999999996",
            0.08235918175945967,
            "asymp",
        ),
        (
            &c,
            &d,
            "greater",
            "asymp",
            "0.44999999999999996",
            0.04504920239355784,
            "asymp",
        ),
        (
            &c,
            &d,
            "two-sided",
            "exact",
            "0.45",
            0.12180862615645224,
            "exact",
        ),
        (&c, &d, "less", "asymp", "0.05", 0.9251699970342019, "asymp"),
    ];
    for (x, y, alternative, mode, statistic, pvalue, used) in cases {
        let what = format!("{} vs {}, {alternative} {mode}", p(x), p(y));
        let output = ks_json(x, y, alternative, mode);
        assert_success(&output);
        let text = stdout(&output);
        assert_mentions(&text, &[&format!("\"statistic\": {statistic},")]);
        let value = json(&text);
        let want: f64 = statistic.parse().unwrap();
        assert_eq!(
            f64_at(&value, "/statistic").to_bits(),
            want.to_bits(),
            "{what}"
        );
        let got = f64_at(&value, "/pvalue");
        assert!(
            (got - pvalue).abs() <= 1e-12 * pvalue,
            "{what}: p {got} vs SciPy {pvalue}"
        );
        assert_eq!(value["mode"], used, "{what}");
        assert_eq!(stderr(&output), "", "{what}: no warning expected");
    }
}

#[test]
fn ks_warns_when_the_exact_p_value_falls_back_to_asymp() {
    let scratch = Scratch::new("cli_ks", "fallback");
    // a = range(700), b = [i + 0.25 for i in range(701)]: one-sided exact
    // counting overflows; SciPy warns "ks_2samp: Exact calculation
    // unsuccessful. Switching to method=asymp." (for exact and auto alike)
    // and returns statistic 0.0028530670470756064, pvalue 0.9914820357678736.
    let a_values: Vec<f64> = (0..700).map(f64::from).collect();
    let b_values: Vec<f64> = (0..701).map(|i| f64::from(i) + 0.25).collect();
    let a = column(&scratch, "a.csv", &a_values);
    let b = column(&scratch, "b.csv", &b_values);
    for mode in ["exact", "auto"] {
        let output = ks_json(&a, &b, "greater", mode);
        assert_success(&output);
        assert_eq!(
            stderr(&output),
            "warning: KS test: the exact p-value is not possible for samples of 700 and 701 \
             values (the count of lattice paths C(1401, 700) overflows a double); the \
             asymptotic p-value was used (mode \"asymp\")\n",
            "--mode {mode}"
        );
        let value = json(&stdout(&output));
        assert_eq!(value["mode"], "asymp");
        assert_eq!(f64_at(&value, "/statistic"), 0.0028530670470756064);
        let got = f64_at(&value, "/pvalue");
        assert!((got - 0.9914820357678736).abs() <= 1e-15, "{got}");
    }
    // The readable report warns too, and says so next to the p-value.
    let output = framereg(&[
        "ks",
        p(&a),
        p(&b),
        "--alternative",
        "greater",
        "--mode",
        "exact",
    ]);
    assert_success(&output);
    assert_mentions(
        &stderr(&output),
        &[
            "warning: KS test: the exact p-value is not possible",
            "C(1401, 700)",
        ],
    );
    assert_mentions(
        &stdout(&output),
        &[
            "greater, asymp p-value",
            "the exact p-value was not possible, see the warning",
        ],
    );

    // a = range(1000), b = a + 0.5, two-sided: the exact sum rounds above 1;
    // SciPy warns (same message) and returns 0.001, p = 1.0.
    let a_values: Vec<f64> = (0..1000).map(f64::from).collect();
    let b_values: Vec<f64> = a_values.iter().map(|x| x + 0.5).collect();
    let a = column(&scratch, "a1000.csv", &a_values);
    let b = column(&scratch, "b1000.csv", &b_values);
    let output = ks_json(&a, &b, "two-sided", "exact");
    assert_success(&output);
    assert_mentions(
        &stderr(&output),
        &[
            "warning: KS test: the exact p-value is not possible for samples of 1000 and 1000 \
             values (the exact probability rounds to 1.0000000000000",
            ", outside [0, 1]); the asymptotic p-value was used",
        ],
    );
    let value = json(&stdout(&output));
    assert_eq!(value["mode"], "asymp");
    assert_eq!(f64_at(&value, "/statistic"), 0.001);
    assert_eq!(f64_at(&value, "/pvalue"), 1.0);
}

#[test]
fn ks_does_not_warn_when_nothing_falls_back() {
    let scratch = Scratch::new("cli_ks", "no-fallback");
    let a_values: Vec<f64> = (0..700).map(f64::from).collect();
    let b_values: Vec<f64> = (0..701).map(|i| f64::from(i) + 0.25).collect();
    let a = column(&scratch, "a.csv", &a_values);
    let b = column(&scratch, "b.csv", &b_values);
    // Exact works two-sided; asymp asked for is no fallback (SciPy is silent).
    for (alternative, mode, used) in [
        ("two-sided", "exact", "exact"),
        ("greater", "asymp", "asymp"),
    ] {
        let output = ks_json(&a, &b, alternative, mode);
        assert_success(&output);
        assert_eq!(stderr(&output), "", "{alternative} {mode}");
        assert_eq!(json(&stdout(&output))["mode"], used);
    }
}

// ---------------------------------------------------------------- every alternative and mode, and bad input

/// Reference values from SciPy 1.17.1:
/// `scipy.stats.ks_2samp(a, b, alternative=..., method=...)` with the samples of
/// `ks_files`.
#[test]
fn ks_matches_scipy() {
    let scratch = Scratch::new("cli", "ks");
    let a = scratch.write(
        "a.csv",
        "# short hand, translation error mm\nsite,error\n1,8.1\n2,9.7\n3,4.2\n4,12.5\n5,7.7\n\
         6,15.0\n7,6.3\n8,9.9\n9,5.5\n",
    );
    let b = scratch.write(
        "b.csv",
        "error\n2.9\n3.1\n2.2\n4.0\n2.6\n3.3\n1.9\n2.8\n\n6.1\n4.4\n10.2\n",
    );
    let cases = [
        (
            "two-sided",
            "auto",
            0.7272727272727273,
            0.00409621338413908,
            "exact",
        ),
        (
            "two-sided",
            "asymp",
            0.7272727272727273,
            0.0032211411292075165,
            "asymp",
        ),
        (
            "less",
            "exact",
            0.7272727272727273,
            0.00204810669206954,
            "exact",
        ),
        ("greater", "auto", 0.0, 1.0, "exact"),
    ];
    for (alternative, mode, statistic, pvalue, used) in cases {
        let output = framereg(&[
            "ks",
            p(&a),
            p(&b),
            "--column",
            "error",
            "--alternative",
            alternative,
            "--mode",
            mode,
            "--json",
        ]);
        assert_success(&output);
        let value = json(&stdout(&output));
        assert_eq!(
            f64_at(&value, "/statistic"),
            statistic,
            "{alternative} {mode}"
        );
        let got = f64_at(&value, "/pvalue");
        assert!(
            (got - pvalue).abs() <= 1e-12 * pvalue.max(1e-300),
            "{alternative} {mode}: {got}"
        );
        assert_eq!(value["mode"], used);
        assert_eq!(value["n_a"], 9);
        assert_eq!(value["n_b"], 11);
    }
    // Without --column: the first column of each (site numbers vs errors).
    let output = framereg(&["ks", p(&a), p(&b)]);
    assert_success(&output);
    assert!(stdout(&output).contains("site"), "{}", stdout(&output));
    let readable = stdout(&framereg(&["ks", p(&a), p(&b), "--column", "error"]));
    assert!(readable.contains("differ significantly"), "{readable}");
}

#[test]
fn ks_reports_bad_input_with_its_location() {
    let scratch = Scratch::new("cli", "ks-bad");
    let a = scratch.write("a.csv", "x\n1\n2\n3\n");
    let b = scratch.write("b.csv", "x\n1\n# c\ntwo\n");
    let output = framereg(&["ks", p(&a), p(&b), "--json"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output)
            .contains("b.csv, line 4, column 1 (x): value 1 has \"two\", which is not a number"),
        "{}",
        stderr(&output)
    );
    let output = framereg(&["ks", p(&a), p(&a), "--column", "y"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).contains("no column named \"y\""),
        "{}",
        stderr(&output)
    );
    let header_only = scratch.write("h.csv", "x\n");
    let output = framereg(&["ks", p(&a), p(&header_only)]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).contains("h.csv, line 1: no data"),
        "{}",
        stderr(&output)
    );
    let output = framereg(&["ks", p(&a), p(&a), "--mode", "fast"]);
    assert_eq!(output.status.code(), Some(2));
}
