//! Command-line flags, parsed into typed values (then validated into the library's
//! configuration in `commands`).

use std::path::PathBuf;

use clap::builder::TypedValueParser;
use clap::{Args, Parser, Subcommand, ValueEnum};
use tursiops::gait::Pattern;
use tursiops_calibrate::Parameter;

use crate::values::{self, Holds, ModelArg, Six, TankArg};

/// Simulate how bionic underwater robots swim and turn.
#[derive(Debug, Parser)]
#[command(name = "tursiops", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// Let an output replace a read-only file (an output over a link, pipe, device or
    /// input file is refused regardless).
    #[arg(long, global = true)]
    pub force: bool,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Summary of a robot description (mass, inertia, joints, fins).
    Robot(RobotArgs),
    /// Simulate one gait and print the turning metrics (`--heading-deg`: turn to a
    /// heading under closed-loop control).
    Simulate(Box<SimulateArgs>),
    /// Follow a course of waypoints under closed-loop control (line-of-sight guidance).
    Track(Box<TrackArgs>),
    /// Simulate a series: `--freq` or `--head-deg` take a comma list; cases run in parallel.
    Sweep(Box<SweepArgs>),
    /// The turning metrics of a recorded trajectory (CSV: t, x, y and optionally yaw).
    Analyze(AnalyzeArgs),
    /// SVG figures: a trajectory with its fitted circle, or yaw rate and radius of a sweep.
    Plot(Box<PlotArgs>),
    /// The wrench of a force model at one state, and its per-component breakdown.
    Forces(ForcesArgs),
    /// The same gait under several force models, side by side.
    Compare(Box<CompareArgs>),
    /// Reported against simulated turning results (default: the paper's, embedded).
    Validate(ValidateArgs),
    /// Fit named parameters of a model to reported series and/or measured points.
    Calibrate(CalibrateArgs),
    /// Directional stability of steady swimming: the cycle-averaged surge-sway-yaw
    /// equations linearised about their equilibrium (eigenvalues, manoeuvring criterion).
    Stability(Box<StabilityArgs>),
    /// Steps per second on a standard case (dolphin, Pattern IV, 1 Hz, head 30 deg, dt 1 ms, 60 s).
    Bench(BenchArgs),
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Integrator to time (default: every native one).
    #[arg(long, value_enum)]
    pub integrator: Option<IntegratorArg>,
    /// Runs per integrator; the fastest is reported.
    #[arg(long, value_name = "N", default_value_t = 3)]
    pub repeat: usize,
    /// Force model to time on the standard case's gait: a model file, `paper` (the
    /// embedded default) or `none`.
    #[arg(long, value_name = "M", default_value = "paper", value_parser = values::model)]
    pub model: ModelArg,
    /// The work-precision diagram instead: for each integrator a ladder of steps or
    /// tolerances, each rung's error against a Dormand-Prince reference at rtol 1e-12,
    /// and its cost.
    #[arg(long)]
    pub work_precision: bool,
    /// Time only the command line's defaults on the standard case: RK4 at the step the
    /// default tolerance picks, stopped once settled, as `simulate` runs it (a full
    /// `bench` times it after the integrators).
    #[arg(long, conflicts_with_all = ["integrator", "work_precision"])]
    pub defaults: bool,
    /// Integrators of the work-precision diagram (default: all four).
    #[arg(
        long,
        value_name = "NAME,...",
        value_delimiter = ',',
        value_enum,
        requires = "work_precision"
    )]
    pub integrators: Vec<IntegratorArg>,
    /// Simulated duration of the work-precision case, s.
    #[arg(
        long = "duration",
        value_name = "S",
        default_value_t = 60.0,
        allow_negative_numbers = true,
        requires = "work_precision"
    )]
    pub duration_s: f64,
    /// Write the work-precision diagram (error against cost, log-log) as SVG.
    #[arg(long, value_name = "FILE", requires = "work_precision")]
    pub svg: Option<PathBuf>,
    /// Rungs of other integrators to draw beside the built-in ones: JSON lines as the
    /// library's `WorkPrecision::json_line` writes them (a user's integrator, see
    /// examples/custom_integrator.rs), measured on this same case.
    #[arg(long, value_name = "FILE", requires = "work_precision")]
    pub add_rows: Option<PathBuf>,
    /// Gait file of the work-precision case (TOML, as `simulate --gait`), over the
    /// standard case's gait; the flags below override it.
    #[arg(long, value_name = "FILE", requires = "work_precision")]
    pub gait: Option<PathBuf>,
    /// Turning pattern of the work-precision case: straight, I, II, III or IV (default IV).
    #[arg(long, value_name = "P", value_parser = values::pattern(), requires = "work_precision")]
    pub pattern: Option<Pattern>,
    /// Pectoral fin frequency of the work-precision case, Hz (default 1).
    #[arg(long = "freq", value_name = "HZ", allow_hyphen_values = true, value_parser = values::number, requires = "work_precision")]
    pub freq: Option<f64>,
    /// Head yaw offset of the work-precision case, degrees (default 30).
    #[arg(long = "head-deg", value_name = "DEG", allow_hyphen_values = true, value_parser = values::number, requires = "work_precision")]
    pub head_deg: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Reference file (`[[series]]`, see reference/paper-turning.toml); default: the paper's.
    #[arg(long, value_name = "FILE")]
    pub reference: Option<PathBuf>,
    /// Measured points (`[[point]]`, see reference/tank-experiments.toml), scored beside
    /// the reported series.
    #[arg(long, value_name = "FILE")]
    pub data: Option<PathBuf>,
    #[command(flatten)]
    pub setup: SetupArgs,
    /// Exit with status 1 when any relative error exceeds X.
    #[arg(
        long = "max-rel-error",
        value_name = "X",
        allow_negative_numbers = true
    )]
    pub max_rel_error: Option<f64>,
    /// Integrate every case's 300 s instead of stopping each once its turning metrics
    /// have settled to 1e-4 (the run's metrics are then those of its last 20 s or more).
    #[arg(long = "full-duration")]
    pub full_duration: bool,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Data: a reference file (`[[series]]`) and/or measurements (`[[point]]`).
    #[arg(long, value_name = "FILE")]
    pub data: PathBuf,
    /// Comma list of the parameters to fit (at most 8), each named once.
    #[arg(long, value_name = "NAME,...", value_delimiter = ',', required = true, value_parser = parameter_parser())]
    pub free: Vec<Parameter>,
    /// The robot and the starting model.
    #[command(flatten)]
    pub setup: SetupArgs,
    /// Write the calibrated model file here.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Maximum Levenberg-Marquardt iterations.
    #[arg(long, value_name = "N", default_value_t = 30)]
    pub iterations: usize,
    /// Simulated duration of each case, s (the metrics are averaged over its last 40%;
    /// the default, as `validate`'s, is long enough for Pattern II to settle).
    #[arg(
        long = "duration",
        value_name = "S",
        default_value_t = 300.0,
        allow_negative_numbers = true
    )]
    pub duration_s: f64,
    /// Exponent p of the norm minimised, `sum |e|^p` over the relative errors (2: least
    /// squares; larger p weighs the worst numbers more, towards a minimax fit).
    #[arg(long = "norm", value_name = "P", default_value_t = 2.0)]
    pub norm_exponent: f64,
    /// Minimiser: `lm` (Levenberg-Marquardt, default) or `nelder-mead` (derivative-free,
    /// for costs that are not smooth; `--iterations` then counts simplex moves, of which
    /// a fit needs a few hundred).
    #[arg(long, value_name = "M", value_enum, default_value_t = MethodArg::Lm)]
    pub method: MethodArg,
    /// Where each parameter is searched: `search` (its search bounds, wider than its
    /// physical range, so that data pushing it outside show as a finding) or `physical`
    /// (its physical range: the best fit with every value physical).
    #[arg(long, value_name = "B", value_enum, default_value_t = BoundsArg::Search)]
    pub bounds: BoundsArg,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct ForcesArgs {
    #[command(flatten)]
    pub setup: SetupArgs,
    /// Body-frame twist u,v,w,p,q,r (m/s, rad/s).
    #[arg(
        long,
        value_name = "U,V,W,P,Q,R",
        default_value = "0.3,0,0,0,0,0",
        allow_hyphen_values = true,
        value_parser = values::state
    )]
    pub state: Six,
    /// Joint angles, degrees: NAME=DEG,NAME=DEG.
    #[arg(long, value_name = "NAME=DEG,...", value_delimiter = ',', allow_hyphen_values = true, value_parser = values::named)]
    pub joints: Vec<(String, f64)>,
    /// Joint rates, degrees per second: NAME=DEG_S,...
    #[arg(long, value_name = "NAME=DEG_S,...", value_delimiter = ',', allow_hyphen_values = true, value_parser = values::named)]
    pub rates: Vec<(String, f64)>,
    /// Time since the joints' strokes began, s (Wagner factor, eq. 20); default: long ago.
    #[arg(long = "stroke-time", value_name = "S", allow_negative_numbers = true)]
    pub stroke_time_s: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Comma list of force models (files, `paper`, `none`).
    #[arg(long, value_name = "M,M,...", value_delimiter = ',', required = true, value_parser = values::model)]
    pub models: Vec<ModelArg>,
    #[command(flatten)]
    pub gait: GaitArgs,
    /// Worker threads.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Print a JSON array.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub gait: GaitArgs,
    /// Worker threads (default: all cores, at most 256). Results do not depend on it.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// The cases from a file instead of a comma list: CSV with a header of gait-file keys
    /// (`pectoral_frequency_hz`, `head_offset_deg`, `pectoral_posture_deg`, `pattern`, ...)
    /// and one case per row, or TOML with one `[[case]]` table per case. Each case's keys
    /// replace the flags' values.
    #[arg(long, value_name = "FILE")]
    pub cases: Option<PathBuf>,
    /// Print a JSON array, one object per case, written as the cases finish.
    #[arg(long)]
    pub json: bool,
    /// Print JSON Lines: one compact object per case and line, as the cases finish.
    #[arg(long)]
    pub jsonl: bool,
}

