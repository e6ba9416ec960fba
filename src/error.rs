/// Any error of a simulation, composed from the workspace crates' errors.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Robot description.
    #[error(transparent)]
    Robot(#[from] tursiops_robot::RobotError),
    /// Force model file or parameter.
    #[error(transparent)]
    Hydro(#[from] tursiops_hydro::HydroError),
    /// Dynamics or integration (divergence included).
    #[error(transparent)]
    Dynamics(#[from] tursiops_dynamics::DynamicsError),
    /// Gait parameters.
    #[error(transparent)]
    Gait(#[from] tursiops_gait::GaitError),
    /// Metrics of the resulting trajectory.
    #[error(transparent)]
    Metrics(#[from] tursiops_metrics::MetricsError),
    /// The simulation diverged; `advice` says what to try for this integrator.
    #[error("{source}; {advice}")]
    Diverged {
        /// Where, when and what diverged.
        source: tursiops_dynamics::DynamicsError,
        /// What to try: a fixed step may be too long; an adaptive one points at the model.
        advice: &'static str,
    },
    /// A simulation setting is out of range.
    #[error("`{key}` = {value}: {reason}")]
    InvalidValue {
        /// The setting.
        key: String,
        /// Its value.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
    /// A streamed row could not be written (see [`crate::Stepper::stream`]).
    #[error("writing the recorded rows at t = {t_s} s: {source}")]
    Output {
        /// The time of the first row that failed, s.
        t_s: f64,
        /// What the writer said.
        source: std::io::Error,
    },
}
