//! Error-field models: one global registration plus a smooth model of what it
//! leaves.
//!
//! A rigid registration `T` cannot absorb a robot's systematic, position-dependent
//! error; its residual field
//!
//! ```text
//! e(x) = y − T x        (target frame, at each source point x)
//! ```
//!
//! is smooth over the work volume (the paper's R1: it grows with the distance from
//! the origin). Learning `e` from the registration pairs and mapping by
//!
//! ```text
//! f(x) = T x + ê(x)
//! ```
//!
//! corrects it everywhere in between — the "learned corrections" of the paper's
//! future work. Two regressors, both solved with faer:
//!
//! - [`GaussianProcess`] ([`gp`]): squared-exponential or Matérn kernel,
//!   hyper-parameters by marginal likelihood or closed-form leave-one-out, with a
//!   predictive variance (Rasmussen & Williams 2006).
//! - [`ThinPlateSpline`] ([`rbf`]): polyharmonic radial basis functions with a
//!   linear tail, smoothing by closed-form leave-one-out (Duchon 1977; Wahba 1990).
//!
//! [`ErrorFieldModel`] puts either behind the [`Mapping`] trait. The orientation of
//! a mapped pose is the global registration's: the field corrects positions.
//!
//! ```
//! use framereg_core::{Isometry3, Mapping, Point3, PointPair, Problem, Vector3};
//! use framereg_estimators::Kabsch;
//! use framereg_fusion::field::{ErrorFieldModel, GpConfig, RbfConfig};
//! let world_from_robot = Isometry3::new(Vector3::new(400.0, -300.0, 0.0), Vector3::z() * 0.3);
//! // A robot whose z sags quadratically with reach.
//! let sag = |p: &Point3| Vector3::new(0.0, 0.0, -4e-6 * (p.x * p.x + p.y * p.y));
//! let pairs: Vec<PointPair> = (0..125)
//!     .map(|i| {
//!         let p = Point3::new((i % 5) as f64 * 250.0, ((i / 5) % 5) as f64 * 250.0 - 500.0, (i / 25) as f64 * 200.0);
//!         PointPair::new(p, world_from_robot * (p + sag(&p)))
//!     })
//!     .collect();
//! let problem = Problem::new(&pairs);
//! let gp = ErrorFieldModel::fit(&problem, &Kabsch::new(), &GpConfig::new())?;
//! let rbf = ErrorFieldModel::fit(&problem, &Kabsch::new(), &RbfConfig::new())?;
//! let query = Point3::new(620.0, 130.0, 310.0);
//! let truth = world_from_robot * (query + sag(&query));
//! assert!((gp.map_point(&query) - truth).norm() < 0.05);
//! assert!((rbf.map_point(&query) - truth).norm() < 0.05);
//! # Ok::<(), framereg_fusion::FusionError>(())
//! ```

mod dense;
pub mod gp;
mod kernel;
mod nullspace;
pub mod rbf;
pub(crate) mod search;

pub use gp::{
    GaussianProcess, GpConfig, GpHyperparameters, HyperparameterSearch, Hyperparameters, Objective,
};
pub use kernel::{KernelKind, Polyharmonic};
pub use rbf::{RbfConfig, Smoothing, SmoothingSelection, ThinPlateSpline};

use framereg_core::{Estimator, Isometry3, Mapping, Point3, Problem, Translation3, Vector3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::average::Sample;
use crate::checked_fit::{Checks, checked_fit};
use crate::error::FusionError;

/// Most fixed-point iterations of the inverse map.
const INVERSE_ITERATIONS: usize = 100;

/// A smooth 3-vector field over the source frame.
pub trait VectorField: Send + Sync {
    /// The field's value at `point` (source frame).
    fn value(&self, point: &Point3) -> Vector3;
}

/// Something that fits a [`VectorField`] to samples: [`GpConfig`] and
/// [`RbfConfig`].
pub trait FieldFitter {
    /// The fitted field type.
    type Field: VectorField;

    /// Fits the field to `values` at `inputs`.
    ///
    /// # Errors
    /// The regressor's errors.
    fn fit_field(&self, inputs: &[Point3], values: &[Vector3]) -> Result<Self::Field, FusionError>;
}

impl FieldFitter for GpConfig {
    type Field = GaussianProcess;

    fn fit_field(
        &self,
        inputs: &[Point3],
        values: &[Vector3],
    ) -> Result<GaussianProcess, FusionError> {
        GaussianProcess::fit(inputs, values, self)
    }
}

impl FieldFitter for RbfConfig {
    type Field = ThinPlateSpline;

    fn fit_field(
        &self,
        inputs: &[Point3],
        values: &[Vector3],
    ) -> Result<ThinPlateSpline, FusionError> {
        ThinPlateSpline::fit(inputs, values, self)
    }
}

/// A global registration corrected by a learned residual field:
/// `f(x) = s R x + t + ê(x)`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ErrorFieldModel<F> {
    /// The registry name of the estimator of the global registration.
    pub method: String,
    /// The global registration.
    #[serde(with = "crate::average::sample_file::quaternion_layout")]
    pub global: Sample,
    /// RMS residual of the global registration over the training pairs (what the
    /// field starts from).
    pub global_rms: f64,
    /// The residual field `ê(x)` (target frame, at source points).
    pub field: F,
}

