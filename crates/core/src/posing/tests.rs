//! The engine against eq. 2 summed from scratch: drags of one and of several points, both handle
//! modes, edits and what they report, readback in file order, picking; in both coordinate modes.

use super::*;
use crate::control_point_layouts::benchmark_points;
use crate::normals::vertex_normals;
use crate::packed_normal::unpack_normal;
use crate::ray::Ray;
use crate::{ChangedVertices, CoordinateMode, Deformer, HandleMode, Mesh, PointKind, Scene};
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

fn engine(seed: u64, coordinates: CoordinateMode) -> (PosedMesh, Vec<DVec3>) {
    let (mesh, points) = scene(seed);
    let scene = Scene {
        coordinates,
        ..Scene::new(mesh, &points)
    };
    let engine = PosedMesh::for_scene(&scene, &BuildOptions::default()).unwrap();
    assert_eq!(engine.deformer().mode(), coordinates);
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
    for mode in CoordinateMode::ALL {
        for handles in HandleMode::ALL {
            let (mut engine, points) = engine(1, mode);
            let interior: Vec<usize> = (0..points.len())
                .filter(|&i| engine.deformer().point_kind(i) == PointKind::Interior)
                .collect();
            // One hull point, one interior point, a mirror-like pair, three points (the largest
            // set a drag takes), and five (drawn by the full sum).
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
                let moving = engine.moving_effective_points(selection, handles);
                let drags = moving.len() <= MAX_DRAG_POINTS;
                assert_eq!(engine.prepare_drag(selection, handles, &frame), drags);
                for frame_step in 1..4 {
                    for &point in selection {
                        targets[point] = points[point] + step(point, frame_step);
                    }
                    let posed = engine
                        .pose(&targets, handles, Summation::Incremental, &mut frame)
                        .unwrap();
                    let expected = if drags {
                        Drawn::Drag {
                            moving: moving.len(),
                            started: false,
                        }
                    } else {
                        Drawn::FullSum
                    };
                    assert_eq!(posed.drawn, expected, "{handles:?} {selection:?}");
                    assert_eq!(frame.drawn_by_drag(), drags);
                    assert_frame_is_eq2(&engine, &frame, &targets, handles);
                }
            }
            // The pose redrawn with the full sum is the one summed from scratch, bit for bit
            // (a frame the full sum drew already stays).
            let by_drag = frame.drawn_by_drag();
            let posed = engine
                .pose(&targets, handles, Summation::Full, &mut frame)
                .unwrap();
            let redrawn = if by_drag {
                Drawn::FullSum
            } else {
                Drawn::Unchanged
            };
            assert_eq!(posed.drawn, redrawn);
            assert_eq!(frame.positions(), full_sum(&engine, &targets, handles));
            let again = engine
                .pose(&targets, handles, Summation::Full, &mut frame)
                .unwrap();
            assert_eq!(again.drawn, Drawn::Unchanged);
        }
    }
}

