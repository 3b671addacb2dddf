//! The error every loader and validator returns: it names the file and the line or element.

use std::fmt;
use std::path::{Path, PathBuf};

/// Where in a file (or mesh) a problem is.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Location {
    /// Nowhere more precise than the file.
    File,
    /// A 1-based line of a text file (OBJ, MTL).
    Line(usize),
    /// An element of a structured file or a mesh: `meshes[0].primitives[1]`, `position 12`.
    Element(String),
}

/// A mesh that could not be loaded or is not valid.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MeshError {
    /// The file, where the mesh came from one.
    pub file: Option<PathBuf>,
    /// Where in it.
    pub location: Location,
    /// What is wrong.
    pub message: String,
}

impl MeshError {
    /// An error about a mesh not tied to a file.
    pub fn element(element: impl Into<String>, message: impl Into<String>) -> Self {
        Self { file: None, location: Location::Element(element.into()), message: message.into() }
    }

    /// An error about a whole file.
    pub fn file(file: &Path, message: impl Into<String>) -> Self {
        Self { file: Some(file.to_path_buf()), location: Location::File, message: message.into() }
    }

    /// An error at a line of a file.
    pub fn line(file: &Path, line: usize, message: impl Into<String>) -> Self {
        Self { file: Some(file.to_path_buf()), location: Location::Line(line), message: message.into() }
    }

    /// The same error, attributed to `file` if it names none yet.
    #[must_use]
    pub fn in_file(mut self, file: &Path) -> Self {
        if self.file.is_none() {
            self.file = Some(file.to_path_buf());
        }
        self
    }
}

/// Control characters (terminal escapes, NUL) a file name or file content put in a message
/// are written escaped (`\u{1b}`).
impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let escape = crate::input::escape_control;
        if let Some(file) = &self.file {
            write!(f, "{}", escape(&file.display().to_string()))?;
            match &self.location {
                Location::File => write!(f, ": ")?,
                Location::Line(line) => write!(f, ":{line}: ")?,
                Location::Element(element) => write!(f, ": {}: ", escape(element))?,
            }
        } else if let Location::Element(element) = &self.location {
            write!(f, "{}: ", escape(element))?;
        }
        write!(f, "{}", escape(&self.message))
    }
}

impl std::error::Error for MeshError {}
