//! The engine against eq. 2 summed from scratch: drags of one and of several points, both handle
//! modes, edits and what they report, readback in file order, picking.

use super::*;
use crate::control_point_layouts::benchmark_points;
use crate::normals::vertex_normals;
use crate::packed_normal::unpack_normal;
use crate::ray::Ray;
use crate::{ChangedVertices, Deformer, HandleMode, Mesh, PointKind};
use glam::{DVec3, Vec3};
use std::sync::Arc;

/// A bumpy sphere of `rows` x `columns` vertices listed in shuffled order (so that the file's
/// order is not the engine's), poking out of the hull of the benchmark layout around
/// `0.1..0.9`, and that layout.
fn scene(seed: u64) -> (Arc<Mesh>, Vec<DVec3>) {
    let mut rng = fastrand::Rng::with_seed(seed);
    let (rows, columns) = (30, 40);
    let mut file_index: Vec<u32> = (0..(rows * columns) as u32).collect();
    rng.shuffle(&mut file_index);
    let mut positions = vec![DVec3::ZERO; rows * columns];
    for r in 0..rows {
        for c in 0..columns {
            let theta = std::f64::consts::PI * (r as f64 + 0.5) / rows as f64;
            let phi = std::f64::consts::TAU * c as f64 / columns as f64;
            let radius = 0.5 + 0.03 * (5.0 * phi).sin() + 0.01 * rng.f64();
            let direction = DVec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            );
            positions[file_index[r * columns + c] as usize] =
                DVec3::splat(0.5) + radius * direction;
        }
    }
    let at = |r: usize, c: usize| file_index[r * columns + c % columns];
    let mut triangles = Vec::new();
    for r in 0..rows - 1 {
        for c in 0..columns {
            triangles.push([at(r, c), at(r + 1, c), at(r + 1, c + 1)]);
            triangles.push([at(r, c), at(r + 1, c + 1), at(r, c + 1)]);
        }
    }
    let mesh = Mesh {
        positions,
        triangles,
    };
    let points = benchmark_points(DVec3::splat(0.1), DVec3::splat(0.9), seed);
    (Arc::new(mesh), points)
}

fn engine(seed: u64) -> (PosedMesh, Vec<DVec3>) {
    let (mesh, points) = scene(seed);
    let engine = PosedMesh::build(mesh, &points, BuildParams::default()).unwrap();
    assert!(
        engine.deformer().outside_count() > 0,
        "some vertices outside the hull"
    );
    (engine, points)
}

/// Eq. 2 for `targets` summed from scratch in `f32`, in the engine's order.
fn full_sum(engine: &PosedMesh, targets: &[DVec3], handles: HandleMode) -> Vec<Vec3> {
    let mut out = vec![Vec3::ZERO; engine.vertex_count()];
    engine
        .deformer()
        .deform_into(targets, handles, &mut out)
        .unwrap();
    out
}

/// The frame is eq. 2 of `targets` within `f32` rounding, and its normals are those of its
/// positions within packing precision.
fn assert_frame_is_eq2(engine: &PosedMesh, frame: &Frame, targets: &[DVec3], handles: HandleMode) {
    for (got, want) in frame
        .positions()
        .iter()
        .zip(full_sum(engine, targets, handles))
    {
        assert!((*got - want).abs().max_element() < 1e-5, "{got} vs {want}");
    }
    let expected = vertex_normals(frame.positions(), engine.triangles());
    for (&got, &want) in frame.normals().iter().zip(&expected) {
        let (got, want) = (unpack_normal(got), unpack_normal(want));
        assert!((got - want).length() < 1e-3, "normal {got} vs {want}");
    }
}

/// A displacement per frame step and point, different for every point.
fn step(point: usize, frame_step: usize) -> DVec3 {
    let (p, s) = (point as f64, frame_step as f64);
    DVec3::new(0.03 * s, -0.02 * s + 0.01 * p, 0.015 * s * (p - 3.0)) * 0.5
}