#[test]
fn a_hull_point_under_interpolating_handles_moves_every_interior_point() {
    let (engine, points) = engine(2, CoordinateMode::Paper);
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
    for mode in CoordinateMode::ALL {
        let (mut engine, points) = engine(3, mode);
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
        // Then another point moving too: a drag of it starts from the frame just drawn.
        for (point, step) in [
            (4, DVec3::new(0.1, 0.0, 0.05)),
            (9, DVec3::new(0.0, 0.1, 0.0)),
        ] {
            targets[point] += step;
            let posed = engine
                .pose(&targets, handles, Summation::Incremental, &mut frame)
                .unwrap();
            let started = Drawn::Drag {
                moving: 1,
                started: true,
            };
            assert_eq!(posed.drawn, started, "moving point {point}");
            assert_frame_is_eq2(&engine, &frame, &targets, handles);
        }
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
}

#[test]
fn a_drag_never_outlives_an_edit_or_draws_another_engines_frame() {
    for mode in CoordinateMode::ALL {
        let (mut engine, points) = engine(4, mode);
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
        let (mut other, _) = self::engine(4, mode);
        assert!(!other.prepare_drag(&[0], handles, &frame));
        let posed = other
            .pose(&points, handles, Summation::Incremental, &mut frame)
            .unwrap();
        assert_eq!(posed.drawn, Drawn::FullSum);
    }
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
    let (mut engine, points) = engine(5, CoordinateMode::Paper);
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
    for mode in CoordinateMode::ALL {
        let (mut engine, points) = engine(6, mode);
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
}

#[test]
fn a_bake_keeps_the_triangles_and_another_mesh_is_built_afresh() {
    for mode in CoordinateMode::ALL {
        let (mut engine, points) = engine(7, mode);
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
        let scene_of = |mesh: &Arc<Mesh>, points: &[DVec3]| Scene {
            coordinates: mode,
            ..Scene::new(Arc::clone(mesh), points)
        };
        assert!(engine.is_for_scene(&scene_of(&baked, &targets)));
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
        assert!(engine.is_for_scene(&scene_of(&fewer, &other_points)));
    }
}

#[test]
fn what_leaves_the_engine_is_in_file_order() {
    for mode in CoordinateMode::ALL {
        let (engine, points) = engine(9, mode);
        let mesh = engine.mesh();
        let in_file_order = Deformer::with_mode(&mesh.positions, &points, mode).unwrap();
        // The smooth weights are Newton's results, certified to 1e-12 of the diagonal: solved
        // in another order (warm starts from other neighbours) they differ within that.
        let tolerance = match mode {
            CoordinateMode::Paper => 1e-12,
            CoordinateMode::Smooth { .. } => 1e-10,
        };
        let targets: Vec<DVec3> = points
            .iter()
            .enumerate()
            .map(|(i, &p)| p + step(i, 1))
            .collect();
        for handles in HandleMode::ALL {
            let expected = in_file_order.deform(&targets, handles).unwrap();
            let got = engine.deformed_vertices(&targets, handles).unwrap();
            for (got, expected) in got.iter().zip(&expected) {
                assert!(got.distance(*expected) < tolerance, "{got} vs {expected}");
            }
        }
        let dense = engine.dense_coordinates_in_file_order();
        let expected = in_file_order.coordinates().to_dense();
        assert_eq!(dense.len(), expected.len());
        for (got, expected) in dense.iter().zip(&expected) {
            assert!((got - expected).abs() < tolerance, "{got} vs {expected}");
        }
        let column = engine.column_in_file_order(8).unwrap();
        for (v, alpha) in column.iter().enumerate() {
            assert!((alpha - expected[v * points.len() + 8]).abs() < 1e-6);
        }
        assert!(engine.column_in_file_order(points.len()).is_err());
    }
}

#[test]
fn a_ray_picks_the_shape_the_frame_shows() {
    for mode in CoordinateMode::ALL {
        let (mut engine, points) = engine(10, mode);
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
}

#[test]
fn in_smooth_mode_an_edit_recomputes_every_vertex_as_a_fresh_build_would() {
    let (mut engine, points) = engine(11, CoordinateMode::SMOOTH);
    let vertices = engine.deformer().rest_vertices().to_vec();
    let fresh =
        |points: &[DVec3]| Deformer::with_mode(&vertices, points, CoordinateMode::SMOOTH).unwrap();
    let inside = DVec3::splat(0.5) + DVec3::new(0.02, -0.03, 0.01);
    let edit = Edit::Insert(inside);
    assert!(!engine.edits_locally(&edit), "it recomputes every vertex");
    let edited = engine.apply(edit).unwrap();
    assert!(!edited.coordinates.hull_changed);
    assert_eq!(edited.coordinates.vertices, ChangedVertices::All);
    let mut with_it = points.clone();
    with_it.push(inside);
    let expected = fresh(&with_it).coordinates().to_dense();
    assert_eq!(engine.deformer().coordinates().to_dense(), expected);

    let interior = (0..points.len())
        .find(|&i| engine.deformer().point_kind(i) == PointKind::Interior)
        .unwrap();
    let edited = engine.apply(Edit::Delete(interior)).unwrap();
    assert!(!edited.coordinates.hull_changed);
    assert_eq!(edited.coordinates.vertices, ChangedVertices::All);
    with_it.remove(interior);
    let expected = fresh(&with_it).coordinates().to_dense();
    assert_eq!(engine.deformer().coordinates().to_dense(), expected);
    assert_eq!(engine.deformer().mode(), CoordinateMode::SMOOTH);
}

#[test]
fn smooth_interpolating_handles_land_each_interior_rest_position_on_its_target() {
    let (engine, points) = engine(12, CoordinateMode::SMOOTH);
    let deformer = engine.deformer();
    let interior: Vec<usize> = (0..points.len())
        .filter(|&i| deformer.point_kind(i) == PointKind::Interior)
        .collect();
    // Any point moves every interior point's effective position.
    let moving = engine.moving_effective_points(&[interior[0]], HandleMode::Interpolating);
    assert_eq!(moving, interior);
    let targets: Vec<DVec3> = points
        .iter()
        .enumerate()
        .map(|(i, &p)| p + step(i, 2))
        .collect();
    let effective = deformer
        .effective_points(&targets, HandleMode::Interpolating)
        .unwrap();
    for &k in &interior {
        let alpha = deformer.coordinates_at(points[k]);
        let landed: DVec3 = alpha.iter().zip(&effective).map(|(&w, &q)| q * w).sum();
        assert!(landed.distance(targets[k]) < 1e-9, "point {k}: {landed}");
    }
    // The paper's handles would not land it: in the smooth mode α_k(q_k) is not ½.
    let paper = deformer
        .effective_points(&targets, HandleMode::Paper)
        .unwrap();
    let k = interior[0];
    let alpha = deformer.coordinates_at(points[k]);
    let landed: DVec3 = alpha.iter().zip(&paper).map(|(&w, &q)| q * w).sum();
    assert!(landed.distance(targets[k]) > 1e-3);
}
