//! Standard control-point layouts: the 8 points a new mesh gets, and the seeded benchmark
//! layout that reproduces Table 1 of the paper (8 surrounding points, 6 interior).

use glam::DVec3;

/// Margin around the mesh's bounding box, as a fraction of its diagonal, so that every vertex
/// is strictly inside the hull.
pub const SURROUNDING_MARGIN: f64 = 0.05;

/// The 8 corners of the mesh's bounding box grown by 5% of its diagonal on every side, in binary order
/// (x fastest). A flat mesh still gets a box with volume; a mesh of one point, a box a
/// thousandth of its distance from the origin (or of a unit) across. Nothing depends on the
/// mesh's units.
pub fn surrounding_points(lo: DVec3, hi: DVec3) -> Vec<DVec3> {
    // The diagonal without squaring the extent, which overflows beyond 1e154.
    let extent = hi - lo;
    let largest = extent.max_element();
    let margin = if largest > 0.0 {
        largest * (extent / largest).length() * SURROUNDING_MARGIN
    } else {
        lo.abs().max_element().max(1.0) * 1e-3
    };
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
/// up to 2% of the box so the hull is in general position, then 6 points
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
    use crate::deformer::Deformer;

    #[test]
    fn benchmark_layout_has_the_table_1_structure() {
        let (lo, hi) = (DVec3::new(-1.0, 0.0, 2.0), DVec3::new(3.0, 1.0, 2.5));
        // Seed 1 puts its fourth interior point within 0.7% of its cell's height from a face,
        // which partition 1 inserts as on that face (30 cells): not the paper's general case.
        let points = benchmark_points(lo, hi, 2);
        assert_eq!(points, benchmark_points(lo, hi, 2));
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

    #[test]
    fn the_box_is_the_same_at_every_scale() {
        let (lo, hi) = (DVec3::new(-1.0, 0.0, 2.0), DVec3::new(3.0, 1.0, 2.5));
        let unit = surrounding_points(lo, hi);
        for scale in [1e-200, 1e-3, 1e200, 1e300] {
            let scaled = surrounding_points(lo * scale, hi * scale);
            for (a, b) in unit.iter().zip(&scaled) {
                assert!(
                    (*a * scale - *b).length() <= 1e-12 * scale,
                    "{scale:e}: {b}"
                );
            }
            let centre = (lo + hi) * 0.5 * scale;
            assert!(Deformer::new(&[centre], &scaled).is_ok(), "{scale:e}");
        }
        for single in [DVec3::ZERO, DVec3::splat(1e200), DVec3::splat(-1e-200)] {
            let points = surrounding_points(single, single);
            assert!(Deformer::new(&[single], &points).is_ok(), "{single}");
        }
    }
}
