//! Incremental edits give the same coordinates as a rebuild from scratch, say what they changed,
//! and keep the state when they fail.

use super::common::{
    assert_conforming, assert_neighbors_match_shared_faces, jitter, max_abs_difference,
    random_points, random_vertices,
};
use crate::{ChangedVertices, ContractError, DeformationError, Deformer};
use glam::DVec3;

fn assert_same_coordinates(edited: &Deformer, context: &str) {
    let fresh = Deformer::new(edited.rest_vertices(), edited.points())
        .expect("points that an edit accepted rebuild from scratch");
    assert_eq!(edited.convex_count(), fresh.convex_count(), "{context}");
    let (a, b) = (
        edited.coordinates().to_dense(),
        fresh.coordinates().to_dense(),
    );
    let worst = max_abs_difference(&a, &b);
    assert!(
        worst < 1e-12,
        "{context}: incremental differs from rebuild by {worst}"
    );
}

#[test]
fn seeded_random_edit_sequences_equal_rebuilds() {
    let mut rng = fastrand::Rng::with_seed(11);
    for scene in 0..6 {
        let points = random_points(&mut rng, 2);
        let vertices = random_vertices(&mut rng, &points, 300);
        let mut deformer = Deformer::new(&vertices, &points).unwrap();
        for step in 0..25 {
            let context = format!("scene {scene}, step {step}");
            let count = deformer.points().len();
            match rng.u32(0..10) {
                0..=5 => {
                    let p = jitter(&mut rng, 0.8);
                    let before = paper_cells(&deformer).to_vec();
                    let rows_before = deformer.coordinates().to_dense();
                    let change = deformer.insert_point(p).unwrap();
                    assert_neighbors_match_shared_faces(deformer.partition());
                    if let ChangedVertices::Some(changed) = &change.vertices {
                        assert!(changed.windows(2).all(|w| w[0] < w[1]), "{context}: order");
                        // Only vertices in split cells changed, and only those are listed.
                        let now = paper_cells(&deformer);
                        let rows_now = deformer.coordinates().to_dense();
                        for v in 0..before.len() {
                            let listed = changed.contains(&(v as u32));
                            let row_now = &rows_now[v * (count + 1)..(v + 1) * (count + 1)];
                            let row_before = &rows_before[v * count..(v + 1) * count];
                            let same = row_now[..count] == *row_before && row_now[count] == 0.0;
                            assert!(listed || same, "{context}: vertex {v} changed, not listed");
                            if !listed {
                                assert_eq!(before[v], now[v], "{context}: vertex {v} moved cells");
                            }
                        }
                        assert!(!change.hull_changed);
                    }
                }
                6 => {
                    deformer.insert_point(jitter(&mut rng, 1.6)).unwrap();
                }
                _ if count > 9 => {
                    deformer.remove_point(rng.usize(0..count)).unwrap();
                }
                _ => continue,
            }
            assert_conforming(&deformer, &context);
            assert_same_coordinates(&deformer, &context);
        }
    }
}

#[test]
fn insertions_on_a_cell_face_or_edge_split_every_cell_around_it() {
    let cube: Vec<DVec3> = (0..8)
        .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
        .collect();
    let mut points = cube.clone();
    points.push(DVec3::splat(0.5));
    let deformer = Deformer::new(&[], &points).unwrap();
    assert_eq!(deformer.convex_count(), 13);

    // (0.5, 0.25, 0.25) lies exactly on the plane y = z through the centre and the x axis edge,
    // a face shared by two cone cells: both split into three.
    let mut on_face = deformer.clone();
    let change = on_face.insert_point(DVec3::new(0.5, 0.25, 0.25)).unwrap();
    assert_eq!(
        (change.cells.removed.len(), change.cells.added.len()),
        (2, 6)
    );
    assert_eq!(on_face.convex_count(), 13 + 4);

    // The midpoint of the centre and the origin corner is on an edge shared by every cone cell
    // over a hull triangle at the origin: each splits into two.
    let mut on_edge = deformer.clone();
    let around = deformer
        .partition()
        .cells()
        .filter(|(_, c)| c.contains(&0) && c.contains(&8))
        .count();
    let change = on_edge.insert_point(DVec3::splat(0.25)).unwrap();
    assert_eq!(change.cells.removed.len(), around);
    assert_eq!(change.cells.added.len(), 2 * around);
    for edited in [&on_face, &on_edge] {
        assert_neighbors_match_shared_faces(edited.partition());
        let volume = edited.partition().volume(edited.points());
        assert!((volume - 1.0).abs() < 1e-12);
    }
}

#[test]
fn failed_edits_keep_the_state_and_say_why() {
    let mut rng = fastrand::Rng::with_seed(12);
    let points = random_points(&mut rng, 3);
    let vertices = random_vertices(&mut rng, &points, 50);
    let mut deformer = Deformer::new(&vertices, &points).unwrap();
    let before = deformer.coordinates().to_dense();
    let duplicate = deformer.insert_point(points[9]);
    assert!(matches!(
        duplicate,
        Err(DeformationError::DuplicatePoints {
            first: 9,
            second: 11,
            ..
        })
    ));
    assert!(matches!(
        deformer.insert_point(DVec3::new(f64::NAN, 0.0, 0.0)),
        Err(DeformationError::NonFinitePoint { index: 11 })
    ));
    assert_eq!(
        deformer.remove_point(99),
        Err(DeformationError::Contract(ContractError::NoSuchPoint {
            index: 99,
            count: 11
        }))
    );
    assert_eq!(deformer.points(), &points[..]);
    assert_eq!(deformer.coordinates().to_dense(), before);

    let tet = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
    let mut minimal = Deformer::new(&vertices, &tet).unwrap();
    assert_eq!(
        minimal.remove_point(2),
        Err(DeformationError::TooFewPoints { count: 3 })
    );
    assert_eq!(minimal.points(), &tet);
    assert!(matches!(
        Deformer::new(&[DVec3::new(0.0, f64::INFINITY, 0.0)], &tet),
        Err(DeformationError::NonFiniteVertex { index: 0 })
    ));
}

/// The partition-1 cell of each vertex (the deformer is in the paper's mode).
fn paper_cells(deformer: &Deformer) -> &[u32] {
    let paper = deformer.coordinates().paper();
    paper.expect("the paper's mode").cells()
}
