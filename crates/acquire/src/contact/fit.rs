//! The least-squares contact point of many wrenches and its covariance
//! (module docs, "Least squares over the samples" and "Frames").

use serde::{Deserialize, Serialize};

use framereg_core::{Matrix3, Point3, Vector3};
use nalgebra::{Matrix2, Vector2};

use super::CopEstimator;
use crate::cop::{PlaneFrame, PlaneJacobian, solve_in_plane};
use crate::error::AcquireError;
use crate::mounting::SensorMounting;
use crate::robust::median;
use crate::wrench::Wrench;

/// The frame a point is expressed in.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PointFrame {
    /// The force/torque sensor's frame.
    Sensor,
    /// World coordinates, through a [`SensorMounting`].
    World,
}

/// The least-squares contact point of many wrenches, with its covariance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CopFit {
    /// The contact point (length unit), in [`CopFit::frame`].
    pub point: Point3,
    /// Which frame `point` and the covariances are in.
    pub frame: PointFrame,
    /// The total covariance (length unit²): `noise + systematic`.
    pub covariance: Matrix3,
    /// The part from per-sample noise, `(Σ Wᵢ)⁻¹` (shrinks with more samples).
    pub noise_covariance: Matrix3,
    /// The part from errors common to all samples: the sensor's systematic
    /// covariance, the plate offset's uncertainty and the mounting's.
    pub systematic_covariance: Matrix3,
    /// The sample covariance of the per-sample points (length unit²), `None`
    /// for a single sample.
    pub scatter: Option<Matrix3>,
    /// `χ² / (2(N − 1))` of the per-sample points about the fit under the noise
    /// model (≈ 1 when the model is right), `None` for a single sample.
    pub reduced_chi_square: Option<f64>,
    /// Samples used.
    pub samples: usize,
    /// Mean pressing force of the samples used, newtons.
    pub mean_normal_force: f64,
    /// Median angle between force and plate of the samples used, radians.
    pub median_plate_angle: f64,
    /// Median `|M − p × F|` of the samples (a free moment such as torsional
    /// friction), newton × length unit.
    pub median_residual_moment: f64,
}

impl CopFit {
    /// The standard deviation along each axis of [`CopFit::frame`]: the square
    /// roots of the covariance's diagonal (length unit).
    pub fn std(&self) -> Vector3 {
        self.covariance.diagonal().map(|v| v.max(0.0).sqrt())
    }
}

impl CopEstimator {
    /// The least-squares point of wrenches known to come from one contact (no
    /// detection, no transient rejection).
    ///
    /// # Errors
    ///
    /// [`AcquireError::TooFewReadings`] for no wrenches; the first failure of
    /// [`CopSolver::check`](crate::cop::CopSolver::check) otherwise.
    ///
    /// ```
    /// use framereg_acquire::contact::CopEstimator;
    /// use framereg_acquire::cop::CopSolver;
    /// use framereg_acquire::noise::SensorNoise;
    /// use framereg_acquire::plane::ContactPlane;
    /// use framereg_acquire::wrench::Wrench;
    ///
    /// let solver = CopSolver::new(ContactPlane::horizontal(10.0)?);
    /// let estimator = CopEstimator::new(solver, SensorNoise::new(0.05, 2.0)?);
    /// let wrenches = [
    ///     Wrench::from_components([0.0, 0.0, -20.0, 800.0, 600.0, 0.0]),
    ///     Wrench::from_components([0.0, 0.0, -40.0, 1600.0, 1200.0, 0.0]),
    /// ];
    /// let fit = estimator.fit(&wrenches)?;
    /// assert!((fit.point.x - 30.0).abs() < 1e-12 && (fit.point.y + 40.0).abs() < 1e-12);
    /// assert_eq!(fit.samples, 2);
    /// # Ok::<(), framereg_acquire::AcquireError>(())
    /// ```
    pub fn fit(&self, wrenches: &[Wrench]) -> Result<CopFit, AcquireError> {
        if wrenches.is_empty() {
            return Err(AcquireError::TooFewReadings {
                required: 1,
                got: 0,
            });
        }
        for wrench in wrenches {
            self.solver.check(wrench)?;
        }
        Ok(self.fit_checked(wrenches))
    }

