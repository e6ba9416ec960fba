//! `tursiops plot`: SVG figures with plotters: a trajectory with its fitted circle, or the
//! yaw rate and turning radius of a sweep against the swept parameter (the paper's
//! Figs. 5-10).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::bail;
use plotters::prelude::*;

use crate::analyze::{metrics_of, read_csv};
use crate::args::PlotArgs;
use crate::case::case;
use crate::output::{check_output, write_atomic};
use crate::sweep::{Swept, list_cases, run_all};

/// A plotters error as this tool's one-line error.
pub fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow::anyhow!("drawing failed: {e:?}")
}

pub fn plot(a: PlotArgs) -> anyhow::Result<ExitCode> {
    let (svg, inputs) = match &a.trajectory {
        Some(path) => {
            check_output("--svg", &a.svg, &[path])?;
            (trajectory_svg(path)?, vec![path.clone()])
        }
        None => sweep_svg(&a)?,
    };
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    write_atomic("--svg", &a.svg, svg.as_bytes(), &inputs)?;
    eprintln!("tursiops: wrote {}", a.svg.display());
    Ok(ExitCode::SUCCESS)
}

/// The most points a plotted path keeps: a 720-pixel figure shows no more, and a
/// ten-million-row path would otherwise make an SVG of tens of megabytes.
const MAX_PLOTTED_POINTS: usize = 4000;

/// Every k-th point of the path (k chosen so that at most `max` remain), and the last.
fn thinned<'a>(x: &'a [f64], y: &'a [f64], max: usize) -> impl Iterator<Item = (f64, f64)> + 'a {
    let n = x.len().min(y.len());
    let k = n.div_ceil(max.max(2) - 1).max(1);
    (0..n)
        .filter(move |i| i % k == 0 || *i + 1 == n)
        .map(move |i| (x[i], y[i]))
}

/// The path with its fitted circle, equal axes.
pub fn trajectory_svg(path: &Path) -> anyhow::Result<String> {
    let rec = read_csv(path)?;
    let period = rec
        .meta
        .get("period_s")
        .and_then(|v| v.parse().ok())
        .unwrap_or(1.0);
    // A course recorded by `track`: its waypoints, and no circle to fit.
    let course: Option<Vec<(f64, f64)>> = rec.meta.get("waypoints").map(|w| {
        crate::values::waypoints(w)
            .map(|c| c.0.iter().map(|p| (p[0], p[1])).collect())
            .unwrap_or_default()
    });
    let (m, _, _) = metrics_of(&rec, path, Some(period), None)?;
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in rec.x.iter().zip(&rec.y) {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        y0 = y0.min(*y);
        y1 = y1.max(*y);
    }
    let circle: Vec<(f64, f64)> = if m.radius_m.is_finite() && course.is_none() {
        (0..=360)
            .map(|k| {
                let a = (k as f64).to_radians();
                (
                    m.centre_m[0] + m.radius_m * a.cos(),
                    m.centre_m[1] + m.radius_m * a.sin(),
                )
            })
            .collect()
    } else {
        Vec::new()
    };
    for (x, y) in circle.iter().chain(course.iter().flatten()) {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        y0 = y0.min(*y);
        y1 = y1.max(*y);
    }
    let span = (x1 - x0).max(y1 - y0).max(1e-3) * 1.1;
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (720, 720)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let name = path
            .file_name()
            .map(|f| f.to_string_lossy())
            .unwrap_or_default();
        let title = if let Some(c) = &course {
            format!(
                "{name}: a course of {} waypoints, speed {:.3} m/s",
                c.len(),
                m.speed_m_s
            )
        } else if m.radius_m.is_finite() {
            format!(
                "{}: R = {:.3} m ({:.2} BL), yaw rate {:.3} rad/s",
                path.file_name()
                    .map(|f| f.to_string_lossy())
                    .unwrap_or_default(),
                m.radius_m,
                m.radius_bl,
                m.yaw_rate_rad_s
            )
        } else {
            format!("{}: straight, speed {:.3} m/s", path.display(), m.speed_m_s)
        };
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d(
                cx - span / 2.0..cx + span / 2.0,
                cy - span / 2.0..cy + span / 2.0,
            )
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .draw()
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(
                thinned(&rec.x, &rec.y, MAX_PLOTTED_POINTS),
                BLUE.stroke_width(2),
            ))
            .map_err(err)?
            .label("centre-of-mass path")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        if let Some(c) = &course {
            let legs = std::iter::once((rec.x[0], rec.y[0])).chain(c.iter().copied());
            chart
                .draw_series(LineSeries::new(legs, RED.stroke_width(1)))
                .map_err(err)?
                .label("course (legs between waypoints)")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
            chart
                .draw_series(c.iter().map(|p| Circle::new(*p, 5, RED.filled())))
                .map_err(err)?;
        }
        if !circle.is_empty() {
            chart
                .draw_series(LineSeries::new(circle, RED.stroke_width(1)))
                .map_err(err)?
                .label("fitted circle (steady cycles)")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        }
        chart
            .draw_series(std::iter::once(Circle::new(
                (rec.x[0], rec.y[0]),
                5,
                BLACK.filled(),
            )))
            .map_err(err)?;
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(out)
}

