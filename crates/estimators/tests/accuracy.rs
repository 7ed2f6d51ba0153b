//! Accuracy of the rotation kernel, the moment accumulation and the estimators
//! built on them: agreement with nalgebra's SVD, noiseless recovery to a few ulps,
//! the awkward matrices (rank 2, rank 1, zero, 180°, huge, tiny), and coordinates
//! from 1e-6 to 1e9.

use framereg_core::metrics::{
    orthogonality_defect, rotation_angle, rotation_error, translation_error,
};
use framereg_core::testkit::{pairs_through, random_isometry, random_points, random_rotation};
use framereg_core::{
    Estimator, Frame, Isometry3, Matrix3, PairMoments, Point3, PointPair, Problem,
    RegistrationError, Rotation3, Translation3, UnitQuaternion, Vector3, Warning,
};
use framereg_estimators::parallel::{
    Parallelism, accumulate_cross_moments_with, accumulate_moments, accumulate_moments_with,
};
use framereg_estimators::rotation::{SignedSvd, best_rotation};
use framereg_estimators::{Kabsch, Umeyama};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// The reference: nalgebra's SVD with the determinant fix.
fn nalgebra_rotation(h: &Matrix3) -> (Matrix3, [f64; 3], f64) {
    let svd = h.svd(true, true);
    let (u, v_t) = (svd.u.unwrap(), svd.v_t.unwrap());
    let sign = (u * v_t).determinant().signum();
    let mut s = [
        svd.singular_values[0],
        svd.singular_values[1],
        svd.singular_values[2],
    ];
    s.sort_by(|a, b| b.total_cmp(a));
    (
        u * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, sign)) * v_t,
        s,
        sign,
    )
}

fn angle_between(a: &Rotation3, b: &Rotation3) -> f64 {
    rotation_angle(&UnitQuaternion::from_rotation_matrix(&(a.inverse() * b)))
}

fn assert_rotation(r: &Rotation3, what: &str) {
    let defect = orthogonality_defect(r.matrix());
    let det = r.matrix().determinant();
    assert!(defect < 1e-14, "{what}: orthogonality defect {defect:e}");
    assert!((det - 1.0).abs() < 1e-14, "{what}: det {det}");
}

#[test]
fn kernel_agrees_with_nalgebra_on_random_matrices() {
    let mut rng = rng(11);
    let (mut worst, mut worst_scaled, mut worst_singular) = (0.0_f64, 0.0_f64, 0.0_f64);
    for trial in 0..20_000 {
        let h = Matrix3::from_fn(|_, _| rng.random_range(-1.0..1.0)) * 10f64.powi(trial % 7 - 3);
        let fit = best_rotation(&h);
        let svd = SignedSvd::new(&h);
        let (reference, singular, sign) = nalgebra_rotation(&h);
        assert_rotation(&fit.rotation, "random H");
        assert!((svd.recompose() - h).norm() <= 1e-14 * h.norm(), "{h}");
        // The problem's own conditioning: σ₁ / (σ₂ + det(UVᵀ) σ₃).
        let condition = singular[0] / (singular[1] + sign * singular[2]);
        let difference = (fit.rotation.matrix() - reference).norm();
        worst = worst.max(difference);
        worst_scaled = worst_scaled.max(difference / condition);
        assert!(
            difference <= 2e-14 * condition,
            "{difference:e} at condition {condition:e}"
        );
        if condition < 100.0 {
            assert!(difference < 1e-12);
        }
        assert_eq!(fit.determinant_sign, sign);
        for k in 0..3 {
            let error = (fit.singular_values[k] - singular[k]).abs() / singular[0];
            worst_singular = worst_singular.max(error);
            assert!(error < 1e-14, "σ{k}: {error:e}");
        }
    }
    eprintln!(
        "random H: max |R − R_nalgebra| = {worst:.2e}, max over condition = {worst_scaled:.2e}, \
         max singular value error / σ₁ = {worst_singular:.2e}"
    );
}

