//! The document with its undo history and the file it belongs to. The document is read through
//! [`DocState::doc`]; the only way to change it is a [`Command`] through [`DocState::apply`]
//! (or undo / redo), so that undo, autosave and the tests see every change.

use std::path::PathBuf;

use super::commands::{Command, CommandError, EditKind, History};
use super::selection::Selection;
use super::tools::Edit;
use crate::app::document::Document;

/// The document, its history and its file.
#[derive(Debug, Default, Clone)]
pub struct DocState {
    doc: Document,
    history: History,
    /// The file the document came from (a project file; `None` for an import or a new one).
    pub path: Option<PathBuf>,
    /// The name shown in the title when there is no project file (an opened SVG or font).
    pub source_name: Option<String>,
    next_gesture: u64,
}

impl DocState {
    /// A fresh history on `doc`.
    pub fn new(doc: Document, path: Option<PathBuf>) -> Self {
        DocState {
            doc,
            history: History::new(),
            path,
            source_name: None,
            next_gesture: 0,
        }
    }

    /// The document (read only).
    pub fn doc(&self) -> &Document {
        &self.doc
    }

    /// The undo history.
    pub fn history(&self) -> &History {
        &self.history
    }

    /// The history, for marking saved / dirty and closing gestures (never for editing).
    pub fn history_mut(&mut self) -> &mut History {
        &mut self.history
    }

    /// The document revision.
    pub fn revision(&self) -> u64 {
        self.history.revision()
    }

    /// Applies one edit.
    pub fn apply(&mut self, e: Edit) -> Result<(), CommandError> {
        self.history
            .apply(&mut self.doc, e.command, e.kind, e.label)
    }

    /// Applies several commands as one undo step (all or nothing).
    pub fn apply_all(&mut self, commands: Vec<Command>, label: &str) -> Result<(), CommandError> {
        self.history.apply_all(&mut self.doc, commands, label)
    }

    /// Applies a command as its own undo step.
    pub fn apply_command(
        &mut self,
        command: Command,
        label: &'static str,
    ) -> Result<(), CommandError> {
        self.apply(Edit {
            command,
            kind: EditKind::Discrete,
            label,
        })
    }

    /// Undo; false if there was nothing to undo.
    pub fn undo(&mut self) -> bool {
        self.history.undo(&mut self.doc)
    }

    /// Redo; false if there was nothing to redo.
    pub fn redo(&mut self) -> bool {
        self.history.redo(&mut self.doc)
    }

    /// A fresh gesture key (a drag's edits share it and merge into one undo step).
    pub fn new_gesture(&mut self) -> u64 {
        self.next_gesture += 1;
        self.next_gesture
    }

    /// The gesture key source (for a tool's context).
    pub fn gesture_source(&mut self) -> &mut u64 {
        &mut self.next_gesture
    }

    /// Splits the state into the document (read only) and the gesture key source.
    pub fn parts(&mut self) -> (&Document, &mut u64) {
        (&self.doc, &mut self.next_gesture)
    }
}

/// The borrows a panel that edits the curves needs: the document with its history, the
/// selection (kept valid after every edit) and the status line (where a refused command shows).
/// [`super::EditorApp::apply`] is this, on the app's own parts.
#[derive(Debug)]
pub struct Editing<'a> {
    /// The document and its history.
    pub doc: &'a mut DocState,
    /// The selection.
    pub selection: &'a mut Selection,
    /// The status bar's message.
    pub status: &'a mut Option<String>,
}

impl Editing<'_> {
    /// Applies one edit through the history; a refused command shows in the status bar.
    pub fn apply(&mut self, e: Edit) {
        if let Err(err) = self.doc.apply(e) {
            *self.status = Some(err.to_string());
        }
        self.selection.clamp(self.doc.doc());
    }

    /// Applies several commands as one undo step (all or nothing; a refusal shows in the
    /// status bar and leaves the document as it was). True when applied.
    pub fn apply_all(&mut self, commands: Vec<Command>, label: &str) -> bool {
        let r = self.doc.apply_all(commands, label);
        self.selection.clamp(self.doc.doc());
        match r {
            Ok(()) => true,
            Err(e) => {
                *self.status = Some(e.to_string());
                false
            }
        }
    }
}