#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// Trajectory CSV: a header naming the columns with their units (t_s, x_m, y_m and
    /// optionally yaw_rad or yaw_deg; x_mm, t_ms ... are converted), then one row per sample.
    #[arg(long, value_name = "FILE.csv")]
    pub trajectory: PathBuf,
    /// Averaging window (one gait cycle), s. Default: from the file's `# period_s=` comment.
    #[arg(long = "period", value_name = "S", allow_negative_numbers = true)]
    pub period_s: Option<f64>,
    /// Body length for radii in BL, m. Default: from the file's comment, else 1.011.
    #[arg(long = "body-length", value_name = "M", allow_negative_numbers = true)]
    pub body_length_m: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Plot this trajectory CSV (path and fitted circle) instead of running a sweep.
    #[arg(long, value_name = "FILE.csv")]
    pub trajectory: Option<PathBuf>,
    #[command(flatten)]
    pub gait: GaitArgs,
    /// Output SVG file.
    #[arg(long, value_name = "FILE.svg")]
    pub svg: PathBuf,
    /// Draw the sweep under each of these force models (files, `paper`, `none`), one line
    /// per model, in place of `--model`.
    #[arg(long, value_name = "M,M,...", value_delimiter = ',', value_parser = values::model)]
    pub models: Vec<ModelArg>,
    /// Worker threads for a sweep.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
}

