//! G, R and S as in Blender: a modal transform of the selection. The mouse drives it; X/Y/Z
//! hold it to an axis and Shift+X/Y/Z to a plane (the same key again frees it); typed numbers
//! set the amount (`R Z 90 Enter`); G/R/S switch the kind; Enter or a left click confirm, Esc
//! or a right click put everything back exactly. Every frame goes through the engine's drag of
//! the moving points, and the whole transform is one undo step.

use glam::{DQuat, DVec3, Vec2};

use super::editor::Editor;
use super::mirror::{Partner, Reflection};
use super::point_transform::{
    Constraint, PointTransform, TransformKind, View, mouse_transform, typed_transform,
};
use super::pose_tools::Pivot;
use super::selection::describe_points;

/// How a modal transform ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    Confirm,
    Cancel,
}

/// The keys a transform under way reads; the UI turns its key events into these.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModalKey {
    Enter,
    Escape,
    X,
    Y,
    Z,
    G,
    R,
    S,
    Minus,
    Period,
    Comma,
    Backspace,
    /// 0 to 9.
    Digit(u8),
}

#[derive(Clone, Debug)]
pub struct TransformModal {
    pub kind: TransformKind,
    pub constraint: Constraint,
    /// The number typed so far; empty: the mouse sets the amount.
    typed: String,
    /// The selected points, moved by the transform.
    moved: Vec<usize>,
    /// Mirror partners of moved points outside the selection, moved by its mirror image.
    mirrored: Vec<usize>,
    reflection: Option<Reflection>,
    /// Every point's deformed position and orientation when the transform started.
    start_positions: Vec<DVec3>,
    start_rotations: Vec<DQuat>,
    pub pivot: DVec3,
    /// The pointer when it started, in view points.
    start_pointer: Vec2,
    /// A gizmo drag: ends when the button is let go instead of on a click.
    pub ends_on_release: bool,
}

impl TransformModal {
    /// A transform of the editor's selection about its pivot, the mouse starting at
    /// `pointer` (view points). `None` with nothing selected.
    pub fn start(editor: &mut Editor, kind: TransformKind, pointer: Vec2) -> Option<Self> {
        let moved = editor.selected().points();
        if moved.is_empty() {
            editor.notify("Select control points first: click one, Shift+click more, B or A");
            return None;
        }
        let start_positions = editor.document().deformed_points();
        let start_rotations = editor
            .document()
            .control_points
            .iter()
            .map(|p| p.rotation)
            .collect();
        let pivot = transform_pivot(editor)?;
        let reflection = editor.tools().mirror.reflection();
        let mirrored = reflection.map_or_else(Vec::new, |reflection| {
            let partners = reflection.partners(&editor.document().rest_points());
            let mut mirrored: Vec<usize> = moved
                .iter()
                .filter_map(|&i| match partners[i] {
                    Partner::Point(j) if !moved.contains(&j) => Some(j),
                    _ => None,
                })
                .collect();
            mirrored.sort_unstable();
            mirrored.dedup();
            mirrored
        });
        let mut moving: Vec<usize> = moved.iter().chain(&mirrored).copied().collect();
        moving.sort_unstable();
        editor.begin_gesture(format!("{} {}", kind.name(), describe_points(&moved)));
        editor.prepare_drag(&moving);
        Some(Self {
            kind,
            constraint: Constraint::Free,
            typed: String::new(),
            moved,
            mirrored,
            reflection,
            start_positions,
            start_rotations,
            pivot,
            start_pointer: pointer,
            ends_on_release: false,
        })
    }

    /// A key pressed during the transform, with Shift held or not.
    pub fn key(&mut self, key: ModalKey, shift: bool) -> Option<End> {
        match key {
            ModalKey::Enter => return Some(End::Confirm),
            ModalKey::Escape => return Some(End::Cancel),
            ModalKey::X | ModalKey::Y | ModalKey::Z => {
                let axis = match key {
                    ModalKey::X => 0,
                    ModalKey::Y => 1,
                    _ => 2,
                };
                self.constraint = self.constraint.toggled(axis, shift);
            }
            ModalKey::G => self.switch(TransformKind::Grab),
            ModalKey::R => self.switch(TransformKind::Rotate),
            ModalKey::S => self.switch(TransformKind::Scale),
            ModalKey::Minus => {
                if let Some(rest) = self.typed.strip_prefix('-') {
                    self.typed = rest.to_owned();
                } else {
                    self.typed.insert(0, '-');
                }
            }
            ModalKey::Period | ModalKey::Comma => {
                if !self.typed.contains('.') {
                    self.typed.push('.');
                }
            }
            ModalKey::Backspace => {
                self.typed.pop();
            }
            ModalKey::Digit(digit) => {
                if let Some(value) = char::from_digit(u32::from(digit), 10) {
                    self.typed.push(value);
                }
            }
        }
        None
    }

    fn switch(&mut self, kind: TransformKind) {
        self.kind = kind;
        self.typed.clear();
    }

    /// The pointer when the transform started, in view points.
    pub fn start_pointer(&self) -> Vec2 {
        self.start_pointer
    }

    fn typed_amount(&self) -> Option<f64> {
        self.typed.parse::<f64>().ok().filter(|v| v.is_finite())
    }

