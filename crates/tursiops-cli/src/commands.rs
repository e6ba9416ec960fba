//! The subcommands.

use std::path::Path;
use std::process::ExitCode;

use anyhow::bail;
use serde_json::json;
use tursiops::control::{Controller, HeadingController};
use tursiops::robot::JointKind;
use tursiops::{Simulation, SimulationResult};

use crate::args::{BenchArgs, Cli, Command, RobotArgs, SimulateArgs, StabilityArgs};
use crate::case::{Case, Lists, case, case_of, load_model_spec, load_robot};
use crate::output::{RunRecord, angle_deg, check_output, write_atomic_with};

pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    crate::output::allow_replacing_read_only(cli.force);
    match cli.command {
        Command::Robot(a) => robot(a),
        Command::Simulate(a) => simulate(*a),
        Command::Track(a) => crate::control::track(*a),
        Command::Sweep(a) => crate::sweep::sweep(*a),
        Command::Analyze(a) => crate::analyze::analyze(a),
        Command::Plot(a) => crate::plot::plot(*a),
        Command::Forces(a) => crate::forces::forces(a),
        Command::Compare(a) => crate::compare::compare(*a),
        Command::Validate(a) => crate::validate::validate(a),
        Command::Calibrate(a) => crate::calibrate::calibrate(a),
        Command::Stability(a) => stability(*a),
        Command::Bench(a) => bench(a),
    }
}

/// The comment lines and the column header of a trajectory CSV: `# key=value` comments
/// that `analyze` reads back (`meta`, more of them, each with a leading space), then the
/// path's columns and those `Record` added (attitude, every joint's, each force
/// component's).
fn write_csv_head(
    w: &mut dyn std::io::Write,
    case: &Case,
    period_s: f64,
    meta: &str,
    attitude: bool,
    joints: bool,
    forces: &mut dyn Iterator<Item = &str>,
) -> std::io::Result<()> {
    writeln!(
        w,
        "# tursiops simulate: pattern={} pectoral_frequency_hz={} head_offset_deg={} model={} integrator={}",
        case.gait.params.pattern,
        case.gait.params.pectoral_frequency_hz,
        angle_deg(case.gait.params.head_offset_rad),
        case.model.name,
        case.integrator.name()
    )?;
    writeln!(
        w,
        "# period_s={} body_length_m={}{meta}",
        period_s,
        case.robot.body_length_m()
    )?;
    let name = |s: &str| -> String {
        s.chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
            .collect()
    };
    let mut header = String::from("t_s,x_m,y_m,z_m,yaw_rad,u_m_s,v_m_s,r_rad_s,kinetic_energy_j");
    if attitude {
        header.push_str(",roll_rad,pitch_rad,w_m_s,p_rad_s,q_rad_s");
    }
    if joints {
        for j in case.robot.joints() {
            let n = name(&j.name);
            header.push_str(&format!(",{n}_rad,{n}_rad_s"));
        }
    }
    for c in forces {
        let n = name(c);
        for axis in ["x_n", "y_n", "z_n", "k_n_m", "m_n_m", "n_n_m"] {
            header.push_str(&format!(",{n}_{axis}"));
        }
    }
    writeln!(w, "{header}")
}

/// One CSV row: the path's nine columns, then the attitude's five, each joint's angle and
/// rate, each force component's wrench.
fn write_csv_row(
    w: &mut dyn std::io::Write,
    path: [f64; 9],
    attitude: Option<[f64; 5]>,
    joints: &mut dyn Iterator<Item = (f64, f64)>,
    forces: &mut dyn Iterator<Item = &[f64; 6]>,
) -> std::io::Result<()> {
    let [t, x, y, z, yaw, u, v, r, e] = path;
    write!(w, "{t},{x},{y},{z},{yaw},{u},{v},{r},{e}")?;
    if let Some([roll, pitch, heave, p, q]) = attitude {
        write!(w, ",{roll},{pitch},{heave},{p},{q}")?;
    }
    for (angle, rate) in joints {
        write!(w, ",{angle},{rate}")?;
    }
    for wrench in forces {
        for v in wrench {
            write!(w, ",{v}")?;
        }
    }
    writeln!(w)
}

