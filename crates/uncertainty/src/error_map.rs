//! [`ErrorMap`]: the predicted RMS error over a grid of the work volume, as CSV,
//! and a slice of it for a heat map.

use std::fmt::Write as _;

use framereg_core::Point3;
use rayon::prelude::*;

use crate::error::UncertaintyError;
use crate::registration_covariance::RegistrationCovariance;

/// A regular grid over a box of the source frame: `counts[a]` points from
/// `min[a]` to `max[a]` along axis `a` (one point sits at `min`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    min: Point3,
    max: Point3,
    counts: [usize; 3],
}

impl Grid {
    /// A grid over the box `[min, max]` with `counts` points per axis.
    ///
    /// # Errors
    /// [`UncertaintyError::InvalidPlacement`] (a bad request) for a zero count,
    /// more than 10⁸ points, a non-finite corner, or `max < min`.
    ///
    /// ```
    /// use framereg_core::Point3;
    /// use framereg_uncertainty::Grid;
    /// let grid = Grid::new(Point3::new(0.0, 0.0, 0.0), Point3::new(1000.0, 500.0, 0.0), [11, 6, 1])?;
    /// assert_eq!(grid.len(), 66);
    /// assert_eq!(grid.point(10, 5, 0), Point3::new(1000.0, 500.0, 0.0));
    /// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
    /// ```
    pub fn new(min: Point3, max: Point3, counts: [usize; 3]) -> Result<Self, UncertaintyError> {
        let bad = |reason: String| Err(UncertaintyError::InvalidPlacement { reason });
        if counts.contains(&0) {
            return bad(format!("grid counts {counts:?}: each must be at least 1"));
        }
        if counts.iter().map(|&c| c as f64).product::<f64>() > 1e8 {
            return bad(format!("grid counts {counts:?}: more than 10^8 points"));
        }
        if !(min.iter().chain(max.iter()).all(|c| c.is_finite())) {
            return bad("the grid's corners must be finite".to_string());
        }
        if (0..3).any(|a| max[a] < min[a]) {
            return bad(format!("the grid's max {max:?} is below its min {min:?}"));
        }
        Ok(Self { min, max, counts })
    }

    /// Points per axis.
    pub fn counts(&self) -> [usize; 3] {
        self.counts
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.counts.iter().product()
    }

    /// Whether the grid has no points (never, by construction).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The point of indices `(i, j, k)`.
    pub fn point(&self, i: usize, j: usize, k: usize) -> Point3 {
        let along = |axis: usize, index: usize| {
            if self.counts[axis] == 1 {
                self.min[axis]
            } else {
                self.min[axis]
                    + (self.max[axis] - self.min[axis]) * index as f64
                        / (self.counts[axis] - 1) as f64
            }
        };
        Point3::new(along(0, i), along(1, j), along(2, k))
    }

    /// The point of flat index `n` (x fastest, then y, then z).
    pub fn point_at(&self, n: usize) -> Point3 {
        let [nx, ny, _] = self.counts;
        self.point(n % nx, (n / nx) % ny, n / (nx * ny))
    }
}

/// The predicted RMS error at every point of a grid.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorMap {
    /// The grid.
    pub grid: Grid,
    /// RMS error per grid point, flat index order (x fastest).
    pub rms: Vec<f64>,
}

impl ErrorMap {
    /// The map of `covariance` over `grid` (in parallel).
    ///
    /// ```
    /// use framereg_core::{Isometry3, Point3, PointPair};
    /// use framereg_uncertainty::{ErrorMap, Grid, NoiseModel, RegistrationCovariance};
    /// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [300.0, 0.0, 0.0], [0.0, 300.0, 0.0]]
    ///     .map(|p| PointPair::from_arrays(p, p)).to_vec();
    /// let covariance = RegistrationCovariance::first_order(&pairs, None, &Isometry3::identity(), &NoiseModel::from_fle(0.5)?)?;
    /// let grid = Grid::new(Point3::new(0.0, 0.0, 0.0), Point3::new(1000.0, 1000.0, 0.0), [5, 5, 1])?;
    /// let map = ErrorMap::predict(&covariance, &grid);
    /// assert!(map.rms[24] > map.rms[0]); // far corner vs the triangle's corner
    /// assert!(map.to_csv().starts_with("x,y,z,rms\n"));
    /// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
    /// ```
    pub fn predict(covariance: &RegistrationCovariance, grid: &Grid) -> Self {
        let field = covariance.rms_field();
        let rms = (0..grid.len())
            .into_par_iter()
            .map(|n| field.rms(&grid.point_at(n)))
            .collect();
        Self { grid: *grid, rms }
    }

    /// `x,y,z,rms`, one line per grid point (shortest round-trip numbers).
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(self.rms.len() * 40 + 16);
        out.push_str("x,y,z,rms\n");
        for (n, rms) in self.rms.iter().enumerate() {
            let p = self.grid.point_at(n);
            // Writing to a String cannot fail.
            let _ = writeln!(out, "{},{},{},{}", p.x, p.y, p.z, rms);
        }
        out
    }

    /// The slice at z index `k`: `ny` rows of `nx` values (`None` past the end).
    pub fn slice(&self, k: usize) -> Option<Vec<Vec<f64>>> {
        let [nx, ny, nz] = self.grid.counts;
        if k >= nz {
            return None;
        }
        Some(
            (0..ny)
                .map(|j| (0..nx).map(|i| self.rms[i + nx * (j + ny * k)]).collect())
                .collect(),
        )
    }
}
