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

/// The longest TOML message [`toml_message`] keeps, in characters.
const MAX_TOML_MESSAGE: usize = 400;

/// A TOML error on one line, as every loader of tursiops reports it: `line L, column C:
/// what is wrong` when the error has a place in `text`, else what is wrong; no excerpt
/// of the file (which may be a 200 KB line), control characters escaped, at most a few
/// hundred characters.
///
/// ```
/// let text = "name = \"x\"\ndescription = 5\n";
/// let e = toml::from_str::<toml::Table>("a = [[[").unwrap_err();
/// let one = tursiops_robot::toml_message(Some("a = [[["), &e);
/// assert!(one.starts_with("line 1, column "), "{one}");
/// assert!(!one.contains('\n'));
/// # let _ = text;
/// ```
#[must_use]
pub fn toml_message(text: Option<&str>, e: &toml::de::Error) -> String {
    let what = shown_text(e.message().trim());
    let what = match what.char_indices().nth(MAX_TOML_MESSAGE) {
        Some((cut, _)) => format!("{}...", &what[..cut]),
        None => what,
    };
    match (text, e.span()) {
        (Some(text), Some(span)) => {
            let start = span.start.min(text.len());
            let before = text.get(..start).unwrap_or(text);
            let line = 1 + before.matches('\n').count();
            let column = 1 + before.rsplit('\n').next().map_or(0, |l| l.chars().count());
            format!("line {line}, column {column}: {what}")
        }
        _ => what,
    }
}

/// A number for a message: as written for ordinary magnitudes, in exponent form for huge
/// and tiny ones, so that a value of `1e300` reads `1e300`, not three hundred digits.
///
/// ```
/// use tursiops_robot::shown_number;
/// assert_eq!(shown_number(1e300), "1e300");
/// assert_eq!(shown_number(-2.5e9), "-2.5e9");
/// assert_eq!(shown_number(0.25), "0.25");
/// assert_eq!(shown_number(f64::NAN), "NaN");
/// ```
#[must_use]
pub fn shown_number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-5..1e7).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Text from a file for a message: control characters (a newline, an ANSI escape)
/// escaped, so that one error stays one line and a name cannot drive the terminal.
///
/// ```
/// use tursiops_robot::shown_text;
/// assert_eq!(shown_text("dolphin"), "dolphin");
/// assert_eq!(shown_text("a\u{1b}[31mred"), "a\\u{1b}[31mred");
/// ```
#[must_use]
pub fn shown_text(text: &str) -> String {
    text.chars()
        .flat_map(|c| {
            let escaped: Vec<char> = if c.is_control() {
                c.escape_default().collect()
            } else {
                vec![c]
            };
            escaped
        })
        .collect()
}