#[test]
fn drags_of_one_and_of_several_points_draw_eq2() {
    for handles in HandleMode::ALL {
        let (mut engine, points) = engine(1);
        let interior: Vec<usize> = (0..points.len())
            .filter(|&i| engine.deformer().point_kind(i) == PointKind::Interior)
            .collect();
        // One hull point, one interior point, a mirror-like pair, three points (the largest
        // set whose normals are summed), and five (normals from the patches).
        let selections: [Vec<usize>; 5] = [
            vec![0],
            vec![interior[0]],
            vec![1, interior[1]],
            vec![2, 5, interior[2]],
            vec![0, 3, 6, interior[0], interior[3]],
        ];
        let mut frame = Frame::default();
        let mut targets = points.clone();
        engine
            .pose(&targets, handles, Summation::Full, &mut frame)
            .unwrap();
        for selection in &selections {
            assert!(engine.prepare_drag(selection, handles, &frame));
            let moving = engine.moving_effective_points(selection, handles);
            for frame_step in 1..4 {
                for &point in selection {
                    targets[point] = points[point] + step(point, frame_step);
                }
                let posed = engine
                    .pose(&targets, handles, Summation::Incremental, &mut frame)
                    .unwrap();
                assert_eq!(
                    posed.drawn,
                    Drawn::Drag {
                        moving: moving.len(),
                        started: false
                    },
                    "{handles:?} {selection:?}"
                );
                assert!(frame.drawn_by_drag());
                assert_frame_is_eq2(&engine, &frame, &targets, handles);
            }
        }
        // The pose redrawn with the full sum is the one summed from scratch, bit for bit.
        let posed = engine
            .pose(&targets, handles, Summation::Full, &mut frame)
            .unwrap();
        assert_eq!(posed.drawn, Drawn::FullSum);
        assert_eq!(frame.positions(), full_sum(&engine, &targets, handles));
        let again = engine
            .pose(&targets, handles, Summation::Full, &mut frame)
            .unwrap();
        assert_eq!(again.drawn, Drawn::Unchanged);
    }
}

#[test]
fn a_hull_point_under_interpolating_handles_moves_every_interior_point() {
    let (engine, points) = engine(2);
    let interior = engine.deformer().interior_count();
    let moving = engine.moving_effective_points(&[0], HandleMode::Interpolating);
    assert_eq!(moving.len(), 1 + interior);
    assert_eq!(
        engine.moving_effective_points(&[0], HandleMode::Paper),
        vec![0]
    );
    let last = points.len() - 1;
    assert_eq!(
        engine.moving_effective_points(&[last], HandleMode::Interpolating),
        vec![last]
    );
}

#[test]
fn an_unprepared_gesture_starts_its_drag_on_its_first_moving_frame() {
    let (mut engine, points) = engine(3);
    let mut frame = Frame::default();
    let handles = HandleMode::Paper;
    let posed = engine
        .pose(&points, handles, Summation::Incremental, &mut frame)
        .unwrap();
    assert_eq!(
        posed.drawn,
        Drawn::FullSum,
        "nothing drawn yet to start from"
    );
    let mut targets = points.clone();
    targets[4] += DVec3::new(0.1, 0.0, 0.05);
    let posed = engine
        .pose(&targets, handles, Summation::Incremental, &mut frame)
        .unwrap();
    assert_eq!(
        posed.drawn,
        Drawn::Drag {
            moving: 1,
            started: true
        }
    );
    assert_frame_is_eq2(&engine, &frame, &targets, handles);
    // Another point moving too: a drag of it starts from the frame just drawn.
    targets[9] += DVec3::new(0.0, 0.1, 0.0);
    let posed = engine
        .pose(&targets, handles, Summation::Incremental, &mut frame)
        .unwrap();
    assert_eq!(
        posed.drawn,
        Drawn::Drag {
            moving: 1,
            started: true
        }
    );
    assert_frame_is_eq2(&engine, &frame, &targets, handles);
    // Every point at once is more than a drag takes when there are more of them than that.
    let all: Vec<DVec3> = targets.iter().map(|p| *p + DVec3::X * 0.01).collect();
    let posed = engine
        .pose(&all, handles, Summation::Incremental, &mut frame)
        .unwrap();
    if all.len() > MAX_DRAG_POINTS {
        assert_eq!(posed.drawn, Drawn::FullSum);
    }
    assert_frame_is_eq2(&engine, &frame, &all, handles);
}

