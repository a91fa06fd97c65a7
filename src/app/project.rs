//! Project files (`*.conica.json`): `{"version": 1, "document": {…}}` holding the whole
//! [`Document`] (every curve, the overlay, polyline and fit settings, the view).
//!
//! Reading checks the version first (a newer file says so instead of failing on a field it
//! does not know), then the structure; every error says where (line and column) and why.
//! Reading never touches a document in memory: [`read_project`] returns a new one, and
//! [`open_project_into`] replaces the caller's document only on success.
//!
//! Writing is deterministic (fields in declaration order, pretty-printed, numbers in the
//! shortest round-trip form, a final newline), so project file → document → project file is
//! byte-identical. serde_json's `float_roundtrip` feature makes the reading exact.

use serde::{Deserialize, Serialize};

use super::document::Document;
use super::fileio::{self, FileError};

/// The schema version this build writes and reads.
pub const PROJECT_VERSION: u64 = 1;

/// The file extension (without the leading dot).
pub const PROJECT_EXTENSION: &str = "conica.json";

#[derive(Serialize)]
struct ProjectOut<'a> {
    version: u64,
    document: &'a Document,
}

#[derive(Deserialize)]
struct ProjectIn {
    #[allow(dead_code)]
    version: u64,
    document: Document,
}

#[derive(Deserialize)]
struct VersionOnly {
    version: Option<serde_json::Value>,
}

/// Why a project file could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum ProjectError {
    /// Not JSON, or JSON of the wrong shape.
    #[error("{context}line {line}, column {column}: {message}")]
    Syntax {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
        /// "file: " prefix where a file name is known.
        context: String,
    },
    /// Written by a newer Conica.
    #[error(
        "{context}the file has version {found}; this Conica reads version {PROJECT_VERSION} (it was written by a newer version)"
    )]
    NewerVersion {
        /// The version in the file.
        found: u64,
        /// "file: " prefix.
        context: String,
    },
    /// No usable `"version"` field.
    #[error("{context}not a Conica project file: {message}")]
    BadVersion {
        /// What is wrong.
        message: String,
        /// "file: " prefix.
        context: String,
    },
    /// A value cannot be written (NaN or infinite setting).
    #[error("cannot write the project: {0}")]
    NotFinite(String),
    /// Reading or writing the file failed.
    #[error(transparent)]
    File(#[from] FileError),
}

fn syntax(e: &serde_json::Error, context: &str) -> ProjectError {
    ProjectError::Syntax {
        line: e.line(),
        column: e.column(),
        message: strip_position(&e.to_string()),
        context: context.to_string(),
    }
}

/// serde_json appends " at line L column C"; the error prints its own position.
fn strip_position(s: &str) -> String {
    match s.rfind(" at line ") {
        Some(k) => s[..k].to_string(),
        None => s.to_string(),
    }
}

/// Checks the numbers that serde would write as `null` (and then fail to read back).
fn check_finite(doc: &Document) -> Result<(), ProjectError> {
    let checks = [
        ("view.center.x", doc.view.center[0]),
        ("view.center.y", doc.view.center[1]),
        ("view.zoom", doc.view.zoom),
        ("overlays.comb_scale", doc.overlays.comb_scale),
        ("overlays.osculating_at", doc.overlays.osculating_at),
        ("polyline.tolerance", doc.polyline.tolerance),
        ("fit.epsilon", doc.fit.epsilon),
    ];
    for (name, v) in checks {
        if !v.is_finite() {
            return Err(ProjectError::NotFinite(format!("{name} is {v}")));
        }
    }
    Ok(())
}

/// The project file text of `doc`.
pub fn project_to_string(doc: &Document) -> Result<String, ProjectError> {
    check_finite(doc)?;
    let mut s = serde_json::to_string_pretty(&ProjectOut {
        version: PROJECT_VERSION,
        document: doc,
    })
    .map_err(|e| ProjectError::NotFinite(e.to_string()))?;
    s.push('\n');
    Ok(s)
}

/// Reads a project file's text into a new document.
pub fn project_from_str(text: &str) -> Result<Document, ProjectError> {
    read_with_context(text, "")
}

fn read_with_context(text: &str, context: &str) -> Result<Document, ProjectError> {
    let v: VersionOnly = serde_json::from_str(text).map_err(|e| syntax(&e, context))?;
    let found = match v.version {
        None => {
            return Err(ProjectError::BadVersion {
                message: "no \"version\" field".into(),
                context: context.into(),
            });
        }
        Some(serde_json::Value::Number(n)) => match n.as_u64() {
            Some(k) => k,
            None => {
                return Err(ProjectError::BadVersion {
                    message: format!("\"version\" is {n}, not a positive integer"),
                    context: context.into(),
                });
            }
        },
        Some(other) => {
            return Err(ProjectError::BadVersion {
                message: format!("\"version\" is {other}, not a number"),
                context: context.into(),
            });
        }
    };
    if found > PROJECT_VERSION {
        return Err(ProjectError::NewerVersion {
            found,
            context: context.into(),
        });
    }
    if found != PROJECT_VERSION {
        return Err(ProjectError::BadVersion {
            message: format!("unknown version {found}"),
            context: context.into(),
        });
    }
    let p: ProjectIn = serde_json::from_str(text).map_err(|e| syntax(&e, context))?;
    Ok(p.document)
}

/// Reads a project file.
pub fn read_project(path: &std::path::Path) -> Result<Document, ProjectError> {
    let text = std::fs::read_to_string(path).map_err(|e| FileError::Io {
        path: path.to_path_buf(),
        action: "read",
        message: e.to_string(),
    })?;
    read_with_context(&text, &format!("{}: ", path.display()))
}

/// Reads a project file and, only if that succeeds, replaces `doc` with it.
pub fn open_project_into(path: &std::path::Path, doc: &mut Document) -> Result<(), ProjectError> {
    let new = read_project(path)?;
    *doc = new;
    Ok(())
}

/// Writes `doc` to `path` atomically (temporary file, fsync, rename; see [`fileio::atomic_write`]).
/// On error the old file is intact.
pub fn write_project(path: &std::path::Path, doc: &Document) -> Result<(), ProjectError> {
    let text = project_to_string(doc)?;
    fileio::atomic_write(path, text.as_bytes())?;
    Ok(())
}
