//! `framereg ks` beyond one column of two files: two columns of one file
//! (`--column a,b`), the long format (`--by`), the warning for a sample tested
//! against itself, and p-values in scientific notation.

mod common;

use common::{Scratch, assert_mentions, assert_success, f64_at, framereg, json, p, stderr, stdout};

/// Two samples, as two columns (`wide.csv`), as two files, and in the long format.
struct Samples {
    scratch: Scratch,
    a: Vec<f64>,
    b: Vec<f64>,
}

impl Samples {
    fn new(name: &str, a: Vec<f64>, b: Vec<f64>) -> Self {
        assert_eq!(a.len(), b.len());
        Self {
            scratch: Scratch::new("ks-samples", name),
            a,
            b,
        }
    }

    fn file(&self, name: &str, values: &[f64]) -> std::path::PathBuf {
        let body: String = values.iter().map(|v| format!("{v}\n")).collect();
        self.scratch.write(name, &format!("error\n{body}"))
    }

    fn wide(&self) -> std::path::PathBuf {
        let body: String = self
            .a
            .iter()
            .zip(&self.b)
            .map(|(a, b)| format!("{a},{b}\n"))
            .collect();
        self.scratch
            .write("wide.csv", &format!("kabsch,three_point\n{body}"))
    }

    fn long(&self) -> std::path::PathBuf {
        // Interleaved, so that grouping (not order) makes the samples.
        let mut body = String::new();
        for (a, b) in self.a.iter().zip(&self.b) {
            body.push_str(&format!("{a},kabsch\n{b},three_point\n"));
        }
        self.scratch
            .write("long.csv", &format!("error,method\n{body}"))
    }
}

fn ks_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["ks"];
    all.extend_from_slice(args);
    all.push("--json");
    let output = framereg(&all);
    assert_success(&output);
    json(&stdout(&output))
}

#[test]
fn wide_long_and_two_files_give_the_same_test() {
    let a: Vec<f64> = (0..9).map(|k| f64::from(k) * 1.1 + 0.3).collect();
    let b: Vec<f64> = (0..9).map(|k| f64::from(k) * 0.9 + 2.05).collect();
    let samples = Samples::new("same", a.clone(), b.clone());
    let (fa, fb) = (samples.file("a.csv", &a), samples.file("b.csv", &b));
    let files = ks_json(&[p(&fa), p(&fb)]);
    let wide_path = samples.wide();
    let wide = ks_json(&[p(&wide_path), "--column", "kabsch,three_point"]);
    let long_path = samples.long();
    let long = ks_json(&[p(&long_path), "--by", "method", "--column", "error"]);
    let first_other = ks_json(&[p(&long_path), "--by", "method"]);
    for other in [&wide, &long, &first_other] {
        assert_eq!(other["statistic"], files["statistic"]);
        assert_eq!(f64_at(other, "/pvalue"), f64_at(&files, "/pvalue"));
        assert_eq!(other["n_a"], 9);
        assert_eq!(other["n_b"], 9);
    }
    // a,b across two files: column a of A, column b of B.
    let across = ks_json(&[
        p(&wide_path),
        p(&wide_path),
        "--column",
        "kabsch,three_point",
    ]);
    assert_eq!(across["statistic"], files["statistic"]);
    let report = stdout(&framereg(&["ks", p(&long_path), "--by", "method"]));
    assert_mentions(
        &report,
        &["error (method = kabsch)", "error (method = three_point)"],
    );
}

#[test]
fn a_sample_against_itself_is_warned_about() {
    let samples = Samples::new("self", vec![1.0, 2.0, 3.0], vec![4.0, 5.0, 6.0]);
    let fa = samples.file("a.csv", &samples.a);
    let output = framereg(&["ks", p(&fa), p(&fa)]);
    assert_success(&output);
    assert_mentions(
        &stderr(&output),
        &[
            "warning: KS test: both samples are column \"error\" of",
            "compares a sample with itself",
        ],
    );
    let wide = samples.wide();
    let output = framereg(&["ks", p(&wide), "--column", "kabsch,KABSCH"]);
    assert_mentions(&stderr(&output), &["both samples are column"]);
    // Two different files or columns: no warning.
    let fb = samples.file("b.csv", &samples.b);
    assert_eq!(stderr(&framereg(&["ks", p(&fa), p(&fb)])), "");
    assert_eq!(
        stderr(&framereg(&[
            "ks",
            p(&wide),
            "--column",
            "kabsch,three_point"
        ])),
        ""
    );
}

#[test]
fn tiny_p_values_are_printed_in_scientific_notation() {
    let a: Vec<f64> = (0..300).map(f64::from).collect();
    let b: Vec<f64> = (0..300).map(|k| f64::from(k) + 150.5).collect();
    let samples = Samples::new("tiny", a.clone(), b.clone());
    let (fa, fb) = (samples.file("a.csv", &a), samples.file("b.csv", &b));
    let value = ks_json(&[p(&fa), p(&fb), "--mode", "asymp"]);
    let pvalue = f64_at(&value, "/pvalue");
    assert!(pvalue > 0.0 && pvalue < 1e-20, "{pvalue}");
    let report = stdout(&framereg(&["ks", p(&fa), p(&fb), "--mode", "asymp"]));
    let expected = format!("p-value:   {pvalue:.3e}");
    assert!(expected.contains("e-"), "{expected}");
    assert_mentions(&report, &[&expected]);
    assert!(!report.contains("0.0000000000"), "{report}");
}

#[test]
fn one_file_needs_two_columns_or_a_group() {
    let samples = Samples::new("usage", vec![1.0, 2.0], vec![3.0, 4.0]);
    let fa = samples.file("a.csv", &samples.a);
    let output = framereg(&["ks", p(&fa)]);
    assert_eq!(output.status.code(), Some(2));
    assert_mentions(&stderr(&output), &["--column a,b", "--by GROUP"]);
    let output = framereg(&["ks", p(&fa), p(&fa), "--by", "error"]);
    assert_eq!(output.status.code(), Some(2));
    // A group column with three labels is an input error naming them.
    let three = samples
        .scratch
        .write("three.csv", "error,method\n1,x\n2,y\n3,z\n");
    let output = framereg(&["ks", p(&three), "--by", "method"]);
    assert_eq!(output.status.code(), Some(1));
    assert_mentions(
        &stderr(&output),
        &["holds 3 labels (\"x\", \"y\", \"z\")", "exactly two"],
    );
    let output = framereg(&["ks", p(&three), "--by", "sample"]);
    assert_mentions(&stderr(&output), &["no column named \"sample\""]);
}

#[test]
fn a_declared_unit_labels_the_values() {
    let samples = Samples::new("unit", vec![1.0, 2.0, 3.0], vec![1.5, 2.5, 3.5]);
    let wide = samples.wide();
    let value = ks_json(&[p(&wide), "--column", "kabsch,three_point", "--unit", "m"]);
    assert_eq!(value["unit"], "m");
    let value = ks_json(&[p(&wide), "--column", "kabsch,three_point"]);
    assert!(value["unit"].is_null(), "{value}");
    let report = stdout(&framereg(&[
        "ks",
        p(&wide),
        "--column",
        "kabsch,three_point",
        "--unit",
        "mm",
    ]));
    assert_mentions(&report, &["values in mm"]);
}