#[test]
fn noiseless_clouds_are_recovered_to_a_few_ulps() {
    let mut rng = rng(12);
    let mut worst = 0.0_f64;
    for trial in 0..5_000 {
        let truth = random_isometry(&mut rng, 100.0);
        let count = 4 + trial % 60;
        let points = random_points(&mut rng, count, Point3::new(1.0, -2.0, 0.5), 10.0);
        let pairs = pairs_through(&truth, 1.0, &points);
        let moments = PairMoments::accumulate(&pairs, None);
        let fit = best_rotation(&moments.cross_covariance());
        assert_rotation(&fit.rotation, "noiseless");
        let error = angle_between(&fit.rotation, &truth.rotation.to_rotation_matrix());
        worst = worst.max(error);
        assert!(error < 5e-15, "trial {trial}: {error:e}");
    }
    eprintln!("noiseless clouds: worst rotation error {worst:.2e} rad");
}

/// Two singular values tied to within `δ`: the Jacobi sweeps must go on until
/// every pair of columns is orthogonal. A quarter turn folded into a rotation
/// of columns (1, 2) or (1, 3) used to pass for convergence when its Jacobi
/// angle was small, leaving a pair unchecked: about half of these matrices came
/// back with a recomposition error up to 8e-4 (found by review). The rotation
/// is well determined here (`σ₂ + σ₃ ≥ 0.01`), and it is `Q₁ Q₂ᵀ` exactly.
#[test]
fn nearly_tied_singular_values_are_converged() {
    let mut rng = rng(21);
    let (mut worst_recomposition, mut worst_angle, mut most_sweeps) = (0.0_f64, 0.0_f64, 0);
    for delta in [0.0, 1e-16, 1e-15, 1e-14, 1e-13, 1e-12, 1e-10, 1e-8, 1e-6] {
        for s3 in [0.999, 0.99, 0.9, -0.99] {
            for _ in 0..500 {
                let (q1, q2) = (random_rotation(&mut rng), random_rotation(&mut rng));
                let singular = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0 - delta, s3));
                let h = q1.to_rotation_matrix().matrix()
                    * singular
                    * q2.to_rotation_matrix().matrix().transpose();
                let svd = SignedSvd::new(&h);
                let what = format!("σ = (1, 1 − {delta:e}, {s3})");
                let recomposition = (svd.recompose() - h).abs().max();
                assert!(
                    recomposition < 20.0 * f64::EPSILON,
                    "{what}: {recomposition:e}"
                );
                let fit = best_rotation(&h);
                assert_rotation(&fit.rotation, &what);
                let angle = angle_between(&fit.rotation, &(q1 * q2.inverse()).to_rotation_matrix());
                let condition = 1.0 / (1.0 - delta + s3);
                assert!(angle < 1e-14 * condition, "{what}: {angle:e} rad");
                worst_recomposition = worst_recomposition.max(recomposition);
                worst_angle = worst_angle.max(angle / condition);
                most_sweeps = most_sweeps.max(svd.sweeps);
            }
        }
    }
    assert!(most_sweeps <= 6, "{most_sweeps} sweeps");
    eprintln!(
        "tied singular values: worst recomposition {worst_recomposition:.2e}, worst rotation \
         error over condition {worst_angle:.2e}, at most {most_sweeps} sweeps"
    );
}

/// The noiseless corners of a 100 × 100 × 99 box in random poses (two singular
/// values of `H` tied, the third 1 % off): every pose recovered to rounding
/// (one in seven was off by up to 8e-5 rad before the fix above).
#[test]
fn a_nearly_cubic_box_is_recovered_in_every_pose() {
    let mut rng = rng(22);
    let corners: Vec<Point3> = (0..8)
        .map(|c| {
            Point3::new(
                100.0 * f64::from(c & 1),
                100.0 * f64::from((c >> 1) & 1),
                99.0 * f64::from(c >> 2),
            )
        })
        .collect();
    let mut worst = 0.0_f64;
    for trial in 0..4_000 {
        let placement = random_isometry(&mut rng, 1000.0);
        let truth = random_isometry(&mut rng, 500.0);
        let points: Vec<Point3> = corners.iter().map(|p| placement * p).collect();
        let pairs = pairs_through(&truth, 1.0, &points);
        let fit = framereg_estimators::kernels::kabsch(&pairs, None);
        let error = rotation_error(&fit.target_from_source, &truth);
        assert!(error < 1e-13, "trial {trial}: {error:e} rad");
        worst = worst.max(error);
    }
    eprintln!("nearly cubic box: worst rotation error {worst:.2e} rad");
}