#[test]
fn a_drag_never_outlives_an_edit_or_draws_another_engines_frame() {
    let (mut engine, points) = engine(4);
    let mut frame = Frame::default();
    let handles = HandleMode::Paper;
    engine
        .pose(&points, handles, Summation::Full, &mut frame)
        .unwrap();
    assert!(engine.prepare_drag(&[0], handles, &frame));
    let centre = DVec3::splat(0.5) + DVec3::new(0.01, 0.02, -0.01);
    engine.apply(Edit::Insert(centre)).unwrap();
    let mut targets = engine.points().to_vec();
    assert!(
        !engine.prepare_drag(&[0], handles, &frame),
        "the frame shows the state before"
    );
    targets[0] += DVec3::X * 0.1;
    let posed = engine
        .pose(&targets, handles, Summation::Incremental, &mut frame)
        .unwrap();
    assert_eq!(posed.drawn, Drawn::FullSum);
    assert_frame_is_eq2(&engine, &frame, &targets, handles);
    let (mut other, _) = self::engine(4);
    assert!(!other.prepare_drag(&[0], handles, &frame));
    let posed = other
        .pose(&points, handles, Summation::Incremental, &mut frame)
        .unwrap();
    assert_eq!(posed.drawn, Drawn::FullSum);
}

/// Whether vertex `v` (engine order) has the same coordinates in both, for the first
/// `points` control points (the others' weights are 0 in `before`).
fn same_row(before: &Deformer, after: &Deformer, v: usize) -> bool {
    let mut a = vec![0.0; before.points().len()];
    let mut b = vec![0.0; after.points().len()];
    before.coordinates().row(v, &mut a);
    after.coordinates().row(v, &mut b);
    a.resize(b.len(), 0.0);
    a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-12)
}

#[test]
fn edits_report_what_they_changed() {
    let (mut engine, points) = engine(5);
    let before = engine.deformer().clone();
    let inside = DVec3::splat(0.5) + DVec3::new(0.02, -0.03, 0.01);
    let edit = Edit::Insert(inside);
    assert!(engine.edits_locally(&edit));
    let edited = engine.apply(edit).unwrap();
    assert!(!edited.coordinates.hull_changed && !edited.rest_mesh && !edited.triangles);
    let ChangedVertices::Some(changed) = &edited.coordinates.vertices else {
        panic!("an interior insertion changes some vertices");
    };
    assert!(!changed.is_empty() && changed.len() < engine.vertex_count());
    for v in 0..engine.vertex_count() {
        let listed = changed.binary_search(&(v as u32)).is_ok();
        assert_eq!(
            !same_row(&before, engine.deformer(), v),
            listed,
            "vertex {v}: reported {listed}"
        );
    }
    assert_eq!(engine.points().len(), points.len() + 1);

    let outside = Edit::Insert(DVec3::splat(2.0));
    assert!(!engine.edits_locally(&outside));
    let edited = engine.apply(outside).unwrap();
    assert!(edited.coordinates.hull_changed);
    assert_eq!(edited.coordinates.vertices, ChangedVertices::All);

    let edited = engine.apply(Edit::Delete(points.len() + 1)).unwrap();
    assert_eq!(edited.coordinates.vertices, ChangedVertices::All);
    let edited = engine
        .apply(Edit::MoveRest {
            point: 0,
            to: points[0] - 0.1,
        })
        .unwrap();
    assert!(edited.coordinates.hull_changed);
    assert_eq!(engine.points()[0], points[0] - 0.1);
    let mut reordered = engine.points().to_vec();
    reordered.swap(9, 10);
    let edited = engine.apply(Edit::Points(reordered.clone())).unwrap();
    assert_eq!(edited.coordinates.vertices, ChangedVertices::All);
    assert_eq!(engine.points(), reordered);
}

#[test]
fn a_failed_edit_changes_nothing() {
    let (mut engine, points) = engine(6);
    let mut frame = Frame::default();
    engine
        .pose(&points, HandleMode::Paper, Summation::Full, &mut frame)
        .unwrap();
    assert!(engine.prepare_drag(&[2], HandleMode::Paper, &frame));
    assert!(
        engine.apply(Edit::Insert(points[3])).is_err(),
        "a duplicate point"
    );
    assert!(engine.apply(Edit::Delete(points.len())).is_err());
    assert_eq!(engine.points(), points);
    let posed = engine
        .pose(&points, HandleMode::Paper, Summation::Full, &mut frame)
        .unwrap();
    assert_eq!(
        posed.drawn,
        Drawn::Unchanged,
        "the frame still shows the engine's state"
    );
    assert!(engine.prepare_drag(&[2], HandleMode::Paper, &frame));
}

