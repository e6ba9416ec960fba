//! `tursiops plot`: SVG figures with plotters: a trajectory with its fitted circle, or the
//! yaw rate and turning radius of a sweep against the swept parameter (the paper's
//! Figs. 5-10).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::bail;
use plotters::prelude::*;

use crate::analyze::{metrics_of, read_csv};
use crate::args::PlotArgs;
use crate::case::{case, load_model_spec};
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

/// The colours of a figure's lines, in order: distinguishable, none pale on white.
const LINE_COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// One line of a sweep figure: a model's results against the swept value.
struct Line {
    model: String,
    x: Vec<f64>,
    yaw: Vec<f64>,
    radius: Vec<f64>,
    speed: Vec<f64>,
}

/// The sweep's figure and the files the sweep read: yaw rate, radius and speed against
/// the swept value, one line per model, with the paper's reported range where it has one.
fn sweep_svg(a: &PlotArgs) -> anyhow::Result<(String, Vec<PathBuf>)> {
    let (base, lists) = case(&a.gait)?;
    let mut bases = Vec::new();
    let mut inputs = base.files.clone();
    if a.models.is_empty() {
        bases.push(base.clone());
    } else {
        for m in &a.models {
            let mut b = base.clone();
            b.model = load_model_spec(m)?;
            b.model.build(&b.robot)?;
            if b.model.path().is_file() {
                inputs.push(b.model.path().to_path_buf());
            }
            bases.push(b);
        }
    }
    let input_refs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    check_output("--svg", &a.svg, &input_refs)?;
    let mut cases = Vec::new();
    let mut swept = Swept::Frequency;
    for b in &bases {
        let (c, s) = list_cases(b, &lists)?;
        if c.len() < 2 {
            bail!(
                "plot needs a sweep: give --freq or --head-deg a comma list, or --trajectory FILE.csv"
            );
        }
        swept = s;
        cases.extend(c);
    }
    let results = run_all(&cases, a.threads, true)?;
    let per_model = results.len() / bases.len();
    let lines: Vec<Line> = results
        .chunks(per_model)
        .map(|rs| Line {
            model: rs[0].model.clone(),
            x: rs
                .iter()
                .map(|r| {
                    if swept == Swept::HeadOffset {
                        r.head_offset_deg
                    } else {
                        r.pectoral_frequency_hz
                    }
                })
                .collect(),
            yaw: rs.iter().map(|r| r.yaw_rate_rad_s).collect(),
            radius: rs.iter().map(|r| r.radius_m.unwrap_or(f64::NAN)).collect(),
            speed: rs.iter().map(|r| r.speed_m_s).collect(),
        })
        .collect();
    // The paper's reported range for this series, if it reports one: the smallest and
    // largest value over the series (it gives no per-point values).
    let reference = tursiops_calibrate::Reference::paper()?;
    let paper = reference
        .series
        .iter()
        .find(|s| s.pattern == base.gait.params.pattern.label() && s.sweep == swept.key());
    let xlabel = if swept == Swept::HeadOffset {
        "head offset (deg)"
    } else {
        "pectoral frequency (Hz)"
    };
    let title = if bases.len() == 1 {
        format!(
            "Pattern {} ({}), model {}",
            base.gait.params.pattern,
            format!("{:?}", base.gait.params.direction).to_lowercase(),
            base.model.name
        )
    } else {
        format!(
            "Pattern {} ({}): {} theories",
            base.gait.params.pattern,
            format!("{:?}", base.gait.params.direction).to_lowercase(),
            bases.len()
        )
    };
    let xs: Vec<f64> = lines.iter().flat_map(|l| l.x.iter().copied()).collect();
    let (x0, x1) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let xpad = ((x1 - x0) * 0.08).max(1e-3);
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (1500, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let root = root.titled(&title, ("sans-serif", 20)).map_err(err)?;
        let panels = root.split_evenly((1, 3));
        // What a panel draws: its column, its axis label and the paper's range.
        type Panel = (fn(&Line) -> &Vec<f64>, &'static str, Option<(f64, f64)>);
        let quantities: [Panel; 3] = [
            (
                |l| &l.yaw,
                "yaw rate (rad/s)",
                paper.map(|p| (p.yaw_rate_rad_s.min, p.yaw_rate_rad_s.max)),
            ),
            (
                |l| &l.radius,
                "turning radius (m)",
                paper.map(|p| (p.radius_m.min, p.radius_m.max)),
            ),
            (|l| &l.speed, "speed (m/s)", None),
        ];
        for (i, (panel, (pick, ylabel, band))) in panels.iter().zip(quantities).enumerate() {
            // The legend, once: in the first panel.
            let first = i == 0;
            let finite: Vec<f64> = lines
                .iter()
                .flat_map(|l| pick(l).iter().copied())
                .chain(band.iter().flat_map(|(a, b)| [*a, *b]))
                .filter(|v| v.is_finite())
                .collect();
            let (lo, hi) = finite
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                });
            let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
            let pad = ((hi - lo) * 0.15).max(1e-3);
            // Headroom above the data for the legend.
            let top = hi + pad + (hi - lo.min(0.0)) * 0.5 * f64::from(u8::from(first));
            let mut chart = ChartBuilder::on(panel)
                .margin(20)
                .x_label_area_size(40)
                .y_label_area_size(60)
                .build_cartesian_2d(x0 - xpad..x1 + xpad, (lo - pad).min(0.0)..top)
                .map_err(err)?;
            chart
                .configure_mesh()
                .x_desc(xlabel)
                .y_desc(ylabel)
                .draw()
                .map_err(err)?;
            if let Some((a, b)) = band {
                let grey = RGBColor(150, 150, 150);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x0, a), (x1, b)],
                        grey.mix(0.25).filled(),
                    )))
                    .map_err(err)?
                    .label("paper: reported range over the series")
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 20, y + 5)], grey.mix(0.25).filled())
                    });
            }
            for (k, line) in lines.iter().enumerate() {
                let color = LINE_COLOURS[k % LINE_COLOURS.len()];
                // Earlier lines drawn wider, so that a line lying on another shows.
                let width = 2 + (lines.len() - 1 - k) as u32;
                let pts: Vec<(f64, f64)> = line
                    .x
                    .iter()
                    .copied()
                    .zip(pick(line).iter().copied())
                    .filter(|(_, y)| y.is_finite())
                    .collect();
                chart
                    .draw_series(LineSeries::new(pts.clone(), color.stroke_width(width)))
                    .map_err(err)?
                    .label(line.model.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(3))
                    });
                chart
                    .draw_series(
                        pts.iter()
                            .map(|p| Circle::new(*p, 1 + width as i32, color.filled())),
                    )
                    .map_err(err)?;
            }
            if first {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperLeft)
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .draw()
                    .map_err(err)?;
            }
        }
        root.present().map_err(err)?;
    }
    Ok((out, inputs))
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