/// Uniform weights do not change a least-squares fit, whatever their size (any
/// finite positive weight passes validation). Forming `W H` to save the division
/// squared their range: weights of 1e-170 then underflowed to a rotation 0.97
/// rad off with a zero scale, and 1e160 overflowed (found by review).
#[test]
fn uniform_weights_of_any_size_give_the_unweighted_fit() {
    let mut rng = rng(23);
    let truth = random_isometry(&mut rng, 100.0);
    let points = random_points(&mut rng, 32, Point3::new(50.0, -20.0, 10.0), 100.0);
    let pairs = pairs_through(&truth, 1.0, &points);
    for weight in [1e-300, 1e-170, 1e-160, 1.0, 1e160, 1e300] {
        let weights = vec![weight; pairs.len()];
        let rigid = framereg_estimators::kernels::kabsch(&pairs, Some(&weights));
        let error = rotation_error(&rigid.target_from_source, &truth);
        assert!(error < 1e-14, "weight {weight:e}: kabsch {error:e} rad");
        let similarity = framereg_estimators::kernels::umeyama(&pairs, Some(&weights));
        let error = rotation_error(&similarity.target_from_source, &truth);
        assert!(error < 1e-14, "weight {weight:e}: umeyama {error:e} rad");
        assert!(
            (similarity.scale - 1.0).abs() < 1e-14,
            "weight {weight:e}: scale {}",
            similarity.scale
        );
    }
}

#[test]
fn rank_two_rank_one_and_zero() {
    let mut rng = rng(13);
    for _ in 0..2_000 {
        // Three points: H = R S with S of rank 2.
        let truth = random_rotation(&mut rng).to_rotation_matrix();
        let points: Vec<Vector3> = (0..3)
            .map(|_| Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)))
            .collect();
        let centroid = (points[0] + points[1] + points[2]) / 3.0;
        let scatter = points.iter().fold(Matrix3::zeros(), |s, p| {
            s + (p - centroid) * (p - centroid).transpose()
        });
        let h = truth.matrix() * scatter;
        let fit = best_rotation(&h);
        assert_rotation(&fit.rotation, "rank 2");
        let [s1, s2, s3] = fit.singular_values;
        assert!(s3 <= 1e-15 * s1, "σ₃ = {s3:e} of an exactly planar set");
        assert!(fit.reflection().is_none());
        let error = angle_between(&fit.rotation, &truth);
        assert!(error < 1e-14 * s1 / s2, "{error:e}");
    }
    // Rank 1: any rotation taking v₁ to u₁ is optimal.
    let u = Vector3::new(1.0, 2.0, -0.5).normalize();
    let v = Vector3::new(-0.3, 0.1, 1.0).normalize();
    let h = u * v.transpose() * 7.0;
    let fit = best_rotation(&h);
    assert_rotation(&fit.rotation, "rank 1");
    assert!((fit.rotation * v - u).norm() < 1e-15);
    assert!(fit.singular_values[1] < 1e-15 * fit.singular_values[0]);
    // Zero: the identity, with zero singular values.
    let zero = best_rotation(&Matrix3::zeros());
    assert_eq!(zero.rotation, Rotation3::identity());
    assert_eq!(zero.singular_values, [0.0; 3]);
    assert_eq!(zero.optimal_trace(), 0.0);
}

#[test]
fn rotations_near_half_a_turn() {
    let scatter = Matrix3::new(4.0, 0.5, 0.2, 0.5, 3.0, -0.1, 0.2, -0.1, 2.0);
    let mut rng = rng(14);
    let mut axes = vec![Vector3::x_axis(), Vector3::y_axis(), Vector3::z_axis()];
    axes.extend((0..50).map(|_| {
        nalgebra::Unit::new_normalize(Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)))
    }));
    for axis in axes {
        for angle in [
            std::f64::consts::PI,
            std::f64::consts::PI - 1e-9,
            std::f64::consts::PI - 1e-4,
        ] {
            let truth = Rotation3::from_axis_angle(&axis, angle);
            let fit = best_rotation(&(truth.matrix() * scatter));
            assert_rotation(&fit.rotation, "half turn");
            let error = angle_between(&fit.rotation, &truth);
            assert!(error < 4e-15, "axis {axis:?}, angle {angle}: {error:e}");
        }
    }
}

