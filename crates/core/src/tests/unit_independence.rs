//! Geometry does not depend on the units (issue 16, section 4): the same scene scaled anywhere
//! between 1e-200 and 1e200, or moved far from the origin, gets the same partitions and the same
//! coordinates as at scale 1, and refusals speak in the scene's units.

use super::common::{assert_conforming, max_abs_difference, random_points, random_vertices};
use crate::{DeformationError, Deformer, HandleMode};
use glam::DVec3;

fn sorted_cells(deformer: &Deformer) -> Vec<[u32; 4]> {
    let mut cells: Vec<[u32; 4]> = deformer.partition().cells().map(|(_, c)| c).collect();
    cells.sort_unstable();
    cells
}

/// The scales tried: every power of ten at the ends and around the values that broke (1e100,
/// 1e110), and seeded ones in between.
fn scales(rng: &mut fastrand::Rng) -> Vec<f64> {
    let mut exponents = vec![-200, -110, -100, -1, 0, 1, 100, 110, 200];
    exponents.extend((0..12).map(|_| rng.i32(-200..=200)));
    exponents.into_iter().map(|e| 10f64.powi(e)).collect()
}

#[test]
fn seeded_scenes_give_the_same_cells_and_coordinates_at_every_scale_and_place() {
    let mut rng = fastrand::Rng::with_seed(16);
    for scene in 0..4 {
        let points = random_points(&mut rng, 2 + 2 * scene);
        let vertices = random_vertices(&mut rng, &points, 150);
        let reference = Deformer::new(&vertices, &points).unwrap();
        let cells = sorted_cells(&reference);
        let alpha = reference.coordinates().to_dense();
        let targets: Vec<DVec3> = points
            .iter()
            .map(|&q| q * 1.3 + DVec3::new(0.1, -0.2, 0.05))
            .collect();
        let deformed = reference
            .deform(&targets, HandleMode::Interpolating)
            .unwrap();
        let quality = reference.worst_cell_quality().unwrap();
        // Translations in units of the scene's size: none, and far from the origin.
        for translation in [DVec3::ZERO, DVec3::new(1e3, -2e3, 5e2), DVec3::splat(-1e6)] {
            for scale in scales(&mut rng) {
                let map = |p: DVec3| (p + translation) * scale;
                let context = format!("scene {scene}, scale {scale:e}, translation {translation}");
                let moved: Vec<DVec3> = points.iter().map(|&p| map(p)).collect();
                let moved_vertices: Vec<DVec3> = vertices.iter().map(|&v| map(v)).collect();
                let deformer = Deformer::new(&moved_vertices, &moved).unwrap();
                assert_conforming(&deformer, &context);
                assert_eq!(sorted_cells(&deformer), cells, "{context}");
                assert_eq!(
                    deformer.outside_count(),
                    reference.outside_count(),
                    "{context}"
                );
                // The input itself is rounded: relative 1e-16 of the scene's distance from the
                // origin, which a far translation makes up to 1e6 times the scene.
                let rounding = 1e-12 * (1.0 + translation.length());
                let difference = max_abs_difference(&deformer.coordinates().to_dense(), &alpha);
                assert!(
                    difference < rounding,
                    "{context}: coordinates differ by {difference}"
                );
                let quality_now = deformer.worst_cell_quality().unwrap();
                assert!(
                    (quality_now - quality).abs() < rounding,
                    "{context}: {quality_now}"
                );
                let moved_targets: Vec<DVec3> = targets.iter().map(|&t| map(t)).collect();
                let posed = deformer
                    .deform(&moved_targets, HandleMode::Interpolating)
                    .unwrap();
                for (v, (p, q)) in posed.iter().zip(&deformed).enumerate() {
                    let back = *p / scale - translation;
                    assert!(
                        back.distance(*q) < rounding * 10.0,
                        "{context}: vertex {v} posed at {back}, {q} at scale 1"
                    );
                }
            }
        }
    }
}

fn unit_box() -> Vec<DVec3> {
    (0..8)
        .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
        .collect()
}

