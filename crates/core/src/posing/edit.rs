//! Edits of an engine's rest state, and what each changed.

use crate::deformer::Change;
use crate::mesh::Mesh;
use glam::DVec3;
use std::sync::Arc;

/// A change of the rest state: the control points at rest, or the rest mesh.
#[derive(Clone, Debug, PartialEq)]
pub enum Edit {
    /// Appends a control point (last in the partition order). Strictly inside the hull only
    /// the cells around it are split; elsewhere the hull changes and everything is rebuilt.
    Insert(DVec3),
    /// Deletes a control point; later points shift down by one.
    Delete(usize),
    /// Moves a control point's rest position (a numeric edit).
    MoveRest { point: usize, to: DVec3 },
    /// Any other set of rest points on the same mesh (a reordering, several changes at once).
    Points(Vec<DVec3>),
    /// A new rest mesh and rest points: a pose made the rest pose. With the engine's triangles
    /// the vertex order, the normals' patches and the picking tree are kept; a mesh with other
    /// triangles is built afresh.
    Bake { mesh: Arc<Mesh>, points: Vec<DVec3> },
}

impl Edit {
    /// The edit that turns the rest state `(mesh, points)` into `(to_mesh, to_points)`, the
    /// smallest that does; `None` when they are the same.
    pub fn between(
        (mesh, points): (&Arc<Mesh>, &[DVec3]),
        (to_mesh, to_points): (&Arc<Mesh>, &[DVec3]),
    ) -> Option<Self> {
        if !Arc::ptr_eq(mesh, to_mesh) {
            return Some(Self::Bake {
                mesh: Arc::clone(to_mesh),
                points: to_points.to_vec(),
            });
        }
        if points == to_points {
            return None;
        }
        if let Some((&last, kept)) = to_points.split_last()
            && kept == points
        {
            return Some(Self::Insert(last));
        }
        if let Some(point) = removed_index(points, to_points) {
            return Some(Self::Delete(point));
        }
        if points.len() == to_points.len() {
            let mut moved = (0..points.len()).filter(|&i| points[i] != to_points[i]);
            if let (Some(point), None) = (moved.next(), moved.next()) {
                return Some(Self::MoveRest {
                    point,
                    to: to_points[point],
                });
            }
        }
        Some(Self::Points(to_points.to_vec()))
    }
}

/// The index whose removal turns `before` into `after`, if that is all that changed.
fn removed_index(before: &[DVec3], after: &[DVec3]) -> Option<usize> {
    if before.len() != after.len() + 1 {
        return None;
    }
    let index = before
        .iter()
        .zip(after)
        .position(|(a, b)| a != b)
        .unwrap_or(after.len());
    (before[index + 1..] == after[index..]).then_some(index)
}

/// What an applied [`Edit`] changed, so callers redo (and re-upload) only that.
#[derive(Clone, Debug, PartialEq)]
pub struct Edited {
    /// The hull, the cells of partition 1, and the vertices whose coordinates changed (in the
    /// engine's vertex order, the frames').
    pub coordinates: Change,
    /// The rest positions of the mesh moved (a bake): every vertex is drawn elsewhere.
    pub rest_mesh: bool,
    /// The triangles changed (another mesh): the vertex order and the frames' sizes may too.
    pub triangles: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points(count: usize) -> Vec<DVec3> {
        (0..count).map(|i| DVec3::splat(i as f64)).collect()
    }

    #[test]
    fn removed_index_finds_the_one_missing_point() {
        let points = points(5);
        for index in 0..5 {
            let mut after = points.clone();
            after.remove(index);
            assert_eq!(removed_index(&points, &after), Some(index));
        }
        let mut moved = points.clone();
        moved.remove(1);
        moved[2] = DVec3::splat(9.0);
        assert_eq!(removed_index(&points, &moved), None);
        assert_eq!(removed_index(&points, &points), None);
    }

    #[test]
    fn between_finds_the_smallest_edit() {
        let mesh = Arc::new(Mesh::default());
        let same = |to: &[DVec3]| Edit::between((&mesh, &points(5)), (&mesh, to));
        assert_eq!(same(&points(5)), None);
        assert_eq!(same(&points(6)), Some(Edit::Insert(DVec3::splat(5.0))));
        let mut deleted = points(5);
        deleted.remove(2);
        assert_eq!(same(&deleted), Some(Edit::Delete(2)));
        let mut moved = points(5);
        moved[3] = DVec3::X;
        let to = DVec3::X;
        assert_eq!(same(&moved), Some(Edit::MoveRest { point: 3, to }));
        let mut swapped = points(5);
        swapped.swap(1, 2);
        assert_eq!(same(&swapped), Some(Edit::Points(swapped.clone())));
        assert_eq!(same(&points(3)), Some(Edit::Points(points(3))));
        let baked = Arc::new(Mesh::default());
        assert_eq!(
            Edit::between((&mesh, &points(5)), (&baked, &points(5))),
            Some(Edit::Bake {
                mesh: baked,
                points: points(5)
            })
        );
    }
}
