//! Reading untrusted input: the one place that opens files ([`read_input`]), the memory
//! [`Budget`] every load draws from before it allocates, and the [`ModelFolder`] that
//! resolves the files a model names (glTF buffers and images, OBJ `mtllib` and `map_Kd`).
//!
//! The rules, for a model file written by an attacker:
//! - only regular files are read: a FIFO, a device (`/dev/zero`), a socket or a directory is
//!   refused, with its path in the message, before anything blocks or grows;
//! - a file is read through a limit taken from the budget, whatever length it reports;
//! - a file a model names must lie inside the model's own folder (subfolders allowed): an
//!   absolute path, a URI with a scheme (`file:`, `http:`), or a `..` or symbolic link that
//!   leaves the folder is refused, and messages never give another file's size or contents.

use std::fmt;
use std::io::Read;
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::MeshError;

/// The default memory budget for one load and render: 2 GiB.
pub const DEFAULT_MEMORY_BUDGET: u64 = 2 << 30;

/// A memory budget: a running total of what a load has allocated or will allocate, checked
/// before each allocation. Shared by reference (it counts atomically).
#[derive(Debug)]
pub struct Budget {
    limit: u64,
    used: AtomicU64,
    /// Bytes each loaded triangle will take beyond the mesh (to render it), counted by the
    /// loaders as soon as they know how many triangles a file holds.
    triangle_cost: u64,
}

impl Default for Budget {
    fn default() -> Self {
        Self::new(DEFAULT_MEMORY_BUDGET)
    }
}

impl Clone for Budget {
    fn clone(&self) -> Self {
        Self { limit: self.limit, used: AtomicU64::new(self.used()), triangle_cost: self.triangle_cost }
    }
}

/// An allocation the [`Budget`] refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OverBudget {
    /// What needed the memory.
    pub what: String,
    /// The bytes it needed.
    pub needed: u64,
    /// The bytes already counted.
    pub used: u64,
    /// The budget.
    pub limit: u64,
}

impl fmt::Display for OverBudget {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} needs about {}, ", self.what, mebibytes(self.needed))?;
        if self.used >= self.limit / 100 && self.used > 0 {
            write!(f, "{} with what is already loaded, ", mebibytes(self.used.saturating_add(self.needed)))?;
        }
        write!(f, "over the memory budget of {}", mebibytes(self.limit))
    }
}

impl std::error::Error for OverBudget {}

/// `n` bytes for messages: in MiB, KiB below one MiB, bytes below one KiB.
pub fn mebibytes(bytes: u64) -> String {
    if bytes >= 1 << 20 {
        format!("{} MiB", bytes >> 20)
    } else if bytes >= 1 << 10 {
        format!("{} KiB", bytes >> 10)
    } else {
        format!("{bytes} bytes")
    }
}

impl Budget {
    /// A budget of `limit` bytes.
    pub fn new(limit: u64) -> Self {
        Self { limit, used: AtomicU64::new(0), triangle_cost: 0 }
    }

    /// The same budget, with `bytes` more counted for every triangle a loader reads (what a
    /// renderer will need for it), so that a file with too many triangles is refused before
    /// it is parsed.
    pub fn with_triangle_cost(mut self, bytes: u64) -> Self {
        self.triangle_cost = bytes;
        self
    }

    /// The bytes counted per triangle besides the mesh (see [`Budget::with_triangle_cost`]).
    pub fn triangle_cost(&self) -> u64 {
        self.triangle_cost
    }

    /// The budget in bytes.
    pub fn limit(&self) -> u64 {
        self.limit
    }

    /// Bytes counted so far.
    pub fn used(&self) -> u64 {
        self.used.load(Ordering::Relaxed)
    }

    /// Bytes still available.
    pub fn remaining(&self) -> u64 {
        self.limit.saturating_sub(self.used())
    }

    /// Counts `bytes` for `what`, or refuses them if the total would exceed the budget.
    pub fn reserve(&self, bytes: u64, what: impl fmt::Display) -> Result<(), OverBudget> {
        let mut used = self.used();
        loop {
            let total = used.checked_add(bytes).filter(|&t| t <= self.limit).ok_or_else(|| OverBudget {
                what: what.to_string(),
                needed: bytes,
                used,
                limit: self.limit,
            })?;
            match self.used.compare_exchange_weak(used, total, Ordering::Relaxed, Ordering::Relaxed) {
                Ok(_) => return Ok(()),
                Err(now) => used = now,
            }
        }
    }