#[derive(Debug, Args)]
pub struct RobotArgs {
    /// Robot description: a `*.hydro.toml` (naming its URDF) or a `*.urdf` with a sibling
    /// `*.hydro.toml`. Default: the embedded dolphin.
    #[arg(long, value_name = "FILE")]
    pub robot: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum IntegratorArg {
    Rk4,
    Euler,
    Dopri5,
    Rapier,
}

impl IntegratorArg {
    /// The library's integrator of this flag value (Dormand-Prince at its default
    /// tolerances; `--rtol` and `--atol` replace them where a command takes them).
    pub fn kind(self) -> tursiops::IntegratorKind {
        use tursiops::IntegratorKind;
        let kind = match self {
            IntegratorArg::Rk4 => IntegratorKind::Rk4,
            IntegratorArg::Euler => IntegratorKind::Euler,
            IntegratorArg::Dopri5 => IntegratorKind::DOPRI5,
            IntegratorArg::Rapier => IntegratorKind::Rapier,
        };
        debug_assert_eq!(
            Some(kind.name()),
            self.to_possible_value().as_ref().map(|v| v.get_name())
        );
        kind
    }
}

/// The search interval of `calibrate --bounds`.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum BoundsArg {
    /// Each parameter's search bounds.
    Search,
    /// Each parameter's physical range.
    Physical,
}