#[test]
fn a_bake_keeps_the_triangles_and_another_mesh_is_built_afresh() {
    let (mut engine, points) = engine(7);
    let targets: Vec<DVec3> = points
        .iter()
        .enumerate()
        .map(|(i, &p)| p + step(i, 2))
        .collect();
    let baked = Arc::new(Mesh {
        positions: engine
            .deformed_vertices(&targets, HandleMode::Paper)
            .unwrap(),
        triangles: engine.mesh().triangles.clone(),
    });
    let triangles = Arc::clone(engine.triangles());
    let edited = engine
        .apply(Edit::Bake {
            mesh: Arc::clone(&baked),
            points: targets.clone(),
        })
        .unwrap();
    assert!(edited.rest_mesh && !edited.triangles);
    assert!(engine.is_for(&baked, &targets));
    assert!(
        Arc::ptr_eq(&triangles, engine.triangles()),
        "same order, same triangles"
    );
    // At rest the baked engine draws the pose it was baked from (linear precision).
    let mut frame = Frame::default();
    engine
        .pose(&targets, HandleMode::Paper, Summation::Full, &mut frame)
        .unwrap();
    let shown = engine.in_file_order(frame.positions());
    for (shown, baked) in shown.iter().zip(&baked.positions) {
        assert!(shown.as_dvec3().distance(*baked) < 1e-5);
    }

    let (other, other_points) = scene(8);
    let mut fewer = (*other).clone();
    fewer.triangles.truncate(100);
    let fewer = Arc::new(fewer);
    let edited = engine
        .apply(Edit::Bake {
            mesh: Arc::clone(&fewer),
            points: other_points.clone(),
        })
        .unwrap();
    assert!(edited.rest_mesh && edited.triangles);
    assert_eq!(engine.triangles().len(), 100);
    assert!(engine.is_for(&fewer, &other_points));
}

#[test]
fn what_leaves_the_engine_is_in_file_order() {
    let (engine, points) = engine(9);
    let mesh = engine.mesh();
    let in_file_order = Deformer::new(&mesh.positions, &points).unwrap();
    let targets: Vec<DVec3> = points
        .iter()
        .enumerate()
        .map(|(i, &p)| p + step(i, 1))
        .collect();
    for handles in HandleMode::ALL {
        let expected = in_file_order.deform(&targets, handles).unwrap();
        let got = engine.deformed_vertices(&targets, handles).unwrap();
        for (got, expected) in got.iter().zip(&expected) {
            assert!(got.distance(*expected) < 1e-12, "{got} vs {expected}");
        }
    }
    let dense = engine.dense_coordinates_in_file_order();
    let expected = in_file_order.coordinates().to_dense();
    assert_eq!(dense.len(), expected.len());
    for (got, expected) in dense.iter().zip(&expected) {
        assert!((got - expected).abs() < 1e-12);
    }
    let column = engine.column_in_file_order(8).unwrap();
    for (v, alpha) in column.iter().enumerate() {
        assert!((alpha - expected[v * points.len() + 8]).abs() < 1e-6);
    }
    assert!(engine.column_in_file_order(points.len()).is_err());
}

#[test]
fn a_ray_picks_the_shape_the_frame_shows() {
    let (mut engine, points) = engine(10);
    let mut frame = Frame::default();
    engine
        .pose(&points, HandleMode::Paper, Summation::Full, &mut frame)
        .unwrap();
    // Down beside the sphere's axis (its poles are open): it enters near the top, about 0.5
    // above the centre (the radius varies by 0.04), and leaves near the bottom.
    let ray = Ray::new(DVec3::new(0.6, 0.55, 3.0), DVec3::NEG_Z);
    let hits = engine.pick(&frame, &ray);
    assert_eq!(hits.len(), 2, "{hits:?}");
    let top = ray.at(hits[0].t);
    assert!((top.z - 0.99).abs() < 0.06, "entered at {top}");
    // Every point lifted: the mesh moves up with them (partition of unity), and so do the hits.
    let lifted: Vec<DVec3> = points.iter().map(|&p| p + DVec3::Z * 0.25).collect();
    engine
        .pose(&lifted, HandleMode::Paper, Summation::Full, &mut frame)
        .unwrap();
    let hits = engine.pick(&frame, &ray);
    let lifted_top = ray.at(hits[0].t);
    assert!(
        (lifted_top.z - top.z - 0.25).abs() < 0.01,
        "entered at {lifted_top}, {top} before"
    );
    assert!(
        engine.pick(&Frame::default(), &ray).is_empty(),
        "no frame drawn, nothing to hit"
    );
}