    /// The fit itself, on wrenches that passed
    /// [`CopSolver::check`](crate::cop::CopSolver::check). Runs in the plate's
    /// axes, where the plane is `z' = d`.
    pub(super) fn fit_checked(&self, wrenches: &[Wrench]) -> CopFit {
        let plane = self.solver.plane();
        let method = self.solver.method();
        let frame = PlaneFrame::of(plane);
        let d = frame.d;
        let sigma = frame.covariance_to_plane(self.noise.per_sample());
        let rotated: Vec<([f64; 3], [f64; 3])> =
            wrenches.iter().map(|w| frame.wrench_to_plane(w)).collect();
        let per_sample: Vec<(Vector2<f64>, PlaneJacobian)> = rotated
            .iter()
            .map(|(f, m)| {
                let (u, v, j) = solve_in_plane(method, d, f, m);
                (Vector2::new(u, v), j)
            })
            .collect();
        let points: Vec<Vector2<f64>> = per_sample.iter().map(|(uv, _)| *uv).collect();

        // Pass 1 linearises at each sample's own point, pass 2 at the fit
        // (the wrench of the sample's force applied at the fitted point).
        let mut weights: Vec<Matrix2<f64>> = per_sample
            .iter()
            .map(|(_, j)| invert_2x2(&sandwich(j, &sigma)))
            .collect();
        let mut uv = weighted_mean(&points, &weights);
        let jacobians: Vec<PlaneJacobian> = rotated
            .iter()
            .map(|(f, _)| {
                let p = [uv.x, uv.y, d];
                let m = [
                    p[1] * f[2] - p[2] * f[1],
                    p[2] * f[0] - p[0] * f[2],
                    p[0] * f[1] - p[1] * f[0],
                ];
                solve_in_plane(method, d, f, &m).2
            })
            .collect();
        weights = jacobians
            .iter()
            .map(|j| invert_2x2(&sandwich(j, &sigma)))
            .collect();
        uv = weighted_mean(&points, &weights);

        let information: Matrix2<f64> = weights.iter().sum();
        let noise_2d = invert_2x2(&information);
        // Common errors: the weighted mean Jacobian for the sensor's systematic
        // error, the weighted mean of F/(n·F) for the plate offset.
        let mut weighted_j = [[0.0; 6]; 2];
        let mut weighted_s = Vector2::zeros();
        for ((w, j), (f, _)) in weights.iter().zip(&jacobians).zip(&rotated) {
            for c in 0..6 {
                let column = w * Vector2::new(j[0][c], j[1][c]);
                weighted_j[0][c] += column.x;
                weighted_j[1][c] += column.y;
            }
            weighted_s += w * Vector2::new(f[0] / f[2], f[1] / f[2]);
        }
        let mut mean_j = [[0.0; 6]; 2];
        for c in 0..6 {
            let column = noise_2d * Vector2::new(weighted_j[0][c], weighted_j[1][c]);
            mean_j[0][c] = column.x;
            mean_j[1][c] = column.y;
        }
        let systematic_2d = sandwich(&mean_j, &frame.covariance_to_plane(self.noise.systematic()));
        let slide = noise_2d * weighted_s;
        let offset_direction = frame.r * Vector3::new(slide.x, slide.y, 1.0);
        let offset_var = plane.offset_std() * plane.offset_std();

        let basis = frame.r.fixed_view::<3, 2>(0, 0).into_owned();
        let to_sensor = |c: &Matrix2<f64>| -> Matrix3 { basis * c * basis.transpose() };
        let point = frame.point_from_plane(uv.x, uv.y);
        let noise_covariance = to_sensor(&noise_2d);
        let systematic_covariance = to_sensor(&systematic_2d)
            + offset_direction * offset_direction.transpose() * offset_var;

        let n = wrenches.len();
        let (scatter, reduced_chi_square) = if n >= 2 {
            let mean = points.iter().sum::<Vector2<f64>>() / n as f64;
            let mut s = Matrix2::zeros();
            let mut chi2 = 0.0;
            for (u, w) in points.iter().zip(&weights) {
                let d = u - mean;
                s += d * d.transpose();
                let r = u - uv;
                chi2 += r.dot(&(w * r));
            }
            (
                Some(to_sensor(&(s / (n - 1) as f64))),
                Some(chi2 / (2.0 * (n - 1) as f64)),
            )
        } else {
            (None, None)
        };

        let sense = self.solver.force_sense();
        let normal = Vector3::z();
        let p = [uv.x, uv.y, d];
        let mut forces = Vec::with_capacity(n);
        let mut angles = Vec::with_capacity(n);
        let mut residuals = Vec::with_capacity(n);
        for (f, m) in &rotated {
            let force = Vector3::new(f[0], f[1], f[2]);
            let pressing = sense.pressing_force(&force, &normal);
            forces.push(pressing);
            angles.push((pressing / force.norm()).clamp(0.0, 1.0).asin());
            let residual = Vector3::new(
                m[0] - (p[1] * f[2] - p[2] * f[1]),
                m[1] - (p[2] * f[0] - p[0] * f[2]),
                m[2] - (p[0] * f[1] - p[1] * f[0]),
            );
            residuals.push(residual.norm());
        }
        let mut fit = CopFit {
            point,
            frame: PointFrame::Sensor,
            covariance: noise_covariance + systematic_covariance,
            noise_covariance,
            systematic_covariance,
            scatter,
            reduced_chi_square,
            samples: n,
            mean_normal_force: forces.iter().sum::<f64>() / n as f64,
            median_plate_angle: median(&angles).unwrap_or(0.0),
            median_residual_moment: median(&residuals).unwrap_or(0.0),
        };
        if let Some(mounting) = &self.mounting {
            fit = to_world(&fit, mounting);
        }
        fit
    }
}