    /// Gives back `bytes` counted for something freed again (a file's bytes once parsed).
    pub fn release(&self, bytes: u64) {
        let _ =
            self.used.fetch_update(Ordering::Relaxed, Ordering::Relaxed, |u| Some(u.saturating_sub(bytes)));
    }

    /// [`Budget::reserve`] as a [`MeshError`] about `file`.
    pub fn reserve_for(&self, file: &Path, bytes: u64, what: impl fmt::Display) -> Result<(), MeshError> {
        self.reserve(bytes, what).map_err(|e| MeshError::file(file, e.to_string()))
    }
}

/// Opens `path` for reading if it is a regular file (following symbolic links), without
/// blocking on a FIFO.
pub fn open_regular(path: &Path) -> Result<std::fs::File, MeshError> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        // A FIFO opened for reading would block until a writer comes: never wait.
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file =
        options.open(path).map_err(|e| MeshError::file(path, format!("cannot read: {}", io_reason(&e))))?;
    let kind =
        file.metadata().map_err(|e| MeshError::file(path, format!("cannot read: {}", io_reason(&e))))?;
    if !kind.is_file() {
        return Err(MeshError::file(path, format!("is {}, not a regular file", file_kind(&kind))));
    }
    Ok(file)
}

/// What kind of file `metadata` describes, for messages.
fn file_kind(metadata: &std::fs::Metadata) -> &'static str {
    let kind = metadata.file_type();
    if kind.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "a FIFO";
        }
        if kind.is_char_device() {
            return "a character device";
        }
        if kind.is_block_device() {
            return "a block device";
        }
        if kind.is_socket() {
            return "a socket";
        }
    }
    "a special file"
}

/// An I/O error's reason without the `(os error N)` suffix.
pub fn io_reason(error: &std::io::Error) -> String {
    let text = error.to_string();
    match text.find(" (os error") {
        Some(i) => text[..i].to_string(),
        None => text,
    }
}

/// Reads a whole regular file through a limit: at most what the budget has left, counted in
/// it (give it back with [`Budget::release`] once the bytes are parsed and dropped).
pub fn read_input(path: &Path, budget: &Budget, what: &str) -> Result<Vec<u8>, MeshError> {
    let file = open_regular(path).map_err(|e| MeshError {
        message: e.message.replacen("cannot read", &format!("cannot read the {what}"), 1),
        ..e
    })?;
    let limit = budget.remaining();
    let mut bytes = Vec::new();
    // One byte past the limit tells "too large" from "exactly the limit".
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| MeshError::file(path, format!("cannot read: {}", io_reason(&e))))?;
    let length = bytes.len() as u64;
    if length > limit {
        return Err(MeshError::file(
            path,
            format!(
                "the {what} is larger than the memory budget allows ({} left of {})",
                mebibytes(limit),
                mebibytes(budget.limit())
            ),
        ));
    }
    budget.reserve_for(path, length, format!("the {what}"))?;
    Ok(bytes)
}

/// The folder of a model file, which every file the model names must lie inside.
#[derive(Clone, Debug)]
pub struct ModelFolder {
    /// The folder as given (for messages and joins).
    folder: PathBuf,
    /// The folder with symbolic links resolved (for containment).
    canonical: Option<PathBuf>,
}

impl ModelFolder {
    /// The folder of `model` (a file path).
    pub fn of(model: &Path) -> Self {
        let folder = model.parent().map(Path::to_path_buf).unwrap_or_default();
        let canonical =
            std::fs::canonicalize(if folder.as_os_str().is_empty() { Path::new(".") } else { &folder }).ok();
        Self { folder, canonical }
    }

    /// Resolves `name`, a path the model gives (already percent-decoded where the format
    /// encodes it), to a file inside the folder. The error says why it is refused, without
    /// touching anything outside the folder.
    pub fn resolve(&self, name: &str) -> Result<PathBuf, String> {
        if name.is_empty() {
            return Err("is an empty path".into());
        }
        if name.contains('\0') {
            return Err("contains a NUL byte".into());
        }
        if has_scheme(name) {
            return Err("is a URI with a scheme; only paths relative to the model's folder are read".into());
        }
        let relative = Path::new(name);
        if relative.has_root() || name.starts_with('\\') {
            return Err("is an absolute path; only paths relative to the model's folder are read".into());
        }
        // Lexically first: a `..` above the folder is refused before any lookup.
        let mut depth = 0usize;
        for component in relative.components() {
            match component {
                Component::Normal(_) => depth += 1,
                Component::CurDir => {}
                Component::ParentDir if depth > 0 => depth -= 1,
                _ => return Err("leaves the model's folder".into()),
            }
        }
        let joined = self.folder.join(relative);
        // Then through symbolic links: the file itself must lie inside the folder.
        if let (Some(root), Ok(real)) = (&self.canonical, std::fs::canonicalize(&joined)) {
            if !real.starts_with(root) {
                return Err("leads outside the model's folder (through a symbolic link)".into());
            }
        }
        Ok(joined)
    }
}