/// The sink that writes a streaming run's rows as CSV into `w` (the head before the
/// first row), with the columns `record` asks for.
pub fn csv_sink<'a>(
    w: &'a mut (dyn std::io::Write + Send),
    case: &'a Case,
    period_s: f64,
    meta: &'a str,
    record: tursiops::Record,
) -> tursiops::RowSink<'a> {
    let mut head = false;
    Box::new(move |row: &tursiops::RecordedRow<'_>| {
        if !head {
            head = true;
            write_csv_head(
                &mut *w,
                case,
                period_s,
                meta,
                record.attitude,
                record.joints,
                &mut row.forces.iter().map(|(n, _)| n.as_str()),
            )?;
        }
        let [x, y, z] = row.position_m;
        write_csv_row(
            &mut *w,
            [
                row.t_s,
                x,
                y,
                z,
                row.yaw_rad,
                row.u_m_s,
                row.v_m_s,
                row.r_rad_s,
                row.kinetic_energy_j,
            ],
            row.attitude,
            &mut row.joints.iter().map(|m| (m.angle_rad, m.rate_rad_s)),
            &mut row.forces.iter().map(|(_, wrench)| wrench),
        )
    })
}

/// Runs `run` with `--out FILE` open for its rows (the temporary file written
/// exclusively and renamed at the end, as every output), so that memory does not grow
/// with `--record`'s columns or the duration. A failed write is reported with the time
/// it happened at; a failed run leaves no file.
pub fn streamed<T>(
    out: &Path,
    inputs: &[&Path],
    run: impl FnOnce(&mut (dyn std::io::Write + Send)) -> Result<T, tursiops::Error>,
) -> anyhow::Result<T> {
    let mut failure: Option<tursiops::Error> = None;
    let mut result = None;
    let written = write_atomic_with("--out", out, inputs, |w| match run(w) {
        Ok(r) => {
            result = Some(r);
            Ok(())
        }
        Err(e) => {
            failure = Some(e);
            Err(std::io::Error::other("the simulation stopped"))
        }
    });
    match (failure, written, result) {
        (Some(tursiops::Error::Output { t_s, source }), _, _) => {
            bail!(
                "--out {}: cannot write (at t = {t_s} s): {source}",
                out.display()
            )
        }
        (Some(e), _, _) => Err(e.into()),
        (None, Err(e), _) => Err(e),
        (None, Ok(()), Some(r)) => Ok(r),
        (None, Ok(()), None) => bail!("--out {}: the run produced no result", out.display()),
    }
}

pub fn single(lists: &Lists) -> anyhow::Result<(f64, f64)> {
    if lists.freq_hz.len() > 1 || lists.head_deg.len() > 1 {
        bail!(
            "simulate runs one case; use `tursiops sweep` for a comma list of --freq or --head-deg"
        );
    }
    Ok((lists.freq_hz[0], lists.head_deg[0]))
}

/// The `--json` record of `simulate`: the run's, with the heading response after
/// `--heading-deg`.
#[derive(serde::Serialize)]
#[serde(untagged)]
pub enum SimRecord {
    Open(RunRecord),
    Heading(tursiops::spec::HeadingSummary),
}

