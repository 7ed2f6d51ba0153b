//! Sampling gives the same bits on 1 and 4 threads; the w-test names a 5 mm
//! blunder (20× the RMS residual) on one station of a UR5-sized set and no station
//! of the clean set.

mod common;

use common::*;
use framereg_core::{Estimator, Isometry3, Point3, PointPair, Problem};
use framereg_estimators::Kabsch;
use framereg_uncertainty::{
    DEFAULT_ALPHA, MonteCarlo, NoiseModel, UncertaintyError, bootstrap, leave_one_out,
};

fn in_pool<T: Send>(threads: usize, work: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(work)
}

#[test]
fn monte_carlo_and_bootstrap_bits_do_not_depend_on_the_thread_count() {
    let mut rng = rng(5);
    let points = layout(&mut rng, 12, [0.0, 0.0, 0.0], [300.0, 300.0, 100.0]);
    let transform = cell_transform();
    let mut pairs = exact_pairs(&points, &transform);
    for pair in &mut pairs {
        pair.target += normal3(&mut rng) * 0.1;
    }
    let noise = NoiseModel::per_point(anisotropic_covariances(&mut rng, 12));
    let targets = [
        Point3::new(10.0, 20.0, 30.0),
        Point3::new(800.0, 0.0, 400.0),
    ];
    let run = || {
        let monte_carlo = MonteCarlo::new(300)
            .with_seed(99)
            .run(
                &Kabsch::new(),
                &pairs,
                None,
                &transform,
                &noise,
                &targets,
                None,
            )
            .unwrap();
        let resampled = bootstrap(
            &Kabsch::new(),
            &pairs,
            None,
            &transform,
            &targets,
            300,
            99,
            None,
        )
        .unwrap();
        (monte_carlo, resampled)
    };
    let one = in_pool(1, run);
    let four = in_pool(4, run);
    assert_eq!(one, four);
    // And another seed gives other bits: the seed is used.
    let other = MonteCarlo::new(300)
        .with_seed(100)
        .run(
            &Kabsch::new(),
            &pairs,
            None,
            &transform,
            &noise,
            &targets,
            None,
        )
        .unwrap();
    assert_ne!(other.targets[0].rms, one.0.targets[0].rms);
}

/// Fifteen stations in a UR5's reach (metres, as the real set), the tracker frame
/// two and a half metres away, σ = 0.15 mm per axis.
fn ur5_like_set(seed: u64) -> (Vec<PointPair>, Isometry3) {
    let mut rng = rng(seed);
    let stations = layout(&mut rng, 15, [-0.15, 0.0, 0.7], [0.5, 0.7, 0.38]);
    let transform = Isometry3::new(
        nalgebra::Vector3::new(2.4266, 0.2099, -0.598),
        nalgebra::Vector3::new(0.009, -0.0034, 0.565),
    );
    let mut pairs = exact_pairs(&stations, &transform);
    for pair in &mut pairs {
        pair.target += normal3(&mut rng) * 0.15e-3;
    }
    (pairs, transform)
}

fn flagged(pairs: &[PointPair]) -> (Vec<usize>, f64) {
    let fit = Kabsch::new().fit(&Problem::new(pairs)).unwrap();
    let rms = (pairs
        .iter()
        .map(|p| (p.target - fit.target_from_source * p.source).norm_squared())
        .sum::<f64>()
        / pairs.len() as f64)
        .sqrt();
    let report = leave_one_out(
        &Kabsch::new(),
        pairs,
        None,
        &fit.target_from_source,
        None,
        DEFAULT_ALPHA,
    )
    .unwrap();
    let flagged = report
        .pairs
        .iter()
        .filter(|p| p.flagged)
        .map(|p| p.index)
        .collect();
    (flagged, rms)
}

#[test]
fn a_twenty_fold_blunder_on_one_station_is_flagged_and_the_clean_set_is_not() {
    for seed in 0..15_u64 {
        let (mut pairs, _) = ur5_like_set(seed);
        let (clean_flags, rms) = flagged(&pairs);
        assert!(
            clean_flags.is_empty(),
            "seed {seed}: clean set flags {clean_flags:?}"
        );
        // A 5 mm blunder, 20× the RMS residual, on station `seed`, in a direction
        // that changes with the seed.
        let station = seed as usize;
        let mut rng = rng(1000 + seed);
        let direction = normal3(&mut rng).normalize();
        pairs[station].target += direction * (20.0 * rms);
        let (flags, _) = flagged(&pairs);
        assert_eq!(flags, [station], "seed {seed}");
    }
}

#[test]
fn clean_sets_are_flagged_at_about_the_test_s_false_alarm_rate() {
    // 15 pairs × α = 0.001: about 1.5 % of clean sets have a false alarm.
    let sets = 200;
    let with_alarm = (0..sets)
        .filter(|&seed| !flagged(&ur5_like_set(5000 + seed).0).0.is_empty())
        .count();
    assert!(
        with_alarm <= 10,
        "{with_alarm} of {sets} clean sets flagged"
    );
}

#[test]
fn leave_one_out_needs_redundancy() {
    let (pairs, transform) = ur5_like_set(1);
    let error = leave_one_out(
        &Kabsch::new(),
        &pairs[..3],
        None,
        &transform,
        None,
        DEFAULT_ALPHA,
    )
    .unwrap_err();
    assert!(
        matches!(error, UncertaintyError::NoRedundancy { pairs: 3 }),
        "{error}"
    );
    let error = leave_one_out(&Kabsch::new(), &pairs, None, &transform, None, 1.5).unwrap_err();
    assert!(matches!(error, UncertaintyError::InvalidProbability { .. }));
}

#[test]
fn the_progress_counter_ends_at_the_number_of_trials_on_any_thread_count() {
    // Workers add their finished trials in batches: every one is counted by
    // the time the run returns, whatever the split.
    let mut rng = rng(6);
    let points = layout(&mut rng, 8, [0.0, 0.0, 0.0], [300.0, 300.0, 100.0]);
    let transform = cell_transform();
    let pairs = exact_pairs(&points, &transform);
    let noise = NoiseModel::from_fle(0.3).unwrap();
    let targets = [Point3::new(100.0, 0.0, 50.0)];
    for threads in [1, 3] {
        for trials in [1, 1023, 1024, 2500] {
            let (monte_carlo, resampled) = in_pool(threads, || {
                let counted = std::sync::atomic::AtomicUsize::new(0);
                MonteCarlo::new(trials)
                    .run(
                        &Kabsch::new(),
                        &pairs,
                        None,
                        &transform,
                        &noise,
                        &targets,
                        Some(&counted),
                    )
                    .unwrap();
                let monte_carlo = counted.load(std::sync::atomic::Ordering::Relaxed);
                let counted = std::sync::atomic::AtomicUsize::new(0);
                bootstrap(
                    &Kabsch::new(),
                    &pairs,
                    None,
                    &transform,
                    &targets,
                    trials,
                    1,
                    Some(&counted),
                )
                .unwrap();
                (
                    monte_carlo,
                    counted.load(std::sync::atomic::Ordering::Relaxed),
                )
            });
            assert_eq!(
                (monte_carlo, resampled),
                (trials, trials),
                "{threads} threads"
            );
        }
    }
}