/// Whether `name` starts with a URI scheme (`file:`, `http:`; not a one-letter drive).
fn has_scheme(name: &str) -> bool {
    let Some((scheme, _)) = name.split_once(':') else { return false };
    let mut chars = scheme.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c))
}

/// `text` with control characters (terminal escapes, NUL, newlines) written as `\u{…}`,
/// for messages that echo what a file or its name contains.
pub fn escape_control(text: &str) -> std::borrow::Cow<'_, str> {
    if !text.chars().any(char::is_control) {
        return std::borrow::Cow::Borrowed(text);
    }
    std::borrow::Cow::Owned(
        text.chars()
            .map(|c| if c.is_control() { c.escape_unicode().to_string() } else { c.to_string() })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_budget_is_a_running_total() {
        let budget = Budget::new(100);
        budget.reserve(60, "a").unwrap();
        let e = budget.reserve(50, "the texture").unwrap_err();
        assert_eq!((e.needed, e.used, e.limit), (50, 60, 100));
        assert!(e.to_string().starts_with("the texture needs about"), "{e}");
        budget.release(60);
        budget.reserve(100, "b").unwrap();
        assert_eq!(budget.remaining(), 0);
        // No overflow near u64::MAX.
        assert!(Budget::new(u64::MAX).reserve(u64::MAX, "x").is_ok());
        assert!(Budget::new(10).reserve(u64::MAX, "x").is_err());
    }

    #[test]
    fn special_files_are_refused_without_blocking() {
        let e = read_input(Path::new("/dev/zero"), &Budget::new(1 << 20), "mesh file").unwrap_err();
        assert!(e.message.contains("a character device"), "{e}");
        let e = read_input(Path::new("/"), &Budget::new(1 << 20), "mesh file").unwrap_err();
        assert!(e.message.contains("a directory"), "{e}");
        let dir = std::env::temp_dir().join(format!("ilumina-fifo-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("pipe.obj");
        std::fs::remove_file(&fifo).ok();
        let made = std::process::Command::new("mkfifo").arg(&fifo).status().unwrap();
        assert!(made.success(), "mkfifo failed");
        let e = read_input(&fifo, &Budget::new(1 << 20), "mesh file").unwrap_err();
        assert!(e.message.contains("a FIFO"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn reads_stop_at_the_budget() {
        let dir = std::env::temp_dir().join(format!("ilumina-read-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("big.obj");
        std::fs::write(&file, vec![b'#'; 4096]).unwrap();
        let budget = Budget::new(1000);
        let e = read_input(&file, &budget, "mesh file").unwrap_err();
        assert!(e.message.contains("larger than the memory budget allows"), "{e}");
        assert_eq!(budget.used(), 0);
        assert_eq!(read_input(&file, &Budget::new(4096), "mesh file").unwrap().len(), 4096);
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn names_that_leave_the_folder_are_refused() {
        let folder = ModelFolder::of(Path::new("models/box/box.gltf"));
        assert_eq!(folder.resolve("box.bin").unwrap(), PathBuf::from("models/box/box.bin"));
        assert_eq!(
            folder.resolve("textures/../box.bin").unwrap(),
            PathBuf::from("models/box/textures/../box.bin")
        );
        for bad in
            ["../../../../etc/passwd", "/etc/passwd", "file:///etc/passwd", "http://x/y", "a/../../b", ""]
        {
            assert!(folder.resolve(bad).is_err(), "{bad} was accepted");
        }
        assert!(folder.resolve("../b").unwrap_err().contains("leaves the model's folder"));
    }

    #[test]
    fn symbolic_links_out_of_the_folder_are_refused() {
        let dir = std::env::temp_dir().join(format!("ilumina-link-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let link = dir.join("passwd.bin");
        std::fs::remove_file(&link).ok();
        std::os::unix::fs::symlink("/etc/passwd", &link).unwrap();
        let folder = ModelFolder::of(&dir.join("model.gltf"));
        assert!(folder.resolve("passwd.bin").unwrap_err().contains("symbolic link"));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn control_characters_are_escaped() {
        assert_eq!(escape_control("plain"), "plain");
        assert_eq!(escape_control("a\u{1b}[31mb\0"), "a\\u{1b}[31mb\\u{0}");
    }
}
