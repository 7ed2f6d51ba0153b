//! `framereg advise --candidates grid:...` and `--reachable ROBOT`: the built-in
//! candidate grid, filtered by the digital twin's inverse kinematics.

use serde_json::Value;

mod common;
use common::{Scratch, assert_mentions, assert_success, framereg, p, stderr, stdout};

/// A work region in front of the base, above the table.
fn region(scratch: &Scratch) -> std::path::PathBuf {
    let mut text = String::from("x,y,z\n");
    for i in 0..4 {
        for j in 0..4 {
            text.push_str(&format!("{},{},200\n", 500 + 100 * i, -150 + 100 * j));
        }
    }
    scratch.write("region.csv", &text)
}

#[test]
fn a_grid_filtered_by_reach_gives_reachable_candidates_and_a_layout() {
    let scratch = Scratch::new("cli-advise-candidates", "grid");
    let region = region(&scratch);
    // x from 300 mm to 2700 mm: the far end lies beyond a UR10e's 1.3 m reach.
    let grid = "grid:300,-600,0:2700,600,0:9,5,1";
    let out = framereg(&[
        "advise",
        "--candidates",
        grid,
        "--reachable",
        "ur10e",
        "--region",
        p(&region),
        "--k",
        "3",
        "--fle",
        "0.5",
        "--json",
    ]);
    assert_success(&out);
    let value: Value = common::json(&stdout(&out));
    let reachable = &value["reachable"];
    assert_eq!(reachable["robot"], "ur10e");
    assert_eq!(reachable["candidates"], 45);
    let kept = reachable["reachable"].as_u64().unwrap();
    assert!((3..45).contains(&kept), "{reachable}");
    let chosen = value["chosen"].as_array().unwrap();
    assert_eq!(chosen.len(), 3);
    for point in chosen {
        assert!(point["name"].as_str().unwrap().starts_with('g'), "{point}");
        // Every chosen point lies within the arm's reach of the base.
        let x = point["point"][0].as_f64().unwrap();
        let y = point["point"][1].as_f64().unwrap();
        assert!(x.hypot(y) < 1400.0, "{point}");
    }
    // Without the filter the grid is used whole.
    let out = framereg(&[
        "advise",
        "--candidates",
        grid,
        "--region",
        p(&region),
        "--k",
        "3",
        "--fle",
        "0.5",
        "--json",
    ]);
    let value: Value = common::json(&stdout(&out));
    assert!(value.get("reachable").is_none());
    // The readable report says how many were reachable.
    let out = framereg(&[
        "advise",
        "--candidates",
        grid,
        "--reachable",
        "iiwa14",
        "--region",
        p(&region),
        "--fle",
        "0.5",
    ]);
    assert_success(&out);
    assert_mentions(
        &stdout(&out),
        &["iiwa14 reaches", "of 45 candidates tool-down"],
    );
}

#[test]
fn no_reachable_candidate_and_a_bad_grid_are_errors_saying_why() {
    let scratch = Scratch::new("cli-advise-candidates", "errors");
    let region = region(&scratch);
    let run = |candidates: &str| {
        framereg(&[
            "advise",
            "--candidates",
            candidates,
            "--reachable",
            "ur10e",
            "--region",
            p(&region),
            "--fle",
            "0.5",
        ])
    };
    // 5 m away: out of reach.
    let out = run("grid:5000,5000,0:5500,5500,0:3,3,1");
    assert!(!out.status.success());
    assert_mentions(&stderr(&out), &["ur10e reaches none of the 9 candidates"]);
    for (bad, why) in [
        ("grid:0,0,0:1,1,1", "three parts"),
        ("grid:0,0:1,1,1:2,2,2", "lower corner"),
        ("grid:0,0,0:1,1,nan:2,2,2", "upper corner"),
        ("grid:0,0,0:1,1,1:2,0,2", "1 to 1000"),
        ("grid:2,0,0:1,1,1:2,2,2", "lies above"),
    ] {
        let out = run(bad);
        assert_eq!(out.status.code(), Some(2), "{bad}: {}", stderr(&out));
        assert_mentions(&stderr(&out), &[why]);
    }
}