fn weighted_mean(points: &[Vector2<f64>], weights: &[Matrix2<f64>]) -> Vector2<f64> {
    let mut information = Matrix2::zeros();
    let mut sum = Vector2::zeros();
    for (u, w) in points.iter().zip(weights) {
        information += w;
        sum += w * u;
    }
    invert_2x2(&information) * sum
}

/// `J Σ Jᵀ` for a 2×6 `J` and a 6×6 `Σ`.
fn sandwich(j: &PlaneJacobian, sigma: &[[f64; 6]; 6]) -> Matrix2<f64> {
    let mut js = [[0.0; 6]; 2];
    for r in 0..2 {
        for c in 0..6 {
            js[r][c] = (0..6).map(|k| j[r][k] * sigma[k][c]).sum();
        }
    }
    let entry = |a: usize, b: usize| (0..6).map(|k| js[a][k] * j[b][k]).sum::<f64>();
    let off = 0.5 * (entry(0, 1) + entry(1, 0));
    Matrix2::new(entry(0, 0), off, off, entry(1, 1))
}

/// The inverse of a symmetric positive definite 2×2 matrix (every `J Σ Jᵀ` here
/// is one: `Σ` is positive definite and `J` has rank 2, its moment block being
/// `±1/F'z` on two distinct rows).
fn invert_2x2(m: &Matrix2<f64>) -> Matrix2<f64> {
    let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    Matrix2::new(m[(1, 1)], -m[(0, 1)], -m[(1, 0)], m[(0, 0)]) / det
}

fn to_world(fit: &CopFit, mounting: &SensorMounting) -> CopFit {
    let r = mounting.world_from_sensor().rotation.to_rotation_matrix();
    let rotate = |c: &Matrix3| r.matrix() * c * r.matrix().transpose();
    let extra = mounting.mounting_covariance_at(&fit.point);
    let systematic_covariance = rotate(&fit.systematic_covariance) + extra;
    let noise_covariance = rotate(&fit.noise_covariance);
    CopFit {
        point: mounting.point_to_world(&fit.point),
        frame: PointFrame::World,
        covariance: noise_covariance + systematic_covariance,
        noise_covariance,
        systematic_covariance,
        scatter: fit.scatter.as_ref().map(rotate),
        ..*fit
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::test_streams::{estimator, stream};
    use framereg_core::Isometry3;

    #[test]
    fn mounting_rotates_point_and_covariance() {
        let p = Point3::new(30.0, -40.0, 10.0);
        let samples = stream(500.0, 1.0, &[(0.2, 0.9, 20.0, p)]);
        let world_from_sensor = Isometry3::new(
            Vector3::new(500.0, 200.0, 0.0),
            Vector3::z() * std::f64::consts::FRAC_PI_2,
        );
        let e = estimator().with_mounting(SensorMounting::new(world_from_sensor));
        let in_sensor = estimator().estimate_all(&samples).unwrap()[0]
            .result
            .clone()
            .unwrap()
            .fit;
        let in_world = e.estimate_all(&samples).unwrap()[0]
            .result
            .clone()
            .unwrap()
            .fit;
        assert_eq!(in_world.frame, PointFrame::World);
        assert!((in_world.point - world_from_sensor * p).norm() < 1e-9);
        // 90° about z swaps the x and y variances.
        assert!((in_world.covariance[(0, 0)] - in_sensor.covariance[(1, 1)]).abs() < 1e-15);
        assert!((in_world.covariance[(1, 1)] - in_sensor.covariance[(0, 0)]).abs() < 1e-15);
    }

    #[test]
    fn fit_refuses_bad_wrenches() {
        let e = estimator();
        assert!(matches!(
            e.fit(&[]),
            Err(AcquireError::TooFewReadings { .. })
        ));
        let weak = Wrench::from_components([0.0, 0.0, -0.1, 0.0, 0.0, 0.0]);
        assert!(matches!(
            e.fit(&[weak]),
            Err(AcquireError::ForceTooSmall { .. })
        ));
        let one = e
            .fit(&[Wrench::from_components([
                0.0, 0.0, -20.0, 800.0, 600.0, 0.0,
            ])])
            .unwrap();
        assert!(one.scatter.is_none() && one.reduced_chi_square.is_none());
        // A single sample: the covariance is the single-wrench one.
        let cop = e
            .solver()
            .solve(&Wrench::from_components([
                0.0, 0.0, -20.0, 800.0, 600.0, 0.0,
            ]))
            .unwrap();
        assert!((one.covariance - cop.covariance(e.noise(), 0.0)).amax() < 1e-12);
    }
}
