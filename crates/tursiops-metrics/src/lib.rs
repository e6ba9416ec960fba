//! Turning metrics of any planar trajectory, simulated or measured (motion capture): it
//! depends on nothing else of tursiops.
//!
//! - **Yaw rate**: the mean of the yaw rate over whole gait cycles after the transient.
//! - **Transient**: ends at the first cycle from which the cycle-averaged yaw rate and
//!   speed stay within a tolerance band of their final values (the mean of the last
//!   [`MetricsOptions::stable_cycles`] cycles); a run is *settled* when enough cycles lie
//!   in the band and show no drift.
//! - **Radius**: algebraic least-squares circle fit (Taubin's method, solved by an SVD
//!   with faer) of the centre-of-mass path over those cycles, also in body lengths.
//!
//! ```
//! use tursiops_metrics::{MetricsOptions, Path2, turning_metrics};
//! // A circle of radius 0.8 m run at 0.3 rad/s, sampled at 100 Hz for 60 s.
//! let t: Vec<f64> = (0..6000).map(|i| i as f64 * 0.01).collect();
//! let x: Vec<f64> = t.iter().map(|t| 0.8 * (0.3 * t).sin()).collect();
//! let y: Vec<f64> = t.iter().map(|t| 0.8 - 0.8 * (0.3 * t).cos()).collect();
//! let yaw: Vec<f64> = t.iter().map(|t| 0.3 * t).collect();
//! let m = turning_metrics(&Path2 { t: &t, x: &x, y: &y, yaw: Some(&yaw) }, &MetricsOptions::new(1.0, 1.011))?;
//! assert!(m.settled);
//! assert!((m.radius_m - 0.8).abs() < 1e-6 && (m.yaw_rate_rad_s - 0.3).abs() < 1e-9);
//! # Ok::<(), tursiops_metrics::MetricsError>(())
//! ```

mod circle;
mod heading;
mod settle;
mod turning;

pub use circle::{Circle, fit_circle};
pub use heading::{HeadingResponse, heading_response};
pub use settle::{STRAIGHT_YAW_SCALE, heading_change_rad, settled_to};
pub use turning::{
    MIN_SWIMMING_SPEED_M_S, MetricsError, MetricsOptions, Path2, TurningMetrics, turning_metrics,
};
