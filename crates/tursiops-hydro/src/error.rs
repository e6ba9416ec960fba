use std::path::PathBuf;

/// Errors of model files and model parameters.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum HydroError {
    /// A model file could not be read.
    #[error("{path}: cannot read: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// Not valid TOML, an unknown key or component, or a missing key.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What the parser said (it names the key).
        message: String,
    },
    /// A parameter is out of range.
    #[error("{path}: `{key}` = {value}: {reason}")]
    InvalidValue {
        /// The file.
        path: PathBuf,
        /// The key.
        key: String,
        /// The value as written.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
}
