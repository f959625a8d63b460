//! Checking partition 1 against its points and hull, as spade validates its triangulations.

use super::{NO_NEIGHBOR, Partition};
use crate::hull::ConvexHull;
use crate::predicates::orient3d;
use crate::validation_error::ValidationError;
use glam::DVec3;
use std::collections::HashSet;

/// How far apart [`Partition::validate`] lets the cells' volume and the hull's be, relative to
/// the hull's: the rounding of a few hundred cell volumes, each a sum of a few products.
const VOLUME_TOLERANCE_RELATIVE: f64 = 1e-9;

impl Partition {
    /// Checks the partition against `points` (normalized) and `hull`, as spade validates its
    /// triangulations: every cell positively oriented (exact predicate), neighbour links
    /// symmetric and through a shared face, every face without a neighbour a hull triangle
    /// (and every hull triangle such a face), every interior point a corner, and the cells'
    /// volumes summing to the hull's to rounding. Together these make the cells a conforming
    /// tiling of the hull: no overlap, no gap, no vertex inside another cell's face. Debug
    /// builds run it after every edit.
    pub fn validate(&self, points: &[DVec3], hull: &ConvexHull) -> Result<(), ValidationError> {
        if self.is_hull() {
            return Ok(());
        }
        let mut hull_faces: HashSet<u128> = hull
            .triangles
            .iter()
            .map(|t| Self::face_key([t[0], t[1], t[2], t[0]], 3))
            .collect();
        let hull_triangles = hull_faces.len();
        let mut boundary_faces = 0;
        let mut corners = vec![false; points.len()];
        for (id, cell) in self.cells() {
            if let Some(&point) = cell.iter().find(|&&v| v as usize >= points.len()) {
                return Err(ValidationError::NoSuchCorner { point });
            }
            for &v in &cell {
                corners[v as usize] = true;
            }
            let [a, b, c, d] = cell.map(|v| points[v as usize]);
            if orient3d(a, b, c, d) <= 0.0 {
                return Err(ValidationError::CellNotPositive { cell: id });
            }
            for (k, neighbor) in self.neighbors[id as usize].into_iter().enumerate() {
                let key = Self::face_key(cell, k);
                if neighbor == NO_NEIGHBOR {
                    if !hull_faces.remove(&key) {
                        return Err(ValidationError::FaceNotShared {
                            cell: id,
                            corner: k,
                        });
                    }
                    boundary_faces += 1;
                    continue;
                }
                let links_back = self.cell(neighbor).is_some_and(|other| {
                    (0..4).any(|j| {
                        self.neighbors[neighbor as usize][j] == id
                            && Self::face_key(other, j) == key
                    })
                });
                if !links_back {
                    return Err(ValidationError::NeighborNotSymmetric {
                        cell: id,
                        corner: k,
                    });
                }
            }
        }
        if boundary_faces != hull_triangles || !hull_faces.is_empty() {
            return Err(ValidationError::BoundaryIsNotTheHull {
                cell_faces: boundary_faces,
                hull_triangles,
            });
        }
        if let Some(point) = hull
            .interior_points()
            .into_iter()
            .find(|&i| !corners[i as usize])
        {
            return Err(ValidationError::InteriorPointMissing { point });
        }
        let (cells, hull_volume) = (self.volume(points), hull.normalized_volume(points));
        if (cells - hull_volume).abs() > VOLUME_TOLERANCE_RELATIVE * hull_volume {
            return Err(ValidationError::VolumeMismatch {
                cells,
                hull: hull_volume,
            });
        }
        Ok(())
    }

    /// Total volume of the cells (equals the hull volume for a conforming partition).
    pub fn volume(&self, points: &[DVec3]) -> f64 {
        self.cells()
            .map(|(_, c)| {
                let [a, b, c, d] = c.map(|v| points[v as usize]);
                orient3d(a, b, c, d) / 6.0
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A jittered box with interior points, and its partition 1 (the frame is the identity).
    fn scene(seed: u64, interior: usize) -> (Vec<DVec3>, ConvexHull, Partition) {
        let mut rng = fastrand::Rng::with_seed(seed);
        let mut random = |r: f64| DVec3::new(rng.f64(), rng.f64(), rng.f64()) * 2.0 * r - r;
        let mut points: Vec<DVec3> = (0..8)
            .map(|i| {
                let c = DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64);
                (c - 0.5) * 2.0 + random(0.1)
            })
            .collect();
        points.extend((0..interior).map(|_| random(0.6)));
        let hull = ConvexHull::new(&points).unwrap();
        let partition = Partition::build(&points, &hull, &hull.interior_points());
        (points, hull, partition)
    }

    #[test]
    fn validate_accepts_built_partitions_and_names_what_a_broken_one_breaks() {
        for seed in 0..20 {
            let (points, hull, partition) = scene(seed, 1 + seed as usize % 7);
            assert_eq!(partition.validate(&points, &hull), Ok(()), "seed {seed}");
        }
        let (points, hull, partition) = scene(1, 4);
        let id = partition.any_cell().unwrap_or_default();

        let mut inverted = partition.clone();
        if let Some(cell) = &mut inverted.cells[id as usize] {
            cell.swap(0, 1);
        }
        assert!(matches!(
            inverted.validate(&points, &hull),
            Err(ValidationError::CellNotPositive { cell }) if cell == id
        ));

        let inner = (0..4)
            .find(|&k| partition.neighbors[id as usize][k] != NO_NEIGHBOR)
            .unwrap_or_default();
        let mut one_way = partition.clone();
        let neighbor = one_way.neighbors[id as usize][inner];
        if let Some(back) = one_way.neighbors[neighbor as usize]
            .iter_mut()
            .find(|n| **n == id)
        {
            *back = NO_NEIGHBOR;
        }
        assert!(one_way.validate(&points, &hull).is_err());

        let mut cut = partition.clone();
        cut.neighbors[id as usize][inner] = NO_NEIGHBOR;
        assert!(matches!(
            cut.validate(&points, &hull),
            Err(ValidationError::FaceNotShared { cell, corner }) if cell == id && corner == inner
        ));

        // A cell removed leaves a hole: its faces have no twin across them.
        let mut holed = partition.clone();
        holed.cells[id as usize] = None;
        assert!(holed.validate(&points, &hull).is_err());

        // The partition of fewer interior points misses one.
        let mut fewer = hull.interior_points();
        let last = fewer.pop().unwrap_or_default();
        let partial = Partition::build(&points, &hull, &fewer);
        assert_eq!(
            partial.validate(&points, &hull),
            Err(ValidationError::InteriorPointMissing { point: last })
        );
    }
}
