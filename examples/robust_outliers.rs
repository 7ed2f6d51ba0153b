//! Robust registration against gross outliers: where each method breaks down.
//!
//! The set of the robust-estimators issue: 1 000 pairs in a 1 m cube (millimetres),
//! 0.1 mm Gaussian noise per axis on the measured (target) points, and a fraction
//! of gross outliers whose target is the image of another uniform point of the
//! cube (a seat docked in the wrong place), from 10 % to 99 %. Every robust method
//! is compared with the oracle, Kabsch on the true inliers, and the table says how
//! far each one lands from it (rotation in radians, translation at the cube's centre
//! in millimetres, the worst over three seeded sets), and whether it recovered the
//! oracle's fit:
//!
//! - `ransac`, `gnc` and `clique` (and the first two with `prune=clique`) must
//!   find the true inlier set exactly and then match the oracle to 1e-9;
//! - `irls` must stay within 1e-4 rad and 0.1 mm;
//! - `minimax` must not have a worse worst residual than Kabsch on all pairs.
//!
//! A method that runs out of iterations ([`RegistrationError::NotConverged`]) is
//! judged on the best estimate it returns, and the cell says how often that
//! happened.
//!
//! Run: `cargo run --release --example robust_outliers` (about half a minute).

use framereg_bench::scenario::{CUBE_SIDE, Contaminated};
use framereg_core::{
    Estimator, Isometry3, Point3, PointPair, Problem, Registration, RegistrationError,
};
use framereg_estimators::Kabsch;
use framereg_estimators::robust::{
    Clique, Gnc, GncParams, Irls, IrlsParams, Kernel, L1, Minimax, Prune, Ransac, RansacParams,
    Surrogate,
};

const PAIRS: usize = 1000;
const CUBE: f64 = CUBE_SIDE;
const RATIOS: [f64; 9] = [0.1, 0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 0.98, 0.99];
const SEEDS: u64 = 3;

/// A seeded set: the pairs and which of them are inliers
/// ([`Contaminated::shuffled`]: outliers at seeded random indices, each at least
/// 10 mm from where it belongs).
fn contaminated(ratio: f64, seed: u64) -> (Vec<PointPair>, Vec<bool>) {
    let set = Contaminated::shuffled(PAIRS, ratio, seed);
    (set.pairs, set.inliers)
}

/// Rotation (rad) and translation at the cube's centre (mm) between two fits.
fn distance(a: &Isometry3, b: &Isometry3) -> (f64, f64) {
    let centre = Point3::new(CUBE / 2.0, CUBE / 2.0, CUBE / 2.0);
    (
        a.rotation.angle_to(&b.rotation),
        (a * centre - b * centre).norm(),
    )
}

/// What a method must achieve to count as having recovered the oracle.
#[derive(Clone, Copy)]
enum Goal {
    /// The exact inlier set, then 1e-9 rad and 1e-9 mm.
    ExactSet,
    /// 1e-4 rad and 0.1 mm.
    Close,
}

/// The worst outcome of a method over the seeds at one ratio.
#[derive(Default, Clone, Copy)]
struct Cell {
    rotation: f64,
    translation: f64,
    exact_sets: u64,
    failed: bool,
    errors: u64,
}

