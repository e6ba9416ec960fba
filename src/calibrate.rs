//! Validation against reported results and calibration of free parameters.
//!
//! A *setup* is a robot and a model file as a TOML table; the model file's
//! `[gait_defaults]` hold the gait parameters the paper leaves out. Parameters are named
//! (see [`PARAMETERS`]) and live in that table, so a calibrated model is written back as a
//! model file that records what was fitted, to what, and when.
//!
//! Calibration minimises the relative errors of the reported numbers by
//! Levenberg-Marquardt (Marquardt's diagonal scaling, forward-difference Jacobian, bounds by
//! projection), with the normal equations solved by faer. For smooth residuals the
//! turning metrics are taken over a fixed window (the last 40% of each run) rather than
//! from the steady-state detector, whose discrete transient end would make the cost
//! piecewise constant.

use std::path::{Path, PathBuf};

use faer::Mat;
use faer::linalg::solvers::Solve;
use rayon::prelude::*;
use tursiops_dynamics::{DynamicsOptions, IntegratorKind};
use tursiops_gait::{GaitParams, GaitSpec, Pattern};
use tursiops_hydro::{ModelSpec, QuasiSteady};
use tursiops_metrics::TurningMetrics;
use tursiops_robot::Robot;

use crate::error::Error;
use crate::reference::{Reference, Series};
use crate::simulation::Simulation;

/// A free parameter: name, where it lives, its physical bounds, its unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parameter {
    /// Name used by `--free`.
    pub name: &'static str,
    /// Where it lives in the model file.
    pub location: &'static str,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// The range a physical value lies in, which may be narrower than the search bounds;
    /// a fitted value outside it, or on a bound, is a finding (`calibrate` says so).
    pub physical_range: [f64; 2],
    /// Where the physical range comes from.
    pub source: &'static str,
}

