//! End-to-end tests of the whole numeric range (issue 17): the cases the
//! hostile tester reported, through the real binary. Inside the range the
//! answers are exact; outside it, and wherever a result would not be finite,
//! the command fails with a typed message naming the input, and prints no
//! number.

use std::process::Output;

use framereg::core::{Isometry3, Point3, PointPair, Vector3};

mod common;
use common::pairs::{HEADER, SOURCE};
use common::{Scratch, assert_success, framereg, json, p, stderr, stdout};

/// Fails unless the run exited with `code`; returns standard error.
fn assert_fails(output: &Output, code: i32) -> String {
    assert_eq!(
        output.status.code(),
        Some(code),
        "stdout: {}\nstderr: {}",
        stdout(output),
        stderr(output)
    );
    stderr(output)
}

/// A transform whose translation is multiplied by `factor`.
fn truth(factor: f64) -> Isometry3 {
    Isometry3::new(
        Vector3::new(600.0, 150.0, -20.0) * factor,
        Vector3::new(1.0, 2.0, 3.0).normalize() * 0.7,
    )
}

/// The shared five points times `factor`, their images, and a weight column
/// when `weights` is given.
fn scaled_csv(factor: f64, weights: Option<&[f64]>) -> String {
    let mut text = String::from(HEADER);
    if weights.is_some() {
        text.push_str(",weight");
    }
    text.push('\n');
    for (i, &s) in SOURCE.iter().enumerate() {
        let source = Point3::from(s) * factor;
        let pair = PointPair::new(source, truth(factor) * source);
        let [a, b, c] = [pair.source.x, pair.source.y, pair.source.z];
        let [d, e, f] = [pair.target.x, pair.target.y, pair.target.z];
        text.push_str(&format!("{a:e},{b:e},{c:e},{d:e},{e:e},{f:e}"));
        if let Some(weights) = weights {
            text.push_str(&format!(",{:e}", weights[i]));
        }
        text.push('\n');
    }
    text
}

/// The rotation (row-major) and translation of a registration JSON.
fn transform_of(value: &serde_json::Value) -> ([[f64; 3]; 3], [f64; 3]) {
    let t = &value["target_from_source"];
    let row = |i: usize| [0, 1, 2].map(|j| t["rotation"][i][j].as_f64().unwrap());
    let translation = [0, 1, 2].map(|j| t["translation"][j].as_f64().unwrap());
    ([row(0), row(1), row(2)], translation)
}

/// Registers the CSV with `method` (JSON) and checks the exact answer.
fn assert_registers_exactly(scratch: &Scratch, csv: &str, method: &str, factor: f64) {
    let input = scratch.write("pairs.csv", csv);
    let output = framereg(&["register", p(&input), "--method", method, "--json"]);
    assert_success(&output);
    let value = json(&stdout(&output));
    let (rotation, translation) = transform_of(&value);
    let expected = truth(factor);
    let expected_rotation = expected.rotation.to_rotation_matrix().into_inner();
    for i in 0..3 {
        for j in 0..3 {
            assert!(
                (rotation[i][j] - expected_rotation[(i, j)]).abs() < 1e-12,
                "{method} at {factor:e}: {rotation:?}"
            );
        }
        let relative = (translation[i] - expected.translation.vector[i]).abs()
            / expected.translation.vector.norm();
        assert!(relative < 1e-12, "{method} at {factor:e}: {translation:?}");
    }
    let matrix = framereg::core::Matrix3::from_fn(|i, j| rotation[i][j]);
    assert!(
        (matrix.determinant() - 1.0).abs() < 1e-12,
        "{method} at {factor:e}"
    );
    assert!(
        !stderr(&output).contains("warning"),
        "{method} at {factor:e}: {}",
        stderr(&output)
    );
}

/// `three-point` returned a NaN matrix with exit 0 near 1e-120, and a
/// "rotation" 0.5·R of determinant 0.125 near 1e100.
#[test]
fn three_point_is_exact_near_1e_minus_120_and_1e100() {
    let scratch = Scratch::new("cli-range", "three-point");
    for factor in [1e-150, 1e-120, 1e100, 1e150] {
        assert_registers_exactly(&scratch, &scaled_csv(factor, None), "three-point", factor);
        assert_registers_exactly(&scratch, &scaled_csv(factor, None), "kabsch", factor);
    }
}