fn main() {
    let methods: Vec<(&str, Box<dyn Estimator>, Goal)> = vec![
        // The threshold and noise bound given (1 mm, ten times the noise), and
        // taken from the data (the defaults, `robust::scale`).
        (
            "ransac",
            Box::new(Ransac::new(RansacParams::default().with_threshold(1.0)).unwrap()),
            Goal::ExactSet,
        ),
        ("ransac auto", Box::new(Ransac::default()), Goal::ExactSet),
        (
            "gnc tls",
            Box::new(Gnc::new(GncParams::default().with_noise_bound(1.0)).unwrap()),
            Goal::ExactSet,
        ),
        ("gnc tls auto", Box::new(Gnc::default()), Goal::ExactSet),
        (
            "gnc gm",
            Box::new(
                Gnc::new(
                    GncParams::default()
                        .with_noise_bound(1.0)
                        .with_surrogate(Surrogate::Gm),
                )
                .unwrap(),
            ),
            Goal::ExactSet,
        ),
        ("clique", Box::new(Clique::default()), Goal::ExactSet),
        (
            "ransac prune=clique",
            Box::new(Ransac::default().with_prune(Prune::Clique)),
            Goal::ExactSet,
        ),
        (
            "gnc prune=clique",
            Box::new(Gnc::default().with_prune(Prune::Clique)),
            Goal::ExactSet,
        ),
        ("irls huber", irls(Kernel::Huber), Goal::Close),
        ("irls cauchy", irls(Kernel::Cauchy), Goal::Close),
        ("irls gm", irls(Kernel::GemanMcClure), Goal::Close),
        ("irls tukey", irls(Kernel::Tukey), Goal::Close),
        ("irls welsch", irls(Kernel::Welsch), Goal::Close),
        ("irls l1", irls(Kernel::L1), Goal::Close),
        ("l1 (socp)", Box::new(L1::default()), Goal::Close),
        ("kabsch (all)", Box::new(Kabsch::new()), Goal::Close),
    ];
    let mut table = vec![vec![Cell::default(); RATIOS.len()]; methods.len()];
    let mut minimax_ok = vec![true; RATIOS.len()];
    let mut minimax_gain = vec![f64::INFINITY; RATIOS.len()];
    for (column, &ratio) in RATIOS.iter().enumerate() {
        for seed in 0..SEEDS {
            let (pairs, inliers) = contaminated(ratio, 1000 * seed + column as u64);
            let problem = Problem::new(&pairs);
            let chosen: Vec<PointPair> = pairs
                .iter()
                .zip(&inliers)
                .filter(|(_, i)| **i)
                .map(|(p, _)| *p)
                .collect();
            let oracle = Kabsch::new().estimate(&Problem::new(&chosen)).unwrap();
            for (row, (_, method, goal)) in methods.iter().enumerate() {
                let cell = &mut table[row][column];
                let registration = match method.estimate(&problem) {
                    Ok(registration) => registration,
                    Err(RegistrationError::NotConverged { best, .. }) => {
                        cell.errors += 1;
                        *best
                    }
                    Err(_) => {
                        cell.errors += 1;
                        cell.failed = true;
                        cell.rotation = f64::INFINITY;
                        cell.translation = f64::INFINITY;
                        continue;
                    }
                };
                let (rotation, translation) =
                    distance(&registration.target_from_source, &oracle.target_from_source);
                let exact = registration.inliers.as_deref() == Some(inliers.as_slice());
                cell.rotation = cell.rotation.max(rotation);
                cell.translation = cell.translation.max(translation);
                cell.exact_sets += u64::from(exact);
                let recovered = match goal {
                    Goal::ExactSet => exact && rotation < 1e-9 && translation < 1e-9,
                    Goal::Close => rotation < 1e-4 && translation < 0.1,
                };
                cell.failed |= !recovered;
            }
            let worst = |r: &Registration| r.max_residual();
            let kabsch = Kabsch::new().estimate(&problem).unwrap();
            let minimax = match Minimax::default().estimate(&problem) {
                Ok(registration) => registration,
                Err(RegistrationError::NotConverged { best, .. }) => *best,
                Err(error) => panic!("minimax: {error}"),
            };
            minimax_ok[column] &= worst(&minimax) <= worst(&kabsch);
            minimax_gain[column] = minimax_gain[column].min(worst(&kabsch) - worst(&minimax));
        }
    }

    println!(
        "1 000 pairs in a 1 m cube, 0.1 mm noise, gross outliers; worst over {SEEDS} seeds of the"
    );
    println!(
        "rotation (rad) / translation (mm) distance to Kabsch on the true inliers; ✓ = recovered it"
    );
    println!(
        "(ransac, gnc, clique: exact inlier set and 1e-9; irls, l1, kabsch: 1e-4 rad and 0.1 mm)\n"
    );
    print!("| method |");
    for ratio in RATIOS {
        print!(" {:.0} % |", ratio * 100.0);
    }
    println!(" breaks down at |");
    print!("|---|");
    for _ in RATIOS {
        print!("---|");
    }
    println!("---|");
    for (row, (name, _, goal)) in methods.iter().enumerate() {
        print!("| {name} |");
        for column in 0..RATIOS.len() {
            let cell = table[row][column];
            let mark = if cell.failed { "✗" } else { "✓" };
            let sets = match goal {
                Goal::ExactSet => format!(", set {}/{SEEDS}", cell.exact_sets),
                Goal::Close => String::new(),
            };
            let unconverged = if cell.errors > 0 {
                format!(", {} not converged", cell.errors)
            } else {
                String::new()
            };
            if cell.rotation.is_finite() {
                print!(
                    " {:.0e} / {:.0e}{sets}{unconverged} {mark} |",
                    cell.rotation, cell.translation
                );
            } else {
                print!(" error {mark} |");
            }
        }
        let breakdown = (0..RATIOS.len()).find(|&c| table[row][c].failed);
        match breakdown {
            Some(c) => println!(" {:.0} % |", RATIOS[c] * 100.0),
            None => println!(" > {:.0} % |", RATIOS[RATIOS.len() - 1] * 100.0),
        }
    }
    print!("| minimax: worst residual ≤ kabsch's |");
    for column in 0..RATIOS.len() {
        let mark = if minimax_ok[column] { "✓" } else { "✗" };
        print!(" −{:.0} mm {mark} |", minimax_gain[column]);
    }
    println!(" — |");
}

fn irls(kernel: Kernel) -> Box<dyn Estimator> {
    Box::new(Irls::new(IrlsParams::default().with_kernel(kernel)).unwrap())
}
