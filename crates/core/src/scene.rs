//! [`Scene`]: what a user edits and saves, the one data model of cagefree. A rest mesh, its
//! control points in insertion order (each with the position it was dragged to), the handle
//! and coordinate modes, and the keyframes of an animation.
//!
//! Plain data: the editor clones it whole into its undo history (the mesh is shared, so a
//! snapshot costs only the points and keys), [`crate::io`] reads and writes it, and
//! [`crate::posing::PosedMesh::for_scene`] builds the engine that poses it.

pub use crate::animation::{Animation, AnimationError, PoseKey};
pub use crate::control_point_layouts::{benchmark_points, surrounding_points};
use crate::coordinates::CoordinateMode;
use crate::coordinates::HandleMode;
use crate::error::{ContractError, DeformationError};
use crate::hull::ConvexHull;
use crate::mesh::Mesh;
use crate::point_insertion::PointInsertion;
use glam::{DQuat, DVec3};
use std::sync::Arc;

/// One control point: where it was placed, where it has been dragged, and how it has been
/// turned (identity at rest). A point carries a rotation as a bone does: the R tool turns it
/// with the point's position, so that a rotated part can be carried rigidly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlPoint {
    pub rest: DVec3,
    pub deformed: DVec3,
    /// A unit quaternion, from the rest orientation to the posed one.
    pub rotation: DQuat,
}

impl ControlPoint {
    pub fn at_rest(rest: DVec3) -> Self {
        Self {
            rest,
            deformed: rest,
            rotation: DQuat::IDENTITY,
        }
    }

    /// Whether the point is where it was placed, unturned.
    pub fn is_at_rest(&self) -> bool {
        self.deformed == self.rest && self.rotation == DQuat::IDENTITY
    }
}

#[derive(Clone, Debug)]
pub struct Scene {
    /// The rest shape eq. 2 deforms, shared by every snapshot of the scene.
    pub mesh: Arc<Mesh>,
    /// In insertion order, which is the order partition 1 is built in.
    pub control_points: Vec<ControlPoint>,
    pub handles: HandleMode,
    /// The coordinates the engine computes (the file's `"coordinates"` and `"locality"`).
    pub coordinates: CoordinateMode,
    /// Keys of the points' targets, one target per point: the point edits below keep them so.
    pub animation: Option<Animation>,
}

/// Equal scenes have equal meshes; the same shared mesh is recognised without comparing half a
/// million vertices (the editor compares scenes to skip empty undo steps).
impl PartialEq for Scene {
    fn eq(&self, other: &Self) -> bool {
        (Arc::ptr_eq(&self.mesh, &other.mesh) || self.mesh == other.mesh)
            && self.control_points == other.control_points
            && self.handles == other.handles
            && self.coordinates == other.coordinates
            && self.animation == other.animation
    }
}

impl Scene {
    /// `mesh` with `points` at rest, paper handles and coordinates, no animation.
    pub fn new(mesh: Arc<Mesh>, points: &[DVec3]) -> Self {
        Self {
            mesh,
            control_points: points.iter().copied().map(ControlPoint::at_rest).collect(),
            handles: HandleMode::default(),
            coordinates: CoordinateMode::default(),
            animation: None,
        }
    }

    /// `mesh` with the 8 points around its bounding box, so that it can be deformed at once.
    pub fn with_surrounding_points(mesh: Arc<Mesh>) -> Self {
        let points = surrounding(&mesh);
        Self::new(mesh, &points)
    }

    /// The 8 points around the rest mesh's bounding box, which bring every vertex inside the
    /// hull.
    pub fn surrounding_points(&self) -> Vec<ControlPoint> {
        surrounding(&self.mesh)
            .into_iter()
            .map(ControlPoint::at_rest)
            .collect()
    }

    pub fn rest_points(&self) -> Vec<DVec3> {
        self.control_points.iter().map(|p| p.rest).collect()
    }

    /// Whether the control points rest at `points` (in order), compared without a copy.
    pub fn has_rest_points(&self, points: &[DVec3]) -> bool {
        self.control_points
            .iter()
            .map(|p| p.rest)
            .eq(points.iter().copied())
    }

    pub fn deformed_points(&self) -> Vec<DVec3> {
        self.control_points.iter().map(|p| p.deformed).collect()
    }

    /// Whether any point has been dragged away from its rest position: whether eq. 2 changes
    /// the shape (it does not read orientations, so a turned point alone does not).
    pub fn is_deformed(&self) -> bool {
        self.control_points.iter().any(|p| p.rest != p.deformed)
    }

    /// Makes the current pose the rest pose: the mesh becomes `deformed_vertices` (eq. 2 of
    /// the current pose, in file order) and every point rests where it was dragged. With rest
    /// and deformed points equal, eq. 2 reproduces the rest mesh (linear precision) whatever
    /// the partition, so a structural edit after a bake does not make the shape jump.
    pub fn bake(&mut self, deformed_vertices: Vec<DVec3>) {
        if !self.is_deformed() {
            return;
        }
        self.mesh = Arc::new(Mesh {
            positions: deformed_vertices,
            triangles: self.mesh.triangles.clone(),
        });
        for point in &mut self.control_points {
            *point = ControlPoint::at_rest(point.deformed);
        }
    }

    /// Appends a point at `rest`, at rest, and to every key where the insertion rule puts it,
    /// which keeps each key's shape. Called on a scene at rest (an animated scene is never
    /// baked, since a bake would change every key's shape).
    pub fn push_point(&mut self, rest: DVec3) -> Result<(), DeformationError> {
        if self.animation.is_some() {
            let insertion = PointInsertion::new(&self.rest_points(), self.handles, rest)?;
            if let Some(animation) = &mut self.animation {
                animation.insert_point(&insertion)?;
            }
        }
        self.control_points.push(ControlPoint::at_rest(rest));
        Ok(())
    }

    /// Deletes point `index` from the points and from every key; later points move down by
    /// one.
    pub fn remove_point(&mut self, index: usize) -> Result<(), ContractError> {
        self.check_point(index)?;
        if let Some(animation) = &mut self.animation {
            animation.remove_point(index)?;
        }
        self.control_points.remove(index);
        Ok(())
    }

    /// Moves point `from` to place `to` of the insertion order, in the points and every key.
    pub fn move_point(&mut self, from: usize, to: usize) -> Result<(), ContractError> {
        self.check_point(from)?;
        self.check_point(to)?;
        if let Some(animation) = &mut self.animation {
            animation.move_point(from, to)?;
        }
        let point = self.control_points.remove(from);
        self.control_points.insert(to, point);
        Ok(())
    }

    /// Checks that the control points at rest can carry a deformation (enough of them, not in
    /// one plane, none coinciding or non-finite), without computing any coordinates: an edit
    /// is refused at once rather than undone once its engine fails.
    pub fn validate_control_points(&self) -> Result<(), DeformationError> {
        ConvexHull::new(&self.rest_points()).map(drop)
    }

    fn check_point(&self, index: usize) -> Result<(), ContractError> {
        ContractError::check_point(index, self.control_points.len())
    }
}

fn surrounding(mesh: &Mesh) -> Vec<DVec3> {
    let (lo, hi) = mesh.bounds().unwrap_or((DVec3::ZERO, DVec3::ONE));
    surrounding_points(lo, hi)
}
