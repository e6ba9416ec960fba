//! The subcommands.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use serde_json::json;
use tursiops::dynamics::{DynamicsOptions, IntegratorKind};
use tursiops::gait::{Direction, GaitParams, Pattern};
use tursiops::hydro::{ForceModel, ModelSpec};
use tursiops::robot::{JointKind, Robot};
use tursiops::{Simulation, SimulationResult};

use crate::args::{Cli, Command, DirectionArg, GaitArgs, IntegratorArg, RobotArgs, SimulateArgs};
use crate::output::{RunRecord, finite, write_atomic};

pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Robot(a) => robot(a),
        Command::Simulate(a) => simulate(*a),
    }
}

fn load_robot(path: Option<&PathBuf>) -> anyhow::Result<Robot> {
    Ok(match path {
        Some(p) => Robot::load(p)?,
        None => Robot::dolphin()?,
    })
}

fn load_model(name: &str, robot: &Robot) -> anyhow::Result<(String, Box<dyn ForceModel>)> {
    let spec = match name {
        "paper" | "default" => ModelSpec::paper()?,
        "none" => ModelSpec::none(),
        path => {
            let p = Path::new(path);
            if !p.exists() {
                bail!("--model {path}: no such model file (use a path, `paper` or `none`)");
            }
            ModelSpec::load(p)?
        }
    };
    let model = spec.build(robot)?;
    Ok((spec.name.clone(), Box::new(model)))
}

fn parse_twist(s: &str) -> anyhow::Result<[f64; 6]> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 6 {
        bail!("--initial-twist {s}: expected six comma-separated numbers vx,vy,vz,wx,wy,wz");
    }
    let mut out = [0.0; 6];
    for (o, p) in out.iter_mut().zip(&parts) {
        *o = p
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .with_context(|| format!("--initial-twist {s}: `{p}` is not a finite number"))?;
    }
    Ok(out)
}

/// Everything a simulating subcommand needs, validated.
pub struct Case {
    pub robot: Robot,
    pub model_name: String,
    pub params: GaitParams,
    pub integrator: IntegratorKind,
    pub integrator_name: &'static str,
    pub dynamics: DynamicsOptions,
    pub twist: [f64; 6],
    pub duration_s: f64,
    pub dt_s: f64,
    pub model_arg: String,
}

fn positive(flag: &str, v: f64) -> anyhow::Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        bail!("{flag} {v}: must be a finite positive number")
    }
}

pub fn case(a: &GaitArgs) -> anyhow::Result<Case> {
    let robot = load_robot(a.robot.as_ref())?;
    let (model_name, _) = load_model(&a.model, &robot)?;
    let pattern: Pattern = a.pattern.parse()?;
    let duration_s = positive("--duration", a.duration_s)?;
    let dt_s = positive("--dt", a.dt_s)?;
    if dt_s > duration_s {
        bail!("--dt {dt_s}: longer than --duration {duration_s}");
    }
    let freq = a.freq_hz;
    if pattern.uses_fins() {
        positive("--freq", freq)?;
    }
    if !a.head_deg.is_finite() {
        bail!("--head-deg {}: must be a finite number", a.head_deg);
    }
    let mut params = GaitParams {
        pattern,
        direction: match a.direction {
            DirectionArg::Left => Direction::Left,
            DirectionArg::Right => Direction::Right,
        },
        pectoral_frequency_hz: freq,
        head_offset_rad: if pattern.uses_head() {
            a.head_deg.to_radians()
        } else {
            0.0
        },
        ..GaitParams::default()
    };
    if let Some(v) = a.caudal_freq_hz {
        params.caudal_frequency_hz = positive("--caudal-freq", v)?;
    }
    if let Some(v) = a.caudal_amp_deg {
        params.caudal_amplitude_rad = v.to_radians();
    }
    if let Some(v) = a.flap_amp_deg {
        params.flap_amplitude_rad = v.to_radians();
    }
    if let Some(v) = a.swing_amp_deg {
        params.swing_amplitude_rad = v.to_radians();
    }
    if let Some(v) = a.outer_ratio {
        params.outer_amplitude_ratio = v;
    }
    if let Some(v) = a.phase_deg {
        params.pectoral_phase_rad = v.to_radians();
    }
    if let Some(v) = a.ramp_s {
        params.ramp_s = v;
    }
    // Validate the gait against the robot now, so errors name the flags' values.
    tursiops::PatternGait::new(&robot, params)?;
    positive("--rtol", a.rtol)?;
    positive("--atol", a.atol)?;
    let (integrator, integrator_name) = match a.integrator {
        IntegratorArg::Rk4 => (IntegratorKind::Rk4, "rk4"),
        IntegratorArg::Euler => (IntegratorKind::Euler, "euler"),
        IntegratorArg::Dopri5 => (
            IntegratorKind::Dopri5 {
                rtol: a.rtol,
                atol: a.atol,
            },
            "dopri5",
        ),
        IntegratorArg::Rapier => bail!(
            "--integrator rapier: the rapier backend is not implemented yet (issue #4); use rk4 or euler"
        ),
    };
    let twist = match &a.initial_twist {
        Some(s) => parse_twist(s)?,
        None => [0.0; 6],
    };
    Ok(Case {
        robot,
        model_name,
        params,
        integrator,
        integrator_name,
        dynamics: DynamicsOptions {
            munk_moment: !a.no_munk,
            planar: a.planar,
        },
        twist,
        duration_s,
        dt_s,
        model_arg: a.model.clone(),
    })
}