/// The single case `simulate` runs, every flag checked (the `--out` file aside).
pub fn simulate_case(a: &SimulateArgs) -> anyhow::Result<Case> {
    // The one case in the spec: its fin frequency and head offset, the heading it turns
    // to and the control rate (checked whether or not a heading uses it).
    let mut spec = a.gait.spec();
    if let Some([f]) = a.gait.freq.as_deref() {
        spec.gait.pectoral_frequency_hz = Some(*f);
    }
    if let Some([h]) = a.gait.head_deg.as_deref() {
        spec.gait.head_offset_deg = Some(*h);
    }
    spec.heading_deg = a.heading_deg;
    spec.control_rate_hz = a.control_rate_hz;
    let (base, lists) = case_of(&a.gait, spec)?;
    let (f, h) = single(&lists)?;
    let case = base.with(f, h);
    if a.heading_deg.is_some() {
        return Ok(case);
    }
    // A setting the pattern does not use, given on the command line: said, not silently
    // dropped (the run is the same without it).
    let pattern = case.gait.params.pattern;
    if a.gait.head_deg.is_some() && h != 0.0 && !pattern.uses_head() {
        eprintln!(
            "tursiops: warning: --head-deg {}: pattern {pattern} holds the head straight (Patterns III and IV offset it)",
            crate::output::num(h)
        );
    }
    if a.gait.freq.is_some() && !pattern.uses_fins() {
        eprintln!(
            "tursiops: warning: --freq {}: pattern {pattern} does not move the pectoral fins (Patterns I, II and IV do)",
            crate::output::num(f)
        );
    }
    Ok(case)
}

/// What drives a `simulate` run: the simulation, and the heading controller when
/// `--heading-deg` closes the loop.
struct Plan {
    sim: Simulation,
    heading: Option<(f64, HeadingController)>,
    /// The open loop's controller, which commands nothing.
    open: (),
}

impl Plan {
    fn new(a: &SimulateArgs, case: &Case) -> anyhow::Result<Plan> {
        let heading = match case.spec.heading_deg {
            Some(deg) => Some((deg, case.heading_controller(deg.to_radians())?)),
            None => None,
        };
        Ok(Plan {
            sim: case.simulation()?.record(a.output.record.0),
            heading,
            open: (),
        })
    }

    /// The simulation and what controls it.
    fn parts(&mut self) -> (&Simulation, &mut dyn Controller) {
        let controller: &mut dyn Controller = match &mut self.heading {
            Some((_, c)) => c,
            None => &mut self.open,
        };
        (&self.sim, controller)
    }

    fn simulated(&self, case: &Case, result: &SimulationResult) -> SimRecord {
        match self.heading {
            Some((deg, _)) => SimRecord::Heading(case.heading_summary(deg, result)),
            None => SimRecord::Open(case.record(result)),
        }
    }
}

/// Runs a case of [`simulate_case`], recording the `--record` columns.
pub fn run_simulate(a: &SimulateArgs, case: &Case) -> anyhow::Result<SimRecord> {
    let mut plan = Plan::new(a, case)?;
    let (sim, controller) = plan.parts();
    let result = sim.run_controlled(controller)?;
    Ok(plan.simulated(case, &result))
}

fn simulate(a: SimulateArgs) -> anyhow::Result<ExitCode> {
    let case = simulate_case(&a)?;
    crate::control::record_needs_out(&a.output)?;
    let inputs: Vec<&Path> = case.files.iter().map(|p| p.as_path()).collect();
    let s = match &a.output.out {
        Some(out) => {
            check_output("--out", out, &inputs)?;
            let mut plan = Plan::new(&a, &case)?;
            let (sim, controller) = plan.parts();
            let result = streamed(out, &inputs, |w| {
                let mut run = sim.start()?;
                run.stream(csv_sink(w, &case, run.period_s(), "", a.output.record.0))?;
                run.run(controller)?;
                run.finish()
            })?;
            plan.simulated(&case, &result)
        }
        None => run_simulate(&a, &case)?,
    };
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&s)?);
        return Ok(ExitCode::SUCCESS);
    }
    match &s {
        SimRecord::Open(rec) => {
            print_record(rec)?;
            if !rec.settled {
                eprintln!(
                    "tursiops: warning: the yaw rate did not settle; metrics are of the last half of the run"
                );
            }
        }
        SimRecord::Heading(rec) => crate::control::print_heading(rec)?,
    }
    Ok(ExitCode::SUCCESS)
}

#[derive(serde::Serialize)]
struct StabilityRecord {
    pattern: String,
    model: String,
    surge_m_s: f64,
    sway_m_s: f64,
    yaw_rate_rad_s: f64,
    eigenvalues: Vec<[f64; 2]>,
    stable: bool,
    criterion: f64,
    derivatives: Derivatives,
    components: Vec<ComponentRecord>,
    period_s: f64,
}