/// Just outside the range least squares lost four digits with exit 0.
#[test]
fn least_squares_just_outside_the_range_fails_saying_so() {
    let scratch = Scratch::new("cli-range", "outside");
    for factor in [1e-160, 1e160] {
        let input = scratch.write("pairs.csv", &scaled_csv(factor, None));
        for method in ["kabsch", "three-point", "umeyama"] {
            let message = assert_fails(&framereg(&["register", p(&input), "--method", method]), 1);
            assert!(
                message.contains("outside the range"),
                "{method} {factor:e}: {message}"
            );
            assert!(message.contains("source points"), "{message}");
        }
    }
}

/// `userframe` printed NaN angles near 1e-90.
#[test]
fn userframe_prints_finite_exact_angles_near_1e_minus_90() {
    let reference = framereg(&[
        "userframe",
        "--p1",
        "1,2,3",
        "--p2",
        "4,6,3",
        "--p3",
        "0,9,3",
        "--json",
    ]);
    assert_success(&reference);
    let reference = json(&stdout(&reference));
    for factor in [1e-150, 1e-90, 1e90, 1e150] {
        let point = |p: [f64; 3]| {
            format!(
                "{:e},{:e},{:e}",
                p[0] * factor,
                p[1] * factor,
                p[2] * factor
            )
        };
        let output = framereg(&[
            "userframe",
            "--p1",
            &point([1.0, 2.0, 3.0]),
            "--p2",
            &point([4.0, 6.0, 3.0]),
            "--p3",
            &point([0.0, 9.0, 3.0]),
            "--json",
        ]);
        assert_success(&output);
        assert!(!stdout(&output).contains("NaN"));
        let value = json(&stdout(&output));
        // Every value of the pose is a number (`"unit": null` is the
        // undeclared unit, not a failed value).
        assert!((0..6).all(|k| value["pose"][k].is_f64()), "{value}");
        for k in 3..6 {
            let angle = value["pose"][k].as_f64().unwrap();
            let expected = reference["pose"][k].as_f64().unwrap();
            assert!((angle - expected).abs() < 1e-9, "{factor:e}: {value}");
        }
    }
}

/// Uniform weights of 1e-320 lost seven digits silently; of 1e300 they
/// caused false reflection warnings. One weight of 1e300 among ones was
/// blamed on the point spread.
#[test]
fn weights_of_any_scale_register_exactly() {
    let scratch = Scratch::new("cli-range", "weights");
    let uniform_tiny = [1e-320; 5];
    let uniform_huge = [1e300; 5];
    let one_heavy = [1.0, 1.0, 1e300, 1.0, 1.0];
    for weights in [&uniform_tiny, &uniform_huge, &one_heavy] {
        let csv = scaled_csv(1.0, Some(weights));
        assert_registers_exactly(&scratch, &csv, "kabsch", 1.0);
        assert_registers_exactly(&scratch, &csv, "horn", 1.0);
    }
}

/// `ransac` and `gnc` found no consensus at spreads far from 1 (their shape
/// test of minimal samples overflowed beyond about 1e75), and one weight of
/// 1e300 among ones made `ransac` and `irls` call the points coincident.
#[test]
fn robust_methods_register_exactly_over_the_range() {
    let scratch = Scratch::new("cli-range", "robust");
    for factor in [1e-150, 1e-50, 1e100, 1e150] {
        for method in ["ransac", "gnc", "irls"] {
            assert_registers_exactly(&scratch, &scaled_csv(factor, None), method, factor);
        }
    }
    let one_heavy = [1.0, 1.0, 1e300, 1.0, 1.0];
    for method in ["ransac", "gnc", "irls"] {
        assert_registers_exactly(&scratch, &scaled_csv(1.0, Some(&one_heavy)), method, 1.0);
    }
}

/// A registration file with a misspelt field was read with the field dropped
/// in silence; now it is refused, naming the field, its line and column.
#[test]
fn a_registration_file_with_an_unknown_field_is_refused_where_it_stands() {
    let scratch = Scratch::new("cli-range", "unknown-field");
    let good = registration_json([100.0, 0.0, 0.0], 1.0);
    let a = scratch.write("a.json", &good);
    let misspelt = good.replacen("\"scale\"", "\n  \"scales\": 2.0,\n  \"scale\"", 1);
    let b = scratch.write("b.json", &misspelt);
    let output = framereg(&["average", p(&a), p(&b), "--json"]);
    assert!(!output.status.success(), "{}", stdout(&output));
    assert!(stdout(&output).is_empty());
    let message = stderr(&output);
    assert!(
        message.contains("b.json") && message.contains("unknown field `scales`"),
        "{message}"
    );
    assert!(message.contains("line 2, column 10"), "{message}");
}