#[test]
fn huge_tiny_and_subnormal_magnitudes() {
    let mut rng = rng(15);
    for _ in 0..200 {
        let h = Matrix3::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let base = best_rotation(&h);
        // Scaling by a power of two is exact, and so is the kernel's own
        // normalisation: the rotation is the same bits.
        for exponent in [-1000, -500, -3, 7, 500, 1000] {
            let scaled = h * 2f64.powi(exponent);
            let fit = best_rotation(&scaled);
            assert_eq!(fit.rotation, base.rotation, "2^{exponent}");
            assert_eq!(fit.determinant_sign, base.determinant_sign);
            let expected = base.singular_values[0] * 2f64.powi(exponent);
            assert!((fit.singular_values[0] / expected - 1.0).abs() < 1e-15);
        }
        // Subnormal entries have lost bits, but the kernel still works on them, and
        // just as on the same (quantised) matrix brought back to normal range.
        let subnormal = h * 2f64.powi(-530) * 2f64.powi(-530);
        assert!(!subnormal[(0, 0)].is_normal());
        let fit = best_rotation(&subnormal);
        assert_rotation(&fit.rotation, "subnormal");
        let restored = best_rotation(&(subnormal * 2f64.powi(530) * 2f64.powi(530)));
        assert_eq!(fit.rotation, restored.rotation);
        assert!(fit.singular_values[0] > 0.0);
        for factor in [1e-300, 1e-150, 1e150, 1e300] {
            let fit = best_rotation(&(h * factor));
            assert_rotation(&fit.rotation, "scaled");
            assert!(
                angle_between(&fit.rotation, &base.rotation) < 1e-14,
                "{factor}"
            );
        }
    }
}

#[test]
fn special_matrices() {
    // Diagonal with signs: det(UVᵀ) follows det H.
    let cases = [
        (Matrix3::identity(), 1.0),
        (Matrix3::from_diagonal(&Vector3::new(3.0, -2.0, -1.0)), 1.0),
        (Matrix3::from_diagonal(&Vector3::new(-3.0, 2.0, 1.0)), -1.0),
        (
            Matrix3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0),
            -1.0,
        ),
        (
            Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0),
            1.0,
        ),
        (-Matrix3::identity(), -1.0),
        (Matrix3::repeat(1.0), 1.0),
    ];
    for (h, sign) in cases {
        let fit = best_rotation(&h);
        let (reference, _, reference_sign) = nalgebra_rotation(&h);
        assert_rotation(&fit.rotation, "special");
        assert_eq!(fit.determinant_sign, sign, "{h}");
        if h.determinant() != 0.0 {
            assert_eq!(reference_sign, sign);
        }
        // The optimum is unique except when singular values tie: compare the
        // objective instead of the matrix.
        let objective = (fit.rotation.matrix().transpose() * h).trace();
        let best = (reference.transpose() * h).trace();
        assert!(
            (objective - best).abs() < 1e-14 * (1.0 + best.abs()),
            "{h}: {objective} vs {best}"
        );
        assert!((fit.optimal_trace() - best).abs() < 1e-14 * (1.0 + best.abs()));
    }
}

/// A well-spread cloud of size `size` at `offset` (both the caller's unit), moved
/// by a rigid transform whose translation is of the same magnitude.
fn cloud_at(
    rng: &mut ChaCha8Rng,
    size: f64,
    offset: f64,
    count: usize,
) -> (Isometry3, Vec<PointPair>) {
    let center = Point3::new(offset, -0.7 * offset, 0.4 * offset);
    let points = random_points(rng, count, center, size);
    let translation = Vector3::new(0.3, 0.9, -0.5) * offset;
    let truth = Isometry3::from_parts(Translation3::from(translation), random_rotation(rng));
    (truth, pairs_through(&truth, 1.0, &points))
}

#[test]
fn coordinates_from_micrometres_to_gigametres() {
    let mut rng = rng(16);
    for &size in &[1e-6, 1e-3, 1.0, 1e3, 1e6, 1e9] {
        let mut worst = [0.0_f64; 3];
        for _ in 0..20 {
            let (truth, pairs) = cloud_at(&mut rng, size, size, 40);
            for estimator in [&Kabsch::new() as &dyn Estimator, &Umeyama::new()] {
                let registration = estimator.estimate(&Problem::new(&pairs)).unwrap();
                let rotation = rotation_error(&registration.target_from_source, &truth);
                let translation =
                    translation_error(&registration.target_from_source, &truth) / size;
                let residual = registration.max_residual() / size;
                let name = estimator.name();
                assert!(
                    rotation < 1e-12,
                    "{name} size {size:e}: rotation {rotation:e}"
                );
                assert!(
                    translation < 1e-12,
                    "{name} size {size:e}: translation {translation:e}"
                );
                assert!(
                    residual < 1e-12,
                    "{name} size {size:e}: residual {residual:e}"
                );
                assert!((registration.scale - 1.0).abs() < 1e-12);
                worst = [
                    worst[0].max(rotation),
                    worst[1].max(translation),
                    worst[2].max(residual),
                ];
            }
        }
        eprintln!(
            "size {size:e} at {size:e}: worst rotation {:.1e} rad, translation/size {:.1e}, \
             residual/size {:.1e}",
            worst[0], worst[1], worst[2]
        );
    }
}