/// The minimiser of `calibrate --method`.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum MethodArg {
    /// Levenberg-Marquardt.
    Lm,
    /// Nelder-Mead's simplex.
    NelderMead,
}

#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum DirectionArg {
    Left,
    Right,
}

/// Robot and force-model options shared by the subcommands that simulate.
#[derive(Debug, Args, Clone)]
pub struct SetupArgs {
    /// Robot description (default: the embedded dolphin).
    #[arg(long, value_name = "FILE")]
    pub robot: Option<PathBuf>,
    /// Force model: a model file, `paper` (the embedded, calibrated default) or `none` (no
    /// fluid forces).
    #[arg(long, value_name = "M", default_value = "paper", value_parser = values::model)]
    pub model: ModelArg,
}

/// Robot, model and gait options shared by the simulating subcommands.
#[derive(Debug, Args, Clone)]
pub struct GaitArgs {
    #[command(flatten)]
    pub setup: SetupArgs,
    /// Gait file (TOML, see docs/GUIDE.md); flags given on the command line override it.
    #[arg(long, value_name = "FILE")]
    pub gait: Option<PathBuf>,
    /// Turning pattern: straight, I, II, III or IV (default straight).
    #[arg(long, value_name = "P", value_parser = values::pattern())]
    pub pattern: Option<Pattern>,
    /// Turn direction of the fin asymmetry; `right` mirrors the whole gait (default left).
    #[arg(long, value_enum)]
    pub direction: Option<DirectionArg>,
    /// Pectoral fin frequency, Hz (Patterns I, II, IV; default 1). `sweep` takes a comma list.
    #[arg(long = "freq", value_name = "HZ", value_delimiter = ',', allow_hyphen_values = true, value_parser = values::number)]
    pub freq: Option<Vec<f64>>,
    /// Head yaw offset, degrees, positive to the left (Patterns III, IV; default 0).
    /// `sweep` takes a comma list.
    #[arg(long = "head-deg", value_name = "DEG", value_delimiter = ',', allow_hyphen_values = true, value_parser = values::number)]
    pub head_deg: Option<Vec<f64>>,
    /// Caudal offset (bias), degrees: how a fish with a yawing tail turns.
    #[arg(
        long = "caudal-bias-deg",
        value_name = "DEG",
        allow_negative_numbers = true
    )]
    pub caudal_bias_deg: Option<f64>,
    /// Caudal beat frequency, Hz (default: the calibrated value).
    #[arg(long = "caudal-freq", value_name = "HZ", allow_negative_numbers = true)]
    pub caudal_freq_hz: Option<f64>,
    /// Caudal beat amplitude, degrees.
    #[arg(
        long = "caudal-amp-deg",
        value_name = "DEG",
        allow_negative_numbers = true
    )]
    pub caudal_amp_deg: Option<f64>,
    /// Flap amplitude of the inner fin, degrees (Patterns I, IV).
    #[arg(
        long = "flap-amp-deg",
        value_name = "DEG",
        allow_negative_numbers = true
    )]
    pub flap_amp_deg: Option<f64>,
    /// Swing amplitude of the inner fin, degrees (Pattern II).
    #[arg(
        long = "swing-amp-deg",
        value_name = "DEG",
        allow_negative_numbers = true
    )]
    pub swing_amp_deg: Option<f64>,
    /// Posture of both pectoral fins in Patterns I, II and IV, degrees: the swing angle
    /// they hold or oscillate about (90: upright, the paper's eq. 22, the default model's;
    /// 0: level). Pattern III keeps the fins level.
    #[arg(
        long = "posture-deg",
        value_name = "DEG",
        allow_negative_numbers = true
    )]
    pub posture_deg: Option<f64>,
    /// Outer-fin amplitude as a fraction of the inner fin's (0: inner fin alone).
    #[arg(long = "outer-ratio", value_name = "R", allow_negative_numbers = true)]
    pub outer_ratio: Option<f64>,
    /// Phase of the outer fin behind the inner fin, degrees.
    #[arg(long = "phase-deg", value_name = "DEG", allow_negative_numbers = true)]
    pub phase_deg: Option<f64>,
    /// Duration of the smooth ramp-in, s.
    #[arg(long = "ramp", value_name = "S", allow_negative_numbers = true)]
    pub ramp_s: Option<f64>,
    /// Simulated duration, s.
    #[arg(
        long = "duration",
        value_name = "S",
        default_value_t = 300.0,
        allow_negative_numbers = true
    )]
    pub duration_s: f64,
    /// Fixed time step, s. Without it an open-loop run takes the largest RK4 (or Euler)
    /// step that a step-halving check accepts for --tolerance, and a closed-loop one
    /// 1 ms; `--dt 0.001 --full-duration` is the fixed 1 ms run over the whole duration.
    #[arg(long = "dt", value_name = "S", allow_negative_numbers = true)]
    pub dt_s: Option<f64>,
    /// Relative error of the turning metrics to aim for: it picks the step (unless --dt)
    /// and tells when a run has settled.
    #[arg(
        long = "tolerance",
        value_name = "X",
        default_value_t = tursiops::DEFAULT_TOLERANCE,
        allow_negative_numbers = true
    )]
    pub tolerance: f64,
    /// Integrate the whole --duration instead of stopping once the turning metrics have
    /// settled to --tolerance (a run with --out always does).
    #[arg(long = "full-duration")]
    pub full_duration: bool,
    /// Integrator.
    #[arg(long, value_enum, default_value_t = IntegratorArg::Rk4)]
    pub integrator: IntegratorArg,
    /// Relative tolerance of the adaptive integrator (dopri5).
    #[arg(
        long,
        value_name = "X",
        default_value_t = 1e-8,
        allow_negative_numbers = true
    )]
    pub rtol: f64,
    /// Absolute tolerance of the adaptive integrator (dopri5).
    #[arg(
        long,
        value_name = "X",
        default_value_t = 1e-10,
        allow_negative_numbers = true
    )]
    pub atol: f64,
    /// Full 6-DOF motion (heave, roll and pitch restored by buoyancy) instead of the
    /// paper's planar surge-sway-yaw model (eq. 50), which is the default.
    #[arg(long = "six-dof")]
    pub six_dof: bool,
    /// Drop the Munk moment from the rotational equations (the paper's truncated eq. 48).
    #[arg(long = "no-munk")]
    pub no_munk: bool,
    /// Tank walls as colliders (rapier integrator only): `paper` for the paper's
    /// 6.0 x 4.0 x 1.5 m tank, or LX,LY,LZ in metres; centred on the start point.
    #[arg(long, value_name = "paper|LX,LY,LZ", value_parser = values::tank)]
    pub tank: Option<TankArg>,
    /// Hold joints from the start, whatever the gait does with them: NAME=DEG, or
    /// NAME=RPMrpm for a continuous joint's rate, comma-separated (for the REMUS 100,
    /// `rudder=10` or `rudder=10,propeller=1200rpm`). The joints' servos move there with
    /// the hydro file's lags; a propeller turns at its file's rate unless held.
    #[arg(
        long = "hold",
        value_name = "NAME=DEG,...",
        allow_hyphen_values = true,
        value_parser = values::holds
    )]
    pub hold: Option<Holds>,
    /// Initial body-frame twist vx,vy,vz,wx,wy,wz (m/s, rad/s).
    #[arg(
        long = "initial-twist",
        value_name = "VX,VY,VZ,WX,WY,WZ",
        allow_hyphen_values = true,
        value_parser = values::twist
    )]
    pub initial_twist: Option<Six>,
}

