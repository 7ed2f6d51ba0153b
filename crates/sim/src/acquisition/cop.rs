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
//! - **Plate placement** ([`CopPlate::placement_std_mm`],
//!   [`CopPlate::placement_std_deg`]): the plate is bolted where the cell's
//!   drawing puts it, within its mounting tolerance; the as-built sensor frame
//!   is off its nominal pose by a normal shift per horizontal axis and a
//!   normal turn about its normal, drawn once per plate, while the points are
//!   reported through the nominal pose. Every press shares it, so it moves the
//!   CoP registration rigidly, independently of the seats' errors.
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
    /// Standard deviation of the plate's placement per horizontal axis, mm
    /// (0 in files written before it existed).
    #[serde(default)]
    pub placement_std_mm: f64,
    /// Standard deviation of the plate's turn about its normal, degrees.
    #[serde(default)]
    pub placement_std_deg: f64,
}

/// One plate as built: its true thickness.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BuiltPlate {
    /// The model.
    pub plate: CopPlate,
    /// The true thickness, mm.
    pub true_thickness_mm: f64,
    /// Where the sensor really is in the world (the nominal
    /// [`CopPlate::world_from_sensor`] moved by the placement error).
    pub true_world_from_sensor: Isometry3,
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
    /// A plate model placed exactly, checked (thickness and force `> 0`, the
    /// rest `>= 0`); add a placement tolerance with
    /// [`with_placement`](Self::with_placement).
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
            placement_std_mm: 0.0,
            placement_std_deg: 0.0,
        })
    }

    /// The same plate with a placement tolerance (both `>= 0`): `std_mm` per
    /// horizontal axis, `std_deg` about the plate's normal.
    ///
    /// ```
    /// use framereg_core::Isometry3;
    /// use framereg_sim::acquisition::cop::CopPlate;
    /// let plate = CopPlate::new(Isometry3::identity(), 12.0, 0.05, 20.0, 0.05, 4.0)?
    ///     .with_placement(0.5, 0.1)?;
    /// assert_eq!(plate.placement_std_deg, 0.1);
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    ///
    /// # Errors
    /// A negative or non-finite tolerance.
    pub fn with_placement(self, std_mm: f64, std_deg: f64) -> Result<Self, SimError> {
        Ok(Self {
            placement_std_mm: require_non_negative("placement_std_mm", std_mm)?,
            placement_std_deg: require_non_negative("placement_std_deg", std_deg)?,
            ..self
        })
    }

    /// Draws the plate's true thickness, then its placement.
    pub fn build<R: Rng + ?Sized>(&self, rng: &mut R) -> BuiltPlate {
        let true_thickness_mm = self.thickness_mm + normal(rng, self.thickness_std_mm);
        let mut true_world_from_sensor = self.world_from_sensor;
        if self.placement_std_mm > 0.0 || self.placement_std_deg > 0.0 {
            let shift = Vector3::new(
                normal(rng, self.placement_std_mm),
                normal(rng, self.placement_std_mm),
                0.0,
            );
            let turn = normal(rng, self.placement_std_deg).to_radians();
            // The error in the sensor's own frame: shifted in its plane and
            // turned about its normal.
            true_world_from_sensor =
                self.world_from_sensor * Isometry3::new(shift, Vector3::z() * turn);
        }
        BuiltPlate {
            plate: *self,
            true_thickness_mm,
            true_world_from_sensor,
        }
    }
}

impl BuiltPlate {
    /// The true contact point in the world for a press at `(x, y)` on the
    /// plate (sensor frame, mm).
    pub fn contact_in_world(&self, x: f64, y: f64) -> Point3 {
        self.true_world_from_sensor * Point3::new(x, y, self.true_thickness_mm)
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
            true_point_in_world: self.true_world_from_sensor * contact,
            // Reported through the plate's nominal placement.
            measured_point_in_world: plate.world_from_sensor * cop.point,
        })
    }
}
