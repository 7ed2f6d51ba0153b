//! Prints the `paper` scenario's Table I: for both robots and the four cases,
//! the mean and standard deviation of the translation and rotation errors
//! over the 32 sites, with the paper's figures beside them.
//!
//! `cargo run --release -p framereg-sim --example paper_table [SEED [GEOMETRY JOINT_ZERO COMPLIANCE]]`
//! (the three optional scales multiply those error sources; 0 switches one off).

use framereg_core::{Isometry3, Matrix3, Matrix4, Rotation3, Translation3, UnitQuaternion};
use framereg_estimators::three_point_transform;
use framereg_sim::evaluate::{CaseSummary, SiteError, command_sites, summarise};
use framereg_sim::paper::{DEFAULT_SEED, PaperCell};
use framereg_sim::true_robot::ErrorScales;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Table I of the paper: (case, robot, translation mean, std, rotation mean, std).
const TABLE_I: [(&str, &str, f64, f64, f64, f64); 8] = [
    ("short_hand", "r1", 8.824, 4.851, 1.566, 0.797),
    ("short_hand", "r2", 4.639, 1.226, 0.893, 0.585),
    ("long_hand", "r1", 11.478, 6.242, 1.684, 0.992),
    ("long_hand", "r2", 2.711, 0.943, 0.744, 0.443),
    ("cop", "r1", 9.771, 5.274, 1.568, 0.878),
    ("cop", "r2", 3.011, 1.105, 0.773, 0.448),
    ("average", "r1", 10.000, 4.822, 1.515, 0.895),
    ("average", "r2", 3.198, 1.064, 0.786, 0.492),
];

/// The element-wise mean of 4×4 matrices, with its rotation block projected
/// to the nearest rotation (SVD) so that a controller can execute it.
fn element_wise_average(registrations: &[Isometry3]) -> Isometry3 {
    let sum: Matrix4 = registrations.iter().map(|r| r.to_homogeneous()).sum();
    let mean = sum / registrations.len() as f64;
    let block: Matrix3 = mean.fixed_view::<3, 3>(0, 0).into_owned();
    let svd = block.svd(true, true);
    let (u, v_t) = (svd.u.unwrap(), svd.v_t.unwrap());
    let rotation = Rotation3::from_matrix_unchecked(u * v_t);
    Isometry3::from_parts(
        Translation3::new(mean[(0, 3)], mean[(1, 3)], mean[(2, 3)]),
        UnitQuaternion::from_rotation_matrix(&rotation),
    )
}

fn correlation(errors: &[SiteError]) -> f64 {
    let n = errors.len() as f64;
    let (mx, my) = (
        errors.iter().map(|e| e.distance_mm).sum::<f64>() / n,
        errors.iter().map(|e| e.translation_mm).sum::<f64>() / n,
    );
    let sxy: f64 = errors
        .iter()
        .map(|e| (e.distance_mm - mx) * (e.translation_mm - my))
        .sum();
    let sxx: f64 = errors.iter().map(|e| (e.distance_mm - mx).powi(2)).sum();
    let syy: f64 = errors.iter().map(|e| (e.translation_mm - my).powi(2)).sum();
    sxy / (sxx * syy).sqrt()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let seed = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(DEFAULT_SEED);
    // Optional scales of the geometry, joint-zero and compliance sources, for
    // studies of which source dominates.
    let scale = |i: usize| -> Result<f64, Box<dyn std::error::Error>> {
        Ok(std::env::args()
            .nth(i)
            .map(|s| s.parse())
            .transpose()?
            .unwrap_or(1.0))
    };
    let scales = ErrorScales {
        geometry: scale(2)?,
        joint_zero: scale(3)?,
        compliance: scale(4)?,
        ..ErrorScales::ALL
    };
    let cell = PaperCell::build_with(seed, scales)?;
    let scenario = cell.scenario()?;
    let mut distances: Vec<f64> = cell
        .site_targets
        .iter()
        .map(|t| t.translation.vector.norm())
        .collect();
    distances.sort_by(f64::total_cmp);
    println!(
        "seed {seed}: sites {:.0}–{:.0} mm from the origin, median {:.0} mm",
        distances[0],
        distances[distances.len() - 1],
        (distances[15] + distances[16]) / 2.0
    );
    println!(
        "| case | robot | translation mm (sim) | translation mm (paper) | rotation ° (sim) | rotation ° (paper) | corr(distance, error) |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (k, robot) in cell.robots.iter().enumerate() {
        let mut registrations = Vec::new();
        let mut rows: Vec<(String, CaseSummary, f64)> = Vec::new();
        for case in ["short_hand", "long_hand", "cop", "average"] {
            let estimate = if case == "average" {
                element_wise_average(&registrations)
            } else {
                let pairs = scenario.case(&robot.id, case).expect("case").point_pairs();
                let estimate = three_point_transform(
                    [pairs[0].source, pairs[1].source, pairs[2].source],
                    [pairs[0].target, pairs[1].target, pairs[2].target],
                )?;
                registrations.push(estimate);
                estimate
            };
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (100 + k as u64));
            let errors =
                command_sites(robot, &estimate, &cell.site_targets, &cell.mocap, &mut rng)?;
            rows.push((case.to_string(), summarise(&errors), correlation(&errors)));
        }
        for (case, s, r) in rows {
            let paper = TABLE_I
                .iter()
                .find(|t| t.0 == case && t.1 == robot.id)
                .expect("row");
            println!(
                "| {case} | {} | {:.2} ± {:.2} | {:.2} ± {:.2} | {:.2} ± {:.2} | {:.2} ± {:.2} | {r:+.2} |",
                robot.id,
                s.translation_mean_mm,
                s.translation_std_mm,
                paper.2,
                paper.3,
                s.rotation_mean_deg,
                s.rotation_std_deg,
                paper.4,
                paper.5
            );
        }
    }
    // Tables II–III: the self-reported error at each verification seat under
    // the Long Hand registration: H · reported vs the seat's nominal pose.
    println!();
    println!("| seat | world dist, mm | r1 trans mm | r1 rot ° | r2 trans mm | r2 rot ° |");
    println!("|---|---|---|---|---|---|");
    let estimates: Vec<Isometry3> = cell
        .robots
        .iter()
        .map(|robot| {
            let pairs = scenario
                .case(&robot.id, "long_hand")
                .expect("case")
                .point_pairs();
            three_point_transform(
                [pairs[0].source, pairs[1].source, pairs[2].source],
                [pairs[0].target, pairs[1].target, pairs[2].target],
            )
        })
        .collect::<Result<_, _>>()?;
    for index in 1..=6 {
        let mut row = String::new();
        let mut distance = 0.0;
        for (robot, estimate) in cell.robots.iter().zip(&estimates) {
            let seat = scenario
                .verification
                .iter()
                .find(|v| v.robot == robot.id && v.index == index)
                .expect("seat");
            let predicted = estimate * seat.reported_in_robot;
            let nominal = seat.nominal_in_world;
            distance = nominal.translation.vector.norm();
            let t = (predicted.translation.vector - nominal.translation.vector).norm();
            let r = (predicted.rotation * nominal.rotation.inverse())
                .angle()
                .to_degrees();
            row.push_str(&format!(" {t:.2} | {r:.2} |"));
        }
        println!("| {index} | {distance:.2} |{row}");
    }
    Ok(())
}
