//! [`Wrench`]: a force and a moment measured by a 6-axis force/torque sensor,
//! and [`WrenchSample`]s read from a `t,fx,fy,fz,mx,my,mz` log.
//!
//! ## Units
//! Forces in newtons (N). Moments in newton × *your length unit*: N·mm when
//! your points are in millimetres. A sensor that reports N·m gives points in
//! metres; to get millimetres multiply its moments by 1000 first
//! ([`Wrench::scale_moment`]). The plane offset and every length that comes
//! out are in the same length unit.
//!
//! ## 6-vector order
//! Where a wrench is a 6-vector (the noise covariance of
//! [`SensorNoise`](crate::noise::SensorNoise), the Jacobian of
//! [`Cop`](crate::cop::Cop)) it is ordered `[moment M, force F]`:
//! `[mx, my, mz, fx, fy, fz]`. This is the dual of framereg's tangent order
//! `[rotation ω, translation ν]` (the moment pairs with the rotation, the force
//! with the translation), as in Featherstone's spatial forces. Files keep the
//! sensor's own order, force first.

use serde::{Deserialize, Serialize};

use framereg_core::{Isometry3, Point3, Vector3};
use nalgebra::Vector6;

use crate::error::{ParseError, ParseErrorKind};
use crate::table::{self, Separator, Spec};

/// A force and the moment it exerts about the sensor origin, both in sensor
/// axes.
///
/// A force `F` applied at the point `p` (sensor frame) gives the moment
/// `M = p × F` about the origin; that is what a sensor measures, plus noise and
/// any free moment (torsional friction at the contact).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wrench {
    /// Force, newtons, in sensor axes.
    pub force: Vector3,
    /// Moment about the sensor origin, newton × length unit (N·mm for points in
    /// mm), in sensor axes.
    pub moment: Vector3,
}

impl Wrench {
    /// A wrench from its force and its moment about the sensor origin.
    ///
    /// ```
    /// use framereg_acquire::wrench::Wrench;
    /// use framereg_core::Vector3;
    /// let w = Wrench::new(Vector3::new(0.0, 0.0, -20.0), Vector3::new(800.0, 600.0, 0.0));
    /// assert_eq!(w.force.z, -20.0);
    /// ```
    pub fn new(force: Vector3, moment: Vector3) -> Self {
        Self { force, moment }
    }

    /// A wrench from the six numbers in the order sensors and files write them:
    /// `[fx, fy, fz, mx, my, mz]`.
    ///
    /// ```
    /// use framereg_acquire::wrench::Wrench;
    /// let w = Wrench::from_components([0.0, 0.0, -20.0, 800.0, 600.0, 0.0]);
    /// assert_eq!(w.moment.y, 600.0);
    /// ```
    pub fn from_components(values: [f64; 6]) -> Self {
        let [fx, fy, fz, mx, my, mz] = values;
        Self::new(Vector3::new(fx, fy, fz), Vector3::new(mx, my, mz))
    }

    /// The wrench about the origin of a force `force` applied at `point`:
    /// `M = p × F` (both in sensor axes).
    ///
    /// A worked example with the numbers of the crate docs: a 20 N press
    /// straight down (`F = (0, 0, −20)` N) at `p = (30, −40, 10)` mm gives
    /// `M = p × F = (py·Fz − pz·Fy, pz·Fx − px·Fz, px·Fy − py·Fx)
    /// = (800, 600, 0)` N·mm.
    ///
    /// ```
    /// use framereg_acquire::wrench::Wrench;
    /// use framereg_core::{Point3, Vector3};
    /// let w = Wrench::from_point_force(&Point3::new(30.0, -40.0, 10.0), Vector3::new(0.0, 0.0, -20.0));
    /// assert_eq!(w.moment, Vector3::new(800.0, 600.0, 0.0));
    /// ```
    pub fn from_point_force(point: &Point3, force: Vector3) -> Self {
        Self::new(force, point.coords.cross(&force))
    }

    /// The wrench plus a free moment (a pure couple, e.g. torsional friction
    /// at the contact), which moves no line of action.
    ///
    /// ```
    /// use framereg_acquire::wrench::Wrench;
    /// use framereg_core::Vector3;
    /// let w = Wrench::from_components([0.0, 0.0, -20.0, 0.0, 0.0, 0.0])
    ///     .with_free_moment(Vector3::new(0.0, 0.0, 5.0));
    /// assert_eq!(w.moment.z, 5.0);
    /// ```
    #[must_use]
    pub fn with_free_moment(self, couple: Vector3) -> Self {
        Self::new(self.force, self.moment + couple)
    }