/// The parameters `calibrate` can fit.
pub const PARAMETERS: &[Parameter] = &[
    Parameter {
        name: "caudal_frequency_hz",
        location: "gait_defaults.caudal_frequency_hz",
        lower: 0.1,
        upper: 5.0,
        physical_range: [0.3, 3.0],
        source: "robotic dolphins and fish beat their tails at 0.3-3 Hz; the paper gives no value",
    },
    Parameter {
        name: "caudal_amplitude_deg",
        location: "gait_defaults.caudal_amplitude_deg",
        lower: 1.0,
        upper: 45.0,
        physical_range: [1.0, 45.0],
        source: "the caudal joint's limit in robots/dolphin.urdf (assumed +-45 deg; the paper gives no amplitude)",
    },
    Parameter {
        name: "flap_amplitude_deg",
        location: "gait_defaults.flap_amplitude_deg",
        lower: 0.0,
        upper: 60.0,
        physical_range: [0.0, 60.0],
        source: "the flap joint's limit in robots/dolphin.urdf (assumed +-60 deg; the paper gives no amplitude)",
    },
    Parameter {
        name: "swing_amplitude_deg",
        location: "gait_defaults.swing_amplitude_deg",
        lower: 0.0,
        upper: 60.0,
        physical_range: [0.0, 60.0],
        source: "the swing joint's room about the upright posture within its +-150 deg (robots/dolphin.urdf, assumed)",
    },
    Parameter {
        name: "outer_amplitude_ratio",
        location: "gait_defaults.outer_amplitude_ratio",
        lower: 0.0,
        upper: 1.0,
        physical_range: [0.0, 1.0],
        source: "by definition: the outer fin beats at most as widely as the inner one",
    },
    Parameter {
        name: "pectoral_phase_deg",
        location: "gait_defaults.pectoral_phase_deg",
        lower: -360.0,
        upper: 360.0,
        physical_range: [-360.0, 360.0],
        source: "one turn either way",
    },
    Parameter {
        name: "swing_bias_deg",
        location: "gait_defaults.swing_bias_deg",
        lower: -50.0,
        upper: 50.0,
        physical_range: [-50.0, 50.0],
        source: "the swing joint's room about its posture (robots/dolphin.urdf, assumed)",
    },
    Parameter {
        name: "pectoral_posture_deg",
        location: "gait_defaults.pectoral_posture_deg",
        lower: 0.0,
        upper: 90.0,
        physical_range: [0.0, 90.0],
        source: "level (0) to upright (90 deg, the paper's eq. 22)",
    },
    Parameter {
        name: "moment_damping_yaw",
        location: "quasi-steady moment_damping_n_m_s2[2]",
        lower: 0.0,
        upper: 50.0,
        physical_range: [0.0, 1.6],
        source: "at most the hull strips' own quadratic yaw damping, 1/2 rho C_cf integral of h |x|^3 dx = 1.6 N m s^2 (docs/MODEL.md)",
    },
    Parameter {
        name: "drag_scale",
        location: "quasi-steady drag_scale",
        lower: 0.05,
        upper: 20.0,
        physical_range: [0.5, 2.0],
        source: "a factor of two either way on eq. 32's empirical law, whose source the paper does not state",
    },
    Parameter {
        name: "induced_drag_efficiency",
        location: "quasi-steady induced_drag_efficiency",
        lower: 0.05,
        upper: 2.0,
        physical_range: [0.5, 2.0],
        source: "Oswald efficiency: 0.5-1 for a free low-aspect-ratio wing, up to 2 for a fin on a reflection plane (lifting-line theory)",
    },
    Parameter {
        name: "normal_force_coefficient",
        location: "quasi-steady normal_force_coefficient",
        lower: 1.1,
        upper: 2.0,
        physical_range: [1.1, 2.0],
        source: "a plate broadside: 1.17-1.2 at aspect ratio 1-5, 2.0 in two dimensions (Hoerner, Fluid-Dynamic Drag, 1965, ch. 3)",
    },
    Parameter {
        name: "leading_edge_suction",
        location: "quasi-steady leading_edge_suction",
        lower: 0.0,
        upper: 1.0,
        physical_range: [0.0, 1.0],
        source: "by definition: 0 for a sharp edge, 1 for fully attached flow (thin-aerofoil theory)",
    },
    // Cross-flow drag coefficients of bluff sections lie within 0-2 (Hoerner 1965: a
    // circular cylinder about 1.2, a flat plate broadside 2.0); a wider bound let a fit
    // put 18.6 on the head, fitting numbers with an unphysical force.
    Parameter {
        name: "cross_flow_coefficient",
        location: "resistive body_cross_flow_coefficient",
        lower: 0.0,
        upper: 2.0,
        physical_range: [0.6, 1.2],
        source: "a circular cylinder's 1.2 (subcritical), times Allen and Perkins's finite-length factor 0.5-1 (NACA Report 1048, 1951)",
    },
    Parameter {
        name: "fin_normal_drag_coefficient",
        location: "resistive fin_normal_drag_coefficient",
        lower: 0.0,
        upper: 5.0,
        physical_range: [1.1, 2.0],
        source: "a plate broadside: 1.17-1.2 at aspect ratio 1-5, 2.0 in two dimensions (Hoerner 1965)",
    },
    // Skin friction of a fin along its own plane (Hoerner 1965: a smooth plate at
    // Re ~ 1e5, 0.004-0.01 per side) and of the body along its axis, on the wetted area;
    // bounded well above turbulent friction so that a fit cannot hide a pressure drag.
    Parameter {
        name: "fin_tangential_drag_coefficient",
        location: "resistive fin_tangential_drag_coefficient",
        lower: 0.0,
        upper: 0.2,
        physical_range: [0.004, 0.02],
        source: "skin friction of a smooth plate at Re ~ 1e5, 0.004-0.01 per side (Hoerner 1965)",
    },
    Parameter {
        name: "body_axial_friction_coefficient",
        location: "resistive body_axial_friction_coefficient",
        lower: 0.0,
        upper: 0.05,
        physical_range: [0.0, 0.01],
        source: "at most the ITTC-1957 friction line at the body's Re of 2e5 (0.0069) and some",
    },
    // Cross-flow drag coefficients of bluff sections lie within 0-2 (Hoerner 1965: a
    // circular cylinder about 1.2, a flat plate broadside 2.0); a wider bound let a fit
    // put 18.6 on the head, fitting numbers with an unphysical force.
    Parameter {
        name: "head_cross_flow_coefficient",
        location: "resistive head_cross_flow_coefficient",
        lower: 0.0,
        upper: 2.0,
        physical_range: [0.6, 1.2],
        source: "as the body's: a cylinder's 1.2 times Allen and Perkins's finite-length factor (Hoerner 1965; NACA Report 1048)",
    },
    // Allen and Perkins's potential normal force of the inclined head, as a multiple of
    // slender-body theory's (1).
    Parameter {
        name: "head_potential_factor",
        location: "resistive head_potential_factor",
        lower: 0.0,
        upper: 2.0,
        physical_range: [0.5, 1.0],
        source: "the fraction of slender-body theory's potential force a real forebody keeps ((k2 - k1), Allen and Perkins 1951)",
    },
    Parameter {
        name: "munk_relief_fraction",
        location: "munk-relief fraction",
        lower: 0.0,
        upper: 1.0,
        physical_range: [0.0, 0.5],
        source: "viscous relief of the Munk moment on real hulls (Fossen 2011, sec. 6.4)",
    },
    Parameter {
        name: "virtual_mass_scale",
        location: "lighthill virtual_mass_scale",
        lower: 0.0,
        upper: 5.0,
        physical_range: [0.54, 1.0],
        source: "from the fluke's two-dimensional section, 2 c / s, to slender-body theory, 1 (docs/MODEL.md)",
    },
];

/// Looks a parameter up by name.
pub fn parameter(name: &str) -> Result<&'static Parameter, Error> {
    PARAMETERS
        .iter()
        .find(|p| p.name == name)
        .ok_or_else(|| Error::InvalidValue {
            key: "--free".into(),
            value: name.into(),
            reason: format!(
                "unknown parameter; known: {}",
                PARAMETERS
                    .iter()
                    .map(|p| p.name)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })
}

fn component<'t>(table: &'t toml::Table, kind: &str) -> Option<&'t toml::Table> {
    table
        .get("component")?
        .as_array()?
        .iter()
        .filter_map(|c| c.as_table())
        .find(|c| c.get("type").and_then(|t| t.as_str()) == Some(kind))
}

fn component_mut<'t>(table: &'t mut toml::Table, kind: &str) -> Option<&'t mut toml::Table> {
    table
        .get_mut("component")?
        .as_array_mut()?
        .iter_mut()
        .filter_map(|c| c.as_table_mut())
        .find(|c| c.get("type").and_then(|t| t.as_str()) == Some(kind))
}