/// A registration file with a rotation about z and the given translation and scale.
fn registration_json(translation: [f64; 3], scale: f64) -> String {
    format!(
        "{{\"schema\": \"framereg-registration\", \"version\": 1, \"target_from_source\": \
         {{\"rotation\": [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]], \
         \"translation\": [{:e}, {:e}, {:e}]}}, \"scale\": {scale:e}}}",
        translation[0], translation[1], translation[2]
    )
}

/// `average --weights 1e308,1e308` returned the identity (the weights summed
/// to infinity).
#[test]
fn average_with_weights_near_the_top_of_the_range_is_not_the_identity() {
    let scratch = Scratch::new("cli-range", "average");
    let a = scratch.write("a.json", &registration_json([100.0, 0.0, 0.0], 1.0));
    let b = scratch.write("b.json", &registration_json([200.0, 0.0, 0.0], 1.0));
    for method in [
        "chordal",
        "markley",
        "karcher",
        "biinvariant",
        "median",
        "elementwise",
    ] {
        for weights in ["1e308,1e308", "1e-320,1e-320", "1,1"] {
            let output = framereg(&[
                "average",
                p(&a),
                p(&b),
                "--method",
                method,
                "--weights",
                weights,
                "--json",
            ]);
            assert_success(&output);
            let value = json(&stdout(&output));
            let (rotation, translation) = transform_of(&value);
            assert!(
                (translation[0] - 150.0).abs() < 1e-9,
                "{method} {weights}: {translation:?}"
            );
            assert!(
                (rotation[1][0] - 1.0).abs() < 1e-12,
                "{method} {weights}: {rotation:?}"
            );
        }
    }
}

/// A converted pose of `inf`, and `NaN` from a scale of 1e300, were printed
/// with exit 0.
#[test]
fn convert_refuses_a_pose_that_overflows_naming_the_inputs() {
    let scratch = Scratch::new("cli-range", "convert");
    let far = scratch.write("far.json", &registration_json([1.5e308, 0.0, 0.0], 1.0));
    let big_scale = scratch.write("scale.json", &registration_json([0.0, 0.0, 0.0], 1e300));
    for (file, pose) in [
        // The rotation takes -y to +x: 1e308 + 1.5e308 along x overflows.
        (&far, "0, -1e308, 0, 0, 0, 0"),
        (&big_scale, "1e10, 1e10, 0, 0, 0, 0"),
    ] {
        for extra in [&[][..], &["--json"][..], &["--inverse"][..]] {
            let mut args = vec!["convert", "--registration", p(file), "--pose", pose];
            args.extend_from_slice(extra);
            let output = framereg(&args);
            let printed = stdout(&output);
            assert!(
                !printed.contains("inf") && !printed.contains("NaN"),
                "{printed}"
            );
            if extra == ["--inverse"] && output.status.success() {
                // Back through the registration the pose may well be finite.
                continue;
            }
            let message = assert_fails(&output, 1);
            assert!(stdout(&output).is_empty(), "{}", stdout(&output));
            assert!(message.contains("not finite"), "{message}");
            assert!(message.contains(pose), "{message}");
            let name = file.file_name().unwrap().to_str().unwrap();
            assert!(message.contains(name), "{message}");
        }
    }
    // A finite answer near the top of the range is still printed exactly.
    let output = framereg(&[
        "convert",
        "--registration",
        p(&far),
        "--pose",
        "1e307, 0, 0, 0, 0, 0",
    ]);
    assert_success(&output);
}