/// A row switched off with weight 0 may hold anything finite — a typo of 1e9 —
/// and must not cost the fit a digit: the sums are taken about the first pair of
/// positive weight, not about the first row. (About the first row, Umeyama's scale
/// came out 0.55 instead of 1 on this data, and every method warned that the
/// target spread 0.74 times as far as the source.)
#[test]
fn a_far_row_switched_off_with_weight_zero_costs_no_digits() {
    let mut rng = rng(18);
    for info in framereg_estimators::registry::methods() {
        let estimator = framereg_estimators::registry::create(&info.name, &[]).unwrap();
        for _ in 0..5 {
            let (truth, cloud) = cloud_at(&mut rng, 1e3, 1e3, 20);
            let typo = PointPair::from_arrays([1e9, 2e9, 3e9], [5.0, 5.0, 5.0]);
            let pairs: Vec<PointPair> = std::iter::once(typo).chain(cloud).collect();
            let weights: Vec<f64> = (0..pairs.len())
                .map(|i| if i == 0 { 0.0 } else { 1.0 })
                .collect();
            let problem = Problem::new(&pairs).with_weights(&weights);
            let registration = estimator.estimate(&problem).unwrap();
            let name = &info.name;
            let rotation = rotation_error(&registration.target_from_source, &truth);
            let translation = translation_error(&registration.target_from_source, &truth) / 1e3;
            assert!(rotation < 1e-12, "{name}: rotation {rotation:e}");
            assert!(translation < 1e-12, "{name}: translation {translation:e}");
            assert!(
                (registration.scale - 1.0).abs() < 1e-12,
                "{name}: scale {}",
                registration.scale
            );
            assert!(
                registration.diagnostics.warnings.is_empty(),
                "{name}: {:?}",
                registration.diagnostics.warnings
            );
        }
    }
}

/// The same typo left at weight 1: one target at 1e9 among points 1e3 apart makes
/// the whole target set look collinear (σ₂/σ₁ ≈ 1e-7). The least-squares methods
/// must say which pair is far, not that the points lie on a line (they did); the
/// robust ones must reject it and recover the truth — which took offsets about the
/// median point in IRLS and GNC: about the first pair, which is this one, IRLS
/// jittered at 1e-6 of the spread and never converged.
#[test]
fn a_gross_blunder_in_the_first_target_is_named_or_rejected() {
    let mut rng = rng(19);
    let robust = ["ransac", "gnc", "irls", "clique"];
    for info in framereg_estimators::registry::methods() {
        let name = info.name.as_str();
        let estimator = framereg_estimators::registry::create(name, &[]).unwrap();
        for (blunder_at, frame) in [(0, Frame::Target), (7, Frame::Target), (3, Frame::Source)] {
            let (truth, mut pairs) = cloud_at(&mut rng, 1e3, 1e3, 20);
            let blunder = Point3::new(1e9, 2e9, -1e9);
            match frame {
                Frame::Source => pairs[blunder_at].source = blunder,
                Frame::Target => pairs[blunder_at].target = blunder,
            }
            let result = estimator.estimate(&Problem::new(&pairs));
            if !robust.contains(&name) {
                match result {
                    Err(RegistrationError::FarPoints {
                        frame: blamed,
                        pair,
                        count: 1,
                        ratio,
                        also: None,
                    }) => {
                        assert_eq!((pair, blamed), (blunder_at, frame), "{name}");
                        assert!(ratio > 1e5, "{name}: {ratio:e}");
                    }
                    other => panic!("{name}: {other:?}"),
                }
                continue;
            }
            let registration = result.unwrap_or_else(|e| panic!("{name}: {e}"));
            let rotation = rotation_error(&registration.target_from_source, &truth);
            let translation = translation_error(&registration.target_from_source, &truth) / 1e3;
            assert!(rotation < 1e-12, "{name}: rotation {rotation:e}");
            assert!(translation < 1e-12, "{name}: translation {translation:e}");
            let inliers = registration.inliers.as_deref().unwrap();
            assert!(!inliers[blunder_at], "{name}");
            // Noiseless data: IRLS's MAD scale sits at rounding level, where a
            // clean pair can fall outside its inlier bound; the blunder never is in.
            let count = inliers.iter().filter(|&&i| i).count();
            assert!(
                count == 19 || (name == "irls" && count >= 17),
                "{name}: {count}"
            );
            let warnings = &registration.diagnostics.warnings;
            assert!(
                matches!(
                    warnings[0],
                    Warning::FarPoints { frame: blamed, pair, count: 1, .. }
                        if pair == blunder_at && blamed == frame
                ),
                "{name}: {warnings:?}"
            );
            assert!(
                !warnings.iter().any(|w| matches!(
                    w,
                    Warning::NearlyCollinear { .. } | Warning::SpreadMismatch { .. }
                )),
                "{name}: {warnings:?}"
            );
        }
    }
}