    /// The same wrench with its moment multiplied by `factor`: a change of the
    /// moment's length unit (`1000.0` turns N·m into N·mm).
    ///
    /// ```
    /// use framereg_acquire::wrench::Wrench;
    /// let w = Wrench::from_components([0.0, 0.0, -20.0, 0.8, 0.6, 0.0]).scale_moment(1000.0);
    /// assert_eq!(w.moment.x, 800.0);
    /// ```
    #[must_use]
    pub fn scale_moment(self, factor: f64) -> Self {
        Self::new(self.force, self.moment * factor)
    }

    /// The same physical wrench seen from frame `b`, given `b_from_a` where
    /// `self` is in frame `a`: `F_b = R F_a` and, about `b`'s origin,
    /// `M_b = R M_a + t × F_b`.
    ///
    /// ```
    /// use framereg_acquire::wrench::Wrench;
    /// use framereg_core::{Isometry3, Point3, Vector3};
    /// let p = Point3::new(30.0, -40.0, 10.0);
    /// let w = Wrench::from_point_force(&p, Vector3::new(1.0, 2.0, -20.0));
    /// let b_from_a = Isometry3::new(Vector3::new(5.0, 6.0, 7.0), Vector3::new(0.1, 0.2, 0.3));
    /// let expected = Wrench::from_point_force(&(b_from_a * p), b_from_a * w.force);
    /// assert!((w.transformed(&b_from_a).moment - expected.moment).norm() < 1e-9);
    /// ```
    pub fn transformed(&self, b_from_a: &Isometry3) -> Wrench {
        let force = b_from_a.rotation * self.force;
        let moment = b_from_a.rotation * self.moment + b_from_a.translation.vector.cross(&force);
        Wrench::new(force, moment)
    }

    /// The wrench as a 6-vector `[mx, my, mz, fx, fy, fz]` (moment first; see
    /// the module docs).
    ///
    /// ```
    /// use framereg_acquire::wrench::Wrench;
    /// let v = Wrench::from_components([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).to_vector();
    /// assert_eq!(v.as_slice(), &[4.0, 5.0, 6.0, 1.0, 2.0, 3.0]);
    /// ```
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.moment.x,
            self.moment.y,
            self.moment.z,
            self.force.x,
            self.force.y,
            self.force.z,
        )
    }

    /// The wrench of a 6-vector `[mx, my, mz, fx, fy, fz]`.
    ///
    /// ```
    /// use framereg_acquire::wrench::Wrench;
    /// use nalgebra::Vector6;
    /// let w = Wrench::from_vector(&Vector6::new(4.0, 5.0, 6.0, 1.0, 2.0, 3.0));
    /// assert_eq!(w, Wrench::from_components([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]));
    /// ```
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self::new(
            Vector3::new(v[3], v[4], v[5]),
            Vector3::new(v[0], v[1], v[2]),
        )
    }

    /// Whether all six numbers are finite.
    pub fn is_finite(&self) -> bool {
        self.force
            .iter()
            .chain(self.moment.iter())
            .all(|c| c.is_finite())
    }
}

/// One time-stamped reading of a force/torque sensor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WrenchSample {
    /// Time, seconds (any origin; only differences are used).
    pub time: f64,
    /// The reading.
    pub wrench: Wrench,
}

impl WrenchSample {
    /// A sample from its time and reading.
    ///
    /// ```
    /// use framereg_acquire::wrench::{Wrench, WrenchSample};
    /// let w = Wrench::from_components([0.0, 0.0, -20.0, 800.0, 600.0, 0.0]);
    /// let s = WrenchSample::new(0.001, w);
    /// assert_eq!(s.time, 0.001);
    /// ```
    pub fn new(time: f64, wrench: Wrench) -> Self {
        Self { time, wrench }
    }
}

/// The columns of a wrench log, in order.
pub const WRENCH_COLUMNS: [&str; 7] = ["t", "fx", "fy", "fz", "mx", "my", "mz"];

