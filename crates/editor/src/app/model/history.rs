//! Undo and redo by whole-document snapshots: restoring a snapshot gives back exactly the state
//! before the edit, with no inverse operations to get wrong.

use super::document::Document;

/// Oldest snapshots are dropped beyond this many, bounding memory (a bake keeps a mesh alive).
const MAX_UNDO_STEPS: usize = 200;

/// Identifies a document state, so "unsaved changes" survive undoing back to the saved state.
pub type StateId = u64;

#[derive(Debug)]
struct Snapshot {
    label: String,
    document: Document,
    id: StateId,
}

/// The edits before and after the current document.
#[derive(Debug)]
pub struct History {
    undo: Vec<Snapshot>,
    redo: Vec<Snapshot>,
    current_id: StateId,
    next_id: StateId,
}

impl Default for History {
    fn default() -> Self {
        Self {
            undo: Vec::new(),
            redo: Vec::new(),
            current_id: 0,
            next_id: 1,
        }
    }
}

impl History {
    /// Records that the document was `before` until an edit called `label` changed it.
    pub fn record(&mut self, label: impl Into<String>, before: Document) {
        self.undo.push(Snapshot {
            label: label.into(),
            document: before,
            id: self.current_id,
        });
        if self.undo.len() > MAX_UNDO_STEPS {
            self.undo.remove(0);
        }
        self.redo.clear();
        self.current_id = self.next_id;
        self.next_id += 1;
    }

    /// Steps back: swaps `current` with the state before the last edit.
    pub fn undo(&mut self, current: &mut Document) -> Option<String> {
        Self::step(
            &mut self.undo,
            &mut self.redo,
            &mut self.current_id,
            current,
        )
    }

    pub fn redo(&mut self, current: &mut Document) -> Option<String> {
        Self::step(
            &mut self.redo,
            &mut self.undo,
            &mut self.current_id,
            current,
        )
    }

    /// Drops the last edit for good (it turned out invalid): back to the state before it, with
    /// nothing to redo.
    pub fn revert(&mut self, current: &mut Document) -> Option<String> {
        let label = self.undo(current);
        self.redo.pop();
        label
    }

    fn step(
        from: &mut Vec<Snapshot>,
        to: &mut Vec<Snapshot>,
        current_id: &mut StateId,
        current: &mut Document,
    ) -> Option<String> {
        let snapshot = from.pop()?;
        let label = snapshot.label.clone();
        to.push(Snapshot {
            label: snapshot.label,
            document: std::mem::replace(current, snapshot.document),
            id: *current_id,
        });
        *current_id = snapshot.id;
        Some(label)
    }

    pub fn undo_label(&self) -> Option<&str> {
        self.undo.last().map(|s| s.label.as_str())
    }

    pub fn redo_label(&self) -> Option<&str> {
        self.redo.last().map(|s| s.label.as_str())
    }

    pub fn current_id(&self) -> StateId {
        self.current_id
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::model::document::MeshOrigin;
    use cagefree_core::{ControlPoint, Mesh};
    use glam::DVec3;
    use std::sync::Arc;

    fn document(x: f64) -> Document {
        let mut document = Document::with_surrounding_points(
            Arc::new(Mesh {
                positions: vec![DVec3::ZERO, DVec3::X, DVec3::Y],
                triangles: vec![[0, 1, 2]],
            }),
            MeshOrigin::Unsaved { name: "t".into() },
        );
        document
            .control_points
            .push(ControlPoint::at_rest(DVec3::splat(x)));
        document
    }

    #[test]
    fn undo_and_redo_swap_exact_states_and_ids() {
        let mut history = History::default();
        let mut current = document(0.1);
        let first_id = history.current_id();
        history.record("move", current.clone());
        current = document(0.2);
        let second_id = history.current_id();
        assert_ne!(first_id, second_id);
        assert_eq!(history.undo(&mut current).as_deref(), Some("move"));
        assert_eq!(current, document(0.1));
        assert_eq!(history.current_id(), first_id);
        assert_eq!(history.redo(&mut current).as_deref(), Some("move"));
        assert_eq!(current, document(0.2));
        assert_eq!(history.current_id(), second_id);
        assert_eq!(history.redo(&mut current), None);
    }

    #[test]
    fn a_new_edit_clears_redo_and_revert_forgets_the_edit() {
        let mut history = History::default();
        let mut current = document(0.1);
        history.record("a", current.clone());
        current = document(0.2);
        history.undo(&mut current);
        history.record("b", current.clone());
        current = document(0.3);
        assert_eq!(history.redo_label(), None);
        assert_eq!(history.revert(&mut current).as_deref(), Some("b"));
        assert_eq!(current, document(0.1));
        assert_eq!(history.redo_label(), None);
        assert_eq!(history.undo_label(), None);
    }
}
