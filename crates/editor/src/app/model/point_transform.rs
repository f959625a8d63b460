//! The transforms of a selection of control points (grab, rotate, scale about a pivot, maybe
//! held to an axis or a plane) and how the mouse or a typed number sets their amount, with
//! Blender's conventions.

use glam::{DMat3, DQuat, DVec3, Vec2, Vec3};

use super::mirror::AXIS_NAMES;
use super::picking::ray_through;
use crate::render::OrbitCamera;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransformKind {
    Grab,
    Rotate,
    Scale,
}

impl TransformKind {
    pub fn name(self) -> &'static str {
        match self {
            Self::Grab => "Move",
            Self::Rotate => "Rotate",
            Self::Scale => "Scale",
        }
    }
}

/// What a transform is held to (global axes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Constraint {
    Free,
    /// Along (grab, scale) or about (rotate) one axis.
    Axis(usize),
    /// In the plane that excludes the axis (Shift+axis); a rotation in it turns about that axis.
    Plane(usize),
}

impl Constraint {
    /// What pressing axis `axis` (with Shift: its plane) makes of this constraint: the same key
    /// again clears it, as Blender's second press (there are no local axes for points to go to).
    pub fn toggled(self, axis: usize, plane: bool) -> Self {
        let pressed = if plane {
            Self::Plane(axis)
        } else {
            Self::Axis(axis)
        };
        if pressed == self { Self::Free } else { pressed }
    }

    /// " along X", " in the YZ plane", or for a rotation " about X".
    pub fn describe(self, kind: TransformKind) -> String {
        match (self, kind) {
            (Self::Free, _) => String::new(),
            (Self::Axis(axis) | Self::Plane(axis), TransformKind::Rotate) => {
                format!(" about {}", AXIS_NAMES[axis])
            }
            (Self::Axis(axis), _) => format!(" along {}", AXIS_NAMES[axis]),
            (Self::Plane(axis), _) => {
                let others: Vec<&str> = (0..3)
                    .filter(|&a| a != axis)
                    .map(|a| AXIS_NAMES[a])
                    .collect();
                format!(" in the {} plane", others.concat())
            }
        }
    }
}

/// `p' = pivot + linear (p - pivot) + translation`; a point's orientation turns by `turn`
/// (the rotation of a rotate, the identity for a grab or a scale, which leave it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointTransform {
    pub linear: DMat3,
    pub translation: DVec3,
    pub turn: DQuat,
}

impl PointTransform {
    pub const IDENTITY: Self = Self {
        linear: DMat3::IDENTITY,
        translation: DVec3::ZERO,
        turn: DQuat::IDENTITY,
    };

    /// A pure translation adds to `p` itself, so `G X 0.25` moves by exactly 0.25.
    pub fn apply(&self, pivot: DVec3, p: DVec3) -> DVec3 {
        if self.linear == DMat3::IDENTITY {
            p + self.translation
        } else {
            pivot + self.linear * (p - pivot) + self.translation
        }
    }

    fn translation(translation: DVec3) -> Self {
        Self {
            translation,
            ..Self::IDENTITY
        }
    }

    /// A right-handed rotation by `degrees` about `axis` (a unit vector). Multiples of 90° are
    /// exact, so `R Z 90` puts points exactly where a user expects them.
    fn rotation(axis: DVec3, degrees: f64) -> Self {
        let quarter_turns = degrees / 90.0;
        let (sin, cos) = if quarter_turns == quarter_turns.round() {
            match quarter_turns.rem_euclid(4.0) as u8 {
                0 => (0.0, 1.0),
                1 => (1.0, 0.0),
                2 => (0.0, -1.0),
                _ => (-1.0, 0.0),
            }
        } else {
            degrees.to_radians().sin_cos()
        };
        // Rodrigues: cos I + sin [axis]x + (1 - cos) axis axis^T.
        let cross = DMat3::from_cols(
            DVec3::new(0.0, axis.z, -axis.y),
            DVec3::new(-axis.z, 0.0, axis.x),
            DVec3::new(axis.y, -axis.x, 0.0),
        );
        let outer = DMat3::from_cols(axis * axis.x, axis * axis.y, axis * axis.z);
        let linear = DMat3::IDENTITY * cos + cross * sin + outer * (1.0 - cos);
        Self {
            linear,
            translation: DVec3::ZERO,
            turn: DQuat::from_mat3(&linear).normalize(),
        }
    }

    fn scale(factors: DVec3) -> Self {
        Self {
            linear: DMat3::from_diagonal(factors),
            ..Self::IDENTITY
        }
    }
}

fn unit(axis: usize) -> DVec3 {
    DVec3::AXES[axis]
}