fn as_f64(v: &toml::Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// A setup: the robot and a model file as a table.
#[derive(Clone, Debug)]
pub struct Setup {
    /// The robot.
    pub robot: Robot,
    /// The model file.
    pub model: toml::Table,
    /// Where the model came from (labels errors).
    pub model_path: PathBuf,
    /// Simulated duration of each case, s (default 300: Pattern II settles slowly).
    pub duration_s: f64,
    /// Dormand-Prince tolerance (default 1e-7).
    pub rtol: f64,
    /// Fixed averaging window, s, or `None` for the steady-state detector.
    pub window_s: Option<f64>,
    /// Exponent p of the norm calibration minimises, `sum |e_i|^p` over the relative
    /// errors (default 2: least squares). A larger p weighs the worst numbers more, towards
    /// the minimax fit that a bound on every error asks for; the standard errors then
    /// describe that objective's curvature, not a least-squares variance.
    pub norm_exponent: f64,
    /// The minimiser calibration uses (default Levenberg-Marquardt).
    pub method: Method,
}

/// How [`calibrate`] minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Method {
    /// Bounded Levenberg-Marquardt on a forward-difference Jacobian (default).
    #[default]
    LevenbergMarquardt,
    /// Nelder and Mead's simplex (Computer Journal 7, 1965), derivative-free, bounds by
    /// projection; for costs that are not smooth (a turn that jumps between steady
    /// states, a norm exponent far from 2). One iteration is one simplex move (one to
    /// `n + 2` simulations of the reference).
    NelderMead,
}

impl Setup {
    /// The dolphin under the model file `spec`.
    pub fn new(robot: Robot, spec: &ModelSpec) -> Setup {
        Setup {
            robot,
            model: spec.table().clone(),
            model_path: spec.path().to_path_buf(),
            duration_s: 300.0,
            rtol: 1e-7,
            window_s: None,
            norm_exponent: 2.0,
            method: Method::default(),
        }
    }

    /// The value of parameter `name` (its default when the file does not set it).
    pub fn get(&self, name: &str) -> Result<f64, Error> {
        let p = parameter(name)?;
        let t = &self.model;
        let missing = || Error::InvalidValue {
            key: format!("{}: {}", self.model_path.display(), p.location),
            value: "missing".into(),
            reason: format!("the model has no component for parameter {name}"),
        };
        if let Some(key) = p.location.strip_prefix("gait_defaults.") {
            if let Some(v) = t
                .get("gait_defaults")
                .and_then(|g| g.get(key))
                .and_then(as_f64)
            {
                return Ok(v);
            }
            let g = self.gait(Pattern::Straight, 1.0, 0.0)?;
            return GaitSpec::value(&g, key).ok_or_else(missing);
        }
        let (kind, key) = p.location.split_once(' ').ok_or_else(missing)?;
        let c = component(t, kind).ok_or_else(missing)?;
        if let Some(k) = key.strip_suffix("[2]") {
            return c
                .get(k)
                .and_then(|v| v.as_array())
                .and_then(|a| a.get(2))
                .and_then(as_f64)
                .ok_or_else(missing);
        }
        Ok(c.get(key).and_then(as_f64).unwrap_or(match key {
            "drag_scale" | "virtual_mass_scale" => 1.0,
            "leading_edge_suction" => QuasiSteady::default().leading_edge_suction,
            "normal_force_coefficient" => QuasiSteady::default().normal_force_coefficient,
            "head_cross_flow_coefficient" => c
                .get("body_cross_flow_coefficient")
                .and_then(as_f64)
                .unwrap_or(0.0),
            _ => 0.0,
        }))
    }

    /// Sets parameter `name` in the model table.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), Error> {
        let p = parameter(name)?;
        let path = self.model_path.display().to_string();
        let missing = || Error::InvalidValue {
            key: format!("{path}: {}", p.location),
            value: "missing".into(),
            reason: format!("the model has no component for parameter {name}"),
        };
        if let Some(key) = p.location.strip_prefix("gait_defaults.") {
            let g = self
                .model
                .entry("gait_defaults")
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            if let Some(g) = g.as_table_mut() {
                g.insert(key.to_string(), toml::Value::Float(value));
            }
            return Ok(());
        }
        let (kind, key) = p.location.split_once(' ').ok_or_else(missing)?;
        let c = component_mut(&mut self.model, kind).ok_or_else(missing)?;
        if let Some(k) = key.strip_suffix("[2]") {
            let arr = c
                .get_mut(k)
                .and_then(|v| v.as_array_mut())
                .ok_or_else(missing)?;
            if arr.len() < 3 {
                return Err(missing());
            }
            arr[2] = toml::Value::Float(value);
        } else {
            c.insert(key.to_string(), toml::Value::Float(value));
        }
        Ok(())
    }

    /// The model as parsed.
    pub fn spec(&self) -> Result<ModelSpec, Error> {
        Ok(ModelSpec::from_table(&self.model, &self.model_path)?)
    }

    /// The gait of a case: the model's gait defaults, then the case's settings.
    pub fn gait(&self, pattern: Pattern, freq_hz: f64, head_deg: f64) -> Result<GaitParams, Error> {
        let mut params = match self.model.get("gait_defaults").and_then(|g| g.as_table()) {
            Some(g) => {
                let text = toml::to_string(g).map_err(|e| Error::InvalidValue {
                    key: "gait_defaults".into(),
                    value: "(table)".into(),
                    reason: e.to_string(),
                })?;
                GaitSpec::from_toml(&text, &self.model_path)?.params
            }
            None => GaitParams::default(),
        };
        params.pattern = pattern;
        params.pectoral_frequency_hz = freq_hz;
        params.head_offset_rad = if pattern.uses_head() {
            head_deg.to_radians()
        } else {
            0.0
        };
        Ok(params)
    }

    /// Simulates one case (planar, Dormand-Prince) and returns its metrics.
    pub fn metrics(
        &self,
        pattern: Pattern,
        freq_hz: f64,
        head_deg: f64,
    ) -> Result<TurningMetrics, Error> {
        self.metrics_of(self.gait(pattern, freq_hz, head_deg)?)
    }

    /// Simulates `gait` (planar, Munk moment on, Dormand-Prince, the setup's averaging window)
    /// and returns its metrics.
    pub fn metrics_of(&self, gait: GaitParams) -> Result<TurningMetrics, Error> {
        let mut sim = self.simulation(gait)?;
        if let Some(w) = self.window_s {
            sim = sim.metrics_window_s(w);
        }
        Ok(sim.run()?.metrics)
    }

    /// The setup's simulation of `gait`: planar, Munk moment on, Dormand-Prince.
    fn simulation(&self, gait: GaitParams) -> Result<Simulation, Error> {
        let model = self.spec()?.build(&self.robot)?;
        Ok(Simulation::new(self.robot.clone(), Box::new(model))
            .gait(gait)
            .dynamics(DynamicsOptions {
                munk_moment: true,
                planar: true,
            })
            .integrator(IntegratorKind::Dopri5 {
                rtol: self.rtol,
                atol: 1e-10,
            })
            .duration_s(self.duration_s))
    }

    /// Directional stability of straight swimming: the straight gait, started at its
    /// cruising surge with a yaw rate of `kick_rad_s`, over the setup's duration. A model
    /// that is directionally stable ends with a yaw rate near zero; one that is not
    /// sustains a turn on its own (docs/MODEL.md, "Hull manoeuvring forces and directional
    /// stability"), and weak fin asymmetries then all end in much the same turn.
    pub fn straight_line_kick(&self, kick_rad_s: f64) -> Result<TurningMetrics, Error> {
        let sim = self
            .simulation(self.gait(Pattern::Straight, 1.0, 0.0)?)?
            .initial_twist([0.25, 0.0, 0.0, 0.0, 0.0, kick_rad_s]);
        Ok(sim.run()?.metrics)
    }
}