/// The sweep's figure and the files the sweep read.
fn sweep_svg(a: &PlotArgs) -> anyhow::Result<(String, Vec<PathBuf>)> {
    let (base, lists) = case(&a.gait)?;
    let inputs: Vec<&Path> = base.inputs.iter().map(PathBuf::as_path).collect();
    check_output("--svg", &a.svg, &inputs)?;
    let (cases, swept) = list_cases(&base, &lists)?;
    if cases.len() < 2 {
        bail!(
            "plot needs a sweep: give --freq or --head-deg a comma list, or --trajectory FILE.csv"
        );
    }
    let results = run_all(&cases, a.threads, true)?;
    let xs: Vec<f64> = results
        .iter()
        .map(|r| {
            if swept == Swept::HeadOffset {
                r.head_offset_deg
            } else {
                r.pectoral_frequency_hz
            }
        })
        .collect();
    let yaw: Vec<f64> = results.iter().map(|r| r.yaw_rate_rad_s).collect();
    let radius: Vec<f64> = results
        .iter()
        .map(|r| r.radius_m.unwrap_or(f64::NAN))
        .collect();
    let xlabel = if swept == Swept::HeadOffset {
        "head offset (deg)"
    } else {
        "pectoral frequency (Hz)"
    };
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (1100, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let title = format!(
            "Pattern {} ({}), model {}",
            base.params.pattern,
            format!("{:?}", base.params.direction).to_lowercase(),
            base.model.name
        );
        let root = root.titled(&title, ("sans-serif", 20)).map_err(err)?;
        let panels = root.split_evenly((1, 2));
        for (panel, (ys, ylabel, color)) in panels.iter().zip([
            (&yaw, "yaw rate (rad/s)", BLUE),
            (&radius, "turning radius (m)", RED),
        ]) {
            let finite: Vec<f64> = ys.iter().copied().filter(|v| v.is_finite()).collect();
            let (lo, hi) = finite
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                });
            let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
            let pad = ((hi - lo) * 0.15).max(1e-3);
            let (x0, x1) = (xs[0].min(xs[xs.len() - 1]), xs[0].max(xs[xs.len() - 1]));
            let xpad = ((x1 - x0) * 0.08).max(1e-3);
            let mut chart = ChartBuilder::on(panel)
                .margin(20)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(
                    x0 - xpad..x1 + xpad,
                    (lo - pad).min(0.0_f64.max(lo - pad))..hi + pad,
                )
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc(xlabel)
                .y_desc(ylabel)
                .draw()
                .map_err(err)?;
            let pts: Vec<(f64, f64)> = xs
                .iter()
                .copied()
                .zip(ys.iter().copied())
                .filter(|(_, y)| y.is_finite())
                .collect();
            chart
                .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                .map_err(err)?;
            chart
                .draw_series(pts.iter().map(|p| Circle::new(*p, 4, color.filled())))
                .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    Ok((out, base.inputs.clone()))
}

#[cfg(test)]
mod tests {
    use super::thinned;

    #[test]
    fn a_long_path_is_thinned_to_the_limit_and_keeps_its_ends() {
        let x: Vec<f64> = (0..1_000_003).map(f64::from).collect();
        let pts: Vec<(f64, f64)> = thinned(&x, &x, 4000).collect();
        assert!(pts.len() <= 4000, "{}", pts.len());
        assert!(pts.len() > 3000, "{}", pts.len());
        assert_eq!(pts[0], (0.0, 0.0));
        assert_eq!(pts[pts.len() - 1], (1_000_002.0, 1_000_002.0));
        let short: Vec<(f64, f64)> = thinned(&x[..10], &x[..10], 4000).collect();
        assert_eq!(short.len(), 10);
    }
}