/// A transform of `kind` held by `constraint`, by a typed `amount`: a distance (grab: along
/// the axis; free or in a plane, along the first axis it allows, as Blender's first field),
/// degrees (rotate: about the axis, or the view axis `toward_viewer` when free), or a factor
/// (scale: along the axis, in the plane, or uniform).
pub fn typed_transform(
    kind: TransformKind,
    constraint: Constraint,
    amount: f64,
    toward_viewer: DVec3,
) -> PointTransform {
    match (kind, constraint) {
        (TransformKind::Grab, Constraint::Free) => PointTransform::translation(unit(0) * amount),
        (TransformKind::Grab, Constraint::Axis(axis)) => {
            PointTransform::translation(unit(axis) * amount)
        }
        (TransformKind::Grab, Constraint::Plane(axis)) => {
            PointTransform::translation(unit(usize::from(axis == 0)) * amount)
        }
        (TransformKind::Rotate, Constraint::Free) => {
            PointTransform::rotation(toward_viewer.normalize_or(DVec3::Z), amount)
        }
        (TransformKind::Rotate, Constraint::Axis(axis) | Constraint::Plane(axis)) => {
            PointTransform::rotation(unit(axis), amount)
        }
        (TransformKind::Scale, constraint) => {
            PointTransform::scale(scale_factors(constraint, amount))
        }
    }
}

fn scale_factors(constraint: Constraint, factor: f64) -> DVec3 {
    match constraint {
        Constraint::Free => DVec3::splat(factor),
        Constraint::Axis(axis) => {
            let mut factors = DVec3::ONE;
            factors[axis] = factor;
            factors
        }
        Constraint::Plane(axis) => {
            let mut factors = DVec3::splat(factor);
            factors[axis] = 1.0;
            factors
        }
    }
}

/// The camera the mouse is read through: view coordinates in points, origin top left.
#[derive(Clone, Copy, Debug)]
pub struct View {
    pub camera: OrbitCamera,
    pub size_pt: Vec2,
}

impl View {
    fn pixel(&self, world: DVec3) -> Option<Vec2> {
        self.camera.pixel_from_world(world.as_vec3(), self.size_pt)
    }

    pub fn toward_viewer(&self) -> DVec3 {
        (self.camera.rotation() * Vec3::Z).as_dvec3()
    }

    /// Where the ray through `pointer` meets the plane through `point` with `normal`.
    fn plane_hit(&self, pointer: Vec2, point: DVec3, normal: DVec3) -> Option<DVec3> {
        ray_through(&self.camera, self.size_pt, pointer).plane_hit(point, normal)
    }
}

/// The transform the mouse sets, moved from `start` to `pointer` (view points) while
/// transforming about `pivot`: a grab follows the cursor on the view plane through the pivot
/// (or along the axis as it appears on screen, or in the plane), a rotation turns by the angle
/// the cursor swept around the pivot on screen, a scale by the ratio of its distances to it.
pub fn mouse_transform(
    kind: TransformKind,
    constraint: Constraint,
    pivot: DVec3,
    view: &View,
    start: Vec2,
    pointer: Vec2,
) -> PointTransform {
    let pivot_px = view.pixel(pivot);
    match kind {
        TransformKind::Grab => PointTransform::translation(
            grab_translation(constraint, pivot, view, start, pointer).unwrap_or(DVec3::ZERO),
        ),
        TransformKind::Rotate => {
            let Some(centre) = pivot_px else {
                return PointTransform::IDENTITY;
            };
            let (from, to) = (start - centre, pointer - centre);
            if from.length() < 1.0 || to.length() < 1.0 {
                return PointTransform::IDENTITY;
            }
            // On screen (y down) a positive perp_dot turns clockwise, which is a negative turn
            // about an axis pointing at the viewer.
            let screen_degrees = f64::from(from.perp_dot(to).atan2(from.dot(to)).to_degrees());
            let axis = match constraint {
                Constraint::Free => view.toward_viewer(),
                Constraint::Axis(axis) | Constraint::Plane(axis) => unit(axis),
            };
            let facing = if axis.dot(view.toward_viewer()) < 0.0 {
                -1.0
            } else {
                1.0
            };
            typed_transform(
                kind,
                constraint,
                -screen_degrees * facing,
                view.toward_viewer(),
            )
        }
        TransformKind::Scale => {
            let Some(centre) = pivot_px else {
                return PointTransform::IDENTITY;
            };
            let from = start.distance(centre);
            if from < 1.0 {
                return PointTransform::IDENTITY;
            }
            let factor = f64::from(pointer.distance(centre) / from);
            typed_transform(kind, constraint, factor, view.toward_viewer())
        }
    }
}