/// Reported against simulated numbers of one series.
#[derive(Clone, Debug, PartialEq)]
pub struct SeriesCheck {
    /// Series name.
    pub name: String,
    /// Pattern label.
    pub pattern: String,
    /// Swept setting and values.
    pub sweep: String,
    /// The metrics of each case, in the order of the values.
    pub cases: Vec<(f64, TurningMetrics)>,
    /// Reported (min, max) yaw rate, rad/s.
    pub yaw_reported: (f64, f64),
    /// Simulated (min, max) yaw rate.
    pub yaw_simulated: (f64, f64),
    /// Reported (min, max) radius, m.
    pub radius_reported: (f64, f64),
    /// Simulated (min, max) radius.
    pub radius_simulated: (f64, f64),
    /// The paper's trend: yaw rate rises and radius falls along the series.
    pub trend_holds: bool,
}

impl SeriesCheck {
    /// The paper's trend as penalties, one per adjacent pair of cases and quantity: how far
    /// the yaw rate falls or the radius rises from one swept value to the next, relative
    /// to the reported maximum (zero when the trend holds).
    #[must_use]
    pub fn trend_violations(&self) -> Vec<f64> {
        let mut v = Vec::with_capacity(2 * self.cases.len());
        for w in self.cases.windows(2) {
            let (a, b) = (&w[0].1, &w[1].1);
            v.push((a.yaw_rate_rad_s - b.yaw_rate_rad_s).max(0.0) / self.yaw_reported.1.abs());
            v.push((b.radius_m - a.radius_m).max(0.0) / self.radius_reported.1.abs());
        }
        v
    }

    /// Relative errors of the simulated against the reported numbers: (yaw min, yaw max,
    /// radius min, radius max).
    #[must_use]
    pub fn relative_errors(&self) -> [f64; 4] {
        let rel = |s: f64, r: f64| (s - r) / r;
        [
            rel(self.yaw_simulated.0, self.yaw_reported.0),
            rel(self.yaw_simulated.1, self.yaw_reported.1),
            rel(self.radius_simulated.0, self.radius_reported.0),
            rel(self.radius_simulated.1, self.radius_reported.1),
        ]
    }
}

fn pattern_of(s: &str) -> Result<Pattern, Error> {
    Ok(s.parse::<Pattern>()?)
}

/// Runs every series of `reference` (cases in parallel) and compares.
pub fn validate(setup: &Setup, reference: &Reference) -> Result<Vec<SeriesCheck>, Error> {
    let jobs: Vec<(usize, Pattern, f64, f64, f64)> = reference
        .series
        .iter()
        .enumerate()
        .map(|(i, s)| Ok((i, pattern_of(&s.pattern)?, s)))
        .collect::<Result<Vec<_>, Error>>()?
        .into_iter()
        .flat_map(|(i, p, s)| {
            s.cases()
                .into_iter()
                .zip(s.values.clone())
                .map(move |((f, h), v)| (i, p, f, h, v))
        })
        .collect();
    let results: Vec<TurningMetrics> = jobs
        .par_iter()
        .map(|&(_, p, f, h, _)| setup.metrics(p, f, h))
        .collect::<Result<_, _>>()?;
    let mut out = Vec::new();
    for (i, s) in reference.series.iter().enumerate() {
        let cases: Vec<(f64, TurningMetrics)> = jobs
            .iter()
            .zip(&results)
            .filter(|(j, _)| j.0 == i)
            .map(|(j, m)| (j.4, *m))
            .collect();
        out.push(check(s, cases));
    }
    Ok(out)
}