#[test]
fn refusals_speak_in_the_scenes_units_at_every_scale() {
    for exponent in [-300, -200, -110, 0, 110, 200, 300] {
        let scale = 10f64.powi(exponent);
        let mut points: Vec<DVec3> = unit_box().into_iter().map(|p| p * scale).collect();
        // A good box is a good box.
        Deformer::new(&[], &points).unwrap();
        points.push(points[3] + DVec3::new(1e-12, 0.0, 0.0) * scale);
        let Err(DeformationError::DuplicatePoints {
            first: 3,
            second: 8,
            distance,
            tolerance,
        }) = Deformer::new(&[], &points)
        else {
            panic!("1e{exponent}: the duplicate was not refused");
        };
        let relative = |x: f64, expected: f64| ((x - expected) / expected).abs();
        assert!(
            relative(distance, 1e-12 * scale) < 1e-3,
            "1e{exponent}: {distance}"
        );
        assert!(
            relative(tolerance, 1e-9 * 3f64.sqrt() * scale) < 1e-9,
            "1e{exponent}: {tolerance}"
        );
        // A flat set is refused as flat.
        let flat: Vec<DVec3> = unit_box()
            .into_iter()
            .map(|p| DVec3::new(p.x, p.y, 0.0) * scale + DVec3::new(0.0, 0.0, 7.0 * scale))
            .take(4)
            .collect();
        assert_eq!(
            Deformer::new(&[], &flat).unwrap_err(),
            DeformationError::Coplanar { count: 4 }
        );
    }
}

#[test]
fn far_vertices_and_overflowing_poses_are_refused_not_nan() {
    let points = unit_box();
    let mut deformer = Deformer::new(&[], &points).unwrap();
    deformer.insert_point(DVec3::new(0.4, 0.5, 0.6)).unwrap();
    let points = deformer.points().to_vec();
    // Up to 1e3 diagonals away the coordinates reproduce the vertex (linear precision).
    let diagonal = 3f64.sqrt();
    for distance in [2.0, 30.0, 400.0, 999.0] {
        let far =
            [DVec3::splat(0.5) + DVec3::new(1.0, 0.3, -0.2).normalize() * distance * diagonal];
        let deformer = Deformer::new(&far, &points).unwrap();
        let row = deformer.coordinates().to_dense();
        assert!(row.iter().all(|w| w.is_finite()), "{distance}: {row:?}");
        let at_rest = deformer.deform(&points, HandleMode::Paper).unwrap();
        let error = at_rest[0].distance(far[0]);
        assert!(
            error < 1e-4 * diagonal,
            "{distance} diagonals: off by {error}"
        );
    }
    let far = [DVec3::ZERO, DVec3::new(0.0, 2e3, 0.0)];
    let Err(DeformationError::VertexTooFar {
        index: 1,
        distance,
        limit,
    }) = Deformer::new(&far, &points)
    else {
        panic!("a vertex 1150 diagonals away was accepted");
    };
    assert!(
        (distance - (2e3f64 - 0.5).hypot(0.5 * 2f64.sqrt())).abs() < 1e-9,
        "{distance}"
    );
    assert!((limit - 1e3 * diagonal).abs() < 1e-9, "{limit}");
    // Points 1e-200 across and a vertex at 1: 1e200 diagonals away, in the frame too.
    let tiny: Vec<DVec3> = points.iter().map(|&p| p * 1e-200).collect();
    assert!(matches!(
        Deformer::new(&[DVec3::splat(1.0)], &tiny),
        Err(DeformationError::VertexTooFar { index: 0, .. })
    ));
    // Outside the hull the weights extrapolate: a pose near the limit of f64 overflows.
    let deformer = Deformer::new(&[DVec3::splat(-3.0), DVec3::splat(0.5)], &points).unwrap();
    let mut targets = points.clone();
    targets[7] = DVec3::splat(f64::MAX / 2.0);
    targets[0] = DVec3::splat(-f64::MAX / 2.0);
    assert_eq!(
        deformer.deform(&targets, HandleMode::Paper),
        Err(DeformationError::PoseOverflow { vertex: 0 })
    );
}