fn grab_translation(
    constraint: Constraint,
    pivot: DVec3,
    view: &View,
    start: Vec2,
    pointer: Vec2,
) -> Option<DVec3> {
    match constraint {
        Constraint::Free => {
            let normal = view.toward_viewer();
            Some(view.plane_hit(pointer, pivot, normal)? - view.plane_hit(start, pivot, normal)?)
        }
        Constraint::Plane(axis) => Some(
            view.plane_hit(pointer, pivot, unit(axis))?
                - view.plane_hit(start, pivot, unit(axis))?,
        ),
        Constraint::Axis(axis) => {
            // One unit of the axis as it appears on screen, measured over a span that keeps
            // the projection well conditioned at any zoom.
            let depth = (pivot - view.camera.eye().as_dvec3()).length().max(1e-12);
            let span = 0.1 * depth;
            let on_screen = view.pixel(pivot + unit(axis) * span)? - view.pixel(pivot)?;
            let length = on_screen.length();
            if length < 1e-3 {
                return None;
            }
            let along = f64::from((pointer - start).dot(on_screen / length) / length) * span;
            Some(unit(axis) * along)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typed_quarter_turns_and_factors_are_exact() {
        let p = DVec3::new(3.0, 1.0, -2.0);
        let pivot = DVec3::new(1.0, 1.0, 1.0);
        let about_z = typed_transform(TransformKind::Rotate, Constraint::Axis(2), 90.0, DVec3::Z);
        assert_eq!(about_z.apply(pivot, p), DVec3::new(1.0, 3.0, -2.0));
        let back = typed_transform(TransformKind::Rotate, Constraint::Axis(2), -270.0, DVec3::Z);
        assert_eq!(back.apply(pivot, p), DVec3::new(1.0, 3.0, -2.0));
        let about_x = typed_transform(TransformKind::Rotate, Constraint::Plane(0), 180.0, DVec3::Z);
        assert_eq!(about_x.apply(pivot, p), DVec3::new(3.0, 1.0, 4.0));
        let scale_y = typed_transform(TransformKind::Scale, Constraint::Axis(1), 2.0, DVec3::Z);
        assert_eq!(
            scale_y.apply(pivot, DVec3::new(2.0, 3.0, 4.0)),
            DVec3::new(2.0, 5.0, 4.0)
        );
        let grab = typed_transform(TransformKind::Grab, Constraint::Plane(0), 0.5, DVec3::Z);
        assert_eq!(grab.apply(pivot, p), DVec3::new(3.0, 1.5, -2.0));
        let general = typed_transform(TransformKind::Rotate, Constraint::Free, 30.0, DVec3::Z);
        let turned = general.apply(DVec3::ZERO, DVec3::X);
        assert!(turned.distance(DVec3::new(0.75_f64.sqrt(), 0.5, 0.0)) < 1e-15);
    }

    #[test]
    fn pressing_an_axis_again_clears_it() {
        let x = Constraint::Free.toggled(0, false);
        assert_eq!(x, Constraint::Axis(0));
        assert_eq!(x.toggled(0, false), Constraint::Free);
        assert_eq!(x.toggled(0, true), Constraint::Plane(0));
        assert_eq!(x.toggled(1, false), Constraint::Axis(1));
    }

    #[test]
    fn the_mouse_moves_turns_and_scales_as_it_appears_on_screen() {
        let view = View {
            camera: OrbitCamera {
                target: Vec3::ZERO,
                yaw_deg: 0.0,
                pitch_deg: 0.0,
                distance: 5.0,
                fov_y_deg: 40.0,
            },
            size_pt: Vec2::new(400.0, 300.0),
        };
        let centre = Vec2::new(200.0, 150.0);
        let start = centre + Vec2::new(50.0, 0.0);
        // Dragging right along X (which points right in this front view) moves +X.
        let grab = mouse_transform(
            TransformKind::Grab,
            Constraint::Axis(0),
            DVec3::ZERO,
            &view,
            start,
            start + Vec2::new(30.0, 40.0),
        );
        let free = mouse_transform(
            TransformKind::Grab,
            Constraint::Free,
            DVec3::ZERO,
            &view,
            start,
            start + Vec2::new(30.0, 0.0),
        );
        assert!(grab.translation.x > 0.0 && grab.translation.y == 0.0);
        assert!((grab.translation.x - free.translation.x).abs() < 1e-5);
        // A quarter turn anticlockwise on screen (to the top) is +90° about +Z, towards the eye.
        let rotate = mouse_transform(
            TransformKind::Rotate,
            Constraint::Free,
            DVec3::ZERO,
            &view,
            start,
            centre + Vec2::new(0.0, -50.0),
        );
        assert!(rotate.apply(DVec3::ZERO, DVec3::X).distance(DVec3::Y) < 1e-6);
        let scale = mouse_transform(
            TransformKind::Scale,
            Constraint::Free,
            DVec3::ZERO,
            &view,
            start,
            centre + Vec2::new(0.0, 100.0),
        );
        assert!((scale.linear.x_axis.x - 2.0).abs() < 1e-6);
    }
}
