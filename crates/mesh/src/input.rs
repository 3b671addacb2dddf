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
#[must_use]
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
    #[must_use]
    pub fn new(limit: u64) -> Self {
        Self { limit, used: AtomicU64::new(0), triangle_cost: 0 }
    }

    /// The same budget, with `bytes` more counted for every triangle a loader reads (what a
    /// renderer will need for it), so that a file with too many triangles is refused before
    /// it is parsed.
    #[must_use]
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
#[must_use]
pub fn io_reason(error: &std::io::Error) -> String {
    let text = error.to_string();
    match text.find(" (os error") {
        Some(i) => text[..i].to_string(),
        None => text,
    }
}

/// Bytes a file may hold past the size `stat` reported before it is refused: a file that
/// reports less than it holds is a pseudo-file (`/proc/self/pagemap` reports 0) or one being
/// appended to, and is never read to the budget.
pub const UNREPORTED_BYTES: u64 = 1 << 20;

/// The memory counted for each part an OBJ may start (`o`, `g`, `usemtl`), each material
/// its libraries define and each glTF mesh instance: tobj's model or material with its name and vectors, our sub-mesh or
/// material, and what a renderer keeps per part.
pub const OBJ_BYTES_PER_PART: u64 = 1024;

/// Reads a whole regular file through a limit: at most what the budget has left, counted in
/// it (give it back with [`Budget::release`] once the bytes are parsed and dropped).
pub fn read_input(path: &Path, budget: &Budget, what: &str) -> Result<Vec<u8>, MeshError> {
    let file = open_regular(path).map_err(|e| MeshError {
        message: e.message.replacen("cannot read", &format!("cannot read the {what}"), 1),
        ..e
    })?;
    read_opened(file, path, budget, what)
}

/// Reads an opened regular file within the budget: its size from `stat` is checked first (a
/// sparse 100 GB file is refused before a byte is read), then at most that size (plus
/// [`UNREPORTED_BYTES`]) is read.
pub fn read_opened(
    file: std::fs::File,
    path: &Path,
    budget: &Budget,
    what: &str,
) -> Result<Vec<u8>, MeshError> {
    let reported =
        file.metadata().map_err(|e| MeshError::file(path, format!("cannot read: {}", io_reason(&e))))?.len();
    let limit = budget.remaining();
    let too_large = |limit: u64| {
        MeshError::file(
            path,
            format!(
                "the {what} is larger than the memory budget allows ({} left of {})",
                mebibytes(limit),
                mebibytes(budget.limit())
            ),
        )
    };
    if reported > limit {
        return Err(too_large(limit));
    }
    let most = reported.saturating_add(UNREPORTED_BYTES).min(limit);
    let mut bytes = Vec::with_capacity(reported as usize);
    // One byte past the limit tells "too large" from "exactly the limit".
    file.take(most.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| MeshError::file(path, format!("cannot read: {}", io_reason(&e))))?;
    let length = bytes.len() as u64;
    if length > most {
        if most == limit {
            return Err(too_large(limit));
        }
        return Err(MeshError::file(
            path,
            format!(
                "the {what} holds more than the {} its file system reports (a special or growing file)",
                mebibytes(reported)
            ),
        ));
    }
    budget.reserve_for(path, length, format!("the {what}"))?;
    Ok(bytes)
}

/// Why [`ModelFolder::open`] gave no file.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FolderError {
    /// No such file in the folder.
    NotFound,
    /// The name is refused (it leaves the folder, is absolute, is a URI, …) or the file
    /// cannot be read; the text says why.
    Refused(String),
}

impl fmt::Display for FolderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FolderError::NotFound => f.write_str("cannot read: No such file or directory"),
            FolderError::Refused(reason) => f.write_str(reason),
        }
    }
}

/// The folder of a model file, which every file the model names must lie inside.
///
/// On Linux the folder is opened once, and each file is opened relative to that descriptor
/// with `openat2(RESOLVE_BENEATH | RESOLVE_NO_MAGICLINKS)`: the kernel itself refuses a `..`
/// or a symbolic link that leaves the folder while it resolves the name, so a link swapped in
/// between a check and the open cannot lead outside (there is no separate check). Where
/// `openat2` is missing (kernels before 5.6), each component is opened with `O_NOFOLLOW`
/// and every symbolic link is refused.
#[derive(Clone, Debug)]
pub struct ModelFolder {
    /// The folder as given (for messages and joins).
    folder: PathBuf,
    /// The folder with symbolic links resolved (for containment where no descriptor is kept).
    canonical: Option<PathBuf>,
    /// The folder, opened.
    #[cfg(target_os = "linux")]
    directory: Option<std::sync::Arc<std::os::fd::OwnedFd>>,
}