fn check(s: &Series, cases: Vec<(f64, TurningMetrics)>) -> SeriesCheck {
    let yaw: Vec<f64> = cases.iter().map(|(_, m)| m.yaw_rate_rad_s).collect();
    let rad: Vec<f64> = cases.iter().map(|(_, m)| m.radius_m).collect();
    let mm = |v: &[f64]| {
        v.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(*x), b.max(*x))
            })
    };
    let rising = yaw.windows(2).all(|w| w[1] > w[0]);
    let falling = rad.windows(2).all(|w| w[1] < w[0]);
    SeriesCheck {
        name: s.name.clone(),
        pattern: s.pattern.clone(),
        sweep: s.sweep.clone(),
        yaw_reported: (s.yaw_rate_rad_s.min, s.yaw_rate_rad_s.max),
        yaw_simulated: mm(&yaw),
        radius_reported: (s.radius_m.min, s.radius_m.max),
        radius_simulated: mm(&rad),
        trend_holds: rising && falling,
        cases,
    }
}

/// The residuals calibration minimises: relative errors of every reported number (four
/// per series) and of every measured point's radius and yaw rate.
pub fn residuals(setup: &Setup, reference: &Reference) -> Result<Vec<f64>, Error> {
    Ok(objective(setup, reference)?.0)
}

/// Weight of a trend violation against a relative error in the calibration objective: a
/// fall of the yaw rate by 0.1% of its reported maximum where the paper says it rises
/// costs as much as a 10% error on a reported number (weight 10 was too weak: the fit
/// traded a 0.4% reversal in Pattern II for a lower RMS).
pub const TREND_WEIGHT: f64 = 100.0;

/// The calibration objective: the residuals of [`residuals`], then the weighted trend
/// violations of every series ([`SeriesCheck::trend_violations`], zero when the paper's
/// trends hold).
fn objective(setup: &Setup, reference: &Reference) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let mut r = Vec::new();
    let mut trends = Vec::new();
    if !reference.series.is_empty() {
        for c in validate(
            setup,
            &Reference {
                point: Vec::new(),
                ..reference.clone()
            },
        )? {
            r.extend(c.relative_errors());
            trends.extend(c.trend_violations().into_iter().map(|v| TREND_WEIGHT * v));
        }
    }
    let pts: Vec<TurningMetrics> = reference
        .point
        .par_iter()
        .map(|p| {
            setup.metrics(
                pattern_of(&p.pattern)?,
                p.pectoral_frequency_hz,
                p.head_offset_deg,
            )
        })
        .collect::<Result<_, Error>>()?;
    for (p, m) in reference.point.iter().zip(&pts) {
        if let Some(y) = p.yaw_rate_rad_s {
            r.push((m.yaw_rate_rad_s - y) / y.abs().max(1e-9));
        }
        if let Some(rad) = p.radius_m {
            r.push((m.radius_m - rad) / rad.abs().max(1e-9));
        }
    }
    let finite = |v: Vec<f64>| {
        v.into_iter()
            .map(|v| if v.is_finite() { v } else { 1e3 })
            .collect()
    };
    Ok((finite(r), finite(trends)))
}

/// The objective as one vector, and how many of its entries are the reported numbers.
///
/// With a norm exponent p other than 2 the reported numbers' entries are
/// `sgn(e) |e|^(p/2)`, so that their sum of squares is `sum |e|^p`; [`relative_errors`]
/// undoes it.
fn stacked(setup: &Setup, reference: &Reference) -> Result<(Vec<f64>, usize), Error> {
    let (mut r, trends) = objective(setup, reference)?;
    let n = r.len();
    for e in &mut r {
        *e = signed_power(*e, setup.norm_exponent / 2.0);
    }
    r.extend(trends);
    Ok((r, n))
}

/// `sgn(e) |e|^q`, exact for q = 1.
fn signed_power(e: f64, q: f64) -> f64 {
    if q == 1.0 {
        e
    } else {
        e.signum() * e.abs().powf(q)
    }
}

/// The relative errors behind the first `n` entries of a [`stacked`] objective.
fn relative_errors(setup: &Setup, r: &[f64], n: usize) -> Vec<f64> {
    r[..n]
        .iter()
        .map(|e| signed_power(*e, 2.0 / setup.norm_exponent))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::signed_power;

    /// The L^p objective's entries square to |e|^p and map back to the errors.
    #[test]
    fn norm_entries_square_to_the_pth_power_and_invert() {
        for p in [2.0, 4.0, 6.0] {
            for e in [-0.3, -0.01, 0.0, 0.05, 0.25] {
                let s = signed_power(e, p / 2.0);
                assert!((s * s - f64::abs(e).powf(p)).abs() < 1e-15);
                assert!((signed_power(s, 2.0 / p) - e).abs() < 1e-15);
                assert!(s * e >= 0.0, "sign kept");
            }
        }
    }
}

/// What a calibration found.
#[derive(Clone, Debug, PartialEq)]
pub struct Calibration {
    /// The free parameters.
    pub names: Vec<String>,
    /// Their starting values.
    pub initial: Vec<f64>,
    /// Their fitted values.
    pub values: Vec<f64>,
    /// One-sigma standard errors from the Jacobian at the optimum (NaN when not
    /// identifiable).
    pub std_errors: Vec<f64>,
    /// Correlation matrix of the fitted values.
    pub correlation: Vec<Vec<f64>>,
    /// Final residuals (relative errors).
    pub residuals: Vec<f64>,
    /// RMS of the final residuals.
    pub rms: f64,
    /// Largest magnitude of the final residuals (the number a bound on every error
    /// judges).
    pub worst: f64,
    /// Iterations taken (Levenberg-Marquardt steps or simplex moves).
    pub iterations: usize,
    /// Why the iteration stopped.
    pub stop: StopReason,
    /// Parameters (or combinations) the data cannot determine, in words.
    pub unidentifiable: Vec<String>,
}