/// A cloud 1e3 across sitting 1e9 from the origin.
///
/// The bound: the source points are exact by definition, but the noiseless targets
/// `R p + t` are rounded to doubles near 1e9, whose spacing is
/// `ulp(1e9) = 2^-23 ≈ 1.19e-7`; so each target coordinate is off by up to
/// `δ ≈ ulp(|q|)` (half an ulp from the final rounding, the rest from rounding the
/// products and the sum). The moments are taken about the first pair, so the
/// subtraction `q − q₁` is exact (Sterbenz) and nothing further is lost. Linearising
/// the least-squares rotation about the truth, a perturbation `εᵢ` of the targets
/// turns it by `δθ = (tr S · I − S)⁻¹ Σ dᵢ × εᵢ`, `S` the centred source scatter
/// with eigenvalues `s₁ ≥ s₂ ≥ s₃`, so
///
/// `|δθ| ≤ √3 δ Σ|dᵢ| / (s₂ + s₃)`.
///
/// For a cube of side `L` this is about `5 δ / L`, 1e-9 to 2e-9 rad at `L = 1e3`
/// with `δ` between 1.2e-7 and 2.4e-7: the "~1e-9" the input rounding allows. The translation follows, `t = c_q − R c_p`,
/// with error up to `|δθ| · |c_p| + δ`.
#[test]
fn a_small_cloud_far_from_the_origin_is_as_exact_as_its_rounding_allows() {
    let mut rng = rng(17);
    let (mut worst_ratio, mut worst_rotation) = (0.0_f64, 0.0_f64);
    for _ in 0..50 {
        let (truth, pairs) = cloud_at(&mut rng, 1e3, 1e9, 50);
        let largest = pairs
            .iter()
            .flat_map(|p| p.target.iter().map(|x| x.abs()))
            .fold(0.0, f64::max);
        let ulp = largest * f64::EPSILON;
        let moments = PairMoments::accumulate(&pairs, None);
        let centroid = moments.source_centroid();
        let spread: f64 = pairs.iter().map(|p| (p.source - centroid).norm()).sum();
        let mut eigenvalues: Vec<f64> = moments
            .source_scatter()
            .symmetric_eigenvalues()
            .iter()
            .copied()
            .collect();
        eigenvalues.sort_by(|a, b| b.total_cmp(a));
        let bound = 3f64.sqrt() * ulp * spread / (eigenvalues[1] + eigenvalues[2]);
        assert!(bound < 5e-9, "the bound itself: {bound:e}");
        for estimator in [&Kabsch::new() as &dyn Estimator, &Umeyama::new()] {
            let registration = estimator.estimate(&Problem::new(&pairs)).unwrap();
            let rotation = rotation_error(&registration.target_from_source, &truth);
            let translation = translation_error(&registration.target_from_source, &truth);
            let translation_bound = bound * centroid.coords.norm() + 2.0 * ulp;
            assert!(
                rotation <= bound,
                "{}: rotation {rotation:e} > bound {bound:e}",
                estimator.name()
            );
            assert!(
                translation <= translation_bound,
                "{}: translation {translation:e}",
                estimator.name()
            );
            // Residuals: the rotation error across the spread, and the rounding of
            // R p + t − q near 1e9.
            assert!(
                registration.rms() < bound * 1e3 + 8.0 * ulp,
                "{:e}",
                registration.rms()
            );
            worst_ratio = worst_ratio.max(rotation / bound);
            worst_rotation = worst_rotation.max(rotation);
        }
    }
    eprintln!(
        "1e3 cloud at 1e9: worst rotation error {worst_rotation:.2e} rad, worst error / bound = \
         {worst_ratio:.3}"
    );
}