/// Reads a wrench log: one sample a line, `t,fx,fy,fz,mx,my,mz` (seconds,
/// newtons, newton × length unit), comma separated, with an optional header
/// line, `#` comments and blank lines. A header that names all seven columns
/// (any case, any order) selects them by name; one that names none of them is
/// taken as a label; one that names only some is an error listing the seven. Several contacts may follow each other in one log, separated by
/// lift-off ([`CopEstimator`](crate::contact::CopEstimator) finds them).
///
/// # Errors
///
/// A [`ParseError`] with the line and column: a wrong field count, a field that
/// is not a finite number, a time that does not increase
/// ([`ParseErrorKind::TimeNotIncreasing`]), or no data at all.
///
/// ```
/// use framereg_acquire::wrench::parse_wrench_csv;
/// let log = "t,fx,fy,fz,mx,my,mz\n0.000,0,0,-20,800,600,0\n0.001,0,0,-20,801,600,0\n";
/// let samples = parse_wrench_csv(log)?;
/// assert_eq!(samples.len(), 2);
/// assert_eq!(samples[1].wrench.moment.x, 801.0);
///
/// let err = parse_wrench_csv("0.0,0,0,-20,800,600,0\n0.0,0,0,-20,800,600,0\n").unwrap_err();
/// assert_eq!((err.line, err.column), (Some(2), Some(1)));
/// # Ok::<(), framereg_acquire::ParseError>(())
/// ```
pub fn parse_wrench_csv(text: &str) -> Result<Vec<WrenchSample>, ParseError> {
    let spec = Spec {
        names: &WRENCH_COLUMNS,
        aliases: &[],
        allow_id: false,
        allow_header: true,
        separator: Separator::Comma,
    };
    let records = table::read(text, &spec)?;
    let mut samples: Vec<WrenchSample> = Vec::with_capacity(records.len());
    for record in &records {
        let v = &record.values;
        let time = v[0];
        if let Some(previous) = samples.last()
            && time <= previous.time
        {
            return Err(ParseError::at_field(
                record.line,
                record.columns[0],
                "t",
                ParseErrorKind::TimeNotIncreasing {
                    previous: previous.time,
                    time,
                },
            ));
        }
        samples.push(WrenchSample::new(
            time,
            Wrench::from_components([v[1], v[2], v[3], v[4], v[5], v[6]]),
        ));
    }
    Ok(samples)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cross_product_convention() {
        let w = Wrench::from_point_force(&Point3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0));
        assert_eq!(w.moment, Vector3::new(0.0, 0.0, 1.0));
    }

    #[test]
    fn vector_round_trip() {
        let w = Wrench::from_components([1.0, -2.0, 3.0, -4.0, 5.0, -6.0]);
        assert_eq!(Wrench::from_vector(&w.to_vector()), w);
        assert!(w.is_finite());
        assert!(!Wrench::from_components([f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]).is_finite());
    }

    #[test]
    fn transform_composes() {
        let a_from_b = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.3, -0.2, 0.1));
        let b_from_c = Isometry3::new(Vector3::new(-4.0, 0.5, 2.0), Vector3::new(-0.1, 0.4, 0.2));
        let w = Wrench::from_components([1.0, -2.0, 3.0, -4.0, 5.0, -6.0]);
        let two_steps = w.transformed(&b_from_c).transformed(&a_from_b);
        let one_step = w.transformed(&(a_from_b * b_from_c));
        assert!((two_steps.to_vector() - one_step.to_vector()).norm() < 1e-12);
    }

    #[test]
    fn header_by_name_reorders_columns() {
        let s = parse_wrench_csv("FX,FY,FZ,MX,MY,MZ,T\n1,2,3,4,5,6,0.5\n").unwrap();
        assert_eq!(s[0].time, 0.5);
        assert_eq!(
            s[0].wrench,
            Wrench::from_components([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
        );
    }

    #[test]
    fn malformed_logs() {
        let err = parse_wrench_csv("t,fx,fy,fz,mx,my,mz\n0,0,0,-20,8,6\n").unwrap_err();
        assert_eq!((err.line, err.column), (Some(2), Some(7)));
        assert_eq!(err.column_name.as_deref(), Some("mz"));
        let err = parse_wrench_csv("0,0,0,-20,8,6,0\n1,0,0,-2O,8,6,0\n").unwrap_err();
        assert_eq!((err.line, err.column), (Some(2), Some(4)));
        assert_eq!(err.column_name.as_deref(), Some("fz"));
        let err = parse_wrench_csv("1,0,0,-20,8,6,0\n0.5,0,0,-20,8,6,0\n").unwrap_err();
        assert!(matches!(
            err.kind,
            ParseErrorKind::TimeNotIncreasing {
                previous: 1.0,
                time: 0.5
            }
        ));
        assert_eq!(
            parse_wrench_csv("t,fx,fy,fz,mx,my,mz\n").unwrap_err().kind,
            ParseErrorKind::Empty
        );
    }
}
