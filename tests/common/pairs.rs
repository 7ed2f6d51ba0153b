//! The hand-made data set the command-line tests share: five well-spread,
//! non-coplanar robot points, their images under one known transform, and the
//! CSV the binary reads.

use framereg::core::{Isometry3, Point3, PointPair, Vector3};

/// The header of a pairs CSV.
pub const HEADER: &str = "src_x,src_y,src_z,dst_x,dst_y,dst_z";

/// The transform the hand-made data sets use.
pub fn truth() -> Isometry3 {
    Isometry3::new(
        Vector3::new(600.0, 150.0, -20.0),
        Vector3::new(1.0, 2.0, 3.0).normalize() * 0.7,
    )
}

/// Five well-spread, non-coplanar robot points (mm).
pub const SOURCE: [[f64; 3]; 5] = [
    [0.0, 0.0, 0.0],
    [150.0, 0.0, 10.0],
    [0.0, 150.0, -5.0],
    [80.0, 60.0, 200.0],
    [-120.0, 40.0, 90.0],
];

/// [`SOURCE`] and its images under [`truth`], without noise.
pub fn exact_pairs() -> Vec<PointPair> {
    SOURCE
        .iter()
        .map(|&s| {
            let source = Point3::from(s);
            PointPair::new(source, truth() * source)
        })
        .collect()
}

/// A CSV of pairs, every number written in its shortest round-trip form.
pub fn csv(pairs: &[PointPair]) -> String {
    let mut text = format!("{HEADER}\n");
    for pair in pairs {
        let [a, b, c] = [pair.source.x, pair.source.y, pair.source.z];
        let [d, e, f] = [pair.target.x, pair.target.y, pair.target.z];
        text.push_str(&format!("{a},{b},{c},{d},{e},{f}\n"));
    }
    text
}
