//! Scenarios beyond the paper, built on the same cell (the same robots,
//! budgets and acquisition models as [`crate::paper`], drawn from the seed):
//!
//! - [`many_points`] (`many-points`): besides the paper's cases, a `seat_grid`
//!   case per robot of up to 25 seats spread over the work volume (a 5 × 5
//!   grid, 250 mm apart, x 100–1100 mm, y −500–500 mm, z 10 mm; seats out of
//!   either arm's reach dropped), for least squares and local registrations.
//!   The robot finds them the way the paper's verification seats are found:
//!   commanded near each seat and inserted under force control along its
//!   axis, so they carry the docking's clearance and seating errors but not
//!   the operator's push of the hand-guided cases
//!   ([`crate::acquisition::docking::SeatDocking::push_bias_mm`]).
//! - [`outliers`] (`outliers`): `many-points` with two gross errors in each
//!   robot's `seat_grid` case: the third seat docked in the next seat's hole
//!   (the robot point is 250 mm from where its label says; label suffix
//!   `_misdocked`) and a pendant typo in the last seat but one (the first two
//!   digits of the robot point's x swapped when copied off the pendant, at its
//!   0.01 mm; label suffix `_typo`).
//! - [`dense_grid`] (`dense-grid`): the paper's cases, and instead of the 32
//!   random sites a grid of sites 100 mm apart at z = 100 mm, tool down, every
//!   one both arms reach with the paper's margin.

use framereg_core::Point3;

use crate::cell::SimulatedRobot;
use crate::error::SimError;
use crate::paper::{PaperCell, SEAT_HEIGHT_MM, reachable_with_margin, rng};
use crate::scenario::{LabelledPair, RegistrationCase, Scenario};

/// Draw stream of the extra seats, per robot (added to the robot's index).
const GRID_STREAM: u64 = 30;
/// Spacing of the seat grid, mm.
const SEAT_GRID_STEP_MM: f64 = 250.0;
/// Spacing of the dense site grid, mm.
const SITE_GRID_STEP_MM: f64 = 100.0;
/// Height of the dense site grid, mm.
const SITE_GRID_HEIGHT_MM: f64 = 100.0;

fn seat_grid(robots: &[SimulatedRobot]) -> Vec<Point3> {
    let mut seats = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            let seat = Point3::new(
                100.0 + SEAT_GRID_STEP_MM * i as f64,
                -500.0 + SEAT_GRID_STEP_MM * j as f64,
                SEAT_HEIGHT_MM,
            );
            let reachable = robots
                .iter()
                .all(|r| r.guide_to(&r.natural_tool_down_at(&seat)).is_ok());
            if reachable {
                seats.push(seat);
            }
        }
    }
    seats
}

fn add_seat_grid(cell: &PaperCell, scenario: &mut Scenario) -> Result<(), SimError> {
    let seats = seat_grid(&cell.robots);
    for (k, robot) in cell.robots.iter().enumerate() {
        let mut draws = rng(cell.seed, GRID_STREAM + k as u64);
        let mut pairs = Vec::with_capacity(seats.len());
        for (i, seat) in seats.iter().enumerate() {
            // Inserted under force control along the seat's axis: no push.
            let docked =
                robot.dock(&robot.natural_tool_down_at(seat), &cell.docking, &mut draws)?;
            pairs.push(LabelledPair {
                label: format!("grid_{}", i + 1),
                source: Point3::from(docked.reported_in_robot.translation.vector),
                target: *seat,
            });
        }
        scenario.cases.push(RegistrationCase {
            robot: robot.id.clone(),
            case: "seat_grid".to_string(),
            acquisition: "force_controlled_seat".to_string(),
            pairs,
        });
    }
    Ok(())
}

/// The `many-points` scenario (see the module docs).
///
/// ```
/// let scenario = framereg_sim::variants::many_points(1)?;
/// assert!(scenario.case("r1", "seat_grid").unwrap().pairs.len() >= 12);
/// # Ok::<(), framereg_sim::SimError>(())
/// ```
///
/// # Errors
/// As [`crate::paper::scenario`].
pub fn many_points(seed: u64) -> Result<Scenario, SimError> {
    let cell = PaperCell::build(seed)?;
    let mut scenario = cell.scenario()?;
    add_seat_grid(&cell, &mut scenario)?;
    scenario.name = "many-points".to_string();
    scenario.description = format!(
        "{} Plus a seat_grid case per robot: seats 250 mm apart over the work volume, inserted under force control.",
        scenario.description
    );
    Ok(scenario)
}

