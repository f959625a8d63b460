//! Seeded random scenes shared by the core's property tests.

use cagefree_core::partition::{NO_NEIGHBOR, Partition};
use glam::DVec3;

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