impl ModelFolder {
    /// The folder of `model` (a file path).
    pub fn of(model: &Path) -> Self {
        let folder = model.parent().map(Path::to_path_buf).unwrap_or_default();
        let here = if folder.as_os_str().is_empty() { Path::new(".") } else { folder.as_path() };
        let canonical = std::fs::canonicalize(here).ok();
        #[cfg(target_os = "linux")]
        let directory = {
            use rustix::fs::{Mode, OFlags};
            rustix::fs::open(here, OFlags::RDONLY | OFlags::DIRECTORY | OFlags::CLOEXEC, Mode::empty())
                .ok()
                .map(std::sync::Arc::new)
        };
        Self {
            folder,
            canonical,
            #[cfg(target_os = "linux")]
            directory,
        }
    }

    /// Checks `name`, a path the model gives (already percent-decoded where the format
    /// encodes it), lexically, and joins it to the folder. The error says why it is refused,
    /// without touching anything outside the folder. [`ModelFolder::open`] is what reads.
    pub fn resolve(&self, name: &str) -> Result<PathBuf, String> {
        let relative = check_relative(name)?;
        let joined = self.folder.join(relative);
        // Then through symbolic links: the file itself must lie inside the folder.
        if let (Some(root), Ok(real)) = (&self.canonical, std::fs::canonicalize(&joined)) {
            if !real.starts_with(root) {
                return Err("leads outside the model's folder (through a symbolic link)".into());
            }
        }
        Ok(joined)
    }

    /// Opens the regular file `name` inside the folder (see the type's docs for how), without
    /// blocking on a FIFO; gives it with its path (the folder joined with `name`) for messages.
    pub fn open(&self, name: &str) -> Result<(std::fs::File, PathBuf), FolderError> {
        let relative = check_relative(name).map_err(FolderError::Refused)?;
        let joined = self.folder.join(relative);
        let file = self.open_beneath(relative, &joined)?;
        let metadata = file
            .metadata()
            .map_err(|e| FolderError::Refused(format!("cannot be read: {}", io_reason(&e))))?;
        if !metadata.is_file() {
            return Err(FolderError::Refused(format!("is {}, not a regular file", file_kind(&metadata))));
        }
        Ok((file, joined))
    }

    /// [`ModelFolder::open`] and [`read_opened`]: the file's bytes, counted in `budget`, and
    /// its path.
    pub fn read(&self, name: &str, budget: &Budget, what: &str) -> Result<(Vec<u8>, PathBuf), FolderError> {
        let (file, path) = self.open(name)?;
        let bytes = read_opened(file, &path, budget, what).map_err(|e| FolderError::Refused(e.message))?;
        Ok((bytes, path))
    }

