//! Pins of the scenario generators: a few coordinates of each, bit for bit.
//!
//! The values were printed by the generators as the benches, the robust tests
//! and `examples/robust_outliers.rs` wrote them before they moved into
//! `framereg_bench::scenario` (and compared there on every pair of several
//! seeds and sizes). A change to a generator's draws changes every number
//! measured on its data; this test makes such a change visible.

#![cfg(feature = "scenario")]

use framereg_bench::scenario::{
    Contaminated, noisy_cube, reach_dependent_error, scattered_twists, workcell_pairs,
    workcell_points, workcell_world_from_robot,
};
use framereg_core::{Point3, PointPair};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// `pair` is exactly `source → target`.
fn assert_pair(what: &str, pair: &PointPair, source: [f64; 3], target: [f64; 3]) {
    assert_eq!(pair.source, Point3::from(source), "{what}: source");
    assert_eq!(pair.target, Point3::from(target), "{what}: target");
}

#[test]
fn leading_outliers_as_benches_robust_draws_them() {
    let set = Contaminated::leading(1000, 0.5, 1);
    assert_pair(
        "leading(1000, 0.5, 1)[0]",
        &set.pairs[0],
        [152.65269640601264, 874.7810784358925, 706.6240720855617],
        [-604.5347822412597, -1701.7345726418407, 1114.291565040285],
    );
    assert_pair(
        "leading(1000, 0.5, 1)[999]",
        &set.pairs[999],
        [916.5829061135398, 27.464211974225883, 511.6526649188775],
        [-284.72373042881475, -2448.134273556138, 1092.7351462430408],
    );
    // The first half are the outliers, and an inlier follows `truth`.
    assert_eq!(set.outlier_count(), 500);
    assert!(set.inliers[..500].iter().all(|inlier| !inlier));
    assert!((set.truth * set.pairs[999].source - set.pairs[999].target).norm() < 1.0);
}

#[test]
fn shuffled_outliers_as_the_robust_tests_draw_them() {
    let set = Contaminated::shuffled(1000, 0.5, 2003);
    assert_pair(
        "shuffled(1000, 0.5, 2003)[0]",
        &set.pairs[0],
        [369.577583727726, 543.766558458727, 132.08369124358478],
        [-1212.083354384639, 1168.6828600320628, 1720.210459909513],
    );
    assert_pair(
        "shuffled(1000, 0.5, 2003)[999]",
        &set.pairs[999],
        [665.9325351207403, 505.03999081144, 203.51468194386356],
        [-1517.3296841828248, 1188.16931129944, 1690.0300666510996],
    );
    assert_eq!(
        set.inliers[..10],
        [
            true, true, false, true, false, true, false, true, true, false
        ]
    );
    assert_eq!(set.outlier_count(), 500);
    assert_eq!(set.inlier_pairs().len(), 500);
}

#[test]
fn the_noisy_cube_as_benches_estimators_draws_it() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5EED_0001);
    let pairs = noisy_cube(&mut rng, 32);
    assert_pair(
        "noisy_cube(0x5EED_0001, 32)[0]",
        &pairs[0],
        [1547.1989507726234, -885.5196041389888, 568.7335518409973],
        [1525.2970499740907, -597.4217043595831, 465.73499277239256],
    );
    assert_pair(
        "noisy_cube(0x5EED_0001, 32)[31]",
        &pairs[31],
        [2119.3359539615985, -565.315543598075, -74.92489454460645],
        [2366.8140780963417, -957.90738978965, 542.3856670158273],
    );
    // The next call on the same generator draws a new transform and points.
    assert_ne!(noisy_cube(&mut rng, 32), pairs);
}

#[test]
fn the_workcell_as_benches_fusion_draws_it() {
    let pairs = workcell_pairs(1, 10_000);
    assert_pair(
        "workcell_pairs(1, 10000)[0]",
        &pairs[0],
        [582.9827963978175, -503.53954928426174, 515.8722171218258],
        [1370.817091420383, -389.2985724561121, 534.1485931271264],
    );
    assert_pair(
        "workcell_pairs(1, 10000)[9999]",
        &pairs[9999],
        [369.53339690714887, 397.6011315340727, 489.68633680221285],
        [577.6872414830718, 93.90203845467816, 509.4374777023377],
    );
    // Sources are the seed's points, drawn before any noise.
    let points = workcell_points(&mut ChaCha8Rng::seed_from_u64(1), 10_000);
    assert!(pairs.iter().zip(&points).all(|(pair, p)| pair.source == *p));
    let exact = workcell_world_from_robot() * reach_dependent_error(&pairs[0].source);
    assert!((pairs[0].target - exact).abs().max() <= 0.1);
}

#[test]
fn scattered_twists_as_the_averaging_benches_draw_them() {
    let twists = scattered_twists(100, 0.01, 2.0, 100);
    assert_eq!(
        twists[0].as_slice(),
        [
            0.0011364759780784044,
            0.0037461708373057474,
            -0.003398317704867133,
            1.8623415200449607,
            1.0550544810716058,
            -1.1917782866524753
        ]
    );
    assert_eq!(
        twists[99].as_slice(),
        [
            0.0028533127900014672,
            0.0029724230662621174,
            -0.005287644259556754,
            1.6696988976879368,
            0.23772496528530862,
            1.8146410562510589
        ]
    );
}

#[test]
#[should_panic(expected = "the outlier ratio must be in [0, 1], got 1.5")]
fn an_outlier_ratio_above_one_is_a_programming_error() {
    let _ = Contaminated::shuffled(10, 1.5, 0);
}
