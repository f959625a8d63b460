//! What the user edits: a rest mesh, control points in insertion order, the handle mode, the
//! coordinate mode, and the keyframes of a scene's animation. Plain data, cloned whole into the undo history (the
//! mesh is shared, so a snapshot costs only the control points and keys).

use std::path::PathBuf;
use std::sync::Arc;

use cagefree_core::animation::Animation;
use cagefree_core::control_point_layouts::surrounding_points;
use cagefree_core::io::scene::ControlPoint;
use cagefree_core::point_insertion::PointInsertion;
use cagefree_core::{CageError, ContractError, CoordinateMode, HandleMode, Mesh};
use glam::DVec3;

/// Where the rest mesh came from, which decides how a saved scene refers to it.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshOrigin {
    /// Exactly the mesh in this file.
    File(PathBuf),
    /// Built into the program (the default teapot), or a file's mesh after a bake: a scene saved
    /// from it writes the rest mesh next to itself.
    Unsaved { name: String },
}

impl MeshOrigin {
    pub fn name(&self) -> String {
        match self {
            Self::File(path) => path.file_name().map_or_else(
                || path.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            ),
            Self::Unsaved { name } => name.clone(),
        }
    }
}

#[derive(Clone, Debug)]
pub struct Document {
    /// The rest shape eq. 2 deforms.
    pub mesh: Arc<Mesh>,
    pub mesh_origin: MeshOrigin,
    /// In insertion order, which is the order partition 1 is built in.
    pub points: Vec<ControlPoint>,
    pub mode: HandleMode,
    /// The coordinates the engine computes (the scene's `"coordinates"` and `"locality"`).
    pub coordinates: CoordinateMode,
    /// Keys of the points' targets, one target per point: the point edits below keep them so.
    pub animation: Option<Animation>,
}

/// Equal documents have equal meshes; the same shared mesh is recognised without comparing
/// half a million vertices (edits compare documents to skip empty undo steps).
impl PartialEq for Document {
    fn eq(&self, other: &Self) -> bool {
        (Arc::ptr_eq(&self.mesh, &other.mesh) || self.mesh == other.mesh)
            && self.mesh_origin == other.mesh_origin
            && self.points == other.points
            && self.mode == other.mode
            && self.coordinates == other.coordinates
            && self.animation == other.animation
    }
}

impl Document {
    /// `mesh` with the 8 points around its bounding box, so it can be deformed at once.
    pub fn with_surrounding_points(mesh: Arc<Mesh>, mesh_origin: MeshOrigin) -> Self {
        let points = surrounding(&mesh);
        Self {
            mesh,
            mesh_origin,
            points,
            mode: HandleMode::default(),
            coordinates: CoordinateMode::default(),
            animation: None,
        }
    }

    pub fn rest_points(&self) -> Vec<DVec3> {
        self.points.iter().map(|p| p.rest).collect()
    }

    pub fn deformed_points(&self) -> Vec<DVec3> {
        self.points.iter().map(|p| p.deformed).collect()
    }

    /// Whether any point has been dragged away from its rest position.
    pub fn is_deformed(&self) -> bool {
        self.points.iter().any(|p| p.rest != p.deformed)
    }

    /// Makes the current pose the rest pose: the mesh becomes `deformed_vertices` (eq. 2 of the
    /// current pose) and every point rests where it was dragged. Structural edits (insert,
    /// delete, reorder) bake first, so they never make the shape jump: with rest and deformed
    /// points equal, eq. 2 reproduces the rest mesh (linear precision) whatever the partition.
    pub fn bake(&mut self, deformed_vertices: Vec<DVec3>) {
        if !self.is_deformed() {
            return;
        }
        self.mesh = Arc::new(Mesh {
            positions: deformed_vertices,
            triangles: self.mesh.triangles.clone(),
        });
        self.mesh_origin = MeshOrigin::Unsaved {
            name: format!(
                "{} (posed)",
                self.mesh_origin.name().trim_end_matches(" (posed)")
            ),
        };
        for point in &mut self.points {
            point.rest = point.deformed;
        }
    }

    /// Appends a point at `rest`, at rest, and to every key where [`PointInsertion`] puts it,
    /// which keeps each key's shape. Called on a document at rest (an animated document is
    /// never baked, since a bake would change every key's shape).
    pub fn push_point(&mut self, rest: DVec3) -> Result<(), CageError> {
        if self.animation.is_some() {
            let insertion = PointInsertion::new(&self.rest_points(), self.mode, rest)?;
            if let Some(animation) = &mut self.animation {
                animation.insert_point(&insertion)?;
            }
        }
        self.points.push(ControlPoint::at_rest(rest));
        Ok(())
    }

    /// Deletes point `index` from the points and from every key; later points move down by one.
    pub fn remove_point(&mut self, index: usize) -> Result<(), ContractError> {
        self.check_point(index)?;
        if let Some(animation) = &mut self.animation {
            animation.remove_point(index)?;
        }
        self.points.remove(index);
        Ok(())
    }

    /// Moves point `from` to place `to` of the insertion order, in the points and every key.
    pub fn move_point(&mut self, from: usize, to: usize) -> Result<(), ContractError> {
        self.check_point(from)?;
        self.check_point(to)?;
        if let Some(animation) = &mut self.animation {
            animation.move_point(from, to)?;
        }
        let point = self.points.remove(from);
        self.points.insert(to, point);
        Ok(())
    }

    fn check_point(&self, index: usize) -> Result<(), ContractError> {
        ContractError::check_point(index, self.points.len())
    }

    /// The 8 points around the rest mesh's bounding box, which bring every vertex inside the hull.
    pub fn surrounding_points(&self) -> Vec<ControlPoint> {
        surrounding(&self.mesh)
    }
}

fn surrounding(mesh: &Mesh) -> Vec<ControlPoint> {
    let (lo, hi) = mesh.bounds().unwrap_or((DVec3::ZERO, DVec3::ONE));
    surrounding_points(lo, hi)
        .into_iter()
        .map(ControlPoint::at_rest)
        .collect()
}
