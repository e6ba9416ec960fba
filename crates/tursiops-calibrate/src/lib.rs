//! # tursiops-calibrate
//!
//! A tursiops model against reported turning results, and the fit of its free parameters
//! to them. It is a user of the facade's [`tursiops::Simulation`], as the command line is.
//!
//! - [`Setup`]: a robot and a model file, and how a case is simulated (planar,
//!   Dormand-Prince, a fixed averaging window for smooth residuals).
//! - [`Reference`]: reported series (`[[series]]`, the paper's are embedded) and measured
//!   points (`[[point]]`).
//! - [`validate()`]: every series simulated and compared ([`SeriesCheck`]);
//!   [`checks`]: the continuity of the fin patterns in their posture and the paper's
//!   statements about Pattern IV.
//! - [`Parameter`]: what a calibration can fit, each with its unit, search bounds,
//!   physical range and source, and where it lives in a model file ([`Location`]).
//! - [`calibrate()`]: bounded Levenberg-Marquardt or Nelder-Mead on the relative errors and
//!   the trends ([`Calibration`]: values, standard errors, correlations, what the data
//!   cannot determine); [`calibrated_model`] writes the model back with its provenance.
//!
//! ```no_run
//! use tursiops::Robot;
//! use tursiops::hydro::ModelSpec;
//! use tursiops_calibrate::{Parameter, Reference, Setup, calibrate, validate};
//!
//! let mut setup = Setup::new(Robot::dolphin()?, &ModelSpec::paper()?);
//! let reference = Reference::paper()?;
//! for check in validate(&setup, &reference)? {
//!     println!("{}: trend holds {}", check.name, check.trend_holds);
//! }
//! let fit = calibrate(
//!     &mut setup,
//!     &reference,
//!     &[Parameter::CaudalAmplitude, Parameter::FlapAmplitude],
//!     30,
//!     &mut |iteration, rms, worst| eprintln!("{iteration}: rms {rms:.3}, worst {worst:.3}"),
//! )?;
//! println!("{:?} +- {:?}", fit.values, fit.std_errors);
//! # Ok::<(), tursiops::Error>(())
//! ```

mod calibration;
pub mod checks;
mod levenberg_marquardt;
mod nelder_mead;
mod objective;
mod parameter;
mod problem;
mod provenance;
pub mod reference;
mod setup;
mod uncertainty;
mod validate;

pub use calibration::{Calibration, StopReason, calibrate};
pub use objective::{TREND_WEIGHT, residuals};
pub use parameter::{Component, Location, Parameter, Unit, findings};
pub use provenance::calibrated_model;
pub use reference::{PAPER_REFERENCE, Point, Reference, Series};
pub use setup::{Bounds, Method, Setup};
pub use validate::{PointCheck, SeriesCheck, check_points, validate};
