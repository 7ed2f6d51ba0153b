//! [`PointPair`]: one physical point measured in two frames.

use serde::{Deserialize, Serialize};

use crate::error::{Frame, RegistrationError};
use crate::math::Point3;

/// One physical point seen in two frames: `source` (the paper's robot frame R) and
/// `target` (the world frame N). A registration finds `target_from_source` with
/// `target ≈ target_from_source * source`.
///
/// The layout is fixed (`repr(C)`): six `f64`, the source's x, y, z then the
/// target's, 48 bytes, so that a slice of pairs is one contiguous run of
/// coordinates that the moment loops read with plain vector loads.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[repr(C)]
pub struct PointPair {
    /// The point in the source frame (e.g. `point_in_robot`).
    pub source: Point3,
    /// The same point in the target frame (e.g. `point_in_world`).
    pub target: Point3,
}

impl PointPair {
    /// A pair from its two measurements.
    ///
    /// ```
    /// use framereg_core::{Point3, PointPair};
    /// let pair = PointPair::new(Point3::new(1.0, 2.0, 3.0), Point3::new(11.0, 2.0, 3.0));
    /// assert_eq!(pair.target.x - pair.source.x, 10.0);
    /// ```
    pub fn new(source: Point3, target: Point3) -> Self {
        Self { source, target }
    }

    /// A pair from two coordinate triples, `[x, y, z]` in each frame.
    ///
    /// ```
    /// use framereg_core::PointPair;
    /// let pair = PointPair::from_arrays([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    /// assert_eq!(pair.target.x, 1.0);
    /// ```
    pub fn from_arrays(source: [f64; 3], target: [f64; 3]) -> Self {
        Self::new(Point3::from(source), Point3::from(target))
    }

    /// Pairs the i-th source point with the i-th target point.
    ///
    /// # Errors
    /// [`RegistrationError::LengthMismatch`] when the two lists differ in length.
    ///
    /// ```
    /// use framereg_core::{Point3, PointPair};
    /// let source = [Point3::origin(), Point3::new(1.0, 0.0, 0.0)];
    /// let target = [Point3::new(5.0, 0.0, 0.0)];
    /// assert!(PointPair::zip(&source, &target).is_err());
    /// ```
    pub fn zip(source: &[Point3], target: &[Point3]) -> Result<Vec<PointPair>, RegistrationError> {
        if source.len() != target.len() {
            return Err(RegistrationError::LengthMismatch {
                source_len: source.len(),
                target_len: target.len(),
            });
        }
        Ok(source
            .iter()
            .zip(target)
            .map(|(s, t)| PointPair::new(*s, *t))
            .collect())
    }

    /// The point in the given frame.
    pub fn point(&self, frame: Frame) -> &Point3 {
        match frame {
            Frame::Source => &self.source,
            Frame::Target => &self.target,
        }
    }

    /// Whether all six coordinates are finite.
    pub fn is_finite(&self) -> bool {
        self.source
            .iter()
            .chain(self.target.iter())
            .all(|c| c.is_finite())
    }
}
