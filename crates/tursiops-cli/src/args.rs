//! Command-line flags, parsed into typed values (then validated into the library's
//! configuration in `commands`).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// Simulate how bionic underwater robots swim and turn.
#[derive(Debug, Parser)]
#[command(name = "tursiops", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Summary of a robot description (mass, inertia, joints, fins).
    Robot(RobotArgs),
    /// Simulate one gait and print the turning metrics.
    Simulate(Box<SimulateArgs>),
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

#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum DirectionArg {
    Left,
    Right,
}

/// Robot, model and gait options shared by the simulating subcommands.
#[derive(Debug, Args, Clone)]
pub struct GaitArgs {
    /// Robot description (default: the embedded dolphin).
    #[arg(long, value_name = "FILE")]
    pub robot: Option<PathBuf>,
    /// Force model: a model file, `paper` (the embedded default) or `none` (no fluid forces).
    #[arg(long, value_name = "M", default_value = "paper")]
    pub model: String,
    /// Turning pattern: straight, I, II, III or IV.
    #[arg(long, value_name = "P", default_value = "straight")]
    pub pattern: String,
    /// Turn direction of the fin asymmetry; `right` mirrors the whole gait.
    #[arg(long, value_enum, default_value = "left")]
    pub direction: DirectionArg,
    /// Pectoral fin frequency, Hz (Patterns I, II, IV).
    #[arg(
        long = "freq",
        value_name = "HZ",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub freq_hz: f64,
    /// Head yaw offset, degrees, positive to the left (Patterns III, IV).
    #[arg(
        long = "head-deg",
        value_name = "DEG",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub head_deg: f64,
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
        default_value_t = 60.0,
        allow_negative_numbers = true
    )]
    pub duration_s: f64,
    /// Fixed time step, s.
    #[arg(
        long = "dt",
        value_name = "S",
        default_value_t = 0.001,
        allow_negative_numbers = true
    )]
    pub dt_s: f64,
    /// Integrator.
    #[arg(long, value_enum, default_value = "rk4")]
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
    /// Restrict the motion to the horizontal plane (the paper's eq. 50).
    #[arg(long)]
    pub planar: bool,
    /// Drop the Munk moment from the rotational equations (the paper's truncated eq. 48).
    #[arg(long = "no-munk")]
    pub no_munk: bool,
    /// Initial body-frame twist vx,vy,vz,wx,wy,wz (m/s, rad/s).
    #[arg(
        long = "initial-twist",
        value_name = "VX,VY,VZ,WX,WY,WZ",
        allow_negative_numbers = true
    )]
    pub initial_twist: Option<String>,
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub gait: GaitArgs,
    /// Write the trajectory as CSV.
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}
