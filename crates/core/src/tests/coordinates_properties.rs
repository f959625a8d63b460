//! The properties of eq. 6 that the paper proves (section 4.1), checked on seeded random scenes,
//! and the structure of the nested partitions (Table 1, conformity).

use super::common::{
    assert_conforming, face_counts, jitter, max_abs_difference, random_points, random_vertices,
};
use crate::mvc::FACE_TOLERANCE_RELATIVE;
use crate::{Deformer, HandleMode, PointKind};
use glam::{DMat3, DVec3};

fn dense(deformer: &Deformer) -> Vec<f64> {
    deformer.coordinates().to_dense()
}

#[test]
fn partition_of_unity_linear_precision_and_positivity() {
    let mut rng = fastrand::Rng::with_seed(1);
    for interior in [0, 1, 2, 6, 15] {
        let points = random_points(&mut rng, interior);
        let vertices = random_vertices(&mut rng, &points, 400);
        let deformer = Deformer::new(&vertices, &points).unwrap();
        let m = points.len();
        let alpha = dense(&deformer);
        for (v, &x) in vertices.iter().enumerate() {
            let row = &alpha[v * m..(v + 1) * m];
            let sum: f64 = row.iter().sum();
            assert!(
                (sum - 1.0).abs() < 1e-12,
                "vertex {v}: weights sum to {sum}"
            );
            let reproduced: DVec3 = row.iter().zip(&points).map(|(&w, &q)| q * w).sum();
            assert!(
                reproduced.distance(x) < 1e-9 * 2.0 * 3f64.sqrt(),
                "vertex {v} reproduced {reproduced} instead of {x}"
            );
            if !deformer.coordinates().is_outside(v) {
                assert!(
                    row.iter().all(|&w| w >= -1e-12),
                    "vertex {v} has a negative weight: {row:?}"
                );
            }
        }
        assert_eq!(deformer.outside_count(), 1);
    }
}

#[test]
fn vertex_at_a_control_point_gets_that_point_alone() {
    let mut rng = fastrand::Rng::with_seed(2);
    let points = random_points(&mut rng, 4);
    let deformer = Deformer::new(&[], &points).unwrap();
    for (i, &q) in points.iter().enumerate() {
        let row = deformer.coordinates_at(q);
        let expected = if deformer.point_kind(i) == PointKind::Hull {
            1.0
        } else {
            0.5
        };
        assert!((row[i] - expected).abs() < 1e-12, "point {i}: {row:?}");
    }
}

#[test]
fn on_and_near_a_hull_face_the_weights_are_the_triangles_barycentric_coordinates() {
    let mut rng = fastrand::Rng::with_seed(3);
    let points = random_points(&mut rng, 0);
    let deformer = Deformer::new(&[], &points).unwrap();
    for &[a, b, c] in deformer.hull_triangles() {
        let [pa, pb, pc] = [a, b, c].map(|i| points[i as usize]);
        let normal = (pb - pa).cross(pc - pa).normalize();
        let bary = [0.2, 0.3, 0.5];
        let on_face = pa * bary[0] + pb * bary[1] + pc * bary[2];
        for offset in [0.0, 1e-12, -1e-12, -1e-10] {
            let row = deformer.coordinates_at(on_face + normal * offset);
            for (&i, &w) in [a, b, c].iter().zip(&bary) {
                assert!(
                    (row[i as usize] - w).abs() < 1e-9,
                    "offset {offset}: {row:?}"
                );
            }
            let others: f64 = (0..points.len() as u32)
                .filter(|i| ![a, b, c].contains(i))
                .map(|i| row[i as usize].abs())
                .sum();
            assert!(others < 1e-9, "offset {offset}: {row:?}");
        }
    }
}

#[test]
fn mean_value_coordinates_of_a_tetrahedron_are_barycentric_even_next_to_a_face() {
    let corners = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.3, 0.1, 0.0),
        DVec3::new(0.2, 1.1, 0.1),
        DVec3::new(0.3, 0.2, 0.9),
    ];
    let deformer = Deformer::new(&[], &corners).unwrap();
    let m = DMat3::from_cols(
        corners[1] - corners[0],
        corners[2] - corners[0],
        corners[3] - corners[0],
    )
    .inverse();
    let barycentric = |x: DVec3| {
        let l = m * (x - corners[0]);
        [1.0 - l.x - l.y - l.z, l.x, l.y, l.z]
    };
    let face_point = (corners[1] + corners[2] + corners[3]) / 3.0;
    let inward = (corners[0] - face_point).normalize();
    // Straight towards a face, through the distances where the classic formula breaks down.
    // Within the face tolerance the point is snapped onto the face, an error of its distance.
    let snap_distance = FACE_TOLERANCE_RELATIVE * corners[0].distance(DVec3::new(1.3, 1.1, 0.9));
    for exponent in 1..=12 {
        let distance = 10f64.powi(-exponent);
        let x = face_point + inward * distance;
        let row = deformer.coordinates_at(x);
        let allowed = 1e-10
            + if distance <= snap_distance {
                2.0 * distance
            } else {
                0.0
            };
        for (w, b) in row.iter().zip(barycentric(x)) {
            assert!((w - b).abs() < allowed, "distance 1e-{exponent}: {row:?}");
        }
    }
}

