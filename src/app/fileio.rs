//! Never lose work: atomic file writes, recovery copies and the autosave rate limiter.
//!
//! [`atomic_write`] writes a temporary file in the target's folder, flushes it to disk
//! (`fsync`), and renames it over the target (then syncs the folder on Unix). Any failure
//! removes the temporary file and leaves the old target untouched; the error says which step
//! failed. [`RecoveryStore`] keeps one recovery copy per document (a project file with a small
//! header) under the user's data folder or a given folder. [`AutosaveLimiter`] decides when the
//! editor should write one: every 30 s while dirty and at undo-step boundaries, but not more
//! often than a minimum gap. No threads, no UI here: the editor calls these.

use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};

use super::document::Document;
use super::project::{self, ProjectError};

/// A file operation that failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FileError {
    /// An OS-level failure.
    #[error("cannot {action} {}: {message}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What was being done ("create a temporary file in", "write", "rename onto", …).
        action: &'static str,
        /// The OS error.
        message: String,
    },
    /// No folder for recovery files could be determined.
    #[error("no data folder for recovery files: {0}")]
    NoDataDir(String),
}

fn io_err(path: &Path, action: &'static str, e: &io::Error) -> FileError {
    FileError::Io {
        path: path.to_path_buf(),
        action,
        message: e.to_string(),
    }
}

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` atomically; see [`atomic_write_with`].
pub fn atomic_write(path: &Path, bytes: &[u8]) -> Result<(), FileError> {
    atomic_write_with(path, |w| w.write_all(bytes))
}

/// Writes `path` atomically with `fill` producing the content: creates a new temporary file
/// `.NAME.tmp-PID-N` next to `path`, calls `fill` on it, flushes and fsyncs it, copies the old
/// file's permissions, renames it onto `path` and fsyncs the folder (Unix). If any step fails
/// (including `fill` returning an error: the tests inject failures that way) the temporary file
/// is removed, `path` keeps its old content and the error names the failing step.
pub fn atomic_write_with<F>(path: &Path, fill: F) -> Result<(), FileError>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| FileError::Io {
            path: path.to_path_buf(),
            action: "write",
            message: "the path has no file name".into(),
        })?
        .to_string_lossy()
        .into_owned();
    let (tmp_path, file) = loop {
        let k = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!(".{name}.tmp-{}-{k}", std::process::id()));
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => break (tmp, f),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && k < u64::MAX => continue,
            Err(e) => return Err(io_err(&dir, "create a temporary file in", &e)),
        }
    };
    let result = write_and_rename(&tmp_path, file, path, &dir, fill);
    if result.is_err() {
        let _ = fs::remove_file(&tmp_path);
    }
    result
}

fn write_and_rename<F>(
    tmp_path: &Path,
    file: File,
    path: &Path,
    dir: &Path,
    fill: F,
) -> Result<(), FileError>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let mut w = io::BufWriter::new(file);
    fill(&mut w).map_err(|e| io_err(tmp_path, "write", &e))?;
    let file = w
        .into_inner()
        .map_err(|e| io_err(tmp_path, "write", e.error()))?;
    file.sync_all()
        .map_err(|e| io_err(tmp_path, "flush to disk", &e))?;
    if let Ok(meta) = fs::metadata(path) {
        let _ = fs::set_permissions(tmp_path, meta.permissions());
    }
    drop(file);
    fs::rename(tmp_path, path).map_err(|e| io_err(path, "rename the temporary file onto", &e))?;
    #[cfg(unix)]
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    #[cfg(not(unix))]
    let _ = dir;
    Ok(())
}

/// The per-user data folder for Conica: `$XDG_DATA_HOME/conica` or `~/.local/share/conica`
/// (Linux and other Unix), `~/Library/Application Support/Conica` (macOS),
/// `%APPDATA%\Conica` (Windows).
pub fn data_dir() -> Result<PathBuf, FileError> {
    let env = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    if cfg!(windows) {
        return env("APPDATA")
            .or_else(|| env("LOCALAPPDATA"))
            .map(|p| p.join("Conica"))
            .ok_or_else(|| FileError::NoDataDir("%APPDATA% is not set".into()));
    }
    if cfg!(target_os = "macos") {
        return env("HOME")
            .map(|h| h.join("Library/Application Support/Conica"))
            .ok_or_else(|| FileError::NoDataDir("$HOME is not set".into()));
    }
    if let Some(x) = env("XDG_DATA_HOME").filter(|p| p.is_absolute()) {
        return Ok(x.join("conica"));
    }
    env("HOME")
        .map(|h| h.join(".local/share/conica"))
        .ok_or_else(|| FileError::NoDataDir("neither $XDG_DATA_HOME nor $HOME is set".into()))
}

/// The recovery header: what the copy belongs to and when it was written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecoveryInfo {
    /// The document's key (its file path, or an "untitled-…" name).
    pub key: String,
    /// Seconds since the Unix epoch when the copy was written.
    pub written_unix_s: u64,
}

/// A recovery copy found on disk.
#[derive(Debug, Clone, PartialEq)]
pub struct RecoveryEntry {
    /// Header.
    pub info: RecoveryInfo,
    /// The recovery file.
    pub path: PathBuf,
}

/// Recovery copies in one folder, one file per document key.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecoveryStore {
    dir: PathBuf,
}

const RECOVERY_SUFFIX: &str = ".recovery.conica.json";

/// FNV-1a, 64 bit: a stable file name for a key (the same across runs and platforms).
fn fnv1a(s: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.as_bytes() {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

impl RecoveryStore {
    /// Recovery files in `<data dir>/recovery` (see [`data_dir`]).
    pub fn in_data_dir() -> Result<Self, FileError> {
        Ok(Self::at(data_dir()?.join("recovery")))
    }

    /// Recovery files in `dir` (created on the first write).
    pub fn at(dir: impl Into<PathBuf>) -> Self {
        Self { dir: dir.into() }
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The recovery file of `key`.
    pub fn path_for(&self, key: &str) -> PathBuf {
        self.dir
            .join(format!("{:016x}{RECOVERY_SUFFIX}", fnv1a(key)))
    }

    /// Writes (atomically) the recovery copy of `doc` under `key`; returns its path.
    pub fn write(&self, key: &str, doc: &Document) -> Result<PathBuf, ProjectError> {
        fs::create_dir_all(&self.dir).map_err(|e| io_err(&self.dir, "create the folder", &e))?;
        let body = project::project_to_string(doc)?;
        let info = RecoveryInfo {
            key: key.to_string(),
            written_unix_s: SystemTime::now()
                .duration_since(UNIX_EPOCH)
                .map_or(0, |d| d.as_secs()),
        };
        let header =
            serde_json::to_string(&info).map_err(|e| ProjectError::NotFinite(e.to_string()))?;
        let path = self.path_for(key);
        // Line 1: the header; the rest: an ordinary project file.
        atomic_write_with(&path, |w| {
            w.write_all(header.as_bytes())?;
            w.write_all(b"\n")?;
            w.write_all(body.as_bytes())
        })?;
        Ok(path)
    }

    /// Reads the recovery copy of `key`, if there is one.
    pub fn read(&self, key: &str) -> Result<Option<(RecoveryInfo, Document)>, ProjectError> {
        let path = self.path_for(key);
        if !path.exists() {
            return Ok(None);
        }
        read_recovery_file(&path).map(Some)
    }

    /// Deletes the recovery copy of `key` (after a save, or when the user declines it).
    pub fn discard(&self, key: &str) -> Result<(), FileError> {
        let path = self.path_for(key);
        match fs::remove_file(&path) {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
            Err(e) => Err(io_err(&path, "delete", &e)),
        }
    }

    /// All recovery copies in the folder (to offer after a crash), newest first. Unreadable
    /// files are returned as errors beside the good ones, not hidden.
    pub fn list(&self) -> Result<(Vec<RecoveryEntry>, Vec<ProjectError>), FileError> {
        let rd = match fs::read_dir(&self.dir) {
            Ok(r) => r,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok((Vec::new(), Vec::new())),
            Err(e) => return Err(io_err(&self.dir, "list", &e)),
        };
        let mut good = Vec::new();
        let mut bad = Vec::new();
        for ent in rd.flatten() {
            let p = ent.path();
            let is_rec = p
                .file_name()
                .is_some_and(|n| n.to_string_lossy().ends_with(RECOVERY_SUFFIX));
            if !is_rec {
                continue;
            }
            match read_recovery_file(&p) {
                Ok((info, _)) => good.push(RecoveryEntry { info, path: p }),
                Err(e) => bad.push(e),
            }
        }
        good.sort_by_key(|e| std::cmp::Reverse(e.info.written_unix_s));
        Ok((good, bad))
    }
}

/// Reads one recovery file: header line, then a project file.
pub fn read_recovery_file(path: &Path) -> Result<(RecoveryInfo, Document), ProjectError> {
    let text = fs::read_to_string(path).map_err(|e| io_err(path, "read", &e))?;
    let ctx = format!("{}: ", path.display());
    let (head, body) = text
        .split_once('\n')
        .ok_or_else(|| ProjectError::BadVersion {
            message: "recovery file without a header line".into(),
            context: ctx.clone(),
        })?;
    let info: RecoveryInfo = serde_json::from_str(head).map_err(|e| ProjectError::Syntax {
        line: e.line(),
        column: e.column(),
        message: format!("recovery header: {e}"),
        context: ctx.clone(),
    })?;
    let doc = project::project_from_str(body).map_err(|e| match e {
        // Positions inside the body are one line further down in the file.
        ProjectError::Syntax {
            line,
            column,
            message,
            ..
        } => ProjectError::Syntax {
            line: line + 1,
            column,
            message,
            context: ctx.clone(),
        },
        other => other,
    })?;
    Ok((info, doc))
}

/// When to write a recovery copy: while the document is dirty, every `interval` (30 s) and at
/// every undo-step boundary, but never twice within `min_gap` (a boundary inside the gap is
/// remembered and written when the gap has passed). Time is passed in, so it is testable.
#[derive(Debug, Clone)]
pub struct AutosaveLimiter {
    interval: Duration,
    min_gap: Duration,
    last_write: Option<Instant>,
    dirty_since: Option<Instant>,
    pending_boundary: bool,
}

impl Default for AutosaveLimiter {
    fn default() -> Self {
        Self::new(Duration::from_secs(30), Duration::from_secs(2))
    }
}

impl AutosaveLimiter {
    /// A limiter with the periodic `interval` and the minimum gap between writes.
    pub fn new(interval: Duration, min_gap: Duration) -> Self {
        Self {
            interval,
            min_gap,
            last_write: None,
            dirty_since: None,
            pending_boundary: false,
        }
    }

    /// Tells the limiter an undo step ended at `now` (the document changed).
    pub fn undo_boundary(&mut self, now: Instant) {
        self.pending_boundary = true;
        self.dirty_since.get_or_insert(now);
    }

    /// Should a recovery copy be written now? `dirty`: the document has unsaved changes.
    /// When this returns true the caller writes and then calls [`Self::written`].
    pub fn should_write(&mut self, now: Instant, dirty: bool) -> bool {
        if !dirty {
            self.pending_boundary = false;
            self.dirty_since = None;
            return false;
        }
        let since = *self.dirty_since.get_or_insert(now);
        let reference = self.last_write.unwrap_or(since);
        let gap_ok = self
            .last_write
            .is_none_or(|t| now.saturating_duration_since(t) >= self.min_gap);
        if self.pending_boundary && gap_ok {
            return true;
        }
        now.saturating_duration_since(reference) >= self.interval && gap_ok
    }

    /// A recovery copy was written at `now`.
    pub fn written(&mut self, now: Instant) {
        self.last_write = Some(now);
        self.pending_boundary = false;
    }

    /// The document was saved (or discarded): nothing pending.
    pub fn saved(&mut self) {
        self.last_write = None;
        self.pending_boundary = false;
        self.dirty_since = None;
    }
}