    #[cfg(target_os = "linux")]
    fn open_beneath(&self, relative: &Path, _joined: &Path) -> Result<std::fs::File, FolderError> {
        use rustix::fs::{Mode, OFlags, ResolveFlags};
        use rustix::io::Errno;
        let Some(directory) = &self.directory else {
            return Err(FolderError::Refused("cannot be read: the model's folder cannot be opened".into()));
        };
        let flags = OFlags::RDONLY | OFlags::NONBLOCK | OFlags::CLOEXEC | OFlags::NOCTTY;
        let reason = |e: Errno| match e {
            Errno::NOENT | Errno::NOTDIR => FolderError::NotFound,
            Errno::XDEV => {
                FolderError::Refused("leads outside the model's folder (through a symbolic link)".into())
            }
            Errno::LOOP => FolderError::Refused("is a loop of symbolic links".into()),
            other => {
                FolderError::Refused(format!("cannot be read: {}", io_reason(&std::io::Error::from(other))))
            }
        };
        match rustix::fs::openat2(
            directory.as_ref(),
            relative,
            flags,
            Mode::empty(),
            ResolveFlags::BENEATH | ResolveFlags::NO_MAGICLINKS,
        ) {
            Ok(fd) => Ok(std::fs::File::from(fd)),
            // No openat2 (or a sandbox that forbids it): one component at a time, no links.
            Err(Errno::NOSYS | Errno::PERM) => {
                let mut current: Option<std::os::fd::OwnedFd> = None;
                let components: Vec<_> = relative.components().collect();
                for (k, component) in components.iter().enumerate() {
                    let Component::Normal(part) = component else {
                        if matches!(component, Component::CurDir) {
                            continue;
                        }
                        // `..` cannot be followed safely component by component.
                        return Err(FolderError::Refused(
                            "goes through `..`, which is not followed on this system".into(),
                        ));
                    };
                    let last = k + 1 == components.len();
                    let at: &std::os::fd::OwnedFd = current.as_ref().unwrap_or(directory.as_ref());
                    let here =
                        if last { flags } else { OFlags::RDONLY | OFlags::DIRECTORY | OFlags::CLOEXEC };
                    let opened = rustix::fs::openat(at, *part, here | OFlags::NOFOLLOW, Mode::empty())
                        .map_err(|e| match e {
                            // O_NOFOLLOW on a link.
                            Errno::LOOP => FolderError::Refused(
                                "is or goes through a symbolic link, which is not followed on this system"
                                    .into(),
                            ),
                            other => reason(other),
                        })?;
                    current = Some(opened);
                }
                current.map(std::fs::File::from).ok_or(FolderError::Refused("is not a file name".into()))
            }
            Err(e) => Err(reason(e)),
        }
    }

    #[cfg(not(target_os = "linux"))]
    fn open_beneath(&self, _relative: &Path, joined: &Path) -> Result<std::fs::File, FolderError> {
        // Without a descriptor-relative open: the name is checked, then opened (a link
        // swapped in between is not caught on these systems).
        if let (Some(root), Ok(real)) = (&self.canonical, std::fs::canonicalize(joined)) {
            if !real.starts_with(root) {
                return Err(FolderError::Refused(
                    "leads outside the model's folder (through a symbolic link)".into(),
                ));
            }
        }
        if !joined.exists() {
            return Err(FolderError::NotFound);
        }
        open_regular(joined).map_err(|e| FolderError::Refused(e.message))
    }
}

/// The lexical rules for a name a model gives: not empty, no NUL, no URI scheme, not
/// absolute, no `..` above the folder.
fn check_relative(name: &str) -> Result<&Path, String> {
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
    Ok(relative)
}

/// Whether `name` starts with a URI scheme (`file:`, `http:`; not a one-letter drive).
fn has_scheme(name: &str) -> bool {
    let Some((scheme, _)) = name.split_once(':') else { return false };
    let mut chars = scheme.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c))
}

/// Whether `c` must not reach a terminal as it is: a control character (terminal escapes,
/// NUL, newlines), a bidirectional override or isolate (U+202A–U+202E, U+2066–U+2069, the
/// marks U+200E, U+200F, U+061C: they reorder what follows) or a zero-width character
/// (U+200B–U+200D, U+2060, U+FEFF: they hide).
#[must_use]
pub fn is_hidden_or_reordering(c: char) -> bool {
    c.is_control()
        || matches!(c, '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}' | '\u{200e}' | '\u{200f}' | '\u{061c}')
        || matches!(c, '\u{200b}'..='\u{200d}' | '\u{2060}' | '\u{feff}')
}

/// `text` with the characters of [`is_hidden_or_reordering`] written as `\u{…}`, for
/// messages that echo what a file or its name contains.
pub fn escape_control(text: &str) -> std::borrow::Cow<'_, str> {
    if !text.chars().any(is_hidden_or_reordering) {
        return std::borrow::Cow::Borrowed(text);
    }
    std::borrow::Cow::Owned(
        text.chars()
            .map(|c| if is_hidden_or_reordering(c) { c.escape_unicode().to_string() } else { c.to_string() })
            .collect(),
    )
}

/// The most characters of a value a file gives (a key, a name, a string) that a message
/// echoes ([`shown`]).
pub const SHOWN_CHARACTERS: usize = 80;

/// `text` cut after `most` characters, with an ellipsis and the count of the rest.
#[must_use]
pub fn shorten(text: &str, most: usize) -> std::borrow::Cow<'_, str> {
    match text.char_indices().nth(most) {
        None => std::borrow::Cow::Borrowed(text),
        Some((end, _)) => {
            let rest = text[end..].chars().count();
            std::borrow::Cow::Owned(format!("{}… ({rest} more characters)", &text[..end]))
        }
    }
}

