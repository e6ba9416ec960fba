//! Gaits for tursiops: joint trajectories for straight swimming and the paper's four
//! turning patterns (Section II.B), with a smooth ramp-in.
//!
//! ```
//! use tursiops_gait::{Direction, GaitParams, Pattern, PatternGait};
//! use tursiops_robot::{JointMotion, JointTrajectory, Robot};
//! let robot = Robot::dolphin()?;
//! let params = GaitParams { pattern: Pattern::HeadOffset, head_offset_rad: 20f64.to_radians(), ..GaitParams::default() };
//! let gait = PatternGait::new(&robot, params)?;
//! let mut m = vec![JointMotion::default(); robot.joints().len()];
//! gait.sample(30.0, &mut m);
//! let yaw = robot.joint_id("head_yaw")?;
//! assert!((m[yaw.0].angle_rad - 20f64.to_radians()).abs() < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod gait;
mod params;
mod pattern;
mod sinusoid;
mod spec;
mod waveform;

pub use error::GaitError;
pub use gait::PatternGait;
pub use params::{GaitParams, JointNames, MAX_CAUDAL_FREQUENCY_HZ, MAX_PECTORAL_FREQUENCY_HZ};
pub use pattern::{Direction, Pattern};
pub use sinusoid::{SinusoidalGait, SinusoidalGaitBuilder};
pub use spec::{GaitOverrides, GaitSpec, JointOverrides};
pub use waveform::common_period_s;