/// A global registration corrected by a Gaussian process.
pub type GpModel = ErrorFieldModel<GaussianProcess>;
/// A global registration corrected by a thin-plate spline.
pub type RbfModel = ErrorFieldModel<ThinPlateSpline>;

impl<F: VectorField> ErrorFieldModel<F> {
    /// Fits the global registration with `estimator` (its cheap `fit`, refused
    /// where its `estimate` refuses), then the residual field
    /// `e(xᵢ) = yᵢ − T xᵢ` over the pairs with positive weight with `fitter`
    /// ([`GpConfig`] or [`RbfConfig`]).
    ///
    /// # Errors
    /// The estimator's errors (as [`FusionError::Registration`]) and the
    /// regressor's.
    ///
    /// ```
    /// use framereg_core::{Isometry3, Mapping, Point3, PointPair, Problem};
    /// use framereg_estimators::Kabsch;
    /// use framereg_fusion::field::{ErrorFieldModel, RbfConfig};
    /// let pairs: Vec<PointPair> = (0..27)
    ///     .map(|i| {
    ///         let p = Point3::new((i % 3) as f64 * 100.0, ((i / 3) % 3) as f64 * 100.0, (i / 9) as f64 * 100.0);
    ///         PointPair::new(p, Isometry3::translation(5.0, 0.0, 0.0) * p)
    ///     })
    ///     .collect();
    /// let model = ErrorFieldModel::fit(&Problem::new(&pairs), &Kabsch::new(), &RbfConfig::new())?;
    /// // Exactly rigid data leave nothing for the field.
    /// assert!(model.global_rms < 1e-9);
    /// assert!((model.map_point(&Point3::new(50.0, 50.0, 50.0)).x - 55.0).abs() < 1e-6);
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn fit<C>(
        problem: &Problem<'_>,
        estimator: &dyn Estimator,
        fitter: &C,
    ) -> Result<Self, FusionError>
    where
        C: FieldFitter<Field = F>,
    {
        // The cheap path: the fit and estimate's refusals, not its diagnostics,
        // whose warnings the model does not keep.
        let fitted = checked_fit(estimator, problem, Checks::Refusals)?;
        let global = Sample::new(fitted.target_from_source).with_scale(fitted.scale);
        let (mut inputs, mut residuals) = (
            Vec::with_capacity(problem.len()),
            Vec::with_capacity(problem.len()),
        );
        for (i, pair) in problem.pairs().iter().enumerate() {
            if problem.weight(i) > 0.0 {
                inputs.push(pair.source);
                residuals.push(pair.target - apply(&global, &pair.source));
            }
        }
        let field = fitter.fit_field(&inputs, &residuals)?;
        Ok(Self {
            method: estimator.name().to_string(),
            global,
            global_rms: fitted.rms,
            field,
        })
    }

    /// A model from a global registration and a fitted field.
    ///
    /// ```
    /// use framereg_core::{Isometry3, Mapping, Point3, Vector3};
    /// use framereg_fusion::average::Sample;
    /// use framereg_fusion::field::{ErrorFieldModel, VectorField};
    /// struct Shift;
    /// impl VectorField for Shift {
    ///     fn value(&self, _: &Point3) -> Vector3 { Vector3::new(0.0, 0.0, 1.0) }
    /// }
    /// let model = ErrorFieldModel::from_parts("hand-made", Sample::new(Isometry3::identity()), Shift);
    /// assert_eq!(model.map_point(&Point3::origin()), Point3::new(0.0, 0.0, 1.0));
    /// ```
    pub fn from_parts(method: impl Into<String>, global: Sample, field: F) -> Self {
        Self {
            method: method.into(),
            global,
            global_rms: f64::NAN,
            field,
        }
    }