#[derive(Debug, Args)]
pub struct StabilityArgs {
    #[command(flatten)]
    pub gait: GaitArgs,
    /// Print JSON: `eigenvalues` ([re, im] pairs, 1/s), `stable`, `criterion`,
    /// `derivatives` and the per-component `components`.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub gait: GaitArgs,
    #[command(flatten)]
    pub output: OutArgs,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Turn to this world heading and hold it, degrees counter-clockwise from the start
    /// heading's x axis: the heading controller drives the head (and the pectoral fins
    /// in hard turns, with the gait's fin stroke) over the gait's caudal beat. Prints the
    /// closed-loop results: the heading error at the end, the settling time into 3 deg,
    /// the overshoot, the clipped commands and the speed. Takes no --pattern or
    /// --head-deg (the controller moves the head and fins).
    #[arg(
        long = "heading-deg",
        value_name = "DEG",
        allow_negative_numbers = true
    )]
    pub heading_deg: Option<f64>,
    /// Controller calls per second (with `--heading-deg`).
    #[arg(
        long = "control-rate",
        value_name = "HZ",
        default_value_t = 50.0,
        allow_negative_numbers = true
    )]
    pub control_rate_hz: f64,
}

/// The trajectory CSV of `simulate` and `track`.
#[derive(Debug, Args)]
pub struct OutArgs {
    /// Write the trajectory as CSV (`analyze` and `plot --trajectory` read it).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// More columns in the `--out` CSV: a comma list of `attitude` (roll_rad, pitch_rad,
    /// w_m_s, p_rad_s, q_rad_s), `joints` (each joint's NAME_rad and NAME_rad_s) and
    /// `forces` (each force component's body-frame wrench, COMPONENT_x_n ... _n_n_m).
    #[arg(long, value_name = "attitude,joints,forces", default_value = "", hide_default_value = true, value_parser = values::record)]
    pub record: values::RecordArg,
}

