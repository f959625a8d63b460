//! The edits of the control points (insert, delete, reorder, drag, reset, modes): each builds
//! the next document from the current one and commits it as one undo step, or refuses it with
//! an error that keeps the current one.

use cagefree_core::ControlPoint;
use cagefree_core::{CoordinateMode, DeformationError, HandleMode};
use glam::{DQuat, DVec3};

use super::{Editor, Gesture};
use crate::app::model::document::Document;
use crate::app::model::mirror::Partner;
use crate::app::model::selection::{Selection, describe_points};

impl Editor {
    /// The document with its current pose made the rest pose, ready for a structural edit.
    fn baked(&mut self) -> Option<Document> {
        self.end_gesture();
        let mut document = self.document.clone();
        if document.is_deformed() {
            if document.animation.is_some() {
                self.fail(
                    "this scene has an animation: adding or removing points while it is posed would change the shape of every key, so put all points back at rest first (A, then Alt+G)",
                );
                return None;
            }
            let Some(vertices) = self.solver.deformed_vertices(&self.document) else {
                self.fail("the coordinates are still being computed: try again in a moment");
                return None;
            };
            document.bake(vertices);
        }
        Some(document)
    }

    /// Checks that `document`'s points can carry a deformation before committing it, so a bad
    /// edit is refused at once instead of undone later.
    fn check_points(&mut self, document: &Document) -> bool {
        match document.validate_control_points() {
            Ok(()) => true,
            Err(error) => {
                self.fail(error.to_string());
                false
            }
        }
    }

    /// Appends a control point at `position` (on the current shape); it becomes the last in
    /// the partition order. If the mesh is deformed, the current shape becomes the rest shape.
    /// With the mirror on, its mirror image follows it (unless it lies on the plane), in the
    /// same undo step.
    pub fn insert_point(&mut self, position: DVec3) {
        let Some(mut next) = self.baked() else {
            return;
        };
        let mut positions = vec![position];
        if let Some(reflection) = self.tools.mirror.reflection()
            && !reflection.on_plane(position)
        {
            positions.push(reflection.reflect(position));
        }
        for &position in &positions {
            if let Err(error) = next.push_point(position) {
                self.fail(error.to_string());
                return;
            }
        }
        if self.check_points(&next) {
            let first = next.control_points.len() - positions.len();
            let label = match positions.len() {
                1 => format!("Insert point {first}"),
                _ => format!("Insert points {first} and its mirror {}", first + 1),
            };
            self.commit(label, next);
            self.selection = Selection::only(first);
        }
    }

    /// Deletes control point `index`; later points move down by one. Bakes like an insertion.
    pub fn delete_point(&mut self, index: usize) {
        if index >= self.document.control_points.len() {
            return;
        }
        let Some(mut next) = self.baked() else {
            return;
        };
        if let Err(error) = next.remove_point(index) {
            self.fail(DeformationError::from(error).to_string());
            return;
        }
        if self.check_points(&next) {
            self.commit(format!("Delete point {index}"), next);
            self.selection = Selection::default();
        }
    }

    /// Deletes every selected point in one undo step.
    pub fn delete_selected(&mut self) {
        let mut points = self.selection.points();
        if points.is_empty() {
            return;
        }
        let Some(mut next) = self.baked() else {
            return;
        };
        // From the last, so the indices still to delete stay put.
        points.reverse();
        for &index in &points {
            if let Err(error) = next.remove_point(index) {
                self.fail(error.to_string());
                return;
            }
        }
        if self.check_points(&next) {
            let label = format!("Delete {}", describe_points(&points));
            self.commit(label, next);
            self.selection = Selection::default();
        }
    }

    /// Moves control point `from` to position `to` of the insertion order (which rebuilds
    /// partition 1 in the new order). Bakes like an insertion.
    pub fn reorder_point(&mut self, from: usize, to: usize) {
        let count = self.document.control_points.len();
        if from >= count || to >= count || from == to {
            return;
        }
        let Some(mut next) = self.baked() else {
            return;
        };
        if let Err(error) = next.move_point(from, to) {
            self.fail(DeformationError::from(error).to_string());
            return;
        }
        self.commit(format!("Move point {from} to place {to}"), next);
        self.selection = Selection::only(to);
    }

    /// Drags point `index` to `deformed` (with the mirror on, its partner by the mirrored
    /// move). Successive calls form one undo step, closed by [`Self::end_gesture`]; the shape
    /// follows at the next [`Self::poll`].
    pub fn set_deformed(&mut self, index: usize, deformed: DVec3) {
        let Some(current) = self.document.control_points.get(index).map(|p| p.deformed) else {
            return;
        };
        if self.gesture.is_none() {
            self.begin_gesture(format!("Move point {index}"));
        }
        let mut targets = vec![(index, deformed)];
        if let Some(reflection) = self.tools.mirror.reflection()
            && let Partner::Point(partner) =
                reflection.partners(&self.document.rest_points())[index]
        {
            let moved = reflection.reflect(deformed) - reflection.reflect(current);
            targets.push((
                partner,
                self.document.control_points[partner].deformed + moved,
            ));
        }
        self.set_targets(&targets);
    }