    /// The learned correction `ê(x)` at a source point (target frame).
    pub fn correction(&self, point_in_source: &Point3) -> Vector3 {
        self.field.value(point_in_source)
    }

    /// The global registration alone, `T x`.
    pub fn map_point_global(&self, point_in_source: &Point3) -> Point3 {
        apply(&self.global, point_in_source)
    }

    /// Maps many points in parallel (rayon).
    pub fn map_points(&self, points_in_source: &[Point3]) -> Vec<Point3> {
        points_in_source
            .par_iter()
            .map(|p| self.map_point(p))
            .collect()
    }
}

impl ErrorFieldModel<GaussianProcess> {
    /// The mapped point and the Gaussian process's latent predictive variance of its
    /// correction (per axis; the caller's length unit squared). The global
    /// registration's own uncertainty is not included.
    pub fn map_point_with_variance(&self, point_in_source: &Point3) -> (Point3, f64) {
        let (correction, variance) = self.field.predict_with_variance(point_in_source);
        (apply(&self.global, point_in_source) + correction, variance)
    }
}

impl<F: VectorField> Mapping for ErrorFieldModel<F> {
    fn map_point(&self, point_in_source: &Point3) -> Point3 {
        apply(&self.global, point_in_source) + self.field.value(point_in_source)
    }

    /// The position corrected by the field; the orientation by the global rotation.
    fn map_pose(&self, pose_in_source: &Isometry3) -> Isometry3 {
        let position = self.map_point(&Point3::from(pose_in_source.translation.vector));
        Isometry3::from_parts(
            Translation3::from(position.coords),
            self.global.target_from_source.rotation * pose_in_source.rotation,
        )
    }

    /// Solves `T x + ê(x) = y` by the fixed-point iteration
    /// `x ← T⁻¹(y − ê(x))` from `T⁻¹ y` (a contraction while the field changes by
    /// less than the distance moved, as registration errors do); `None` when it
    /// does not converge to 10⁻¹² of the point's size.
    fn inverse_map_point(&self, point_in_target: &Point3) -> Option<Point3> {
        let size = point_in_target
            .coords
            .norm()
            .max(self.global.target_from_source.translation.vector.norm())
            .max(1.0);
        let mut x = unapply(&self.global, point_in_target)?;
        for _ in 0..INVERSE_ITERATIONS {
            let next = unapply(&self.global, &(point_in_target - self.field.value(&x)))?;
            let step = (next - x).norm();
            x = next;
            if step <= 1e-12 * size {
                return Some(x);
            }
        }
        None
    }

    fn inverse_map_pose(&self, pose_in_target: &Isometry3) -> Option<Isometry3> {
        let position = self.inverse_map_point(&Point3::from(pose_in_target.translation.vector))?;
        Some(Isometry3::from_parts(
            Translation3::from(position.coords),
            self.global.target_from_source.rotation.inverse() * pose_in_target.rotation,
        ))
    }
}

fn apply(global: &Sample, x: &Point3) -> Point3 {
    global.target_from_source.rotation * (x * global.scale)
        + global.target_from_source.translation.vector
}

fn unapply(global: &Sample, y: &Point3) -> Option<Point3> {
    (global.scale.is_finite() && global.scale > 0.0).then(|| {
        Point3::from(global.target_from_source.inverse_transform_point(y).coords / global.scale)
    })
}

/// Checks training data: equal lengths, at least `minimum` points, all finite.
pub(crate) fn check_training_data(
    inputs: &[Point3],
    values: &[Vector3],
    minimum: usize,
    what: &str,
) -> Result<(), FusionError> {
    if inputs.len() != values.len() {
        return Err(FusionError::invalid_parameter(
            "values",
            format!("{} inputs but {} values", inputs.len(), values.len()),
        ));
    }
    if inputs.len() < minimum {
        return Err(FusionError::TooFewPoints {
            what: what.into(),
            required: minimum,
            got: inputs.len(),
        });
    }
    if let Some(index) = inputs.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(FusionError::non_finite("input point", index));
    }
    if let Some(index) = values.iter().position(|v| !v.iter().all(|c| c.is_finite())) {
        return Err(FusionError::non_finite("value", index));
    }
    Ok(())
}