impl Case {
    pub fn run(&self) -> anyhow::Result<SimulationResult> {
        let (_, model) = load_model(&self.model_arg, &self.robot)?;
        let result = Simulation::new(self.robot.clone(), model)
            .gait(self.params)
            .integrator(self.integrator)
            .dynamics(self.dynamics)
            .initial_twist(self.twist)
            .duration_s(self.duration_s)
            .dt_s(self.dt_s)
            .run()?;
        Ok(result)
    }

    pub fn record(&self, r: &SimulationResult) -> RunRecord {
        let m = &r.metrics;
        RunRecord {
            pattern: self.params.pattern.label().to_string(),
            direction: format!("{:?}", self.params.direction).to_lowercase(),
            model: self.model_name.clone(),
            integrator: self.integrator_name.to_string(),
            pectoral_frequency_hz: self.params.pectoral_frequency_hz,
            head_offset_deg: self.params.head_offset_rad.to_degrees(),
            yaw_rate_rad_s: m.yaw_rate_rad_s,
            radius_m: finite(m.radius_m),
            radius_bl: finite(m.radius_bl),
            speed_m_s: m.speed_m_s,
            settled: m.settled,
            transient_s: m.transient_s,
            cycles: m.cycles,
            period_s: r.period_s,
            duration_s: self.duration_s,
            dt_s: self.dt_s,
            kinetic_energy_start_j: r.kinetic_energy_start_j,
            kinetic_energy_end_j: r.kinetic_energy_end_j,
        }
    }
}

fn trajectory_csv(r: &SimulationResult) -> String {
    let t = &r.trajectory;
    let mut s = String::with_capacity(t.len() * 100);
    s.push_str("t_s,x_m,y_m,z_m,yaw_rad,u_m_s,v_m_s,r_rad_s,kinetic_energy_j\n");
    for i in 0..t.len() {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{}",
            t.t_s[i],
            t.x_m[i],
            t.y_m[i],
            t.z_m[i],
            t.yaw_rad[i],
            t.u_m_s[i],
            t.v_m_s[i],
            t.r_rad_s[i],
            t.kinetic_energy_j[i]
        );
    }
    s
}

