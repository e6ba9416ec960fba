use std::path::PathBuf;

/// Everything that can go wrong while loading or validating a robot description. Each
/// variant names the file and, where there is one, the key, link or joint and the value.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RobotError {
    /// A file could not be read.
    #[error("{path}: cannot read: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// The URDF is not well-formed XML or not valid URDF.
    #[error("{path}: malformed URDF: {message}")]
    Urdf {
        /// The file.
        path: PathBuf,
        /// What the parser said.
        message: String,
    },
    /// The hydrodynamic annotation file is not valid TOML or has unknown or missing keys.
    #[error("{path}: {message}")]
    Toml {
        /// The file.
        path: PathBuf,
        /// What the parser said (it names the key and line).
        message: String,
    },
    /// A name refers to a link the URDF does not have.
    #[error("{path}: key `{key}` names link `{link}`, which {urdf} does not define")]
    MissingLink {
        /// The file holding the reference.
        path: PathBuf,
        /// The key holding the reference.
        key: String,
        /// The missing link name.
        link: String,
        /// The URDF searched.
        urdf: String,
    },
    /// A name refers to a joint the URDF does not have.
    #[error("{path}: no joint named `{joint}`")]
    MissingJoint {
        /// The file or context.
        path: PathBuf,
        /// The missing joint name.
        joint: String,
    },
    /// A numeric value is out of its physical range (negative mass, NaN area, ...).
    #[error("{path}: `{key}` = {value}: {reason}")]
    InvalidValue {
        /// The file.
        path: PathBuf,
        /// The key (or link/joint and attribute).
        key: String,
        /// The offending value as written.
        value: String,
        /// Why it is rejected.
        reason: String,
    },
    /// The link/joint graph is not a tree rooted at the body link.
    #[error("{path}: {message}")]
    Structure {
        /// The file.
        path: PathBuf,
        /// What is wrong with the tree.
        message: String,
    },
}
