//! The solver on a tube made here: a rigid motion of the held vertices moves the whole tube by
//! it, a bend lowers the energy at every step and keeps the edges' lengths, and the rotation
//! fit finds rotations.

use super::rotation::nearest_rotation;
use super::{ArapSolver, RigidError};
use glam::{DMat3, DQuat, DVec3};

const RINGS: usize = 41;
const SEGMENTS: usize = 16;
const LENGTH: f64 = 10.0;

/// A tube of radius 1 along x from 0 to [`LENGTH`], open at both ends.
fn tube() -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut positions = Vec::new();
    for ring in 0..RINGS {
        let x = LENGTH * ring as f64 / (RINGS - 1) as f64;
        for s in 0..SEGMENTS {
            let angle = std::f64::consts::TAU * s as f64 / SEGMENTS as f64;
            positions.push(DVec3::new(x, angle.cos(), angle.sin()));
        }
    }
    let index = |ring: usize, s: usize| (ring * SEGMENTS + s % SEGMENTS) as u32;
    let mut triangles = Vec::new();
    for ring in 0..RINGS - 1 {
        for s in 0..SEGMENTS {
            let (a, b) = (index(ring, s), index(ring, s + 1));
            let (c, d) = (index(ring + 1, s), index(ring + 1, s + 1));
            triangles.push([a, b, d]);
            triangles.push([a, d, c]);
        }
    }
    (positions, triangles)
}

fn edge_lengths(positions: &[DVec3], triangles: &[[u32; 3]]) -> Vec<f64> {
    triangles
        .iter()
        .flat_map(|&[a, b, c]| [(a, b), (b, c), (c, a)])
        .map(|(i, j)| positions[i as usize].distance(positions[j as usize]))
        .collect()
}

/// The root mean square of the edges' relative change of length.
fn rms_strain(rest: &[DVec3], posed: &[DVec3], triangles: &[[u32; 3]]) -> f64 {
    let (before, after) = (
        edge_lengths(rest, triangles),
        edge_lengths(posed, triangles),
    );
    let sum: f64 = before
        .iter()
        .zip(&after)
        .map(|(b, a)| ((a - b) / b).powi(2))
        .sum();
    (sum / before.len() as f64).sqrt()
}

#[test]
fn a_rigid_motion_of_the_held_vertices_moves_the_whole_mesh_by_it() {
    let (rest, triangles) = tube();
    let held: Vec<bool> = rest.iter().map(|p| p.x < 1.0 || p.x > 9.0).collect();
    let mut solver = ArapSolver::new(&rest, &triangles, &held).unwrap();
    let turn = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, -0.5).normalize(), 1.1);
    let motion = |p: DVec3| turn * p + DVec3::new(3.0, -7.0, 0.25);
    let mut positions: Vec<DVec3> = rest.iter().map(|&p| motion(p)).collect();
    solver.solve(&mut positions, 5).unwrap();
    for (p, &r) in positions.iter().zip(&rest) {
        assert!(p.distance(motion(r)) < 1e-9, "{p} vs {}", motion(r));
    }
}

#[test]
fn a_bend_lowers_the_energy_at_every_step_and_keeps_the_edges_lengths() {
    let (rest, triangles) = tube();
    // The first fifth stays, the last fifth turns by 60 degrees about z around the middle.
    let held: Vec<bool> = rest.iter().map(|p| p.x < 2.0 || p.x > 8.0).collect();
    let turn = DQuat::from_rotation_z(60f64.to_radians());
    let pivot = DVec3::new(5.0, 0.0, 0.0);
    let mut positions: Vec<DVec3> = rest
        .iter()
        .map(|&p| {
            if p.x > 8.0 {
                pivot + turn * (p - pivot)
            } else {
                p
            }
        })
        .collect();
    let start_strain = rms_strain(&rest, &positions, &triangles);
    let mut solver = ArapSolver::new(&rest, &triangles, &held).unwrap();
    let mut energy = solver.energy(&positions);
    for _ in 0..40 {
        solver.solve(&mut positions, 1).unwrap();
        let next = solver.energy(&positions);
        assert!(next <= energy * (1.0 + 1e-9), "{next} after {energy}");
        energy = next;
    }
    // Bending a tube must shorten its inner side and stretch its outer one: a 60 degree turn
    // over 6 radii strains the extreme fibres by about a sixth. Moving only the held end (the
    // start) tears the edges next to it by more than 100%.
    let strain = rms_strain(&rest, &positions, &triangles);
    assert!(
        strain < 0.08 && strain < start_strain / 10.0,
        "RMS edge strain {strain} (from {start_strain})"
    );
    for (p, (&r, &h)) in positions.iter().zip(rest.iter().zip(&held)) {
        if h {
            let target = if r.x > 8.0 {
                pivot + turn * (r - pivot)
            } else {
                r
            };
            assert_eq!(*p, target, "held vertices stay where they were put");
        }
    }
}

#[test]
fn wrong_counts_are_refused() {
    let (rest, triangles) = tube();
    let error = ArapSolver::new(&rest, &triangles, &[true; 3]).unwrap_err();
    assert!(matches!(error, RigidError::VertexCount { given: 3, .. }));
    let held = vec![false; rest.len()];
    let mut solver = ArapSolver::new(&rest, &triangles, &held).unwrap();
    let error = solver.solve(&mut [DVec3::ZERO; 2], 1).unwrap_err();
    assert!(matches!(error, RigidError::VertexCount { given: 2, .. }));
    assert_eq!(solver.vertex_count(), rest.len());
}

#[test]
fn the_nearest_rotation_of_a_stretched_rotation_is_that_rotation() {
    let rotation = DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -1.2, 2.5);
    let stretched = DMat3::from_quat(rotation) * DMat3::from_diagonal(DVec3::new(3.0, 0.5, 1.5));
    for start in [DQuat::IDENTITY, DQuat::from_rotation_y(2.0)] {
        let found = nearest_rotation(&stretched, start);
        assert!(
            found.angle_between(rotation) < 1e-9,
            "{found} vs {rotation}"
        );
    }
    assert_eq!(nearest_rotation(&DMat3::ZERO, rotation), rotation);
}
