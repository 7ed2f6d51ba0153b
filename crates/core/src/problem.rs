//! [`Problem`]: what an estimator is asked to solve.

use crate::error::{Field, RegistrationError};
use crate::math::Isometry3;
use crate::pair::PointPair;

/// The seed every [`Problem`] starts with, so that a method run twice on the same
/// data gives the same bits unless the caller asks for another seed.
pub const DEFAULT_SEED: u64 = 0x5EED_F00D;

/// A registration problem: borrowed pairs, optional per-pair weights, an optional
/// initial guess for iterative methods, and a seed for randomised ones.
///
/// `Problem` only borrows, so building one costs nothing; [`Problem::validate`]
/// checks the data once and every estimator calls it before fitting. It
/// serialises (to log or replay what an estimator was asked) but does not
/// deserialise, as it owns nothing: deserialise the pairs and weights and build a
/// `Problem` on them.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct Problem<'a> {
    pairs: &'a [PointPair],
    weights: Option<&'a [f64]>,
    initial_guess: Option<Isometry3>,
    seed: u64,
}

impl<'a> Problem<'a> {
    /// An unweighted problem over `pairs`.
    ///
    /// ```
    /// use framereg_core::{PointPair, Problem};
    /// let pairs = [
    ///     PointPair::from_arrays([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([1.0, 0.0, 0.0], [2.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([0.0, 1.0, 0.0], [1.0, 1.0, 0.0]),
    /// ];
    /// let problem = Problem::new(&pairs);
    /// assert_eq!(problem.len(), 3);
    /// assert!(problem.validate(3).is_ok());
    /// ```
    pub fn new(pairs: &'a [PointPair]) -> Self {
        Self {
            pairs,
            weights: None,
            initial_guess: None,
            seed: DEFAULT_SEED,
        }
    }

    /// The same problem with one non-negative weight per pair (a pair's weight is
    /// its relative trust; `1 / σ²` of its measurement is the usual choice).
    ///
    /// ```
    /// use framereg_core::{PointPair, Problem};
    /// let pairs = [PointPair::from_arrays([0.0; 3], [0.0; 3]); 3];
    /// let weights = [1.0, 2.0, 0.5];
    /// let problem = Problem::new(&pairs).with_weights(&weights);
    /// assert_eq!(problem.weight(1), 2.0);
    /// ```
    #[must_use]
    pub fn with_weights(mut self, weights: &'a [f64]) -> Self {
        self.weights = Some(weights);
        self
    }

    /// The same problem with a starting estimate for iterative methods.
    #[must_use]
    pub fn with_initial_guess(mut self, target_from_source: Isometry3) -> Self {
        self.initial_guess = Some(target_from_source);
        self
    }

    /// The same problem with another seed for randomised methods.
    #[must_use]
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The pairs, in input order.
    pub fn pairs(&self) -> &'a [PointPair] {
        self.pairs
    }

    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// Whether there are no pairs.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// The weights, if any were given.
    pub fn weights(&self) -> Option<&'a [f64]> {
        self.weights
    }

    /// The weight of pair `index` (1 when unweighted).
    ///
    /// # Panics
    /// When `index` is out of range.
    pub fn weight(&self, index: usize) -> f64 {
        self.weights.map_or(1.0, |weights| weights[index])
    }

    /// The initial guess, if any.
    pub fn initial_guess(&self) -> Option<Isometry3> {
        self.initial_guess
    }

    /// The seed for randomised methods.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The same problem restricted to other pairs (and weights), keeping the guess
    /// and the seed: what composite methods use to hand a subset to an inner method.
    #[must_use]
    pub fn with_pairs(&self, pairs: &'a [PointPair], weights: Option<&'a [f64]>) -> Self {
        Self {
            pairs,
            weights,
            initial_guess: self.initial_guess,
            seed: self.seed,
        }
    }

    /// Checks the input once: at least `min_pairs` pairs (with non-zero weight),
    /// matching weight count, finite coordinates and weights, no negative weight,
    /// not all weights zero. Geometry is checked separately by
    /// [`Diagnostics::prefit`](crate::Diagnostics::prefit).
    ///
    /// # Errors
    /// The first problem found, naming the pair by its 0-based index.
    ///
    /// ```
    /// use framereg_core::{PointPair, Problem, RegistrationError};
    /// let mut pairs = vec![PointPair::from_arrays([0.0; 3], [0.0; 3]); 4];
    /// pairs[2].target.y = f64::NAN;
    /// let error = Problem::new(&pairs).validate(3).unwrap_err();
    /// assert!(matches!(error, RegistrationError::NonFinite { index: 2, .. }));
    /// ```
    pub fn validate(&self, min_pairs: usize) -> Result<(), RegistrationError> {
        if self.pairs.len() < min_pairs {
            return Err(RegistrationError::TooFewPairs {
                required: min_pairs,
                got: self.len(),
            });
        }
        for (index, pair) in self.pairs.iter().enumerate() {
            if !pair.source.iter().all(|c| c.is_finite()) {
                return Err(RegistrationError::NonFinite {
                    index,
                    field: Field::Source,
                });
            }
            if !pair.target.iter().all(|c| c.is_finite()) {
                return Err(RegistrationError::NonFinite {
                    index,
                    field: Field::Target,
                });
            }
        }
        if let Some(weights) = self.weights {
            if weights.len() != self.pairs.len() {
                return Err(RegistrationError::WeightLengthMismatch {
                    weights: weights.len(),
                    pairs: self.pairs.len(),
                });
            }
            let mut positive = 0;
            for (index, &weight) in weights.iter().enumerate() {
                if !weight.is_finite() {
                    return Err(RegistrationError::NonFinite {
                        index,
                        field: Field::Weight,
                    });
                }
                if weight < 0.0 {
                    return Err(RegistrationError::NegativeWeight { index, weight });
                }
                if weight > 0.0 {
                    positive += 1;
                }
            }
            if positive == 0 {
                return Err(RegistrationError::AllWeightsZero {
                    pairs: self.pairs.len(),
                });
            }
            if positive < min_pairs {
                return Err(RegistrationError::TooFewPairs {
                    required: min_pairs,
                    got: positive,
                });
            }
        }
        Ok(())
    }
}