fn simulate(a: SimulateArgs) -> anyhow::Result<ExitCode> {
    let case = case(&a.gait)?;
    let result = case.run()?;
    if let Some(out) = &a.out {
        let mut inputs: Vec<&Path> = Vec::new();
        if let Some(r) = &a.gait.robot {
            inputs.push(r);
        }
        let model_path = Path::new(&a.gait.model);
        inputs.push(model_path);
        write_atomic(out, trajectory_csv(&result).as_bytes(), &inputs)?;
    }
    let rec = case.record(&result);
    if a.json {
        println!("{}", serde_json::to_string_pretty(&rec)?);
    } else {
        print_record(&rec);
        if !rec.settled {
            eprintln!(
                "tursiops: warning: the yaw rate did not settle; metrics are of the last half of the run"
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn print_record(r: &RunRecord) {
    let radius = r.radius_m.map_or("inf (straight)".to_string(), |v| {
        format!("{v:.4} m ({:.3} BL)", r.radius_bl.unwrap_or(f64::NAN))
    });
    println!(
        "pattern {} ({}), model {}, integrator {}",
        r.pattern, r.direction, r.model, r.integrator
    );
    println!("  pectoral frequency  {:.3} Hz", r.pectoral_frequency_hz);
    println!("  head offset         {:.2} deg", r.head_offset_deg);
    println!("  yaw rate            {:.4} rad/s", r.yaw_rate_rad_s);
    println!("  turning radius      {radius}");
    println!("  speed               {:.4} m/s", r.speed_m_s);
    println!(
        "  settled             {} (transient {:.1} s, {} cycles of {:.3} s averaged)",
        if r.settled { "yes" } else { "NO" },
        r.transient_s,
        r.cycles,
        r.period_s
    );
    println!(
        "  kinetic energy      {:.4} J -> {:.4} J",
        r.kinetic_energy_start_j, r.kinetic_energy_end_j
    );
}

fn robot(a: RobotArgs) -> anyhow::Result<ExitCode> {
    let robot = load_robot(a.robot.as_ref())?;
    let rb = robot.rigid_body();
    let geo = robot.geometry();
    let i = rb.inertia_kg_m2;
    let links = robot.links();
    let joints: Vec<_> = robot
        .joints()
        .iter()
        .map(|j| {
            let (kind, lo, hi) = match j.kind {
                JointKind::Revolute { lower_rad, upper_rad } => ("revolute", Some(lower_rad.to_degrees()), Some(upper_rad.to_degrees())),
                JointKind::Continuous => ("continuous", None, None),
                JointKind::Fixed => ("fixed", None, None),
            };
            json!({
                "name": j.name, "type": kind,
                "parent": links[j.parent.0].name, "child": links[j.child.0].name,
                "axis": [j.axis.x, j.axis.y, j.axis.z],
                "origin_m": [j.origin.translation.x, j.origin.translation.y, j.origin.translation.z],
                "lower_deg": lo, "upper_deg": hi,
            })
        })
        .collect();
    let surfaces: Vec<_> = robot
        .surfaces
        .iter()
        .map(|s| {
            json!({
                "link": links[s.link.0].name,
                "role": format!("{:?}", s.role).to_lowercase(),
                "side": s.side.map(|x| format!("{x:?}").to_lowercase()),
                "area_m2": s.area_m2, "chord_m": s.chord_m, "aspect_ratio": s.aspect_ratio,
            })
        })
        .collect();
    let am = robot.added_mass.diagonal;
    let v = json!({
        "name": robot.name(),
        "source": robot.source(),
        "mass_kg": rb.mass_kg,
        "com_m": [rb.com_m.x, rb.com_m.y, rb.com_m.z],
        "inertia_kg_m2": [[i[(0,0)], i[(0,1)], i[(0,2)]], [i[(1,0)], i[(1,1)], i[(1,2)]], [i[(2,0)], i[(2,1)], i[(2,2)]]],
        "body_length_m": robot.body.length_m,
        "wetted_area_m2": robot.body.wetted_area_m2,
        "buoyancy_volume_m3": robot.body.buoyancy_volume_m3,
        "added_mass": {"surge_kg": am[0], "sway_kg": am[1], "heave_kg": am[2], "roll_kg_m2": am[3], "pitch_kg_m2": am[4], "yaw_kg_m2": am[5]},
        "head_area_m2": robot.head.as_ref().map(|h| h.area_m2),
        "joints": joints,
        "surfaces": surfaces,
        "geometry": {
            "volume_m3": geo.volume_m3,
            "centroid_m": [geo.centroid_m.x, geo.centroid_m.y, geo.centroid_m.z],
            "link_areas_m2": geo.link_areas_m2.iter().map(|(n, a)| json!({"link": n, "area_m2": a})).collect::<Vec<_>>(),
        },
    });
    if a.json {
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(ExitCode::SUCCESS);
    }
    println!("robot {} ({})", robot.name(), robot.source());
    println!(
        "  mass              {:.3} kg (composite of {} links)",
        rb.mass_kg,
        links.len()
    );
    println!(
        "  centre of mass    [{:.2e}, {:.2e}, {:.2e}] m",
        rb.com_m.x, rb.com_m.y, rb.com_m.z
    );
    println!(
        "  inertia (diag)    Ixx {:.3}  Iyy {:.3}  Izz {:.3} kg m^2",
        i[(0, 0)],
        i[(1, 1)],
        i[(2, 2)]
    );
    println!(
        "  added mass        surge {:.3} sway {:.3} heave {:.3} kg; roll {:.3} pitch {:.3} yaw {:.3} kg m^2",
        am[0], am[1], am[2], am[3], am[4], am[5]
    );
    println!(
        "  length            {:.3} m, wetted area {:.3} m^2",
        robot.body.length_m, robot.body.wetted_area_m2
    );
    println!(
        "  volume (geometry) {:.5} m^3 (buoyancy volume {:.5} m^3)",
        geo.volume_m3, robot.body.buoyancy_volume_m3
    );
    println!("  joints:");
    for j in robot.joints() {
        match j.limits_rad() {
            Some((lo, hi)) => println!(
                "    {:<22} [{:>7.2}, {:>6.2}] deg",
                j.name,
                lo.to_degrees(),
                hi.to_degrees()
            ),
            None => println!("    {:<22} (no limits)", j.name),
        }
    }
    println!("  fins:");
    for s in &robot.surfaces {
        println!(
            "    {:<22} {:?} area {:.3} m^2, chord {:.3} m, AR {:.2}",
            links[s.link.0].name, s.role, s.area_m2, s.chord_m, s.aspect_ratio
        );
    }
    if let Some(h) = &robot.head {
        println!(
            "    {:<22} head area {:.3} m^2",
            links[h.link.0].name, h.area_m2
        );
    }
    Ok(ExitCode::SUCCESS)
}