#[test]
fn fast_moments_agree_with_core() {
    let mut rng = rng(18);
    for &count in &[1usize, 2, 3, 255, 256, 257, 1000, 10_000, 100_000] {
        let offset = Vector3::new(1e6, -3e6, 2e5);
        let pairs: Vec<PointPair> = (0..count)
            .map(|_| {
                PointPair::new(
                    Point3::from(Vector3::from_fn(|_, _| rng.random_range(-500.0..500.0)) + offset),
                    Point3::from(Vector3::from_fn(|_, _| rng.random_range(-500.0..500.0)) - offset),
                )
            })
            .collect();
        let weights: Vec<f64> = (0..count).map(|_| rng.random_range(0.0..3.0)).collect();
        for w in [None, Some(weights.as_slice())] {
            let core = PairMoments::accumulate(&pairs, w);
            let fast = accumulate_moments(&pairs, w);
            assert_eq!(fast.source_reference, core.source_reference);
            assert_eq!(fast.target_reference, core.target_reference);
            let relative =
                |a: f64, b: f64, scale: f64| (a - b).abs() / scale.max(f64::MIN_POSITIVE);
            let scale_ss = core.sum_source_source.norm();
            let scale_tt = core.sum_target_target.norm();
            let scale_ts = (scale_ss * scale_tt).sqrt();
            let scale_s = (core.weight_sum * scale_ss).sqrt();
            let scale_t = (core.weight_sum * scale_tt).sqrt();
            assert!(relative(fast.weight_sum, core.weight_sum, core.weight_sum) < 1e-12);
            for k in 0..3 {
                assert!(relative(fast.sum_source[k], core.sum_source[k], scale_s) < 1e-12);
                assert!(relative(fast.sum_target[k], core.sum_target[k], scale_t) < 1e-12);
            }
            for k in 0..9 {
                assert!(
                    relative(
                        fast.sum_source_source[k],
                        core.sum_source_source[k],
                        scale_ss
                    ) < 1e-12
                );
                assert!(
                    relative(
                        fast.sum_target_target[k],
                        core.sum_target_target[k],
                        scale_tt
                    ) < 1e-12
                );
                assert!(
                    relative(
                        fast.sum_target_source[k],
                        core.sum_target_source[k],
                        scale_ts
                    ) < 1e-12
                );
            }
            let covariance = (fast.cross_covariance() - core.cross_covariance()).norm();
            assert!(covariance <= 1e-12 * scale_ts, "{count}: {covariance:e}");
            let cross = accumulate_cross_moments_with(&pairs, w, Parallelism::Auto);
            assert_eq!(cross.sum_target_source, fast.sum_target_source);
            assert!(
                relative(
                    cross.sum_source_squared_norm,
                    core.sum_source_source.trace(),
                    scale_ss
                ) < 1e-12
            );
        }
    }
}

#[test]
fn moments_are_the_same_bits_on_any_number_of_threads() {
    let mut rng = rng(19);
    let pairs: Vec<PointPair> = (0..200_003)
        .map(|_| {
            PointPair::from_arrays(
                [rng.random(), rng.random(), rng.random()],
                [rng.random(), rng.random(), rng.random()],
            )
        })
        .collect();
    let weights: Vec<f64> = (0..pairs.len())
        .map(|_| rng.random_range(0.5..1.5))
        .collect();
    for w in [None, Some(weights.as_slice())] {
        let sequential = accumulate_moments_with(&pairs, w, Parallelism::Sequential);
        let cross = accumulate_cross_moments_with(&pairs, w, Parallelism::Sequential);
        for threads in [1, 2, 5] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            for parallelism in [Parallelism::Auto, Parallelism::Parallel] {
                let (full, reduced) = pool.install(|| {
                    (
                        accumulate_moments_with(&pairs, w, parallelism),
                        accumulate_cross_moments_with(&pairs, w, parallelism),
                    )
                });
                assert_eq!(full, sequential, "{threads} threads");
                assert_eq!(reduced, cross, "{threads} threads");
            }
        }
    }
}
