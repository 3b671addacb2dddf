//! The error a scene load returns: the file, the key path, and the line where known.

use std::fmt;
use std::path::PathBuf;

/// What kind of failure a [`SceneError`] is: bad input (exit 2) or anything else.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The input is wrong: syntax, unknown key, out-of-domain value, missing or unreadable file.
    BadInput,
    /// The request cannot be met for another reason.
    Other,
}

/// A scene that could not be loaded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError {
    /// The scene file (or the file it refers to that failed).
    pub file: PathBuf,
    /// The key path (`lights[2].attenuation`, `objects[0].material.shininess`), where known.
    pub key: Option<String>,
    /// 1-based line and column, where known (column 0: the line only).
    pub position: Option<(usize, usize)>,
    /// What is wrong.
    pub message: String,
    /// Bad input or not.
    pub kind: ErrorKind,
}

impl SceneError {
    /// A bad value at `key`.
    pub fn at(file: impl Into<PathBuf>, key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            file: file.into(),
            key: Some(key.into()),
            position: None,
            message: message.into(),
            kind: ErrorKind::BadInput,
        }
    }

    /// Bad input in `file` as a whole (no key): unreadable, not UTF-8, over the budget.
    pub fn in_file(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Self {
            file: file.into(),
            key: None,
            position: None,
            message: message.into(),
            kind: ErrorKind::BadInput,
        }
    }
}

/// Control characters (terminal escapes, NUL) in the file name or the message are written
/// escaped (`\u{1b}`).
impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let escape = mesh::input::escape_control;
        write!(f, "{}", escape(&self.file.display().to_string()))?;
        match self.position {
            Some((line, 0)) => write!(f, ":{line}")?,
            Some((line, column)) => write!(f, ":{line}:{column}")?,
            None => {}
        }
        if let Some(key) = &self.key {
            write!(f, ": {}", mesh::input::shown(key))?;
        }
        write!(f, ": {}", escape(&mesh::input::shorten_quoted(&self.message)))
    }
}

impl std::error::Error for SceneError {}
