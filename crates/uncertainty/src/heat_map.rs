//! An SVG heat map of one slice of an [`ErrorMap`] (plotters, SVG backend only).
//!
//! Each grid cell is a rectangle coloured from dark blue (the smallest RMS error
//! of the slice) through green to yellow (the largest); the caption states the
//! slice's height and the range of the colour scale. The numbers are in the CSV
//! ([`ErrorMap::to_csv`]).

use plotters::prelude::*;

use crate::error::UncertaintyError;
use crate::error_map::ErrorMap;

/// Pixels per side of the drawing area.
const SIZE: u32 = 640;

/// The margin around the cells, in pixels.
const MARGIN: i32 = 40;

/// The colour of `t` in [0, 1]: a three-stop blue–green–yellow scale.
fn colour(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let stops = [
        (68.0, 1.0, 84.0),
        (33.0, 145.0, 140.0),
        (253.0, 231.0, 37.0),
    ];
    let (a, b, f) = if t < 0.5 {
        (stops[0], stops[1], t * 2.0)
    } else {
        (stops[1], stops[2], (t - 0.5) * 2.0)
    };
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The SVG of the slice at z index `k`, with `unit` in its caption.
///
/// # Errors
/// [`UncertaintyError::InvalidPlacement`] for a slice index past the grid, or
/// when plotters fails to draw.
///
/// ```
/// use framereg_core::{Isometry3, Point3, PointPair};
/// use framereg_uncertainty::{ErrorMap, Grid, NoiseModel, RegistrationCovariance, heat_map_svg};
/// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [300.0, 0.0, 0.0], [0.0, 300.0, 0.0]]
///     .map(|p| PointPair::from_arrays(p, p)).to_vec();
/// let covariance = RegistrationCovariance::first_order(&pairs, None, &Isometry3::identity(), &NoiseModel::from_fle(0.5)?)?;
/// let grid = Grid::new(Point3::new(-500.0, -500.0, 0.0), Point3::new(1000.0, 1000.0, 0.0), [16, 16, 1])?;
/// let svg = heat_map_svg(&ErrorMap::predict(&covariance, &grid), 0, Some("mm"))?;
/// assert!(svg.starts_with("<svg") && svg.matches("<rect").count() >= 256);
/// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
/// ```
pub fn heat_map_svg(
    map: &ErrorMap,
    k: usize,
    unit: Option<&str>,
) -> Result<String, UncertaintyError> {
    let rows = map
        .slice(k)
        .ok_or_else(|| UncertaintyError::InvalidPlacement {
            reason: format!(
                "slice {k} is past the grid's {} z levels",
                map.grid.counts()[2]
            ),
        })?;
    let (low, high) = rows
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let span = if high > low { high - low } else { 1.0 };
    let [nx, ny, _] = map.grid.counts();
    let z = map.grid.point(0, 0, k).z;
    let unit = unit.unwrap_or("");
    let mut svg = String::new();
    {
        let backend = SVGBackend::with_string(&mut svg, (SIZE, SIZE));
        let area = backend.into_drawing_area();
        let fail = |e: &dyn std::fmt::Display| UncertaintyError::InvalidPlacement {
            reason: format!("drawing the heat map: {e}"),
        };
        area.fill(&WHITE).map_err(|e| fail(&e))?;
        let inner = (SIZE as i32) - 2 * MARGIN;
        let cell_w = inner as f64 / nx as f64;
        let cell_h = inner as f64 / ny as f64;
        for (j, row) in rows.iter().enumerate() {
            for (i, &value) in row.iter().enumerate() {
                let x0 = MARGIN + (i as f64 * cell_w).floor() as i32;
                let x1 = MARGIN + ((i + 1) as f64 * cell_w).ceil() as i32;
                // y grows upward in the frame, downward on the page.
                let y1 = MARGIN + inner - (j as f64 * cell_h).floor() as i32;
                let y0 = MARGIN + inner - ((j + 1) as f64 * cell_h).ceil() as i32;
                area.draw(&Rectangle::new(
                    [(x0, y0), (x1, y1)],
                    colour((value - low) / span).filled(),
                ))
                .map_err(|e| fail(&e))?;
            }
        }
        area.present().map_err(|e| fail(&e))?;
    }
    // The caption as plain SVG text (no font rasteriser is built in).
    let caption = format!(
        "<text x=\"{MARGIN}\" y=\"{}\" font-family=\"sans-serif\" font-size=\"14\">predicted RMS \
         error at z = {z}: {low:.4} {unit} (blue) to {high:.4} {unit} (yellow); x to the right, \
         y up</text>\n</svg>",
        MARGIN / 2 + 5
    );
    match svg.rfind("</svg>") {
        Some(end) => {
            svg.replace_range(end.., &caption);
            svg.push('\n');
            Ok(svg)
        }
        None => Err(UncertaintyError::InvalidPlacement {
            reason: "plotters wrote no SVG".to_string(),
        }),
    }
}
