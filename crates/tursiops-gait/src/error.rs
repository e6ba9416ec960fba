/// Errors of gait parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GaitError {
    /// A parameter is NaN, infinite or out of its range.
    #[error("gait parameter `{key}` = {value}: {reason}")]
    InvalidValue {
        /// The parameter.
        key: String,
        /// Its value (in the unit the user gave, see the key).
        value: String,
        /// Why it is rejected.
        reason: String,
    },
    /// A commanded angle lies beyond the URDF joint limit.
    #[error(
        "joint `{joint}`: {what} of {} deg is beyond the joint limit [{lower_deg:.3}, {upper_deg:.3}] deg",
        three_places(*.value_deg)
    )]
    BeyondLimit {
        /// The joint.
        joint: String,
        /// What was commanded ("head offset", "flap amplitude + bias").
        what: String,
        /// The commanded extreme, deg.
        value_deg: f64,
        /// Lower limit, deg.
        lower_deg: f64,
        /// Upper limit, deg.
        upper_deg: f64,
    },
    /// A gait file is not valid TOML or has unknown keys.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: String,
        /// What the parser said.
        message: String,
    },
    /// The pattern needs a joint the robot does not have.
    #[error("pattern {pattern} needs joint `{joint}`, which robot `{robot}` does not have")]
    MissingJoint {
        /// The pattern.
        pattern: String,
        /// The joint name looked for.
        joint: String,
        /// The robot.
        robot: String,
    },
}

/// `v` to three decimals, or in exponent form when that would be a string of digits.
fn three_places(v: f64) -> String {
    if v.is_finite() && v.abs() >= 1e7 {
        format!("{v:.3e}")
    } else {
        format!("{v:.3}")
    }
}
