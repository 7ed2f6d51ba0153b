//! Force/torque centre of pressure on a plate.
//!
//! The robot presses its tool tip on a plate mounted on a 6-axis force/torque
//! sensor; the contact point follows from the measured wrench and the plate's
//! known surface (PAPER.md Eqs 14–15). This model makes the wrench the sensor
//! would see and hands it to framereg-acquire's solver
//! ([`framereg_acquire::cop::CopSolver`]), so the simulated points carry the
//! solver's own behaviour. Two errors enter:
//!
//! - **Sensor noise**: each component of the (averaged) reading gets a normal
//!   error, `force_std_n` on the force and `moment_std_nmm` on the moment. On a
//!   square press of force `F` the point moves by about `σ_M / F` per axis
//!   (20 N·mm at 20 N: 1 mm; workcell note §3).
//! - **Plate thickness**: the plate as built is `thickness + δ`, `δ` normal
//!   with `thickness_std_mm`, drawn once per plate ([`CopPlate::build`]), while
//!   the solver assumes the nominal surface. A square press then puts the point
//!   `δ` low (the solver's plane) but leaves x and y alone; a tilted press
//!   also shifts it along the plate by `δ · F_t / F_n`.
//!
//! Frames: the sensor frame has z along the plate's normal, its surface at
//! `z = thickness`; the plate sits in the world at `world_from_sensor`.

use serde::{Deserialize, Serialize};

use framereg_acquire::cop::CopSolver;
use framereg_acquire::plane::ContactPlane;
use framereg_acquire::wrench::Wrench;
use framereg_core::{Isometry3, Point3, Vector3};
use rand::Rng;

use crate::error::{SimError, require_non_negative, require_positive};
use crate::sampling::{normal, normal_vector};

/// The plate, its sensor, and how hard the robot presses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CopPlate {
    /// Where the sensor is in the world.
    pub world_from_sensor: Isometry3,
    /// Nominal plate thickness: the surface is at `z = thickness` in the
    /// sensor frame, mm.
    pub thickness_mm: f64,
    /// Standard deviation of the as-built thickness, mm.
    pub thickness_std_mm: f64,
    /// Press force, N (straight down onto the plate).
    pub press_force_n: f64,
    /// Force noise per component, N.
    pub force_std_n: f64,
    /// Moment noise per component, N·mm.
    pub moment_std_nmm: f64,
}

/// One plate as built: its true thickness.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BuiltPlate {
    /// The model.
    pub plate: CopPlate,
    /// The true thickness, mm.
    pub true_thickness_mm: f64,
}

/// One press: where the tool really touched and where the solver puts it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CopPress {
    /// The true contact point, world frame, mm.
    pub true_point_in_world: Point3,
    /// The solver's contact point, world frame, mm.
    pub measured_point_in_world: Point3,
}

impl CopPlate {
    /// A plate model, checked (thickness and force `> 0`, the rest `>= 0`).
    ///
    /// ```
    /// use framereg_core::Isometry3;
    /// use framereg_sim::acquisition::cop::CopPlate;
    /// let plate = CopPlate::new(Isometry3::translation(800.0, -250.0, 0.0), 12.0, 0.05, 20.0, 0.05, 20.0)?;
    /// assert_eq!(plate.thickness_mm, 12.0);
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    pub fn new(
        world_from_sensor: Isometry3,
        thickness_mm: f64,
        thickness_std_mm: f64,
        press_force_n: f64,
        force_std_n: f64,
        moment_std_nmm: f64,
    ) -> Result<Self, SimError> {
        Ok(Self {
            world_from_sensor,
            thickness_mm: require_positive("thickness_mm", thickness_mm)?,
            thickness_std_mm: require_non_negative("thickness_std_mm", thickness_std_mm)?,
            press_force_n: require_positive("press_force_n", press_force_n)?,
            force_std_n: require_non_negative("force_std_n", force_std_n)?,
            moment_std_nmm: require_non_negative("moment_std_nmm", moment_std_nmm)?,
        })
    }

    /// Draws the plate's true thickness.
    pub fn build<R: Rng + ?Sized>(&self, rng: &mut R) -> BuiltPlate {
        BuiltPlate {
            plate: *self,
            true_thickness_mm: self.thickness_mm + normal(rng, self.thickness_std_mm),
        }
    }
}

impl BuiltPlate {
    /// The true contact point in the world for a press at `(x, y)` on the
    /// plate (sensor frame, mm).
    pub fn contact_in_world(&self, x: f64, y: f64) -> Point3 {
        self.plate.world_from_sensor * Point3::new(x, y, self.true_thickness_mm)
    }

    /// One press at `(x, y)` (sensor frame, mm): the wrench of the true
    /// contact, plus sensor noise, through framereg-acquire's solver on the
    /// nominal plane.
    ///
    /// # Errors
    /// Whatever the solver refuses ([`SimError::Cop`]), e.g. a noise so large
    /// that the press no longer pushes on the plate.
    pub fn press<R: Rng + ?Sized>(
        &self,
        x: f64,
        y: f64,
        rng: &mut R,
    ) -> Result<CopPress, SimError> {
        let plate = &self.plate;
        let contact = Point3::new(x, y, self.true_thickness_mm);
        let force = Vector3::new(0.0, 0.0, -plate.press_force_n);
        let exact = Wrench::from_point_force(&contact, force);
        let noisy = Wrench::new(
            exact.force + normal_vector(rng, plate.force_std_n),
            exact.moment + normal_vector(rng, plate.moment_std_nmm),
        );
        let solver = CopSolver::new(ContactPlane::horizontal(plate.thickness_mm)?);
        let cop = solver.solve(&noisy)?;
        Ok(CopPress {
            true_point_in_world: plate.world_from_sensor * contact,
            measured_point_in_world: plate.world_from_sensor * cop.point,
        })
    }
}
