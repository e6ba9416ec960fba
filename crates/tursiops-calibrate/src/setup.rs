//! A setup: a robot and a model file, and how each case of a series is simulated.

use std::path::PathBuf;

use tursiops::dynamics::IntegratorKind;
use tursiops::gait::{GaitParams, Pattern};
use tursiops::hydro::{ModelSpec, QuasiSteady};
use tursiops::metrics::TurningMetrics;
use tursiops::spec::SimulationSpec;
use tursiops::{Error, Robot, Simulation};

use crate::parameter::{Component, Location, Parameter};

fn component_table(table: &toml::Table, component: Component) -> Option<&toml::Table> {
    table
        .get("component")?
        .as_array()?
        .iter()
        .filter_map(|c| c.as_table())
        .find(|c| c.get("type").and_then(|t| t.as_str()) == Some(component.type_name()))
}

fn component_table_mut(table: &mut toml::Table, component: Component) -> Option<&mut toml::Table> {
    table
        .get_mut("component")?
        .as_array_mut()?
        .iter_mut()
        .filter_map(|c| c.as_table_mut())
        .find(|c| c.get("type").and_then(|t| t.as_str()) == Some(component.type_name()))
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
    /// Integrate every case's whole duration (default `true`: calibration's objective
    /// stays smooth in the parameters); `false` stops each once its metrics have settled
    /// to 1e-4 (see `Simulation::full_duration`), as `validate` does by default.
    pub full_duration: bool,
    /// Exponent p of the norm calibration minimises, `sum |e_i|^p` over the relative
    /// errors (default 2: least squares). A larger p weighs the worst numbers more, towards
    /// the minimax fit that a bound on every error asks for; the standard errors then
    /// describe that objective's curvature, not a least-squares variance.
    pub norm_exponent: f64,
    /// The minimiser calibration uses (default Levenberg-Marquardt).
    pub method: Method,
    /// Where the fit may look (default: each parameter's search bounds, wider than its
    /// physical range so that a fit pushing outside it shows as a finding).
    pub bounds: Bounds,
}

/// The range a fit searches each parameter in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Bounds {
    /// The search bounds ([`Parameter::bounds`]), wider than the physical range: a value
    /// the data push outside it shows as a finding (default).
    #[default]
    Search,
    /// The physical range ([`Parameter::physical_range`]): the best fit with every value
    /// physical; a value that ends on the range's edge is a finding.
    Physical,
}

impl Bounds {
    /// The interval `p` is searched in.
    #[must_use]
    pub fn of(self, p: Parameter) -> [f64; 2] {
        match self {
            Bounds::Search => p.bounds(),
            Bounds::Physical => p.physical_range(),
        }
    }
}

/// How [`calibrate`](crate::calibrate()) minimises.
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
            full_duration: true,
            norm_exponent: 2.0,
            method: Method::default(),
            bounds: Bounds::default(),
        }
    }

    /// The value of parameter `p` (its default when the file does not set it).
    pub fn get(&self, p: Parameter) -> Result<f64, Error> {
        let t = &self.model;
        let missing = || self.missing(p);
        let (component, key, index) = match p.location() {
            Location::GaitDefault(key) => {
                if let Some(v) = t
                    .get("gait_defaults")
                    .and_then(|g| g.get(key))
                    .and_then(as_f64)
                {
                    return Ok(v);
                }
                let g = self.gait(Pattern::Straight, 1.0, 0.0)?;
                return p.gait_value(&g).ok_or_else(missing);
            }
            Location::Component {
                component,
                key,
                index,
            } => (component, key, index),
        };
        let c = component_table(t, component).ok_or_else(missing)?;
        if let Some(i) = index {
            return c
                .get(key)
                .and_then(|v| v.as_array())
                .and_then(|a| a.get(i))
                .and_then(as_f64)
                .ok_or_else(missing);
        }
        // A key the file leaves out takes the component's own default.
        Ok(c.get(key).and_then(as_f64).unwrap_or(match p {
            Parameter::DragScale | Parameter::VirtualMassScale => 1.0,
            Parameter::LeadingEdgeSuction => QuasiSteady::default().leading_edge_suction,
            Parameter::NormalForceCoefficient => QuasiSteady::default().normal_force_coefficient,
            Parameter::HeadCrossFlowCoefficient => c
                .get("body_cross_flow_coefficient")
                .and_then(as_f64)
                .unwrap_or(0.0),
            _ => 0.0,
        }))
    }

    /// Sets parameter `p` in the model table.
    pub fn set(&mut self, p: Parameter, value: f64) -> Result<(), Error> {
        let missing = self.missing(p);
        let (component, key, index) = match p.location() {
            Location::GaitDefault(key) => {
                let g = self
                    .model
                    .entry("gait_defaults")
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                let g = g.as_table_mut().ok_or(missing)?;
                g.insert(key.to_string(), toml::Value::Float(value));
                return Ok(());
            }
            Location::Component {
                component,
                key,
                index,
            } => (component, key, index),
        };
        let Some(c) = component_table_mut(&mut self.model, component) else {
            return Err(missing);
        };
        match index {
            Some(i) => match c.get_mut(key).and_then(|v| v.as_array_mut()) {
                Some(arr) if arr.len() > i => arr[i] = toml::Value::Float(value),
                _ => return Err(missing),
            },
            None => {
                c.insert(key.to_string(), toml::Value::Float(value));
            }
        }
        Ok(())
    }

    fn missing(&self, p: Parameter) -> Error {
        Error::InvalidValue {
            key: format!("{}: {}", self.model_path.display(), p.location()),
            value: "missing".into(),
            reason: format!("the model has no component for parameter {p}"),
        }
    }

    /// The model as parsed.
    pub fn spec(&self) -> Result<ModelSpec, Error> {
        Ok(ModelSpec::from_table(&self.model, &self.model_path)?)
    }

    /// The gait of a case: the model's gait defaults, then the case's settings.
    pub fn gait(&self, pattern: Pattern, freq_hz: f64, head_deg: f64) -> Result<GaitParams, Error> {
        let mut params = tursiops::spec::model_gait(&self.spec()?)?.params;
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

    /// The setup's simulation of `gait`: planar, Munk moment on, Dormand-Prince at the
    /// setup's tolerance, over the setup's duration (a [`SimulationSpec`] over the robot
    /// and the model being calibrated).
    fn simulation(&self, gait: GaitParams) -> Result<Simulation, Error> {
        // Dormand-Prince chooses its steps; `dt_s` is the 10 ms grid of rows (every
        // tenth 1 ms step), as it always was.
        let spec = SimulationSpec {
            integrator: IntegratorKind::DOPRI5,
            rtol: self.rtol,
            atol: 1e-10,
            duration_s: self.duration_s,
            dt_s: Some(1e-3),
            full_duration: self.full_duration,
            ..SimulationSpec::default()
        };
        spec.load_with(self.robot.clone(), self.spec()?)?
            .simulation_with(gait)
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