    /// The transform for the pointer at `pointer` (or the typed number, which wins).
    pub fn transform(&self, view: &View, pointer: Vec2) -> PointTransform {
        match self.typed_amount() {
            Some(amount) => {
                typed_transform(self.kind, self.constraint, amount, view.toward_viewer())
            }
            None => mouse_transform(
                self.kind,
                self.constraint,
                self.pivot,
                view,
                self.start_pointer,
                pointer,
            ),
        }
    }

    /// The new position of every point the transform moves: the selection by `transform`, the
    /// mirror partners by its mirror image.
    pub fn targets(&self, transform: &PointTransform) -> Vec<(usize, DVec3)> {
        let moved = self
            .moved
            .iter()
            .map(|&i| (i, transform.apply(self.pivot, self.start_positions[i])));
        let mirrored = self.reflection.iter().flat_map(|reflection| {
            self.mirrored.iter().map(|&j| {
                let image = reflection.reflect(self.start_positions[j]);
                let pivot = self.pivot;
                (j, reflection.reflect(transform.apply(pivot, image)))
            })
        });
        moved.chain(mirrored).collect()
    }

    /// The new orientation of every point the transform moves: the selection turned by the
    /// transform's turn, the mirror partners by its mirror image (as Blender rotates bones).
    pub fn rotations(&self, transform: &PointTransform) -> Vec<(usize, DQuat)> {
        let moved = self
            .moved
            .iter()
            .map(|&i| (i, (transform.turn * self.start_rotations[i]).normalize()));
        let mirrored = self.reflection.iter().flat_map(|reflection| {
            let turn = reflection.reflect_rotation(transform.turn);
            self.mirrored
                .iter()
                .map(move |&j| (j, (turn * self.start_rotations[j]).normalize()))
        });
        moved.chain(mirrored).collect()
    }

    /// What the header over the view says, e.g. "Rotate along Z: 90".
    pub fn header(&self) -> String {
        let amount = if self.typed.is_empty() {
            "move the mouse or type a number".to_owned()
        } else {
            self.typed.clone()
        };
        format!(
            "{}{}: {amount}\nX/Y/Z: axis, Shift+X/Y/Z: plane, Enter or click: confirm, Esc or right click: cancel",
            self.kind.name(),
            self.constraint.describe(self.kind)
        )
    }
}

/// What the selection turns and scales about now (`None` with nothing selected).
pub fn transform_pivot(editor: &Editor) -> Option<DVec3> {
    let selected = editor.selected();
    if selected.is_empty() {
        return None;
    }
    match editor.tools().pivot {
        Pivot::MedianPoint => selected.median(&editor.document().deformed_points()),
        Pivot::Cursor => Some(editor.tools().cursor),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::OrbitCamera;

    #[test]
    fn typed_keys_hold_an_axis_and_set_the_amount_without_a_window() {
        let mut editor = Editor::with_default_scene(None, true).unwrap();
        editor.select(Some(0));
        let mut modal =
            TransformModal::start(&mut editor, TransformKind::Grab, Vec2::ZERO).unwrap();
        for key in [
            ModalKey::Z,
            ModalKey::Minus,
            ModalKey::Digit(2),
            ModalKey::Comma,
            ModalKey::Digit(5),
        ] {
            assert_eq!(modal.key(key, false), None);
        }
        assert_eq!(modal.constraint, Constraint::Axis(2));
        assert!(
            modal.header().starts_with("Move along Z: -2.5\n"),
            "{}",
            modal.header()
        );
        let view = View {
            camera: OrbitCamera::default(),
            size_pt: Vec2::new(800.0, 600.0),
        };
        let start = editor.document().control_points[0].deformed;
        let targets = modal.targets(&modal.transform(&view, Vec2::new(300.0, 100.0)));
        assert_eq!(targets, [(0, start + DVec3::new(0.0, 0.0, -2.5))]);
        assert_eq!(modal.key(ModalKey::Z, true), None);
        assert_eq!(modal.constraint, Constraint::Plane(2));
        assert_eq!(modal.key(ModalKey::Escape, false), Some(End::Cancel));
    }

    #[test]
    fn a_rotation_turns_the_points_and_their_mirror_partners_the_other_way() {
        let mut editor = Editor::with_default_scene(None, true).unwrap();
        editor.tools_mut().mirror.enabled = true;
        editor.tools_mut().mirror.axis = 0;
        editor.poll();
        editor.select(Some(0));
        let mut modal =
            TransformModal::start(&mut editor, TransformKind::Rotate, Vec2::ZERO).unwrap();
        for key in [ModalKey::Z, ModalKey::Digit(9), ModalKey::Digit(0)] {
            assert_eq!(modal.key(key, false), None);
        }
        let view = View {
            camera: OrbitCamera::default(),
            size_pt: Vec2::new(800.0, 600.0),
        };
        let rotations = modal.rotations(&modal.transform(&view, Vec2::ZERO));
        let quarter = DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2);
        assert_eq!(
            rotations.len(),
            2,
            "point 0 and its partner across x: {rotations:?}"
        );
        assert_eq!(rotations[0].0, 0);
        assert!(rotations[0].1.angle_between(quarter) < 1e-12);
        assert!(rotations[1].1.angle_between(quarter.inverse()) < 1e-12);
        editor.set_rotations(&rotations);
        assert!(
            editor.document().control_points[0]
                .rotation
                .angle_between(quarter)
                < 1e-12
        );
        editor.cancel_gesture();
        assert_eq!(
            editor.document().control_points[0].rotation,
            DQuat::IDENTITY
        );
    }
}