/// `convert --model` accepted a zero or unnormalised quaternion.
#[test]
fn convert_refuses_a_model_with_a_zero_or_unnormalised_quaternion() {
    let scratch = Scratch::new("cli-range", "model");
    // Eight pairs (a zone needs six).
    let mut csv = scaled_csv(1.0, None);
    for s in [
        [40.0, -90.0, 15.0],
        [-60.0, 110.0, 130.0],
        [200.0, 30.0, -40.0],
    ] {
        let t = truth(1.0) * Point3::from(s);
        csv.push_str(&format!(
            "{},{},{},{},{},{}\n",
            s[0], s[1], s[2], t.x, t.y, t.z
        ));
    }
    let pairs = scratch.write("pairs.csv", &csv);
    let model = scratch.path("model.json");
    assert_success(&framereg(&[
        "local",
        p(&pairs),
        "--zones",
        "1",
        "-o",
        p(&model),
    ]));
    let text = std::fs::read_to_string(&model).unwrap();
    let mut value = json(&text);
    let pose = "10, 20, 30, 0, 0, 0";
    assert_success(&framereg(&[
        "convert",
        "--model",
        p(&model),
        "--pose",
        pose,
    ]));
    for bad in [[0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 3.0]] {
        assert!(replace_rotations(&mut value, bad) > 0, "{text}");
        let broken = scratch.write("broken.json", &value.to_string());
        let output = framereg(&["convert", "--model", p(&broken), "--pose", pose]);
        let message = assert_fails(&output, 1);
        assert!(stdout(&output).is_empty());
        assert!(message.contains("broken.json"), "{message}");
        assert!(
            message.contains("rotation") && message.contains("norm"),
            "{message}"
        );
    }
}

/// Replaces every `rotation` of four numbers; returns how many.
fn replace_rotations(value: &mut serde_json::Value, rotation: [f64; 4]) -> usize {
    match value {
        serde_json::Value::Object(map) => {
            let mut count = 0;
            for (key, item) in map.iter_mut() {
                if key == "rotation" && item.as_array().is_some_and(|a| a.len() == 4) {
                    *item = serde_json::json!(rotation);
                    count += 1;
                } else {
                    count += replace_rotations(item, rotation);
                }
            }
            count
        }
        serde_json::Value::Array(items) => items
            .iter_mut()
            .map(|i| replace_rotations(i, rotation))
            .sum(),
        _ => 0,
    }
}

/// `pairs` wrote NaN rows (a tool point beyond the number range).
#[test]
fn pairs_refuses_a_tool_point_that_overflows_and_writes_nothing() {
    let scratch = Scratch::new("cli-range", "pairs");
    let robot = scratch.write(
        "poses.csv",
        "id,x,y,z,roll,pitch,yaw\nA,1.5e308,0,0,0,0,0\nB,0,100,0,0,0,0\nC,0,0,100,0,0,0\n",
    );
    let world = scratch.write("world.csv", "id,x,y,z\nA,0,0,0\nB,0,100,0\nC,0,0,100\n");
    let out = scratch.path("pairs.csv");
    let output = framereg(&[
        "pairs",
        "--robot",
        p(&robot),
        "--convention",
        "xyzrpy",
        "--world",
        p(&world),
        "--tcp",
        "1e308,0,0",
        "-o",
        p(&out),
    ]);
    let message = assert_fails(&output, 1);
    assert!(!out.exists(), "a pair file was written");
    assert!(
        message.contains("poses.csv") && message.contains("not finite"),
        "{message}"
    );
    assert!(message.contains("line 2"), "the line of pose A: {message}");
}

/// `cop` reported "3 located" with NaN points: forces of 1e100 N (a unit
/// gone wrong) overflow the fit's squares. The contact is named, and no point
/// is printed.
#[test]
fn cop_refuses_contact_points_that_are_not_finite() {
    let scratch = Scratch::new("cli-range", "cop");
    let point = Point3::new(12.0, -7.0, 10.0);
    let mut text = String::from("t,fx,fy,fz,mx,my,mz\n");
    for i in 0..500 {
        let t = i as f64 * 0.002;
        let force = if (0.2..0.8).contains(&t) { -1e100 } else { 0.0 };
        let f = Vector3::new(0.0, 0.0, force);
        let m = point.coords.cross(&f);
        text.push_str(&format!(
            "{t},{:e},{:e},{:e},{:e},{:e},{:e}\n",
            f.x, f.y, f.z, m.x, m.y, m.z
        ));
    }
    let log = scratch.write("huge.csv", &text);
    for extra in [&[][..], &["--json"][..]] {
        let mut args = vec!["cop", p(&log), "--plane", "0,0,1,10", "--threshold", "1e99"];
        args.extend_from_slice(extra);
        let output = framereg(&args);
        let message = assert_fails(&output, 1);
        assert!(stdout(&output).is_empty(), "{}", stdout(&output));
        assert!(message.contains("huge.csv"), "{message}");
        assert!(
            message.contains("contact 0") && message.contains("not finite"),
            "{message}"
        );
    }
}