/// `message` with each value it quotes between backticks cut at [`SHOWN_CHARACTERS`] (a
/// serde message that echoes a 10 MB key).
#[must_use]
pub fn shorten_quoted(message: &str) -> std::borrow::Cow<'_, str> {
    let long =
        message.split('`').skip(1).step_by(2).any(|quoted| quoted.chars().nth(SHOWN_CHARACTERS).is_some());
    if !long {
        return std::borrow::Cow::Borrowed(message);
    }
    let pieces: Vec<std::borrow::Cow<'_, str>> =
        message
            .split('`')
            .enumerate()
            .map(|(k, piece)| {
                if k % 2 == 1 {
                    shorten(piece, SHOWN_CHARACTERS)
                } else {
                    std::borrow::Cow::Borrowed(piece)
                }
            })
            .collect();
    std::borrow::Cow::Owned(pieces.join("`"))
}

/// A value from a file for a message: escaped ([`escape_control`]) and cut at
/// [`SHOWN_CHARACTERS`].
#[must_use]
pub fn shown(value: &str) -> String {
    let cut = shorten(value, SHOWN_CHARACTERS);
    escape_control(&cut).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh folder for one test, in the system's temporary folder.
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("ilumina-{name}-{}", std::process::id()));
        std::fs::remove_dir_all(&dir).ok();
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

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
        let dir = scratch("fifo");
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
        let dir = scratch("read");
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
        let dir = scratch("link");
        let link = dir.join("passwd.bin");
        std::fs::remove_file(&link).ok();
        std::os::unix::fs::symlink("/etc/passwd", &link).unwrap();
        let folder = ModelFolder::of(&dir.join("model.gltf"));
        assert!(folder.resolve("passwd.bin").unwrap_err().contains("symbolic link"));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn files_open_beneath_the_folder_only() {
        let dir = scratch("beneath");
        let model = dir.join("model");
        std::fs::create_dir_all(model.join("textures")).unwrap();
        std::fs::write(dir.join("secret.bin"), b"SECRET").unwrap();
        std::fs::write(model.join("textures/inside.bin"), b"inside").unwrap();
        std::os::unix::fs::symlink("textures/inside.bin", model.join("near.bin")).unwrap();
        std::os::unix::fs::symlink("../secret.bin", model.join("far.bin")).unwrap();
        std::os::unix::fs::symlink("..", model.join("up")).unwrap();
        let folder = ModelFolder::of(&model.join("model.gltf"));
        let budget = Budget::new(1 << 20);
        let (bytes, path) = folder.read("textures/inside.bin", &budget, "buffer").unwrap();
        assert_eq!((bytes.as_slice(), path), (&b"inside"[..], model.join("textures/inside.bin")));
        // A link that stays inside is followed; one that leaves is refused, as is a folder link.
        assert_eq!(folder.read("near.bin", &budget, "buffer").unwrap().0, b"inside");
        for outside in ["far.bin", "up/secret.bin", "../secret.bin", "textures/../../secret.bin"] {
            let e = folder.read(outside, &budget, "buffer").unwrap_err();
            assert!(matches!(e, FolderError::Refused(_)), "{outside}: {e:?}");
        }
        assert_eq!(folder.read("missing.bin", &budget, "buffer").unwrap_err(), FolderError::NotFound);
        let e = folder.read("textures", &budget, "buffer").unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_link_swapped_while_reading_never_leads_outside() {
        // The check-then-open race: another process swaps `buffer.bin` between a link inside
        // the folder and one to a file outside, as fast as it can, while the model's buffer
        // is read at least 600 times. Opened beneath the folder's descriptor, the outside file is never
        // read (each read gives the inside bytes or an error).
        let dir = scratch("race");
        let model = dir.join("model");
        std::fs::create_dir_all(&model).unwrap();
        std::fs::write(dir.join("secret.bin"), b"SECRET").unwrap();
        std::fs::write(model.join("inside.bin"), b"inside").unwrap();
        let link = model.join("buffer.bin");
        std::os::unix::fs::symlink("inside.bin", &link).unwrap();
        let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        // The swaps so far: on a loaded machine the swapper may start late, so the reads go on
        // until it has swapped a few hundred times (within a deadline), not for a fixed count.
        let swaps = std::sync::Arc::new(std::sync::atomic::AtomicU64::new(0));
        let swapper = {
            let (stop, swaps, model) = (stop.clone(), swaps.clone(), model.clone());
            std::thread::spawn(move || {
                while !stop.load(Ordering::Relaxed) {
                    let done = swaps.load(Ordering::Relaxed);
                    let target = if done % 2 == 0 { "../secret.bin" } else { "inside.bin" };
                    let fresh = model.join("fresh.bin");
                    std::fs::remove_file(&fresh).ok();
                    std::os::unix::fs::symlink(target, &fresh).unwrap();
                    std::fs::rename(&fresh, model.join("buffer.bin")).unwrap();
                    swaps.store(done + 1, Ordering::Relaxed);
                }
            })
        };
        let folder = ModelFolder::of(&model.join("model.gltf"));
        let (mut inside, mut refused) = (0, 0);
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(30);
        while inside + refused < 600
            || (swaps.load(Ordering::Relaxed) < 300 && std::time::Instant::now() < deadline)
        {
            match folder.read("buffer.bin", &Budget::new(1 << 20), "buffer") {
                Ok((bytes, _)) => {
                    assert_eq!(bytes, b"inside", "read a file outside the model's folder");
                    inside += 1;
                }
                Err(_) => refused += 1,
            }
        }
        stop.store(true, Ordering::Relaxed);
        swapper.join().unwrap();
        let swaps = swaps.load(Ordering::Relaxed);
        assert!(swaps >= 300, "swaps {swaps}, inside {inside}, refused {refused}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_size_from_stat_is_checked_before_reading() {
        let dir = scratch("sparse");
        // 100 GB, sparse: refused at once, nothing read.
        let sparse = dir.join("sparse.obj");
        std::fs::File::create(&sparse).unwrap().set_len(100 << 30).unwrap();
        let start = std::time::Instant::now();
        let e = read_input(&sparse, &Budget::new(2 << 30), "OBJ file").unwrap_err();
        assert!(e.message.contains("larger than the memory budget"), "{e}");
        assert!(start.elapsed() < std::time::Duration::from_secs(5));
        std::fs::remove_dir_all(&dir).ok();
        // A pseudo-file reports 0 bytes and holds many: read no further than the slack past it.
        let start = std::time::Instant::now();
        assert!(read_input(Path::new("/proc/self/pagemap"), &Budget::new(2 << 30), "OBJ file").is_err());
        assert!(start.elapsed() < std::time::Duration::from_secs(5));
        // kallsyms reports 0 bytes and holds megabytes (where it can be read at all).
        if std::fs::File::open("/proc/kallsyms").is_ok() {
            let e = read_input(Path::new("/proc/kallsyms"), &Budget::new(2 << 30), "OBJ file").unwrap_err();
            assert!(e.message.contains("holds more than") || e.message.contains("cannot read"), "{e}");
        }
    }

    #[test]
    fn control_characters_are_escaped() {
        assert_eq!(escape_control("plain"), "plain");
        assert_eq!(escape_control("a\u{1b}[31mb\0"), "a\\u{1b}[31mb\\u{0}");
        assert_eq!(escape_control("txt.\u{202e}gnp"), "txt.\\u{202e}gnp");
        assert_eq!(escape_control("a\u{200b}b\u{2067}"), "a\\u{200b}b\\u{2067}");
        assert_eq!(escape_control("ñandú → 光"), "ñandú → 光");
    }

    #[test]
    fn long_quoted_values_are_cut() {
        let message = format!("unknown field `{}`, expected `color`", "k".repeat(10_000));
        let cut = shorten_quoted(&message);
        assert!(cut.len() < 200 && cut.ends_with("more characters)`, expected `color`"), "{cut}");
        assert_eq!(shorten_quoted("plain `short`"), "plain `short`");
    }

    #[test]
    fn long_values_are_cut() {
        assert_eq!(shorten("short", 80), "short");
        let long = "é".repeat(1000);
        let cut = shown(&long);
        assert!(cut.starts_with(&"é".repeat(80)), "{cut}");
        assert!(cut.ends_with("… (920 more characters)"), "{cut}");
        assert_eq!(
            shown(&format!("{}\u{202e}", "x".repeat(100))),
            format!("{}… (21 more characters)", "x".repeat(80))
        );
    }
}
