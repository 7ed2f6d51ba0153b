//! The report's SVG figures, drawn with plotters: error against distance per
//! robot with one series per result (the paper's Figs 7–8), the error per
//! site as bars, and the error map of a slice of the work volume.

use plotters::prelude::*;

use crate::evaluation::results::{ErrorMap, StudyResults};

type Drawn = Result<String, Box<dyn std::error::Error>>;

/// Every figure of `results`: `(file name, SVG text)`. A figure that cannot be
/// drawn (nothing to plot) is left out.
pub fn all(results: &StudyResults) -> Vec<(String, String)> {
    let mut figures = Vec::new();
    for robot in results.robots() {
        let drawn = [
            (
                format!("error_vs_distance_{robot}.svg"),
                against_distance(results, &robot, Quantity::Translation),
            ),
            (
                format!("rotation_vs_distance_{robot}.svg"),
                against_distance(results, &robot, Quantity::Rotation),
            ),
            (
                format!("site_errors_{robot}.svg"),
                site_bars(results, &robot),
            ),
        ];
        figures.extend(
            drawn
                .into_iter()
                .filter_map(|(name, svg)| svg.ok().map(|svg| (name, svg))),
        );
    }
    for map in &results.error_maps {
        if let Ok(svg) = heat_map(map, &results.unit) {
            figures.push((format!("error_map_{}.svg", map.robot), svg));
        }
    }
    figures
}

#[derive(Clone, Copy)]
enum Quantity {
    Translation,
    Rotation,
}

fn colour(k: usize) -> RGBAColor {
    Palette99::pick(k).to_rgba()
}

fn against_distance(results: &StudyResults, robot: &str, quantity: Quantity) -> Drawn {
    let series: Vec<(String, Vec<(f64, f64)>)> = results
        .results
        .iter()
        .filter(|r| r.robot == robot)
        .map(|r| {
            let mut points: Vec<(f64, f64)> = r
                .sites
                .iter()
                .map(|s| match quantity {
                    Quantity::Translation => (s.distance, s.translation_error),
                    Quantity::Rotation => (s.distance, s.rotation_error_deg),
                })
                .collect();
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            (r.key(), points)
        })
        .collect();
    let all = series.iter().flat_map(|(_, p)| p.iter());
    let (x_max, y_max) = all.fold((0.0f64, 0.0f64), |(x, y), p| (x.max(p.0), y.max(p.1)));
    if x_max.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        || y_max.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
    {
        return Err("nothing to plot".into());
    }
    let (what, axis) = match quantity {
        Quantity::Translation => (
            "translation error",
            format!("translation error, {}", results.unit),
        ),
        Quantity::Rotation => ("rotation error", "rotation error, deg".to_string()),
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (960, 600)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{robot}: {what} against distance from the world origin"),
                ("sans-serif", 20),
            )
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..x_max * 1.05, 0.0..y_max * 1.1)?;
        chart
            .configure_mesh()
            .x_desc(format!("distance from the world origin, {}", results.unit))
            .y_desc(axis)
            .draw()?;
        for (k, (name, points)) in series.iter().enumerate() {
            let c = colour(k);
            chart.draw_series(LineSeries::new(points.iter().copied(), c.stroke_width(1)))?;
            chart
                .draw_series(points.iter().map(|&p| Circle::new(p, 3, c.filled())))?
                .label(name.clone())
                .legend(move |(x, y)| Circle::new((x + 8, y), 4, c.filled()));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    Ok(svg)
}

fn site_bars(results: &StudyResults, robot: &str) -> Drawn {
    let own: Vec<_> = results
        .results
        .iter()
        .filter(|r| r.robot == robot)
        .collect();
    let n_sites = own.iter().map(|r| r.sites.len()).max().unwrap_or(0);
    let y_max = own
        .iter()
        .flat_map(|r| r.sites.iter().map(|s| s.translation_error))
        .fold(0.0f64, f64::max);
    if n_sites == 0 || y_max.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return Err("nothing to plot".into());
    }
    let width = 0.8 / own.len() as f64;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1200, 600)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{robot}: translation error at each site"),
                ("sans-serif", 20),
            )
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(0.4..n_sites as f64 + 0.6, 0.0..y_max * 1.1)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n_sites.min(32))
            .x_label_formatter(&|x| format!("{:.0}", x))
            .x_desc("site")
            .y_desc(format!("translation error, {}", results.unit))
            .draw()?;
        for (k, result) in own.iter().enumerate() {
            let c = colour(k);
            chart
                .draw_series(result.sites.iter().map(|s| {
                    let left = s.site as f64 - 0.4 + k as f64 * width;
                    Rectangle::new(
                        [(left, 0.0), (left + width, s.translation_error)],
                        c.filled(),
                    )
                }))?
                .label(result.key())
                .legend(move |(x, y)| {
                    Rectangle::new([(x + 2, y - 4), (x + 12, y + 4)], c.filled())
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    Ok(svg)
}

/// Blue (low) through yellow to red (high).
fn heat(fraction: f64) -> RGBColor {
    let t = fraction.clamp(0.0, 1.0);
    let lerp = |a: f64, b: f64, u: f64| (a + (b - a) * u).round() as u8;
    if t < 0.5 {
        let u = t / 0.5;
        RGBColor(
            lerp(40.0, 250.0, u),
            lerp(70.0, 220.0, u),
            lerp(200.0, 60.0, u),
        )
    } else {
        let u = (t - 0.5) / 0.5;
        RGBColor(
            lerp(250.0, 200.0, u),
            lerp(220.0, 30.0, u),
            lerp(60.0, 30.0, u),
        )
    }
}

fn heat_map(map: &ErrorMap, unit: &str) -> Drawn {
    let values: Vec<f64> = map.errors.iter().flatten().flatten().copied().collect();
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if values.is_empty() || hi < lo || map.x.len() < 2 || map.y.len() < 2 {
        return Err("nothing to plot".into());
    }
    let (dx, dy) = (map.x[1] - map.x[0], map.y[1] - map.y[0]);
    let (x0, x1) = (map.x[0] - dx / 2.0, map.x[map.x.len() - 1] + dx / 2.0);
    let (y0, y1) = (map.y[0] - dy / 2.0, map.y[map.y.len() - 1] + dy / 2.0);
    let span = (hi - lo).max(f64::MIN_POSITIVE);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (820, 760)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!(
                    "{}: true translation error of {} at z = {:.0} {unit}; {:.2} (blue) to {:.2} (red) {unit}; blank: out of reach",
                    map.robot, map.result, map.z, lo, hi
                ),
                ("sans-serif", 15),
            )
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(format!("world x, {unit}"))
            .y_desc(format!("world y, {unit}"))
            .draw()?;
        chart.draw_series(map.errors.iter().enumerate().flat_map(|(j, row)| {
            row.iter().enumerate().filter_map(move |(i, value)| {
                value.map(|v| {
                    let (x, y) = (map.x[i], map.y[j]);
                    Rectangle::new(
                        [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                        heat((v - lo) / span).filled(),
                    )
                })
            })
        }))?;
        root.present()?;
    }
    Ok(svg)
}
