/// Errors of the dynamics and of integration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// The mass matrix is not symmetric positive definite.
    #[error("mass matrix (rigid body + added mass) is not positive definite: {detail}")]
    MassMatrix {
        /// Which check failed.
        detail: String,
    },
    /// A parameter is out of range.
    #[error("`{key}` = {value}: {reason}")]
    InvalidValue {
        /// The parameter.
        key: String,
        /// Its value.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
    /// The state became non-finite or ran away.
    #[error("simulation diverged at t = {time_s:.6} s: {variable} = {value:.6e} ({reason})")]
    Diverged {
        /// Time of the first bad state, s.
        time_s: f64,
        /// The state variable that diverged.
        variable: &'static str,
        /// Its value.
        value: f64,
        /// Non-finite or beyond which bound.
        reason: String,
    },
}