#[derive(Debug, Args)]
pub struct TrackArgs {
    #[command(flatten)]
    pub gait: GaitArgs,
    /// The course: world x,y of each waypoint in metres, `;`-separated, from a start at
    /// the origin heading along x (for example "2,0;2,2;0,2;0,0").
    #[arg(
        long,
        value_name = "X,Y;X,Y;...",
        allow_hyphen_values = true,
        value_parser = values::waypoints
    )]
    pub waypoints: values::Course,
    /// Acceptance radius around each waypoint, m.
    #[arg(
        long = "acceptance-m",
        value_name = "M",
        default_value_t = 0.3,
        allow_negative_numbers = true
    )]
    pub acceptance_m: f64,
    /// Lookahead distance of the line-of-sight guidance, m.
    #[arg(
        long = "lookahead-m",
        value_name = "M",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub lookahead_m: f64,
    /// Controller calls per second.
    #[arg(
        long = "control-rate",
        value_name = "HZ",
        default_value_t = 50.0,
        allow_negative_numbers = true
    )]
    pub control_rate_hz: f64,
    #[command(flatten)]
    pub output: OutArgs,
    /// Print JSON: `waypoints_reached`, `waypoints_total`, `time_s`,
    /// `max_cross_track_m`, `mean_speed_m_s`, `extent_m`.
    #[arg(long)]
    pub json: bool,
}

/// `--free`'s values: the names of [`Parameter::ALL`], listed by `--help`.
fn parameter_parser() -> impl TypedValueParser<Value = Parameter> {
    clap::builder::PossibleValuesParser::new(Parameter::ALL.map(Parameter::name))
        .try_map(|s| s.parse::<Parameter>())
}