#[derive(serde::Serialize)]
struct Derivatives {
    y_v: f64,
    y_r: f64,
    n_v: f64,
    n_r: f64,
}

impl From<[f64; 4]> for Derivatives {
    fn from(d: [f64; 4]) -> Self {
        Derivatives {
            y_v: d[0],
            y_r: d[1],
            n_v: d[2],
            n_r: d[3],
        }
    }
}

#[derive(serde::Serialize)]
struct ComponentRecord {
    name: String,
    #[serde(flatten)]
    derivatives: Derivatives,
}

fn stability(a: StabilityArgs) -> anyhow::Result<ExitCode> {
    if a.gait.integrator != crate::args::IntegratorArg::Rk4 {
        bail!(
            "--integrator {}: stability finds the cycle-averaged equilibrium by Newton's method from an RK4 run's last cycle; leave it out",
            a.gait.integrator.kind().name()
        );
    }
    let (base, lists) = case(&a.gait)?;
    let (f, h) = single(&lists)?;
    let case = base.with(f, h);
    let s = case.stability()?;
    let rec = StabilityRecord {
        pattern: case.gait.params.pattern.label().to_string(),
        model: case.model.name.clone(),
        surge_m_s: s.equilibrium[0],
        sway_m_s: s.equilibrium[1],
        yaw_rate_rad_s: s.equilibrium[2],
        eigenvalues: s.eigenvalues.clone(),
        stable: s.stable,
        criterion: s.criterion,
        derivatives: s.derivatives.into(),
        components: s
            .components
            .iter()
            .map(|c| ComponentRecord {
                name: c.name.clone(),
                derivatives: c.derivatives.into(),
            })
            .collect(),
        period_s: s.period_s,
    };
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&rec)?);
        return Ok(ExitCode::SUCCESS);
    }
    outln!(
        "{} under {}: steady state u {:.4} m/s, v {:.4} m/s, r {:.4} rad/s (cycle-averaged, period {} s)",
        rec.pattern,
        rec.model,
        rec.surge_m_s,
        rec.sway_m_s,
        rec.yaw_rate_rad_s,
        rec.period_s
    );
    outln!("  eigenvalues (1/s):");
    for [re, im] in &rec.eigenvalues {
        outln!("    {re:+.5} {im:+.5}i");
    }
    let d = &rec.derivatives;
    outln!(
        "  Y_v {:+.4} N s/m, Y_r {:+.4} N s, N_v {:+.4} N s, N_r {:+.4} N m s",
        d.y_v,
        d.y_r,
        d.n_v,
        d.n_r
    );
    // The largest real part, zero to rounding: a perturbation neither grows nor decays.
    let largest = rec
        .eigenvalues
        .iter()
        .map(|z| z[0])
        .fold(f64::NEG_INFINITY, f64::max);
    outln!(
        "  criterion C = Y_v N_r - N_v Y_r = {:+.5}: {}",
        rec.criterion,
        if rec.stable {
            "directionally stable (every eigenvalue decays)"
        } else if largest.abs() <= 1e-9 {
            "neutral (the largest eigenvalue is zero: a perturbation neither grows nor decays)"
        } else {
            "unstable (an eigenvalue grows)"
        }
    );
    outln!("  per component (Y_v, Y_r, N_v, N_r):");
    for c in &rec.components {
        let d = &c.derivatives;
        if [d.y_v, d.y_r, d.n_v, d.n_r].iter().any(|x| x.abs() > 1e-9) {
            outln!(
                "    {:<22} {:+.4} {:+.4} {:+.4} {:+.4}",
                c.name,
                d.y_v,
                d.y_r,
                d.n_v,
                d.n_r
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// One row of `tursiops bench`: the fastest of `--repeat` runs of one integrator.
#[derive(Debug, serde::Serialize)]
struct BenchRow {
    integrator: &'static str,
    steps: usize,
    seconds: f64,
    steps_per_second: f64,
    us_per_step: f64,
}

fn bench(a: BenchArgs) -> anyhow::Result<ExitCode> {
    use tursiops::Simulation;
    use tursiops::dynamics::IntegratorKind;
    if a.repeat == 0 {
        bail!("--repeat 0: must be at least 1");
    }
    if a.repeat > 100 {
        bail!(
            "--repeat {}: at most 100 (the fastest of a few runs is the measurement)",
            a.repeat
        );
    }
    if a.work_precision {
        if a.integrator.is_some() {
            bail!("--integrator with --work-precision: name the ladders with --integrators");
        }
        return crate::work_precision::work_precision(&a);
    }
    let kinds: Vec<IntegratorKind> = match a.integrator {
        None => IntegratorKind::ALL.to_vec(),
        Some(arg) => vec![arg.kind()],
    };
    let gait = tursiops::work_precision::standard_gait();
    let spec = load_model_spec(&a.model)?;
    let mut rows = Vec::new();
    for kind in kinds {
        let name = kind.name();
        // One simulation per integrator, its model built on the simulation's own robot,
        // run `repeat` times (a run does not change it).
        let sim = Simulation::dolphin()?;
        let model = spec.build(sim.robot())?;
        let sim = sim
            .model(Box::new(model))
            .gait(gait)
            .integrator(kind)
            .dt_s(1e-3)
            .duration_s(60.0);
        let mut best = f64::INFINITY;
        let mut steps = 0;
        for _ in 0..a.repeat {
            let t0 = std::time::Instant::now();
            let r = sim.run()?;
            best = best.min(t0.elapsed().as_secs_f64());
            steps = r.steps;
        }
        rows.push(BenchRow {
            integrator: name,
            steps,
            seconds: best,
            steps_per_second: steps as f64 / best,
            us_per_step: best * 1e6 / steps as f64,
        });
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        outln!(
            "standard case: dolphin, Pattern IV, pectoral 1 Hz, head 30 deg, dt 1 ms, 60 s simulated (best of {})",
            a.repeat
        );
        outln!(
            "{:<10} {:>8} {:>12} {:>16} {:>12}",
            "integrator",
            "steps",
            "seconds",
            "steps_per_second",
            "us_per_step"
        );
        for r in &rows {
            outln!(
                "{:<10} {:>8} {:>12.4} {:>16.0} {:>12.3}",
                r.integrator,
                r.steps,
                r.seconds,
                r.steps_per_second,
                r.us_per_step
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

pub fn print_record(r: &RunRecord) -> std::io::Result<()> {
    let radius = r.radius_m.map_or("inf (straight)".to_string(), |v| {
        format!("{v:.4} m ({:.3} BL)", r.radius_bl.unwrap_or(f64::NAN))
    });
    outln!(
        "pattern {} ({}), model {}, integrator {}",
        r.pattern,
        r.direction,
        r.model,
        r.integrator
    );
    outln!("  pectoral frequency  {:.3} Hz", r.pectoral_frequency_hz);
    outln!("  head offset         {:.2} deg", r.head_offset_deg);
    outln!("  yaw rate            {:.4} rad/s", r.yaw_rate_rad_s);
    outln!("  turning radius      {radius}");
    outln!("  speed               {:.4} m/s", r.speed_m_s);
    outln!("  surge               {:.4} m/s", r.surge_m_s);
    outln!(
        "  settled             {} (transient {:.1} s, {} cycles of {:.3} s averaged)",
        if r.settled { "yes" } else { "NO" },
        r.transient_s,
        r.cycles,
        r.period_s
    );
    outln!(
        "  kinetic energy      {:.4} J -> {:.4} J",
        r.kinetic_energy_start_j,
        r.kinetic_energy_end_j
    );
    Ok(())
}

fn robot(a: RobotArgs) -> anyhow::Result<ExitCode> {
    use std::io::Write as _;
    let robot = load_robot(a.robot.as_ref())?;
    let rb = robot.rigid_body();
    let geo = robot.geometry();
    let i = rb.inertia_kg_m2;
    let links = robot.links();
    let am = robot.added_mass().diagonal;
    if a.json {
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
            .surfaces()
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
        let v = json!({
            "name": robot.name(),
            "source": robot.source(),
            "mass_kg": rb.mass_kg,
            "com_m": [rb.com_m.x, rb.com_m.y, rb.com_m.z],
            "inertia_kg_m2": [[i[(0,0)], i[(0,1)], i[(0,2)]], [i[(1,0)], i[(1,1)], i[(1,2)]], [i[(2,0)], i[(2,1)], i[(2,2)]]],
            "body_length_m": robot.body().length_m,
            "wetted_area_m2": robot.body().wetted_area_m2,
            "buoyancy_volume_m3": robot.body().buoyancy_volume_m3,
            "added_mass": {"surge_kg": am[0], "sway_kg": am[1], "heave_kg": am[2], "roll_kg_m2": am[3], "pitch_kg_m2": am[4], "yaw_kg_m2": am[5]},
            "head_area_m2": robot.head().map(|h| h.area_m2),
            "joints": joints,
            "surfaces": surfaces,
            "geometry": {
                "volume_m3": geo.volume_m3,
                "centroid_m": [geo.centroid_m.x, geo.centroid_m.y, geo.centroid_m.z],
                "link_areas_m2": geo.link_areas_m2.iter().map(|(n, a)| json!({"link": n, "area_m2": a})).collect::<Vec<_>>(),
            },
        });
        // Written straight to a buffered stdout: a robot of 10^5 links is a large document.
        let mut out = std::io::BufWriter::new(std::io::stdout().lock());
        serde_json::to_writer_pretty(&mut out, &v)?;
        writeln!(out)?;
        out.flush()?;
        return Ok(ExitCode::SUCCESS);
    }
    // One line per joint: buffered, not a write per line.
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    writeln!(out, "robot {} ({})", robot.name(), robot.source())?;
    writeln!(
        out,
        "  mass              {:.3} kg (composite of {} links)",
        rb.mass_kg,
        links.len()
    )?;
    writeln!(
        out,
        "  centre of mass    [{:.2e}, {:.2e}, {:.2e}] m",
        rb.com_m.x, rb.com_m.y, rb.com_m.z
    )?;
    writeln!(
        out,
        "  inertia (diag)    Ixx {:.3}  Iyy {:.3}  Izz {:.3} kg m^2",
        i[(0, 0)],
        i[(1, 1)],
        i[(2, 2)]
    )?;
    writeln!(
        out,
        "  added mass        surge {:.3} sway {:.3} heave {:.3} kg; roll {:.3} pitch {:.3} yaw {:.3} kg m^2",
        am[0], am[1], am[2], am[3], am[4], am[5]
    )?;
    writeln!(
        out,
        "  length            {:.3} m, wetted area {:.3} m^2",
        robot.body().length_m,
        robot.body().wetted_area_m2
    )?;
    writeln!(
        out,
        "  volume (geometry) {:.5} m^3 (buoyancy volume {:.5} m^3)",
        geo.volume_m3,
        robot.body().buoyancy_volume_m3
    )?;
    writeln!(out, "  joints:")?;
    for j in robot.joints() {
        match j.limits_rad() {
            Some((lo, hi)) => writeln!(
                out,
                "    {:<22} [{:>7.2}, {:>6.2}] deg",
                j.name,
                lo.to_degrees(),
                hi.to_degrees()
            )?,
            None => writeln!(out, "    {:<22} (no limits)", j.name)?,
        }
    }
    writeln!(out, "  fins:")?;
    for s in robot.surfaces() {
        writeln!(
            out,
            "    {:<22} {:?} area {:.3} m^2, chord {:.3} m, AR {:.2}",
            links[s.link.0].name, s.role, s.area_m2, s.chord_m, s.aspect_ratio
        )?;
    }
    if let Some(h) = robot.head() {
        writeln!(
            out,
            "    {:<22} head area {:.3} m^2",
            links[h.link.0].name, h.area_m2
        )?;
    }
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}
