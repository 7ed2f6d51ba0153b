//! Issue 17, concurrency: every averager of the registry and every mapping
//! (registration, average, local zones, seats, GP and thin-plate-spline fields)
//! shared by 16 threads at once gives the bits one thread gives; the fits that
//! use rayon (local zones, GP, thin-plate spline) give the same bits with 1, 2
//! and 8 threads. Results are compared through their `Debug` text (shortest
//! round-trip `f64`s: equal text is equal bits).

mod common;

use std::sync::{Arc, Barrier};

use framereg_core::{Estimator, Isometry3, Mapping, Point3, Problem, Vector3};
use framereg_estimators::Kabsch;
use framereg_fusion::FusionModel;
use framereg_fusion::average::{self, Averager, Chordal, Sample};
use framereg_fusion::field::{ErrorFieldModel, GpConfig, RbfConfig};
use framereg_fusion::local::{
    LocalConfig, LocalRegistrations, Seat, SeatConfig, SeatCorrections, ZoneCount,
};
use framereg_fusion::se3::Matrix6;

const THREADS: usize = 16;

/// Runs `work` on 16 threads released together and returns their results.
fn on_sixteen_threads<T: Send>(work: impl Fn() -> T + Sync) -> Vec<T> {
    let start = Barrier::new(THREADS);
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..THREADS)
            .map(|_| {
                let (work, start) = (&work, &start);
                scope.spawn(move || {
                    start.wait();
                    work()
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

fn samples() -> Vec<Sample> {
    (0..9)
        .map(|i| {
            let f = i as f64;
            let pose = Isometry3::new(
                Vector3::new(
                    600.0 + f.sin(),
                    -450.0 + (2.0 * f).cos(),
                    20.0 + 0.5 * f.sin(),
                ),
                Vector3::new(0.01 * f.sin(), -0.02 * f.cos(), 0.8 + 0.003 * f),
            );
            Sample::new(pose).with_covariance(Matrix6::identity() * (0.01 + 0.001 * f))
        })
        .collect()
}

fn averager_params(name: &str) -> Vec<(String, String)> {
    match name {
        "workspace" => vec![
            ("center".into(), "600,0,600".into()),
            ("size".into(), "1200,1200,1200".into()),
        ],
        _ => Vec::new(),
    }
}

#[test]
fn every_averager_gives_the_same_bits_on_sixteen_threads() {
    let samples = samples();
    let weights: Vec<f64> = (0..samples.len()).map(|i| 1.0 + i as f64 * 0.5).collect();
    for info in average::methods() {
        let averager: Arc<dyn Averager> =
            Arc::from(average::create(&info.name, &averager_params(&info.name)).unwrap());
        for w in [None, Some(weights.as_slice())] {
            let single = format!("{:?}", averager.average(&samples, w));
            assert!(single.starts_with("Ok("), "{}: {single:.300}", info.name);
            for (thread, result) in
                on_sixteen_threads(|| format!("{:?}", averager.average(&samples, w)))
                    .iter()
                    .enumerate()
            {
                assert_eq!(result, &single, "{} differs on thread {thread}", info.name);
            }
        }
    }
}

/// Every kind of mapping, fitted once.
fn mappings() -> Vec<(&'static str, Arc<dyn Mapping + Send + Sync>)> {
    let pairs = common::registration_pairs(21, 120, 0.05);
    let problem = Problem::new(&pairs);
    let registration = Kabsch::new().estimate(&problem).unwrap();
    let mean = Chordal::new().average(&samples(), None).unwrap();
    let local = LocalRegistrations::fit(
        &problem,
        &Kabsch::new(),
        &LocalConfig::new().with_zones(ZoneCount::Fixed(4)),
    )
    .unwrap();
    let seats: Vec<Seat> = (0..4)
        .map(|i| {
            let p = Isometry3::translation(300.0 + 200.0 * i as f64, 50.0 * i as f64, 100.0);
            Seat::new(
                registration.target_from_source * p,
                p * Isometry3::translation(0.3, -0.2, 0.1),
            )
        })
        .collect();
    let seats = SeatCorrections::new(&registration, &seats, &SeatConfig::new()).unwrap();
    let gp = ErrorFieldModel::fit(&problem, &Kabsch::new(), &GpConfig::new()).unwrap();
    let rbf = ErrorFieldModel::fit(&problem, &Kabsch::new(), &RbfConfig::new()).unwrap();
    vec![
        ("registration", Arc::new(registration)),
        ("average", Arc::new(mean.clone())),
        ("local", Arc::new(local)),
        ("seats", Arc::new(seats)),
        ("gaussian-process", Arc::new(gp)),
        ("thin-plate-spline", Arc::new(rbf)),
        ("fusion-model", Arc::new(FusionModel::Average(mean))),
    ]
}

fn queries() -> Vec<Point3> {
    common::held_out(22, 200)
}

#[test]
fn every_mapping_gives_the_same_bits_on_sixteen_threads() {
    let queries = queries();
    for (name, mapping) in mappings() {
        // All four maps: points and poses, forward and inverse.
        let map_all = || {
            let forward: Vec<Point3> = queries.iter().map(|q| mapping.map_point(q)).collect();
            let back: Vec<Option<Point3>> = forward
                .iter()
                .map(|q| mapping.inverse_map_point(q))
                .collect();
            let poses: Vec<Isometry3> = queries
                .iter()
                .map(|q| mapping.map_pose(&Isometry3::new(q.coords, Vector3::new(0.1, 0.2, 0.3))))
                .collect();
            let poses_back: Vec<Option<Isometry3>> =
                poses.iter().map(|p| mapping.inverse_map_pose(p)).collect();
            format!("{forward:?} {back:?} {poses:?} {poses_back:?}")
        };
        let single = map_all();
        for (thread, result) in on_sixteen_threads(map_all).iter().enumerate() {
            assert_eq!(result, &single, "{name} differs on thread {thread}");
        }
    }
}

/// A fit and its answers to the queries, as text.
type Fitting<'a> = dyn Fn() -> String + Sync + 'a;

fn in_pool<T: Send>(threads: usize, work: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(work)
}

#[test]
fn the_rayon_fits_give_the_same_bits_with_one_two_and_eight_threads() {
    // Small, so that the cross-validations stay quick in debug builds.
    let pairs = common::registration_pairs(23, 60, 0.05);
    let queries = queries();
    let fits: Vec<(&str, Box<Fitting>)> = vec![
        (
            "local auto",
            Box::new(|| {
                let model = LocalRegistrations::fit(
                    &Problem::new(&pairs),
                    &Kabsch::new(),
                    &LocalConfig::new().with_zones(ZoneCount::Auto { max: 3 }),
                )
                .unwrap();
                let mapped: Vec<Point3> = queries.iter().map(|q| model.map_point(q)).collect();
                format!("{model:?} {mapped:?}")
            }),
        ),
        (
            "gaussian-process",
            Box::new(|| {
                let model =
                    ErrorFieldModel::fit(&Problem::new(&pairs), &Kabsch::new(), &GpConfig::new())
                        .unwrap();
                format!("{model:?} {:?}", model.map_points(&queries))
            }),
        ),
        (
            "thin-plate-spline",
            Box::new(|| {
                let model =
                    ErrorFieldModel::fit(&Problem::new(&pairs), &Kabsch::new(), &RbfConfig::new())
                        .unwrap();
                format!("{model:?} {:?}", model.map_points(&queries))
            }),
        ),
    ];
    for (name, fit) in &fits {
        let one = in_pool(1, fit);
        for threads in [2, 8] {
            assert_eq!(
                in_pool(threads, fit),
                one,
                "{name} with {threads} rayon threads"
            );
        }
    }
}
