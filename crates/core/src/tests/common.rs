//! Seeded random scenes shared by the core's property tests.

use crate::deformer::Deformer;
use crate::partition::{NO_NEIGHBOR, Partition};
use crate::predicates::{InTriangle, locate_in_triangle, orient3d};
use glam::DVec3;
use std::collections::HashMap;

/// Eight hull points around the unit cube, jittered into general position, then `interior`
/// points strictly inside.
pub fn random_points(rng: &mut fastrand::Rng, interior: usize) -> Vec<DVec3> {
    let mut points: Vec<DVec3> = (0..8)
        .map(|i| {
            let corner = DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64);
            (corner - 0.5) * 2.0 + jitter(rng, 0.1)
        })
        .collect();
    points.extend((0..interior).map(|_| jitter(rng, 0.7)));
    points
}

/// A point with coordinates uniform in `[-r, r]`.
pub fn jitter(rng: &mut fastrand::Rng, r: f64) -> DVec3 {
    DVec3::new(rng.f64(), rng.f64(), rng.f64()) * 2.0 * r - r
}

/// Mesh vertices: most inside the hull, a few on hull corners and outside it.
pub fn random_vertices(rng: &mut fastrand::Rng, points: &[DVec3], count: usize) -> Vec<DVec3> {
    let mut vertices: Vec<DVec3> = (0..count).map(|_| jitter(rng, 0.85)).collect();
    vertices.extend(points.iter().take(3));
    vertices.push(DVec3::new(3.0, 0.2, -0.1));
    vertices
}

/// The largest entry-wise difference between two equally long rows or matrices.
pub fn max_abs_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The face of `cell` opposite corner `k`, its vertex indices sorted.
pub fn cell_face(cell: [u32; 4], k: usize) -> [u32; 3] {
    let mut face = [cell[(k + 1) % 4], cell[(k + 2) % 4], cell[(k + 3) % 4]];
    face.sort_unstable();
    face
}

/// Checks every neighbor link of partition 1 against a search over all cells: across each cell
/// face lies the one other cell with that face, or nothing on the hull boundary.
pub fn assert_neighbors_match_shared_faces(partition: &Partition) {
    for (id, cell) in partition.cells() {
        for k in 0..4 {
            let twin = partition
                .cells()
                .find(|&(other, c)| {
                    other != id && (0..4).any(|j| cell_face(c, j) == cell_face(cell, k))
                })
                .map_or(NO_NEIGHBOR, |(other, _)| other);
            assert_eq!(
                partition.neighbors(id)[k],
                twin,
                "cell {id} {cell:?}, face opposite corner {k}"
            );
        }
    }
}

/// How many cells of partition 1 share each triangle (vertex indices sorted).
pub fn face_counts(partition: &Partition) -> HashMap<[u32; 3], usize> {
    let mut faces = HashMap::new();
    for (_, cell) in partition.cells() {
        for k in 0..4 {
            *faces.entry(cell_face(cell, k)).or_default() += 1;
        }
    }
    faces
}

/// Partition 1 of `deformer` is a conforming tiling of its hull, checked by `validate` and again
/// by brute force: every interior face shared by exactly two cells, the boundary faces exactly
/// the hull triangles, every cell positively oriented, neighbour links matching shared faces,
/// and no control point inside another cell's face (decided exactly).
pub fn assert_conforming(deformer: &Deformer, context: &str) {
    let points = deformer.normalized_points();
    let partition = deformer.partition();
    deformer
        .hull()
        .validate(deformer.points())
        .unwrap_or_else(|e| panic!("{context}: {e}"));
    partition
        .validate(points, deformer.hull())
        .unwrap_or_else(|e| panic!("{context}: {e}"));
    if partition.is_hull() {
        return;
    }
    assert_neighbors_match_shared_faces(partition);
    let faces = face_counts(partition);
    let mut hull_faces: Vec<[u32; 3]> = deformer
        .hull_triangles()
        .iter()
        .map(|t| {
            let mut t = *t;
            t.sort_unstable();
            t
        })
        .collect();
    hull_faces.sort_unstable();
    let mut boundary: Vec<[u32; 3]> = faces
        .iter()
        .filter(|(_, n)| **n == 1)
        .map(|(f, _)| *f)
        .collect();
    boundary.sort_unstable();
    assert_eq!(boundary, hull_faces, "{context}: boundary is not the hull");
    assert!(
        faces.values().all(|&n| n <= 2),
        "{context}: a face is shared by more than two cells"
    );
    for (id, cell) in partition.cells() {
        let [a, b, c, d] = cell.map(|i| points[i as usize]);
        assert!(
            orient3d(a, b, c, d) > 0.0,
            "{context}: cell {id} is not positive"
        );
    }
    for face in faces.keys() {
        let corners = face.map(|i| points[i as usize]);
        for (v, &p) in points.iter().enumerate() {
            if face.contains(&(v as u32)) {
                continue;
            }
            let coplanar = orient3d(corners[0], corners[1], corners[2], p) == 0.0;
            assert!(
                !coplanar || locate_in_triangle(corners, p) == InTriangle::Outside,
                "{context}: point {v} lies on face {face:?} without being its corner"
            );
        }
    }
}
