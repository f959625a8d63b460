//! Shapes of a posed mesh handed out whole, in file order: what an animation export writes.

use glam::Vec3;

/// Positions and unit normals of every mesh vertex, in `f32` as the editor draws them (and as
/// glTF stores them).
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
}

/// The mesh's shape at one key: one morph target of an export.
#[derive(Clone, Debug, PartialEq)]
pub struct KeyShape {
    pub time_s: f64,
    pub shape: Shape,
}

/// A keyed animation as shapes: the rest shape and each key's, on the rest mesh's triangles.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimationShapes {
    pub rest: Shape,
    pub keys: Vec<KeyShape>,
}
