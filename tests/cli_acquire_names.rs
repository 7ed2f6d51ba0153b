//! Names and units carried through the acquisition commands: `pairs --names`,
//! `associate --names` with a declared unit, and `cop -o` writing world points
//! that `pairs --world` reads, into a pair file that `register` names pairs by.

mod common;

use common::{Scratch, assert_mentions, assert_success, framereg, json, p, stderr, stdout};

/// A noiseless 500 Hz log of three 20 N presses on a plate 10 mm above the
/// sensor origin, at `CONTACTS`, separated by lift-off.
fn three_presses() -> String {
    let mut text = String::from("t,fx,fy,fz,mx,my,mz\n");
    for k in 0..1300u32 {
        let t = f64::from(k) / 500.0;
        let press = [(0.2, 0.7), (0.9, 1.4), (1.6, 2.1)]
            .iter()
            .position(|&(start, end)| t >= start && t < end);
        let (fz, point) = match press {
            Some(i) => (-20.0, CONTACTS[i]),
            None => (0.0, [0.0, 0.0, 10.0]),
        };
        // m = p x f with f = (0, 0, fz).
        let (mx, my) = (point[1] * fz, -point[0] * fz);
        text.push_str(&format!("{t},0,0,{fz},{mx},{my},0\n"));
    }
    text
}

const CONTACTS: [[f64; 3]; 3] = [[30.0, -40.0, 10.0], [-20.0, 50.0, 10.0], [10.0, 10.0, 10.0]];

#[test]
fn cop_points_feed_pairs_and_register_names_the_stations() {
    let scratch = Scratch::new("acquire-names", "cop");
    let log = scratch.write("presses.csv", &three_presses());
    let points = scratch.path("points.csv");
    let output = framereg(&[
        "cop",
        p(&log),
        "--plane",
        "0,0,1,10",
        "-o",
        p(&points),
        "--unit",
        "mm",
    ]);
    assert_success(&output);
    assert_mentions(&stdout(&output), &["lengths in mm"]);
    let written = std::fs::read_to_string(&points).unwrap();
    assert!(
        written.starts_with("# unit: mm\nid,x,y,z\n# contact "),
        "{written}"
    );
    let ids: Vec<&str> = written
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("id"))
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(ids.len(), 3, "{written}");

    // The robot reports each station 100 mm further along -x, under the same ids.
    let mut poses = String::from("id,x,y,z,roll,pitch,yaw\n");
    for (id, c) in ids.iter().zip(CONTACTS) {
        poses.push_str(&format!("{id},{},{},{},0,0,0\n", c[0] - 100.0, c[1], c[2]));
    }
    let poses = scratch.write("poses.csv", &poses);
    let pairs = scratch.path("pairs.csv");
    let output = framereg(&[
        "pairs",
        "--robot",
        p(&poses),
        "--convention",
        "xyzrpy",
        "--world",
        p(&points),
        "--names",
        "-o",
        p(&pairs),
    ]);
    assert_success(&output);
    assert_mentions(&stdout(&output), &["paired by id", "lengths in mm"]);
    let text = std::fs::read_to_string(&pairs).unwrap();
    assert!(text.starts_with("# unit: mm\nname,src_x,"), "{text}");

    let value = json(&stdout(&framereg(&["register", p(&pairs), "--json"])));
    assert_eq!(value["unit"], "mm");
    assert_eq!(value["names"][0], ids[0]);
    let x = value["target_from_source"]["translation"][0]
        .as_f64()
        .unwrap();
    assert!((x - 100.0).abs() < 1e-3, "{x}");
    let report = stdout(&framereg(&["register", p(&pairs)]));
    assert_mentions(&report, &["pair  name", "lengths in mm"]);

    // Declaring another unit for the poses than the points have is an error.
    let metres = scratch.write(
        "poses-m.csv",
        &format!("# unit: m\n{}", std::fs::read_to_string(&poses).unwrap()),
    );
    let output = framereg(&[
        "pairs",
        "--robot",
        p(&metres),
        "--convention",
        "xyzrpy",
        "--world",
        p(&points),
        "-o",
        p(&scratch.path("bad.csv")),
    ]);
    assert_eq!(output.status.code(), Some(1));
    assert_mentions(
        &stderr(&output),
        &["the world points are in mm but the robot poses"],
    );
}

#[test]
fn associate_names_pairs_by_timestamp_and_carries_the_unit() {
    let scratch = Scratch::new("acquire-names", "associate");
    let est = scratch.write(
        "est.tum",
        "# unit: m\n0.0 0 0 0 0 0 0 1\n0.1 1 0 0 0 0 0 1\n0.25 1 1 0 0 0 0 1\n",
    );
    let reference = scratch.write(
        "ref.tum",
        "0.001 5 0 0 0 0 0 1\n0.1015 6 0 0 0 0 0 1\n0.249 6 1 0 0 0 0 1\n",
    );
    let out = scratch.path("pairs.csv");
    let output = framereg(&[
        "associate",
        p(&est),
        p(&reference),
        "--names",
        "-o",
        p(&out),
    ]);
    assert_success(&output);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.starts_with("# unit: m\nname,src_x,src_y,src_z,dst_x,dst_y,dst_z\n0,0,0,0,5,"),
        "{text}"
    );
    assert!(
        text.contains("\n0.1,1,0,0,6,") && text.contains("\n0.25,1,1,0,6,"),
        "{text}"
    );
    let value = json(&stdout(&framereg(&["register", p(&out), "--json"])));
    assert_eq!(value["unit"], "m");
    assert_eq!(value["names"][2], "0.25");
    // A --unit that contradicts the file's line is an error.
    let output = framereg(&[
        "associate",
        p(&est),
        p(&reference),
        "--unit",
        "mm",
        "-o",
        p(&out),
    ]);
    assert_eq!(output.status.code(), Some(1));
    assert_mentions(
        &stderr(&output),
        &["est.tum, line 1: the file declares `# unit: m`"],
    );
}
