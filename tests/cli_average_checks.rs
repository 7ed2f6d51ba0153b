//! `average` names registrations that disagree beyond what explains them, and
//! states the defaults it fell back on.

mod common;
use common::{Scratch, assert_success, framereg, json, p, stdout};

fn registration(yaw_deg: f64, x: f64, y: f64) -> String {
    let (s, c) = yaw_deg.to_radians().sin_cos();
    format!(
        r#"{{"schema": "framereg-registration", "version": 1, "method": "kabsch", "unit": "mm",
            "target_from_source": {{"rotation": [[{c}, {}, 0.0], [{s}, {c}, 0.0], [0.0, 0.0, 1.0]],
            "translation": [{x}, {y}, 0.0]}}, "scale": 1.0}}"#,
        -s
    )
}

fn warnings(args: &[&str]) -> Vec<String> {
    let output = framereg(args);
    assert_success(&output);
    let value = json(&stdout(&output));
    value["diagnostics"]["warnings"]
        .as_array()
        .map(|w| w.iter().map(|m| m.as_str().unwrap().to_string()).collect())
        .unwrap_or_default()
}

#[test]
fn registrations_of_two_cells_are_not_averaged_silently() {
    let scratch = Scratch::new("cli_average_checks", "cells");
    let a = scratch.write("cell-a.json", &registration(45.0, 612.5, 12.5));
    let b = scratch.write("cell-b.json", &registration(-27.0, 450.0, 450.0));
    let near = scratch.write("cell-a2.json", &registration(45.3, 613.0, 12.0));
    let far = warnings(&["average", p(&a), p(&b), "--method", "chordal", "--json"]);
    assert!(
        far.iter()
            .any(|w| w.contains("cell-a.json and ") && w.contains("cell-b.json are 72.0 deg apart")),
        "{far:?}"
    );
    let close = warnings(&["average", p(&a), p(&near), "--method", "chordal", "--json"]);
    assert!(!close.iter().any(|w| w.contains("apart")), "{close:?}");
}

#[test]
fn the_workspace_mean_says_which_volume_it_assumed() {
    let scratch = Scratch::new("cli_average_checks", "workspace");
    let a = scratch.write("a.json", &registration(45.0, 612.5, 12.5));
    let b = scratch.write("b.json", &registration(45.3, 613.0, 12.0));
    let defaults = warnings(&["average", p(&a), p(&b), "--method", "workspace", "--json"]);
    assert!(
        defaults
            .iter()
            .any(|w| w.contains("center 0,0,0 and size 1,1,1")),
        "{defaults:?}"
    );
    let given = warnings(&[
        "average",
        p(&a),
        p(&b),
        "--method",
        "workspace",
        "--param",
        "center=600,0,400",
        "--param",
        "size=1200,1200,800",
        "--json",
    ]);
    assert!(!given.iter().any(|w| w.contains("workspace:")), "{given:?}");
}
