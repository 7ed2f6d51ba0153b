//! What `average` says about its inputs before trusting their mean: two
//! registrations that disagree by more than their uncertainty explains (most
//! likely registrations of different frames), and the defaults a method fell
//! back on.
//!
//! - With a 6×6 covariance on every input (ordered `[ω, ν]`, left
//!   perturbation in the target frame, as `register` writes it): for each pair
//!   `ξ = Log(T_b T_a⁻¹)` and `d² = ξᵀ (C_a + C_b)⁻¹ ξ`, which for two
//!   registrations of the same frames is χ² with 6 degrees of freedom; the
//!   worst pair above the 0.999 quantile (22.458) is named.
//! - Without: the worst pair's rotation gap against [`ROTATION_GAP_DEG`].
//!   Registrations of one robot by any of the paper's methods agree within
//!   about a degree (its Table I); tens of degrees mean different frames. A
//!   translation gap alone is not judged: without uncertainty there is no
//!   length to compare it with that the data would justify.

use framereg::fuse::average::Sample;
use framereg::fuse::se3::se3_log;

/// The rotation gap, degrees, above which two registrations without
/// covariances are said to disagree.
pub const ROTATION_GAP_DEG: f64 = 10.0;

/// The 0.999 quantile of χ² with 6 degrees of freedom.
pub const CHI2_6_999: f64 = 22.4577;

/// The worst disagreement between two of `samples` (named by `names`), when it
/// is more than their uncertainty (or, without one, the rotation bound)
/// explains.
pub fn disagreement(names: &[String], samples: &[Sample]) -> Option<String> {
    let with_covariance = samples.iter().all(|s| s.covariance.is_some());
    let mut worst: Option<(f64, usize, usize)> = None;
    for a in 0..samples.len() {
        for b in a + 1..samples.len() {
            let gap = samples[b].target_from_source * samples[a].target_from_source.inverse();
            let score = if with_covariance {
                let (Some(ca), Some(cb)) = (samples[a].covariance, samples[b].covariance) else {
                    continue;
                };
                let Some(cholesky) = (ca + cb).cholesky() else {
                    continue;
                };
                let xi = se3_log(&gap);
                xi.dot(&cholesky.solve(&xi))
            } else {
                gap.rotation.angle().to_degrees()
            };
            if score.is_finite() && worst.is_none_or(|(w, _, _)| score > w) {
                worst = Some((score, a, b));
            }
        }
    }
    let (score, a, b) = worst?;
    let gap = samples[b].target_from_source * samples[a].target_from_source.inverse();
    let angle = gap.rotation.angle().to_degrees();
    if with_covariance && score > CHI2_6_999 {
        Some(format!(
            "{} and {} disagree by {:.1} standard deviations (Mahalanobis, their covariances added; \
             {angle:.3} deg apart): more than their uncertainty explains (chi-squared, 6 dof, \
             p < 0.001). Are they registrations of the same frames?",
            names[a],
            names[b],
            score.sqrt()
        ))
    } else if !with_covariance && angle > ROTATION_GAP_DEG {
        Some(format!(
            "{} and {} are {angle:.1} deg apart: registrations of one robot agree within a degree \
             or two, so these are most likely of different frames, and their average fits neither",
            names[a], names[b]
        ))
    } else {
        None
    }
}

/// The defaults `method` used that the user may not have meant: the
/// `workspace` mean's work volume, a length, when neither `center` nor
/// `size` was given.
pub fn defaults_used(method: &str, params: &[(String, String)]) -> Option<String> {
    let given = |name: &str| params.iter().any(|(key, _)| key == name);
    if method.eq_ignore_ascii_case("workspace") && !(given("center") && given("size")) {
        let missing: Vec<&str> = ["center", "size"]
            .into_iter()
            .filter(|n| !given(n))
            .collect();
        return Some(format!(
            "workspace: no {} given, so the default {} was used (a 1 x 1 x 1 box about the source \
             origin, in the data's unit), which gives the chordal mean, not one over the robot's \
             work volume: pass --param center=X,Y,Z --param size=LX,LY,LZ",
            missing.join(" or "),
            missing
                .iter()
                .map(|n| if *n == "center" {
                    "center 0,0,0"
                } else {
                    "size 1,1,1"
                })
                .collect::<Vec<_>>()
                .join(" and ")
        ));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use framereg::core::{Isometry3, Vector3};
    use framereg::fuse::se3::{Matrix6, Vector6};

    fn names(n: usize) -> Vec<String> {
        (1..=n).map(|k| format!("r{k}.json")).collect()
    }

    #[test]
    fn registrations_of_different_cells_are_named_and_close_ones_are_not() {
        let near = [
            Sample::new(Isometry3::new(
                Vector3::new(600.0, 10.0, 0.0),
                Vector3::z() * 0.785,
            )),
            Sample::new(Isometry3::new(
                Vector3::new(602.0, 11.0, 0.5),
                Vector3::z() * 0.80,
            )),
        ];
        assert_eq!(disagreement(&names(2), &near), None);
        let far = [
            near[0],
            Sample::new(Isometry3::new(
                Vector3::new(450.0, 450.0, 0.0),
                Vector3::z() * 2.04,
            )),
        ];
        let message = disagreement(&names(2), &far).unwrap();
        assert!(
            message.contains("r1.json and r2.json are 71.9 deg apart"),
            "{message}"
        );
    }

    #[test]
    fn with_covariances_the_gap_is_judged_against_them() {
        let covariance = Matrix6::from_diagonal(&Vector6::new(1e-6, 1e-6, 1e-6, 0.01, 0.01, 0.01));
        let a = Sample::new(Isometry3::translation(600.0, 0.0, 0.0)).with_covariance(covariance);
        // 0.2 mm apart against 0.1 mm per axis each: 1.4 sigma, explained.
        let b = Sample::new(Isometry3::translation(600.2, 0.0, 0.0)).with_covariance(covariance);
        assert_eq!(disagreement(&names(2), &[a, b]), None);
        // 2 mm apart: 14 sigma, not explained, although well under a degree.
        let c = Sample::new(Isometry3::translation(602.0, 0.0, 0.0)).with_covariance(covariance);
        let message = disagreement(&names(2), &[a, c]).unwrap();
        assert!(message.contains("14.1 standard deviations"), "{message}");
    }

    #[test]
    fn the_workspace_default_volume_is_stated() {
        assert!(
            defaults_used("workspace", &[])
                .unwrap()
                .contains("center 0,0,0 and size 1,1,1")
        );
        let one = [("center".to_string(), "600,0,400".to_string())];
        assert!(
            defaults_used("workspace", &one)
                .unwrap()
                .contains("no size given")
        );
        let both = [
            one[0].clone(),
            ("size".to_string(), "1200,1200,800".to_string()),
        ];
        assert_eq!(defaults_used("workspace", &both), None);
        assert_eq!(defaults_used("chordal", &[]), None);
    }
}