#[test]
fn coordinates_are_continuous_across_every_interior_face_of_partition_1() {
    let mut rng = fastrand::Rng::with_seed(4);
    let points = random_points(&mut rng, 8);
    let deformer = Deformer::new(&[], &points).unwrap();
    let faces = face_counts(deformer.partition());
    let delta = 1e-8;
    for (face, count) in faces {
        if count != 2 {
            continue;
        }
        let [a, b, c] = face.map(|i| points[i as usize]);
        let normal = (b - a).cross(c - a).normalize();
        let centre = (a + b + c) / 3.0;
        let front = deformer.coordinates_at(centre + normal * delta);
        let back = deformer.coordinates_at(centre - normal * delta);
        let jump = max_abs_difference(&front, &back);
        assert!(
            jump < 1e-5,
            "coordinates jump by {jump} across face {face:?}"
        );
    }
}

#[test]
fn partition_1_is_conforming_and_fills_the_hull() {
    let mut rng = fastrand::Rng::with_seed(5);
    for interior in [1, 3, 10, 30] {
        let points = random_points(&mut rng, interior);
        let deformer = Deformer::new(&[], &points).unwrap();
        assert_conforming(&deformer, &format!("{interior} interior points"));
        let hull_volume = deformer.hull().volume(&points);
        let cells_volume = deformer.partition().volume(&points);
        assert!((hull_volume - cells_volume).abs() < 1e-12 * hull_volume);
    }
}

#[test]
fn convex_counts_match_table_1() {
    let mut rng = fastrand::Rng::with_seed(6);
    for (interior, convexes) in [(0, 2), (1, 13), (5, 25), (6, 28)] {
        let points = random_points(&mut rng, interior);
        let deformer = Deformer::new(&[], &points).unwrap();
        assert_eq!(deformer.interior_count(), interior);
        assert_eq!(
            deformer.convex_count(),
            convexes,
            "{interior} interior points"
        );
    }
}

#[test]
fn deformation_is_affine_invariant() {
    let mut rng = fastrand::Rng::with_seed(7);
    let points = random_points(&mut rng, 5);
    let vertices = random_vertices(&mut rng, &points, 300);
    let deformer = Deformer::new(&vertices, &points).unwrap();
    let a = DMat3::from_cols(
        DVec3::new(1.2, 0.3, -0.1),
        DVec3::new(-0.2, 0.9, 0.4),
        DVec3::new(0.1, -0.3, 1.5),
    );
    let t = DVec3::new(0.5, -2.0, 3.0);
    let moved: Vec<DVec3> = points.iter().map(|&q| a * q + t).collect();
    for mode in HandleMode::ALL {
        let deformed = deformer.deform(&moved, mode).unwrap();
        for (p, &x) in deformed.iter().zip(&vertices) {
            assert!(
                p.distance(a * x + t) < 1e-9,
                "{mode:?}: {p} vs {}",
                a * x + t
            );
        }
    }
}

#[test]
fn interpolating_handles_put_the_mesh_on_the_dragged_interior_points() {
    let mut rng = fastrand::Rng::with_seed(8);
    let points = random_points(&mut rng, 4);
    let interior: Vec<usize> = (8..points.len()).collect();
    let vertices: Vec<DVec3> = interior.iter().map(|&i| points[i]).collect();
    let deformer = Deformer::new(&vertices, &points).unwrap();
    let mut targets = points.clone();
    for &i in &interior {
        targets[i] += jitter(&mut rng, 0.2);
    }
    let interpolated = deformer
        .deform(&targets, HandleMode::Interpolating)
        .unwrap();
    let paper = deformer.deform(&targets, HandleMode::Paper).unwrap();
    for (k, &i) in interior.iter().enumerate() {
        assert!(interpolated[k].distance(targets[i]) < 1e-12);
        // The paper's mode moves the mesh about half as far.
        let half = (paper[k] - points[i]).length() / (targets[i] - points[i]).length();
        assert!(half < 0.9, "paper mode followed the point to {half}");
    }
}
