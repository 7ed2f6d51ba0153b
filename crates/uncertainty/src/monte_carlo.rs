//! [`MonteCarlo`]: the error of any method, measured by perturbing the points by
//! the noise model and refitting, and [`bootstrap`] over the pairs.
//!
//! Each trial draws fresh noise on the points of a noise-free copy of the problem
//! (`qᵢ = T̂ pᵢ`), refits with the method's cheap [`Estimator::fit`], and records
//! the error `T_trial y − T̂ y` at every target. Trials run in parallel with rayon;
//! trial `k` draws from its own stream (xoshiro256++ seeded from the seed and `k`) and the
//! results are reduced in trial order, so a seed gives the same bits on any number
//! of threads.

use std::sync::atomic::{AtomicUsize, Ordering};

use framereg_core::{
    Estimator, Isometry3, Matrix3, Point3, PointPair, Problem, RegistrationError, Vector3,
};
use rand::Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;

use crate::error::UncertaintyError;
use crate::noise::NoiseModel;
use crate::sampling::{Sampled, reduce};
use crate::trial_rng::trial_rng;

/// A Monte Carlo run: how many trials, from which seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MonteCarlo {
    trials: usize,
    seed: u64,
}

impl MonteCarlo {
    /// `trials` trials from the default seed ([`framereg_core::DEFAULT_SEED`]).
    ///
    /// ```
    /// use framereg_core::{Isometry3, Point3, PointPair};
    /// use framereg_estimators::Kabsch;
    /// use framereg_uncertainty::{MonteCarlo, NoiseModel};
    /// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [300.0, 0.0, 0.0], [0.0, 300.0, 0.0], [300.0, 300.0, 50.0]]
    ///     .map(|p| PointPair::from_arrays(p, p))
    ///     .to_vec();
    /// let noise = NoiseModel::from_fle(0.5)?;
    /// let run = MonteCarlo::new(200).with_seed(7);
    /// let sampled = run.run(&Kabsch::new(), &pairs, None, &Isometry3::identity(), &noise, &[Point3::new(150.0, 150.0, 12.5)], None)?;
    /// assert_eq!((sampled.trials, sampled.failed_trials), (200, 0));
    /// assert!((sampled.targets[0].rms - 0.25).abs() < 0.05); // FLE/√N at the centroid
    /// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
    /// ```
    pub fn new(trials: usize) -> Self {
        Self {
            trials,
            seed: framereg_core::DEFAULT_SEED,
        }
    }

    /// The same run from another seed.
    #[must_use]
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The trials asked for.
    pub fn trials(&self) -> usize {
        self.trials
    }

    /// Runs the trials (see the module docs). `progress`, when given, counts the
    /// finished trials (for a progress bar on another thread).
    ///
    /// # Errors
    /// [`UncertaintyError::NoTrials`], [`UncertaintyError::NoiseLength`],
    /// [`UncertaintyError::NonFiniteTarget`], and
    /// [`UncertaintyError::AllTrialsFailed`] when no trial produced a fit.
    #[allow(clippy::too_many_arguments)]
    pub fn run(
        &self,
        estimator: &dyn Estimator,
        pairs: &[PointPair],
        weights: Option<&[f64]>,
        target_from_source: &Isometry3,
        noise: &NoiseModel,
        targets: &[Point3],
        progress: Option<&AtomicUsize>,
    ) -> Result<Sampled, UncertaintyError> {
        if self.trials == 0 {
            return Err(UncertaintyError::NoTrials);
        }
        noise.check_length(pairs.len())?;
        check_targets(targets)?;
        let weight = |i: usize| weights.map_or(1.0, |w| w[i]);
        let square_roots: Vec<(Option<Matrix3>, Option<Matrix3>)> = (0..pairs.len())
            .map(|i| {
                let covariance = noise.point_covariance(i, weight(i));
                (
                    square_root(&covariance.source),
                    square_root(&covariance.target),
                )
            })
            .collect();
        let ideal: Vec<PointPair> = pairs
            .iter()
            .map(|p| PointPair::new(p.source, target_from_source * p.source))
            .collect();
        let expected: Vec<Point3> = targets.iter().map(|y| target_from_source * y).collect();
        let seed = self.seed;
        let width = targets.len().max(1);
        let mut errors = vec![Vector3::zeros(); self.trials * width];
        let failures: Vec<(usize, RegistrationError)> = errors
            .par_chunks_mut(width)
            .enumerate()
            .map_init(
                || (ideal.clone(), ProgressBatch::new(progress)),
                |(scratch, counted), (trial, slots)| {
                    let mut rng = trial_rng(seed, trial);
                    for ((noisy, clean), roots) in scratch.iter_mut().zip(&ideal).zip(&square_roots)
                    {
                        // A point without noise draws nothing (the isotropic
                        // models put a pair's noise on its target point).
                        if let Some(source_root) = &roots.0 {
                            noisy.source = clean.source + source_root * normal3(&mut rng);
                        }
                        if let Some(target_root) = &roots.1 {
                            noisy.target = clean.target + target_root * normal3(&mut rng);
                        }
                    }
                    let mut problem = Problem::new(scratch).with_seed(seed ^ trial as u64);
                    if let Some(weights) = weights {
                        problem = problem.with_weights(weights);
                    }
                    let outcome = match estimator.fit(&problem) {
                        Ok(fit) => {
                            for ((slot, y), truth) in slots.iter_mut().zip(targets).zip(&expected) {
                                *slot = fit.target_from_source * y - truth;
                            }
                            None
                        }
                        Err(error) => Some((trial, error)),
                    };
                    counted.finished_one();
                    outcome
                },
            )
            .flatten()
            .collect();
        reduce(&errors, width, targets.len(), failures)
    }
}