    /// Starts an edit spread over frames (a transform), one undo step until
    /// [`Self::end_gesture`], or undone without a trace by [`Self::cancel_gesture`].
    pub fn begin_gesture(&mut self, label: impl Into<String>) {
        self.end_gesture();
        self.gesture = Some(Gesture {
            label: label.into(),
            before: self.document.clone(),
        });
    }

    /// Moves points of the gesture under way to new targets (non-finite ones are skipped).
    pub fn set_targets(&mut self, targets: &[(usize, DVec3)]) {
        if self.gesture.is_none() {
            return;
        }
        for &(index, deformed) in targets {
            if let Some(point) = self.document.control_points.get_mut(index)
                && deformed.is_finite()
            {
                point.deformed = deformed;
            }
        }
    }

    /// Turns points of the gesture under way to new orientations (non-finite ones are
    /// skipped): the R tool turns them with their positions.
    pub fn set_rotations(&mut self, rotations: &[(usize, DQuat)]) {
        if self.gesture.is_none() {
            return;
        }
        for &(index, rotation) in rotations {
            if let Some(point) = self.document.control_points.get_mut(index)
                && rotation.is_finite()
            {
                point.rotation = rotation.normalize();
            }
        }
    }

    /// Drops the gesture under way: the document is exactly what it was before it.
    pub fn cancel_gesture(&mut self) {
        if let Some(gesture) = self.gesture.take() {
            self.document = gesture.before;
            self.poll();
        }
    }

    /// Closes a drag or numeric edit as one undo step (nothing if nothing changed).
    pub fn end_gesture(&mut self) {
        if let Some(gesture) = self.gesture.take()
            && gesture.before != self.document
        {
            self.history.record(gesture.label, gesture.before);
        }
    }

    pub fn is_in_gesture(&self) -> bool {
        self.gesture.is_some()
    }

    /// Puts point `index` back at its rest position.
    pub fn reset_point(&mut self, index: usize) {
        let mut next = self.document.clone();
        if let Some(point) = next.control_points.get_mut(index) {
            *point = ControlPoint::at_rest(point.rest);
            self.commit(format!("Reset point {index}"), next);
        }
    }

    /// Puts the selected points back at rest (Alt+G, as Blender clears a location).
    pub fn reset_selected(&mut self) {
        let points = self.selection.points();
        let mut next = self.document.clone();
        for &index in &points {
            if let Some(point) = next.control_points.get_mut(index) {
                *point = ControlPoint::at_rest(point.rest);
            }
        }
        let label = format!("Reset {}", describe_points(&points));
        self.commit(label, next);
    }

    /// Puts every point back at its rest position: the rest mesh again.
    pub fn reset_all(&mut self) {
        let mut next = self.document.clone();
        for point in &mut next.control_points {
            *point = ControlPoint::at_rest(point.rest);
        }
        self.commit("Reset all points".to_owned(), next);
    }

    pub fn set_mode(&mut self, mode: HandleMode) {
        let mut next = self.document.clone();
        next.handles = mode;
        self.commit(format!("Handles: {}", mode.name()), next);
    }

    /// Switches the coordinate mode (or the smooth mode's locality): one undo step; the engine
    /// is rebuilt in the background.
    pub fn set_coordinates(&mut self, coordinates: CoordinateMode) {
        if coordinates == self.document.coordinates {
            return;
        }
        let mut next = self.document.clone();
        next.coordinates = coordinates;
        let label = match coordinates.locality() {
            None => "Coordinates: paper".to_owned(),
            Some(locality) => format!("Coordinates: smooth, locality {}", locality.get()),
        };
        self.commit(label, next);
    }

    /// The one-click fix for vertices outside the hull: adds the 8 points around the (current)
    /// mesh's bounding box, which enclose every vertex.
    pub fn add_surrounding_points(&mut self) {
        let Some(mut next) = self.baked() else {
            return;
        };
        // Corners already there (the usual start) are not added twice.
        let surrounding = next.surrounding_points();
        let diagonal = surrounding[0].rest.distance(surrounding[7].rest);
        let missing: Vec<ControlPoint> = surrounding
            .into_iter()
            .filter(|corner| {
                next.control_points
                    .iter()
                    .all(|p| p.rest.distance(corner.rest) > 1e-6 * diagonal)
            })
            .collect();
        if missing.is_empty() {
            self.notify("The 8 surrounding points are already there");
            return;
        }
        let label = format!("Add {} surrounding points", missing.len());
        for corner in missing {
            if let Err(error) = next.push_point(corner.rest) {
                self.fail(error.to_string());
                return;
            }
        }
        if self.check_points(&next) {
            self.commit(label, next);
        }
    }
}
