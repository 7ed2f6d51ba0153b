//! Readers by header name and bounded error messages (issue 17), through the
//! real binary: columns are found by name in any order, a header that names only
//! some of them is an error that lists them, and a bad field is quoted short,
//! escaped, with large numbers in scientific notation.

mod common;

use common::{Scratch, assert_mentions, assert_success, f64_at, framereg, json, p, stderr};

const COLUMNS: [&str; 7] = ["t", "fx", "fy", "fz", "mx", "my", "mz"];

/// A noiseless press of 20 N at (30, -40) on a plate 10 mm above the sensor,
/// from 0.5 s to 1.2 s, with the columns in the order `order` (indices into
/// [`COLUMNS`]) and `header` as the first line.
fn press_log(header: &str, order: [usize; 7]) -> String {
    let point = [30.0, -40.0, 10.0];
    let mut text = format!("{header}\n");
    for i in 0..1000 {
        let t = i as f64 * 0.002;
        let fz = if (0.5..1.2).contains(&t) { -20.0 } else { 0.0 };
        // M = p x F with F = (0, 0, fz).
        let m = [point[1] * fz, -point[0] * fz, 0.0];
        let values = [t, 0.0, 0.0, fz, m[0], m[1], m[2]];
        let row: Vec<String> = order.iter().map(|&k| values[k].to_string()).collect();
        text.push_str(&row.join(","));
        text.push('\n');
    }
    text
}

fn cop(scratch: &Scratch, log: &str) -> std::process::Output {
    let path = scratch.write("log.csv", log);
    framereg(&["cop", p(&path), "--plane", "0,0,1,10", "--json"])
}

#[test]
fn cop_reads_permuted_columns_by_name() {
    let scratch = Scratch::new("readers", "cop-permuted");
    // mx and my swapped, and everything else shuffled too.
    let order = [6, 0, 5, 1, 3, 4, 2];
    let header: Vec<String> = order.iter().map(|&k| COLUMNS[k].to_uppercase()).collect();
    let output = cop(&scratch, &press_log(&header.join(","), order));
    assert_success(&output);
    let value = json(&common::stdout(&output));
    assert_eq!(value["n_located"], 1);
    let contact = &value["contacts"][0];
    assert!(
        (f64_at(contact, "/point/0") - 30.0).abs() < 1e-6,
        "{contact}"
    );
    assert!(
        (f64_at(contact, "/point/1") + 40.0).abs() < 1e-6,
        "{contact}"
    );
}

#[test]
fn cop_refuses_a_header_naming_only_some_columns() {
    let scratch = Scratch::new("readers", "cop-partial");
    // `time` for `t`, and my/mx swapped: by position this would be read wrong.
    let order = [0, 1, 2, 3, 5, 4, 6];
    let output = cop(&scratch, &press_log("time,fx,fy,fz,my,mx,mz", order));
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert_mentions(
        &stderr(&output),
        &["log.csv, line 1", "t,fx,fy,fz,mx,my,mz", "but not t"],
    );
}

#[test]
fn cop_reads_a_label_row_by_position() {
    let scratch = Scratch::new("readers", "cop-label");
    let order = [0, 1, 2, 3, 4, 5, 6];
    let output = cop(
        &scratch,
        &press_log("time_s,Fx_N,Fy_N,Fz_N,Mx_Nmm,My_Nmm,Mz_Nmm", order),
    );
    assert_success(&output);
    let value = json(&common::stdout(&output));
    assert!((f64_at(&value["contacts"][0], "/point/0") - 30.0).abs() < 1e-6);
}

#[test]
fn pairs_reads_swapped_pose_columns_by_name() {
    let scratch = Scratch::new("readers", "pairs-swapped");
    let robot = scratch.write(
        "poses.csv",
        "id,y,x,z,rz,ry,rx\nA,2,1,3,0,0,0\nB,5,4,6,0,0,0\nC,0,7,0,0,0,0\n",
    );
    let world = scratch.write("world.csv", "id,z,y,x\nC,0,0,7\nA,3,2,1\nB,6,5,4\n");
    let out = scratch.path("pairs.csv");
    let output = framereg(&[
        "pairs",
        "--robot",
        p(&robot),
        "--convention",
        "ur",
        "--world",
        p(&world),
        "-o",
        p(&out),
    ]);
    assert_success(&output);
    let text = std::fs::read_to_string(&out).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows, ["1,2,3,1,2,3", "4,5,6,4,5,6", "7,0,0,7,0,0"]);
}

#[test]
fn a_ten_megabyte_field_is_quoted_short() {
    let scratch = Scratch::new("readers", "huge-field");
    let huge = "7".repeat(10_000_000) + "x";
    let world = scratch.write("world.csv", &format!("1,2,3\n4,{huge},6\n"));
    let robot = scratch.write("poses.csv", "0,0,0,0,0,0\n0,0,0,0,0,0\n");
    let output = framereg(&[
        "pairs",
        "--robot",
        p(&robot),
        "--convention",
        "ur",
        "--world",
        p(&world),
        "-o",
        p(&scratch.path("out.csv")),
    ]);
    assert_eq!(output.status.code(), Some(1));
    let message = stderr(&output);
    assert!(
        message.len() < 400,
        "{} bytes: {:.300}",
        message.len(),
        message
    );
    assert_mentions(
        &message,
        &["world.csv, line 2, column 2", "(10000001 characters)"],
    );
}

#[test]
fn control_characters_in_a_field_are_escaped() {
    let scratch = Scratch::new("readers", "nul-field");
    let world = scratch.write("world.csv", "1,2,3\n4,5\u{0}\u{1b}[31m,6\n");
    let robot = scratch.write("poses.csv", "0,0,0,0,0,0\n0,0,0,0,0,0\n");
    let output = framereg(&[
        "pairs",
        "--robot",
        p(&robot),
        "--convention",
        "ur",
        "--world",
        p(&world),
        "-o",
        p(&scratch.path("out.csv")),
    ]);
    assert_eq!(output.status.code(), Some(1));
    assert!(!output.stderr.contains(&0), "a raw NUL byte in the message");
    assert!(
        !output.stderr.contains(&0x1b),
        "a raw escape byte in the message"
    );
    assert_mentions(&stderr(&output), &[r#""5\0\u{1b}[31m""#]);
}

#[test]
fn a_huge_quaternion_norm_prints_in_scientific_notation() {
    let scratch = Scratch::new("readers", "huge-norm");
    let robot = scratch.write("poses.csv", "0,0,0,1e200,0,0,0\n");
    let world = scratch.write("world.csv", "1,2,3\n");
    let output = framereg(&[
        "pairs",
        "--robot",
        p(&robot),
        "--convention",
        "abb",
        "--world",
        p(&world),
        "-o",
        p(&scratch.path("out.csv")),
    ]);
    assert_eq!(output.status.code(), Some(1));
    let message = stderr(&output);
    assert_mentions(&message, &["1e200"]);
    assert!(!message.contains("00000000000"), "{message}");
}
