//! The robust estimators' set: a noisy cube with a fraction of gross outliers.

use framereg_core::testkit::random_isometry;
use framereg_core::{Isometry3, Point3, PointPair, Problem};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::gaussian::standard_normal_vector;

/// Side of the cube the source points fill (mm), from the origin to
/// (1000, 1000, 1000).
pub const CUBE_SIDE: f64 = 1000.0;
/// Per-axis standard deviation of the Gaussian noise on an inlier's target (mm).
pub const NOISE_SIGMA: f64 = 0.1;
/// A [`Contaminated::shuffled`] outlier's target is the image of a point at
/// least this far from its source (mm): a gross error, never a near miss.
pub const GROSS_MISS: f64 = 10.0;

/// A synthetic registration problem with known truth and known outliers: the
/// robust-estimator issue's accuracy set. Sources are uniform in the cube of
/// side [`CUBE_SIDE`]; an inlier's target is `truth * source` plus Gaussian
/// noise of [`NOISE_SIGMA`] per axis; an outlier's target is `truth` applied
/// to another uniform point of the cube (a seat docked in the wrong place).
/// `truth` is `framereg_core::testkit::random_isometry` with a reach of
/// 2000 mm, drawn first.
#[derive(Debug, Clone, PartialEq)]
pub struct Contaminated {
    /// The transform the inliers follow, `target ≈ truth * source`.
    pub truth: Isometry3,
    /// The pairs, inliers and outliers interleaved as generated.
    pub pairs: Vec<PointPair>,
    /// `true` for the pairs that are not outliers, one per pair.
    pub inliers: Vec<bool>,
}

impl Contaminated {
    /// `count` pairs of which `round(outlier_ratio · count)` are outliers at
    /// seeded random indices, each at least [`GROSS_MISS`] from where it
    /// belongs. The draws, from `ChaCha8Rng::seed_from_u64(seed)`: `truth`;
    /// a Fisher–Yates shuffle of the indices (`j` uniform in `0..=i` for `i`
    /// from `count − 1` down to 1), whose first outlier-count entries are the
    /// outliers; then pair by pair the source, and either the noise (an
    /// inlier, [`standard_normal_vector`](super::standard_normal_vector)) or
    /// uniform points until one is [`GROSS_MISS`] away (an outlier).
    ///
    /// # Panics
    ///
    /// If `outlier_ratio` is not in `[0, 1]` (a programming error).
    ///
    /// # Example
    ///
    /// ```
    /// use framereg_bench::scenario::{Contaminated, GROSS_MISS};
    ///
    /// let set = Contaminated::shuffled(200, 0.5, 3);
    /// assert_eq!(set.outlier_count(), 100);
    /// for (pair, inlier) in set.pairs.iter().zip(&set.inliers) {
    ///     let miss = (set.truth * pair.source - pair.target).norm();
    ///     assert!(if *inlier { miss < 1.0 } else { miss >= GROSS_MISS });
    /// }
    /// ```
    pub fn shuffled(count: usize, outlier_ratio: f64, seed: u64) -> Self {
        check_ratio(outlier_ratio);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let truth = random_isometry(&mut rng, 2000.0);
        let outliers = (outlier_ratio * count as f64).round() as usize;
        let mut order: Vec<usize> = (0..count).collect();
        for i in (1..count).rev() {
            let j = rng.random_range(0..=i);
            order.swap(i, j);
        }
        let mut inliers = vec![true; count];
        for &i in &order[..outliers] {
            inliers[i] = false;
        }
        let pairs = (0..count)
            .map(|i| {
                let source = uniform_in_cube(&mut rng);
                let target = if inliers[i] {
                    truth * source + standard_normal_vector(&mut rng) * NOISE_SIGMA
                } else {
                    loop {
                        let elsewhere = uniform_in_cube(&mut rng);
                        if (elsewhere - source).norm() >= GROSS_MISS {
                            break truth * elsewhere;
                        }
                    }
                };
                PointPair::new(source, target)
            })
            .collect();
        Self {
            truth,
            pairs,
            inliers,
        }
    }

    /// `count` pairs whose first ones, those with index `i < outlier_fraction ·
    /// count`, are outliers (the robust benches' set; no minimum miss, so an
    /// outlier may by chance land near its true target). The draws, from
    /// `ChaCha8Rng::seed_from_u64(seed)`: `truth`, then pair by pair the
    /// source and either one uniform point (an outlier) or the noise (an
    /// inlier).
    ///
    /// # Panics
    ///
    /// If `outlier_fraction` is not in `[0, 1]` (a programming error).
    ///
    /// # Example
    ///
    /// ```
    /// use framereg_bench::scenario::Contaminated;
    ///
    /// let set = Contaminated::leading(10, 0.3, 1);
    /// assert_eq!(set.inliers, [false, false, false, true, true, true, true, true, true, true]);
    /// ```
    pub fn leading(count: usize, outlier_fraction: f64, seed: u64) -> Self {
        check_ratio(outlier_fraction);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let truth = random_isometry(&mut rng, 2000.0);
        let inliers: Vec<bool> = (0..count)
            .map(|i| (i as f64) >= outlier_fraction * count as f64)
            .collect();
        let pairs = inliers
            .iter()
            .map(|&inlier| {
                let source = uniform_in_cube(&mut rng);
                let target = if inlier {
                    truth * source + standard_normal_vector(&mut rng) * NOISE_SIGMA
                } else {
                    truth * uniform_in_cube(&mut rng)
                };
                PointPair::new(source, target)
            })
            .collect();
        Self {
            truth,
            pairs,
            inliers,
        }
    }

    /// The pairs as a [`Problem`] (unweighted, the default seed).
    pub fn problem(&self) -> Problem<'_> {
        Problem::new(&self.pairs)
    }

    /// The true inliers alone, in order: what the oracle (a least-squares fit
    /// on them) is computed from.
    pub fn inlier_pairs(&self) -> Vec<PointPair> {
        self.pairs
            .iter()
            .zip(&self.inliers)
            .filter(|(_, inlier)| **inlier)
            .map(|(pair, _)| *pair)
            .collect()
    }

    /// How many pairs are outliers.
    pub fn outlier_count(&self) -> usize {
        self.inliers.iter().filter(|inlier| !**inlier).count()
    }
}

/// A uniform point of the cube, coordinates drawn in the order x, y, z.
fn uniform_in_cube(rng: &mut ChaCha8Rng) -> Point3 {
    Point3::new(
        rng.random_range(0.0..CUBE_SIDE),
        rng.random_range(0.0..CUBE_SIDE),
        rng.random_range(0.0..CUBE_SIDE),
    )
}

fn check_ratio(ratio: f64) {
    assert!(
        (0.0..=1.0).contains(&ratio),
        "the outlier ratio must be in [0, 1], got {ratio}"
    );
}