/// Why Levenberg-Marquardt stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// The last step reduced the cost by less than 1e-10 of itself.
    Converged,
    /// No step tried (eight damping values) reduced the cost: a local minimum, or a start
    /// point too far from one for the linearisation to help.
    NoDescent,
    /// The iteration limit was reached while the cost was still falling.
    IterationLimit,
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            StopReason::Converged => {
                "converged (the last step changed the cost by less than 1e-10 of it)"
            }
            StopReason::NoDescent => {
                "no step reduced the cost (a local minimum, or a start too far from one)"
            }
            StopReason::IterationLimit => {
                "iteration limit reached while the cost was still falling"
            }
        })
    }
}

fn worst(r: &[f64]) -> f64 {
    r.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// The cost both minimisers reduce: the sum of squares of the stacked objective.
fn sum_of_squares(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

fn rms(r: &[f64]) -> f64 {
    (sum_of_squares(r) / r.len().max(1) as f64).sqrt()
}

/// Fits the `free` parameters of `setup` to `reference` by bounded Levenberg-Marquardt.
/// `progress(iteration, rms, worst)` is called after every iteration with the RMS and the
/// largest magnitude of the relative errors.
pub fn calibrate(
    setup: &mut Setup,
    reference: &Reference,
    free: &[String],
    max_iterations: usize,
    progress: &mut dyn FnMut(usize, f64, f64),
) -> Result<Calibration, Error> {
    if free.is_empty() {
        return Err(Error::InvalidValue {
            key: "--free".into(),
            value: String::new(),
            reason: "name at least one parameter".into(),
        });
    }
    if !(setup.norm_exponent.is_finite() && (1.0..=16.0).contains(&setup.norm_exponent)) {
        return Err(Error::InvalidValue {
            key: "--norm".into(),
            value: setup.norm_exponent.to_string(),
            reason: "must be between 1 and 16".into(),
        });
    }
    let params: Vec<&Parameter> = free
        .iter()
        .map(|n| parameter(n))
        .collect::<Result<_, _>>()?;
    let initial: Vec<f64> = free
        .iter()
        .map(|n| setup.get(n))
        .collect::<Result<_, _>>()?;
    let scale: Vec<f64> = initial
        .iter()
        .zip(&params)
        .map(|(v, p)| {
            if v.abs() > 1e-9 {
                v.abs()
            } else {
                (p.upper - p.lower).abs().max(1e-3) * 0.1
            }
        })
        .collect();
    let apply = |setup: &mut Setup, x: &[f64]| -> Result<(), Error> {
        for ((n, p), (xi, s)) in free.iter().zip(&params).zip(x.iter().zip(&scale)) {
            setup.set(n, (xi * s).clamp(p.lower, p.upper))?;
        }
        Ok(())
    };
    let clamp = |x: &mut [f64]| {
        for ((xi, s), p) in x.iter_mut().zip(&scale).zip(&params) {
            *xi = (*xi * s).clamp(p.lower, p.upper) / s;
        }
    };
    let np = free.len();
    let mut x: Vec<f64> = initial.iter().zip(&scale).map(|(v, s)| v / s).collect();
    clamp(&mut x);
    apply(setup, &x)?;
    // Reported numbers first, then the trend penalties (zero when the trends hold).
    let (mut r, numbers) = stacked(setup, reference)?;
    let nr = r.len();
    let mut cost = sum_of_squares(&r);
    let mut lambda = 1e-2;
    let mut iterations = 0;
    let jacobian = |setup: &mut Setup, x: &[f64], r: &[f64]| -> Result<Mat<f64>, Error> {
        let mut j = Mat::<f64>::zeros(nr, np);
        for k in 0..np {
            let mut xp = x.to_vec();
            let h = 1e-3 * x[k].abs().max(1e-2);
            // Step inward at an upper bound.
            // Forward difference, or backward at an upper bound or where the forward point
            // is infeasible (a joint limit, a diverging run).
            let mut sign = if (xp[k] + h) * scale[k] <= params[k].upper {
                1.0
            } else {
                -1.0
            };
            xp[k] += sign * h;
            apply(setup, &xp)?;
            let rp = match stacked(setup, reference) {
                Ok((rp, _)) => rp,
                Err(_) => {
                    sign = -sign;
                    xp[k] = x[k] + sign * h;
                    apply(setup, &xp)?;
                    stacked(setup, reference)?.0
                }
            };
            for i in 0..nr {
                j[(i, k)] = (rp[i] - r[i]) / (sign * h);
            }
        }
        apply(setup, x)?;
        Ok(j)
    };
    let mut stop = StopReason::IterationLimit;
    if setup.method == Method::NelderMead {
        let eval = |setup: &mut Setup, x: &mut Vec<f64>| -> Result<(f64, Vec<f64>), Error> {
            clamp(x);
            apply(setup, x)?;
            // An infeasible point (beyond a joint limit, diverging) is infinitely bad.
            Ok(match stacked(setup, reference) {
                Ok((r, _)) => (sum_of_squares(&r), r),
                Err(_) => (f64::INFINITY, Vec::new()),
            })
        };
        // The start and one vertex 10% along each parameter (its start value is 1 in
        // these scaled coordinates), stepping inward where that leaves the bounds.
        let mut simplex: Vec<(Vec<f64>, f64, Vec<f64>)> = vec![(x.clone(), cost, r.clone())];
        for k in 0..np {
            let mut v = x.clone();
            v[k] += 0.1;
            clamp(&mut v);
            if (v[k] - x[k]).abs() < 1e-12 {
                v[k] = x[k] - 0.1;
            }
            let (c, rv) = eval(setup, &mut v)?;
            simplex.push((v, c, rv));
        }
        let centroid = |simplex: &[(Vec<f64>, f64, Vec<f64>)]| -> Vec<f64> {
            (0..np)
                .map(|k| simplex[..np].iter().map(|v| v.0[k]).sum::<f64>() / np as f64)
                .collect()
        };
        let along = |c: &[f64], worst: &[f64], t: f64| -> Vec<f64> {
            c.iter().zip(worst).map(|(c, w)| c + t * (c - w)).collect()
        };
        // Kept sorted by cost, best first: here and at the end of every move.
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        while iterations < max_iterations {
            iterations += 1;
            let (lowest, highest) = (simplex[0].1, simplex[np].1);
            let size = (1..=np)
                .flat_map(|i| (0..np).map(move |k| (i, k)))
                .map(|(i, k)| (simplex[i].0[k] - simplex[0].0[k]).abs())
                .fold(0.0, f64::max);
            if (highest - lowest) <= 1e-10 * lowest.max(1e-30) && size < 1e-6 {
                stop = StopReason::Converged;
                break;
            }
            let c = centroid(&simplex);
            // Reflection, expansion, contraction (outside or inside), shrink: Nelder and
            // Mead (1965) with the standard coefficients 1, 2, 1/2, 1/2.
            let mut xr = along(&c, &simplex[np].0, 1.0);
            let (fr, rr) = eval(setup, &mut xr)?;
            if fr < simplex[0].1 {
                let mut xe = along(&c, &simplex[np].0, 2.0);
                let (fe, re) = eval(setup, &mut xe)?;
                simplex[np] = if fe < fr { (xe, fe, re) } else { (xr, fr, rr) };
            } else if fr < simplex[np - 1].1 {
                simplex[np] = (xr, fr, rr);
            } else {
                let t = if fr < simplex[np].1 { 0.5 } else { -0.5 };
                let mut xc = along(&c, &simplex[np].0, t);
                let (fc, rc) = eval(setup, &mut xc)?;
                if fc < fr.min(simplex[np].1) {
                    simplex[np] = (xc, fc, rc);
                } else {
                    let x0 = simplex[0].0.clone();
                    for vertex in simplex.iter_mut().skip(1) {
                        let mut v: Vec<f64> = x0
                            .iter()
                            .zip(&vertex.0)
                            .map(|(a, b)| a + 0.5 * (b - a))
                            .collect();
                        let (f, rv) = eval(setup, &mut v)?;
                        *vertex = (v, f, rv);
                    }
                }
            }
            simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
            let e = relative_errors(setup, &simplex[0].2, numbers);
            progress(iterations, rms(&e), worst(&e));
        }
        let (xb, cb, rb) = simplex.swap_remove(0);
        x = xb;
        cost = cb;
        r = rb;
        apply(setup, &x)?;
    }
    let mut j = jacobian(setup, &x, &r)?;
    while setup.method == Method::LevenbergMarquardt && iterations < max_iterations {
        iterations += 1;
        // Normal equations (J^T J + lambda diag(J^T J)) dx = -J^T r.
        let jtj = j.transpose() * &j;
        let mut jtr = Mat::<f64>::zeros(np, 1);
        for k in 0..np {
            jtr[(k, 0)] = (0..nr).map(|i| j[(i, k)] * r[i]).sum();
        }
        let mut improved = false;
        let mut descended = false;
        for _ in 0..8 {
            let mut a = jtj.clone();
            for k in 0..np {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-12);
            }
            let Ok(lu) = a.as_ref().llt(faer::Side::Lower) else {
                lambda *= 10.0;
                continue;
            };
            let dx = lu.solve(&jtr);
            let mut xn: Vec<f64> = (0..np).map(|k| x[k] - dx[(k, 0)]).collect();
            clamp(&mut xn);
            apply(setup, &xn)?;
            // An infeasible trial point (beyond a joint limit, diverging) is a rejected step.
            let Ok((rn, _)) = stacked(setup, reference) else {
                lambda *= 4.0;
                continue;
            };
            let cn = sum_of_squares(&rn);
            if cn < cost {
                let small = (cost - cn) < 1e-10 * cost.max(1e-30);
                x = xn;
                r = rn;
                cost = cn;
                lambda = (lambda / 3.0).max(1e-7);
                improved = !small;
                descended = true;
                break;
            }
            lambda *= 4.0;
        }
        apply(setup, &x)?;
        let e = relative_errors(setup, &r, numbers);
        progress(iterations, rms(&e), worst(&e));
        if !improved {
            stop = if descended {
                StopReason::Converged
            } else {
                StopReason::NoDescent
            };
            break;
        }
        j = jacobian(setup, &x, &r)?;
    }
    // Uncertainty and identifiability from the Jacobian at the optimum (scaled columns).
    let svd = j.thin_svd().map_err(|e| Error::InvalidValue {
        key: "jacobian".into(),
        value: format!("{e:?}"),
        reason: "SVD failed".into(),
    })?;
    let s: Vec<f64> = (0..np).map(|k| svd.S().column_vector()[k]).collect();
    let smax = s.iter().copied().fold(0.0, f64::max);
    let mut unidentifiable = Vec::new();
    let v = svd.V();
    for k in 0..np {
        if s[k] <= 1e-4 * smax || s[k] < 1e-9 {
            let parts: Vec<String> = (0..np)
                .filter(|&i| v[(i, k)].abs() > 0.3)
                .map(|i| format!("{:+.2} {}", v[(i, k)], free[i]))
                .collect();
            unidentifiable.push(if parts.len() == 1 {
                format!("{} does not change the fitted numbers (singular value {:.1e} of {:.1e})", free[(0..np).find(|&i| v[(i, k)].abs() > 0.3).unwrap_or(0)], s[k], smax)
            } else {
                format!("only one combination of {} is determined (the direction {} is free, singular value {:.1e} of {:.1e})", parts.iter().map(|p| p.split(' ').nth(1).unwrap_or("")).collect::<Vec<_>>().join(" and "), parts.join(" "), s[k], smax)
            });
        }
    }
    // Covariance s^2 (J^T J)^+ in the scaled coordinates from the SVD, leaving out the
    // unidentifiable directions; parameters that take part in those get no standard error.
    let dof = (nr as f64 - np as f64).max(1.0);
    let s2 = cost / dof;
    let mut cov = vec![vec![0.0; np]; np];
    let mut free_direction = vec![false; np];
    for k in 0..np {
        let keep = s[k] > 1e-4 * smax && s[k] >= 1e-9;
        for a in 0..np {
            if !keep && v[(a, k)].abs() > 0.3 {
                free_direction[a] = true;
            }
            if keep {
                for b in 0..np {
                    cov[a][b] += v[(a, k)] * v[(b, k)] / (s[k] * s[k]);
                }
            }
        }
    }
    for a in 0..np {
        for b in 0..np {
            cov[a][b] *= s2 * scale[a] * scale[b];
            if free_direction[a] || free_direction[b] {
                cov[a][b] = f64::NAN;
            }
        }
    }
    let std_errors: Vec<f64> = (0..np).map(|k| cov[k][k].sqrt()).collect();
    let correlation = (0..np)
        .map(|a| {
            (0..np)
                .map(|b| cov[a][b] / (std_errors[a] * std_errors[b]))
                .collect()
        })
        .collect();
    let values = free
        .iter()
        .map(|n| setup.get(n))
        .collect::<Result<_, _>>()?;
    let residuals = relative_errors(setup, &r, numbers);
    Ok(Calibration {
        names: free.to_vec(),
        initial,
        values,
        std_errors,
        correlation,
        rms: rms(&residuals),
        worst: worst(&residuals),
        residuals,
        iterations,
        stop,
        unidentifiable,
    })
}

/// The setup's model file with a `[provenance]` table recording a calibration.
pub fn calibrated_model(setup: &Setup, cal: &Calibration, data: &Path, when: &str) -> String {
    let mut t = setup.model.clone();
    // One flat record: the fit that produced these values (an earlier fit's record is
    // replaced, not nested; its file is the `start`).
    t.remove("provenance");
    let mut prov = toml::Table::new();
    prov.insert(
        "start".into(),
        toml::Value::String(setup.model_path.display().to_string()),
    );
    prov.insert(
        "data".into(),
        toml::Value::String(data.display().to_string()),
    );
    prov.insert("when".into(), toml::Value::String(when.to_string()));
    prov.insert(
        "method".into(),
        toml::Value::String(format!(
            "{} on relative errors{} and trend violations (weight {TREND_WEIGHT}), metrics over the last {:.0} s of {:.0} s runs, planar, dopri5",
            match setup.method {
                Method::LevenbergMarquardt => "Levenberg-Marquardt",
                Method::NelderMead => "Nelder-Mead",
            },
            if setup.norm_exponent == 2.0 {
                String::new()
            } else {
                format!(" in the L^{} norm", setup.norm_exponent)
            },
            setup.window_s.unwrap_or(setup.duration_s),
            setup.duration_s
        )),
    );
    prov.insert("rms_relative_error".into(), toml::Value::Float(cal.rms));
    prov.insert("worst_relative_error".into(), toml::Value::Float(cal.worst));
    let mut params = toml::Table::new();
    for ((n, v), se) in cal.names.iter().zip(&cal.values).zip(&cal.std_errors) {
        let mut e = toml::Table::new();
        e.insert("value".into(), toml::Value::Float(*v));
        // Not identifiable: no standard error (TOML has no NaN).
        if se.is_finite() {
            e.insert("standard_error".into(), toml::Value::Float(*se));
        }
        if let Ok(p) = parameter(n) {
            e.insert("lower".into(), toml::Value::Float(p.lower));
            e.insert("upper".into(), toml::Value::Float(p.upper));
            e.insert(
                "physical_range".into(),
                toml::Value::Array(
                    p.physical_range
                        .iter()
                        .map(|x| toml::Value::Float(*x))
                        .collect(),
                ),
            );
            e.insert("source".into(), toml::Value::String(p.source.into()));
            let findings = findings(p, *v, *se);
            if !findings.is_empty() {
                e.insert("finding".into(), toml::Value::String(findings.join("; ")));
            }
        }
        params.insert(n.clone(), toml::Value::Table(e));
    }
    prov.insert("parameters".into(), toml::Value::Table(params));
    t.insert("provenance".into(), toml::Value::Table(prov));
    // A table of strings, numbers and tables always serialises.
    toml::to_string(&t).unwrap_or_default()
}

/// What is wrong with a fitted value by the project's standards: outside its physical
/// range, on a search bound, or with a standard error of half its value or more.
#[must_use]
pub fn findings(p: &Parameter, value: f64, standard_error: f64) -> Vec<String> {
    let mut out = Vec::new();
    let [lo, hi] = p.physical_range;
    if value < lo || value > hi {
        out.push(format!(
            "outside its physical range [{lo}, {hi}] ({})",
            p.source
        ));
    }
    let tol = 1e-6 * (p.upper - p.lower).abs().max(1e-12);
    if (value - p.lower).abs() <= tol || (value - p.upper).abs() <= tol {
        out.push(format!("on its search bound [{}, {}]", p.lower, p.upper));
    }
    if !(standard_error.is_finite() && standard_error < 0.5 * value.abs()) {
        out.push(if standard_error.is_finite() {
            format!("standard error {standard_error:.3} is not below half the value")
        } else {
            "not identifiable from the data".into()
        });
    }
    out
}