/// The bootstrap over pairs: `trials` resamples of the pairs with replacement
/// (Efron & Tibshirani 1993, ch. 6), each refitted with `estimator.fit`; the
/// error at each target is `T_trial y − T̂ y`. It needs no noise model, and sees
/// what the residuals show (including a systematic misfit), but with few pairs
/// many resamples repeat points and some are degenerate (counted in
/// `failed_trials`): read it for N ≳ 10.
///
/// # Errors
/// As [`MonteCarlo::run`].
///
/// ```
/// use framereg_core::{Isometry3, Point3, PointPair};
/// use framereg_estimators::Kabsch;
/// use framereg_uncertainty::bootstrap;
/// let pairs: Vec<PointPair> = (0..12)
///     .map(|i| {
///         let p = [(i % 4) as f64 * 100.0, (i / 4) as f64 * 100.0, ((i * 7) % 5) as f64 * 20.0];
///         PointPair::from_arrays(p, [p[0] + 0.1 * ((i % 3) as f64 - 1.0), p[1], p[2]])
///     })
///     .collect();
/// let sampled = bootstrap(&Kabsch::new(), &pairs, None, &Isometry3::identity(), &[Point3::new(150.0, 100.0, 40.0)], 100, 1, None)?;
/// assert!(sampled.targets[0].rms > 0.0 && sampled.targets[0].rms < 0.2);
/// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
/// ```
#[allow(clippy::too_many_arguments)]
pub fn bootstrap(
    estimator: &dyn Estimator,
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    target_from_source: &Isometry3,
    targets: &[Point3],
    trials: usize,
    seed: u64,
    progress: Option<&AtomicUsize>,
) -> Result<Sampled, UncertaintyError> {
    if trials == 0 {
        return Err(UncertaintyError::NoTrials);
    }
    check_targets(targets)?;
    let expected: Vec<Point3> = targets.iter().map(|y| target_from_source * y).collect();
    let n = pairs.len();
    let width = targets.len().max(1);
    let mut errors = vec![Vector3::zeros(); trials * width];
    let failures: Vec<(usize, RegistrationError)> = errors
        .par_chunks_mut(width)
        .enumerate()
        .map_init(
            || {
                (
                    Vec::with_capacity(n),
                    Vec::with_capacity(n),
                    ProgressBatch::new(progress),
                )
            },
            |(resampled, resampled_weights, counted): &mut (
                Vec<PointPair>,
                Vec<f64>,
                ProgressBatch<'_>,
            ),
             (trial, slots)| {
                let mut rng = trial_rng(seed, trial);
                resampled.clear();
                resampled_weights.clear();
                for _ in 0..n {
                    let pick = rng.random_range(0..n);
                    resampled.push(pairs[pick]);
                    resampled_weights.push(weights.map_or(1.0, |w| w[pick]));
                }
                let mut problem = Problem::new(resampled).with_seed(seed ^ trial as u64);
                if weights.is_some() {
                    problem = problem.with_weights(resampled_weights);
                }
                let outcome = match estimator.fit(&problem) {
                    Ok(fit) => {
                        for ((slot, y), truth) in slots.iter_mut().zip(targets).zip(&expected) {
                            *slot = fit.target_from_source * y - truth;
                        }
                        None
                    }
                    Err(error) => Some((trial, error)),
                };
                counted.finished_one();
                outcome
            },
        )
        .flatten()
        .collect();
    reduce(&errors, width, targets.len(), failures)
}

/// Trials between two updates of a progress counter.
const PROGRESS_BATCH: usize = 1024;

/// A worker's count of finished trials, added to the shared progress counter
/// every [`PROGRESS_BATCH`] trials and when the worker's share is done (on
/// drop): one atomic update per trial, from every thread on one cache line,
/// cost more than a 3-point fit.
struct ProgressBatch<'a> {
    counter: Option<&'a AtomicUsize>,
    pending: usize,
}

impl<'a> ProgressBatch<'a> {
    fn new(counter: Option<&'a AtomicUsize>) -> Self {
        Self {
            counter,
            pending: 0,
        }
    }

    #[inline]
    fn finished_one(&mut self) {
        if self.counter.is_some() {
            self.pending += 1;
            if self.pending == PROGRESS_BATCH {
                self.flush();
            }
        }
    }

    fn flush(&mut self) {
        if let Some(counter) = self.counter
            && self.pending > 0
        {
            counter.fetch_add(self.pending, Ordering::Relaxed);
            self.pending = 0;
        }
    }
}

impl Drop for ProgressBatch<'_> {
    fn drop(&mut self) {
        self.flush();
    }
}

/// Three independent standard normal draws.
fn normal3(rng: &mut impl Rng) -> Vector3 {
    Vector3::new(
        rng.sample(StandardNormal),
        rng.sample(StandardNormal),
        rng.sample(StandardNormal),
    )
}

/// A square root `L` of a positive semi-definite covariance (`L Lᵀ = Σ`), by the
/// eigen-decomposition so that singular covariances are fine; `None` for zero.
fn square_root(covariance: &Matrix3) -> Option<Matrix3> {
    if covariance.iter().all(|&c| c == 0.0) {
        return None;
    }
    let eigen = covariance.symmetric_eigen();
    let roots = eigen.eigenvalues.map(|l| l.max(0.0).sqrt());
    Some(eigen.eigenvectors * Matrix3::from_diagonal(&roots))
}

/// Every target finite.
fn check_targets(targets: &[Point3]) -> Result<(), UncertaintyError> {
    match targets
        .iter()
        .position(|t| !t.iter().all(|c| c.is_finite()))
    {
        Some(index) => Err(UncertaintyError::NonFiniteTarget { index }),
        None => Ok(()),
    }
}
