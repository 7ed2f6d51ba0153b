//! `convert --model` warns for a pose outside the region the model was fitted
//! in, and stays quiet inside it.

mod common;
use common::{Scratch, assert_success, framereg, json, p, stderr, stdout};

fn pairs_file(scratch: &Scratch) -> std::path::PathBuf {
    let mut text = String::from("src_x,src_y,src_z,dst_x,dst_y,dst_z\n");
    for i in 0..100 {
        let (x, y, z) = (
            (i % 10) as f64 * 50.0,
            ((i / 10) % 10) as f64 * 50.0,
            ((i * 7) % 5) as f64 * 40.0,
        );
        // A shift plus a small bend, so the zones differ.
        text.push_str(&format!(
            "{x},{y},{z},{},{},{}\n",
            x + 500.0,
            y - 120.0 + 1e-4 * x * x,
            z + 40.0
        ));
    }
    scratch.write("pairs.csv", &text)
}

#[test]
fn a_pose_outside_the_fitted_region_is_warned_about() {
    let scratch = Scratch::new("cli_convert_region", "local");
    let pairs = pairs_file(&scratch);
    let model = scratch.path("model.json");
    assert_success(&framereg(&[
        "local",
        p(&pairs),
        "--zones",
        "2",
        "-o",
        p(&model),
    ]));
    let inside = framereg(&[
        "convert",
        "--model",
        p(&model),
        "--pose",
        "250,180,90,0,0,0",
        "--json",
    ]);
    assert_success(&inside);
    assert!(
        json(&stdout(&inside))["warnings"].is_null(),
        "{}",
        stdout(&inside)
    );
    assert!(!stderr(&inside).contains("outside"), "{}", stderr(&inside));
    let outside = framereg(&[
        "convert",
        "--model",
        p(&model),
        "--pose",
        "5000,180,90,0,0,0",
        "--json",
    ]);
    assert_success(&outside);
    let value = json(&stdout(&outside));
    let message = value["warnings"][0].as_str().unwrap();
    assert!(
        message.contains("outside the region") && message.contains("extrapolates"),
        "{message}"
    );
    // Backwards, the pose is judged where it lands in the source frame.
    let back = framereg(&[
        "convert",
        "--model",
        p(&model),
        "--pose",
        "5500,60,130,0,0,0",
        "--inverse",
        "--json",
    ]);
    if back.status.success() {
        assert!(
            json(&stdout(&back))["warnings"][0]
                .as_str()
                .unwrap()
                .contains("outside the region")
        );
    }
}