/// Swaps the first two digits of the integer part of `value` (`512.34` →
/// `152.34`): a transposition typed on the pendant.
fn transpose_digits(value: f64) -> f64 {
    let text = format!("{:.2}", value.abs());
    let mut chars: Vec<char> = text.chars().collect();
    let integer_digits = chars.iter().take_while(|c| c.is_ascii_digit()).count();
    if integer_digits >= 2 && chars[0] != chars[1] {
        chars.swap(0, 1);
    } else if let Some(first) = chars.first_mut() {
        // A one-digit or repeated number: the typo doubles the first digit.
        *first = if *first == '9' {
            '1'
        } else {
            char::from(*first as u8 + 1)
        };
    }
    let swapped: f64 = chars
        .iter()
        .collect::<String>()
        .parse()
        .unwrap_or(value.abs() + 100.0);
    swapped.copysign(value)
}

/// The `outliers` scenario (see the module docs).
///
/// ```
/// let scenario = framereg_sim::variants::outliers(1)?;
/// let grid = scenario.case("r2", "seat_grid").unwrap();
/// assert_eq!(grid.pairs.iter().filter(|p| p.label.ends_with("_misdocked")).count(), 1);
/// assert_eq!(grid.pairs.iter().filter(|p| p.label.ends_with("_typo")).count(), 1);
/// # Ok::<(), framereg_sim::SimError>(())
/// ```
///
/// # Errors
/// As [`crate::paper::scenario`].
pub fn outliers(seed: u64) -> Result<Scenario, SimError> {
    let cell = PaperCell::build(seed)?;
    let mut scenario = cell.scenario()?;
    add_seat_grid(&cell, &mut scenario)?;
    for grid in scenario.cases.iter_mut().filter(|c| c.case == "seat_grid") {
        let n = grid.pairs.len();
        if n < 4 {
            continue;
        }
        // Fixed, documented positions: the third seat is mis-docked into the
        // next seat's hole, the last but one gets the typo.
        let (misdocked, typo) = (2, n - 2);
        let neighbour = grid.pairs[misdocked + 1].source;
        grid.pairs[misdocked].source = neighbour;
        grid.pairs[misdocked].label.push_str("_misdocked");
        let source = &mut grid.pairs[typo].source;
        source.x = transpose_digits(source.x);
        grid.pairs[typo].label.push_str("_typo");
    }
    scenario.name = "outliers".to_string();
    scenario.description = format!(
        "{} Plus a seat_grid case per robot with one mis-docked seat and one pendant typo \
         (label suffixes _misdocked and _typo).",
        scenario.description
    );
    Ok(scenario)
}

/// The `dense-grid` scenario (see the module docs).
///
/// ```
/// let scenario = framereg_sim::variants::dense_grid(1)?;
/// assert!(scenario.sites_of("r1").count() > 32);
/// # Ok::<(), framereg_sim::SimError>(())
/// ```
///
/// # Errors
/// As [`crate::paper::scenario`].
pub fn dense_grid(seed: u64) -> Result<Scenario, SimError> {
    let mut cell = PaperCell::build(seed)?;
    let mut targets = Vec::new();
    for i in 0..=13 {
        for j in 0..=12 {
            let point = Point3::new(
                SITE_GRID_STEP_MM * i as f64,
                -600.0 + SITE_GRID_STEP_MM * j as f64,
                SITE_GRID_HEIGHT_MM,
            );
            let target = crate::cell::tool_down_at(&point);
            if reachable_with_margin(&cell.robots, &target) {
                targets.push(target);
            }
        }
    }
    cell.site_targets = targets;
    let mut scenario = cell.scenario()?;
    scenario.name = "dense-grid".to_string();
    scenario.description = format!(
        "{} The sites replaced by a grid 100 mm apart at z = 100 mm, tool down.",
        scenario
            .description
            .replace("32 evaluation sites", "evaluation sites")
    );
    Ok(scenario)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typos_transpose_the_leading_digits() {
        assert_eq!(transpose_digits(512.34), 152.34);
        assert_eq!(transpose_digits(-512.34), -152.34);
        assert_eq!(transpose_digits(7.5), 8.5);
        assert_eq!(transpose_digits(-337.0), -437.0);
    }
}
