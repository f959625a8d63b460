//! Standard control-point layouts: the 8 points a new mesh gets, and the seeded benchmark
//! layout that reproduces Table 1 of the paper (8 surrounding points, 6 interior).

use glam::DVec3;

/// Margin around the mesh's bounding box, as a fraction of its diagonal, so that every vertex
/// is strictly inside the hull.
pub const SURROUNDING_MARGIN: f64 = 0.05;

/// The 8 corners of the mesh's bounding box grown by [`SURROUNDING_MARGIN`], in binary order
/// (x fastest). A flat mesh still gets a box with volume.
pub fn surrounding_points(lo: DVec3, hi: DVec3) -> Vec<DVec3> {
    let margin = (lo.distance(hi) * SURROUNDING_MARGIN).max(1e-3);
    let (lo, hi) = (lo - margin, hi + margin);
    (0..8)
        .map(|i| {
            DVec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            )
        })
        .collect()
}

/// Interior points of the benchmark layout.
pub const BENCHMARK_INTERIOR: usize = 6;

/// The benchmark layout for a mesh with bounds `lo..hi`: the surrounding points, each moved by
/// up to 2% of the box so the hull is in general position, then [`BENCHMARK_INTERIOR`] points
/// in the middle 60% of the box. Seeded: the same bounds give the same layout every time.
pub fn benchmark_points(lo: DVec3, hi: DVec3, seed: u64) -> Vec<DVec3> {
    let mut rng = fastrand::Rng::with_seed(seed);
    let mut random = move || DVec3::new(rng.f64(), rng.f64(), rng.f64());
    let size = hi - lo;
    let mut points: Vec<DVec3> = surrounding_points(lo, hi)
        .into_iter()
        .map(|p| p + (random() - 0.5) * 0.04 * size)
        .collect();
    let centre = (lo + hi) * 0.5;
    points.extend((0..BENCHMARK_INTERIOR).map(|_| centre + (random() - 0.5) * 0.6 * size));
    points
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Deformer;

    #[test]
    fn benchmark_layout_has_the_table_1_structure() {
        let (lo, hi) = (DVec3::new(-1.0, 0.0, 2.0), DVec3::new(3.0, 1.0, 2.5));
        let points = benchmark_points(lo, hi, 1);
        assert_eq!(points, benchmark_points(lo, hi, 1));
        let deformer = Deformer::new(&[lo, hi, (lo + hi) * 0.5], &points).unwrap();
        assert_eq!(deformer.interior_count(), BENCHMARK_INTERIOR);
        assert_eq!(deformer.convex_count(), 28);
        assert_eq!(deformer.outside_count(), 0);
    }

    #[test]
    fn a_flat_mesh_gets_a_box_with_volume() {
        let points = surrounding_points(DVec3::ZERO, DVec3::new(1.0, 1.0, 0.0));
        assert!(Deformer::new(&[DVec3::new(0.5, 0.5, 0.0)], &points).is_ok());
    }
}
