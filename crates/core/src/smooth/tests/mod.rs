//! The smooth mode's properties (issue 20), on seeded layouts whose hull and interior points are
//! interleaved in the list. The computation paths (the SIMD kernels against the scalar path,
//! one thread against many, the stored `f32` weights against `f64`) are compared in `paths`.

mod paths;

use super::*;
use crate::block::block_points;
use crate::block::{BLOCK, BlockRow, lanes, used_lanes};
use crate::control_point_layouts::surrounding_points;
use crate::hull::ConvexHull;
use crate::mvc::FACE_TOLERANCE_RELATIVE;
use crate::smooth::lme_batch::{LmeBatchScratch, UPDATE_ROUNDING, every_kernel};
use crate::smooth::newton::{
    CERTIFIED_L1, Problem, RESIDUAL_TOLERANCE_RELATIVE, evaluation_rounding,
};
use crate::{CoordinateMode, Deformer, PointKind};
use glam::DVec3;
use std::sync::Arc;

fn random(rng: &mut fastrand::Rng) -> DVec3 {
    DVec3::new(rng.f64(), rng.f64(), rng.f64())
}

/// Eight jittered corners around `[-1, 1]³` and `interior` points in `[-0.7, 0.7]³`, shuffled
/// together.
fn layout(rng: &mut fastrand::Rng, interior: usize) -> Vec<DVec3> {
    let mut points: Vec<DVec3> = (0..8)
        .map(|i| {
            let corner = DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64);
            (corner * 2.0 - 1.0) + (random(rng) - 0.5) * 0.2
        })
        .collect();
    points.extend((0..interior).map(|_| (random(rng) - 0.5) * 1.4));
    rng.shuffle(&mut points);
    points
}

fn smooth(points: &[DVec3], locality: f64) -> SmoothPointCoordinates {
    let hull = ConvexHull::new(points).unwrap();
    SmoothPointCoordinates::new(points, &hull, locality).unwrap()
}

fn alpha(coordinates: &SmoothPointCoordinates, x: DVec3) -> Vec<f64> {
    let mut row = vec![0.0; coordinates.point_count()];
    coordinates.weights(x, &mut SmoothScratch::default(), &mut row);
    row
}

fn lme_weights(lme: &LocalMaxEntropy, x: DVec3) -> (Vec<f64>, Solution) {
    let mut row = vec![0.0; lme.node_count()];
    let solution = lme.weights(x, &mut LmeScratch::default(), &mut row);
    (row, solution)
}

fn reproduced(row: &[f64], points: &[DVec3]) -> DVec3 {
    row.iter().zip(points).map(|(&w, &q)| q * w).sum()
}

/// The largest `|n · x − offset|`-signed height of `x` above the hull's planes: negative inside.
fn height_above_hull(points: &[DVec3], x: DVec3) -> f64 {
    let hull = ConvexHull::new(points).unwrap();
    hull.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| points[v as usize]);
            let n = (b - a).cross(c - a).normalize();
            n.dot(x - a)
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

fn diagonal(points: &[DVec3]) -> f64 {
    let (lo, hi) = points.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    lo.distance(hi)
}

#[test]
fn unity_linear_precision_and_positivity_on_interleaved_layouts() {
    let mut rng = fastrand::Rng::with_seed(1);
    for (interior, locality) in [(0, 2.0), (1, 0.5), (3, 2.0), (8, 6.0), (15, 2.0)] {
        let points = layout(&mut rng, interior);
        let coordinates = smooth(&points, locality);
        let diagonal = diagonal(&points);
        let xs: Vec<DVec3> = (0..300)
            .map(|i| (random(&mut rng) - 0.5) * if i % 10 == 0 { 4.0 } else { 1.9 })
            .chain(points.iter().copied())
            .collect();
        let dense = coordinates.weights_of(&xs);
        for (row, &x) in dense.chunks(points.len()).zip(&xs) {
            let sum: f64 = row.iter().sum();
            assert!((sum - 1.0).abs() < 1e-12, "{x}: sum {sum}");
            let error = reproduced(row, &points).distance(x);
            assert!(error <= 1e-9 * diagonal, "{x}: reproduced within {error}");
            if height_above_hull(&points, x) <= 0.0 {
                assert!(row.iter().all(|&w| w >= -1e-15), "{x}: {row:?}");
            }
        }
    }
}

#[test]
fn reordering_the_interior_points_permutes_the_columns_and_nothing_else() {
    let mut rng = fastrand::Rng::with_seed(2);
    let points = layout(&mut rng, 6);
    let hull = ConvexHull::new(&points).unwrap();
    let interior = hull.interior_points();
    let mut shuffled = interior.clone();
    while shuffled == interior {
        rng.shuffle(&mut shuffled);
    }
    // Point `interior[k]` moves to slot `shuffled[k]`.
    let mut reordered = points.clone();
    for (&from, &to) in interior.iter().zip(&shuffled) {
        reordered[to as usize] = points[from as usize];
    }
    let (a, b) = (smooth(&points, 2.0), smooth(&reordered, 2.0));
    let column = |i: usize| {
        interior
            .iter()
            .position(|&k| k as usize == i)
            .map_or(i, |k| shuffled[k] as usize)
    };
    let xs: Vec<DVec3> = (0..200).map(|_| (random(&mut rng) - 0.5) * 3.0).collect();
    let (dense_a, dense_b) = (a.weights_of(&xs), b.weights_of(&xs));
    let m = points.len();
    for (row_a, row_b) in dense_a.chunks(m).zip(dense_b.chunks(m)) {
        for (i, &w) in row_a.iter().enumerate() {
            assert!(
                (w - row_b[column(i)]).abs() < 1e-12,
                "{row_a:?} vs {row_b:?}"
            );
        }
    }
}

/// `max |α(x + h) − 2 α(x) + α(x − h)| / h²` over every coordinate and every sample at spacing
/// `h` along the segments, from `coordinates(samples)` (row-major, `m` per sample).
fn second_difference(
    segments: &[(DVec3, DVec3)],
    h: f64,
    m: usize,
    coordinates: impl Fn(&[DVec3]) -> Vec<f64>,
) -> f64 {
    let mut worst: f64 = 0.0;
    for &(a, b) in segments {
        let steps = (a.distance(b) / h) as usize;
        let direction = (b - a).normalize();
        let samples: Vec<DVec3> = (0..=steps)
            .map(|i| a + direction * (i as f64 * h))
            .collect();
        let rows = coordinates(&samples);
        for i in 1..steps {
            for k in 0..m {
                let at = |j: usize| rows[j * m + k];
                let second = at(i + 1) - 2.0 * at(i) + at(i - 1);
                worst = worst.max(second.abs() / (h * h));
            }
        }
    }
    worst
}

#[test]
fn along_lines_through_the_hull_smooth_mode_is_smooth_and_the_paper_mode_is_not() {
    let mut rng = fastrand::Rng::with_seed(3);
    let points = layout(&mut rng, 5);
    let diagonal = diagonal(&points);
    let segments: Vec<(DVec3, DVec3)> = (0..3)
        .map(|_| (random(&mut rng) - 0.5, random(&mut rng) - 0.5))
        .map(|(a, b)| (a, a + (b - a).normalize() * 0.8))
        .collect();
    let m = points.len();
    // Both through the engine's seam: a deformer of the samples in each mode.
    let points = &points;
    let in_mode = |mode: CoordinateMode| {
        move |xs: &[DVec3]| {
            let deformer = Deformer::with_mode(xs, points, mode).unwrap();
            deformer.coordinates().to_dense()
        }
    };
    let (smooth_mode, paper_mode) = (
        in_mode(CoordinateMode::SMOOTH),
        in_mode(CoordinateMode::Paper),
    );
    let [smooth_coarse, smooth_fine, paper_coarse, paper_fine] = [
        (1e-3, &smooth_mode as &dyn Fn(&[DVec3]) -> Vec<f64>),
        (1e-4, &smooth_mode),
        (1e-3, &paper_mode),
        (1e-4, &paper_mode),
    ]
    .map(|(h, f)| second_difference(&segments, h * diagonal, m, f));
    // Bounded second derivatives: the same maximum at both spacings.
    assert!(
        smooth_fine <= 1.1 * smooth_coarse,
        "smooth: {smooth_coarse} at 1e-3, {smooth_fine} at 1e-4"
    );
    // A crease: the second difference grows as 1/h.
    assert!(
        paper_fine >= 5.0 * paper_coarse,
        "paper: {paper_coarse} at 1e-3, {paper_fine} at 1e-4"
    );
}

/// The weights by the formula, the plainest way: Newton from 0 with backtracking, Cramer's rule,
/// to a residual far below the solver's.
fn independent_lme(points: &[DVec3], beta: f64, p: DVec3) -> Vec<f64> {
    let u: Vec<DVec3> = points.iter().map(|&q| q - p).collect();
    let weights = |lambda: DVec3| {
        let f: Vec<f64> = u.iter().map(|&u| lambda.dot(u) - beta * u.dot(u)).collect();
        let top = f.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let e: Vec<f64> = f.iter().map(|&f| (f - top).exp()).collect();
        let z: f64 = e.iter().sum();
        (e.iter().map(|&e| e / z).collect::<Vec<f64>>(), top + z.ln())
    };
    let mut lambda = DVec3::ZERO;
    for _ in 0..100 {
        let (w, log_z) = weights(lambda);
        let s: DVec3 = w.iter().zip(&u).map(|(&w, &u)| u * w).sum();
        if s.length() < 1e-14 {
            return w;
        }
        let mut j = [[0.0; 3]; 3];
        for (&w, &u) in w.iter().zip(&u) {
            for (r, row) in j.iter_mut().enumerate() {
                for (c, entry) in row.iter_mut().enumerate() {
                    *entry += w * (u[r] - s[r]) * (u[c] - s[c]);
                }
            }
        }
        let det = |m: [[f64; 3]; 3]| {
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        };
        let d = det(j);
        let step = DVec3::from_array(std::array::from_fn(|c| {
            let mut replaced = j;
            for (r, row) in replaced.iter_mut().enumerate() {
                row[c] = s[r];
            }
            det(replaced) / d
        }));
        let mut t = 1.0;
        // Rounding allowed: near the minimum log Z no longer decreases visibly.
        while weights(lambda - step * t).1 > log_z + 1e-15 && t > 1e-10 {
            t *= 0.5;
        }
        lambda -= step * t;
    }
    panic!("the independent Newton did not converge at {p}");
}

#[test]
fn away_from_the_boundary_the_weights_are_those_of_an_independent_newton() {
    let mut rng = fastrand::Rng::with_seed(4);
    for (interior, locality) in [(2, 0.5), (6, 2.0), (12, 6.0)] {
        let points = layout(&mut rng, interior);
        let coordinates = smooth(&points, locality);
        let lme = coordinates.lme();
        let diagonal = diagonal(&points);
        let mut tested = 0;
        while tested < 100 {
            let x = (random(&mut rng) - 0.5) * 2.0;
            if height_above_hull(&points, x) > -0.05 * diagonal {
                continue;
            }
            let (row, solution) = lme_weights(lme, x);
            assert!(solution.converged && !solution.on_boundary);
            let expected = independent_lme(&points, lme.beta(), x);
            for (a, b) in row.iter().zip(&expected) {
                assert!((a - b).abs() < 1e-9, "{x}: {row:?} vs {expected:?}");
            }
            tested += 1;
        }
    }
}

#[test]
fn on_hull_triangles_the_coordinates_are_their_barycentric_ones() {
    let mut rng = fastrand::Rng::with_seed(5);
    let points = layout(&mut rng, 4);
    let hull = ConvexHull::new(&points).unwrap();
    let coordinates = smooth(&points, 2.0);
    for t in &hull.triangles {
        for k in 0..6 {
            let w = match k {
                0 => DVec3::new(0.5, 0.5, 0.0),
                1 => DVec3::new(0.0, 0.3, 0.7),
                _ => random(&mut rng),
            };
            let w = w / (w.x + w.y + w.z);
            let x = points[t[0] as usize] * w.x
                + points[t[1] as usize] * w.y
                + points[t[2] as usize] * w.z;
            let row = alpha(&coordinates, x);
            let mut expected = vec![0.0; points.len()];
            for (&corner, weight) in t.iter().zip(w.to_array()) {
                expected[corner as usize] = weight;
            }
            for (a, b) in row.iter().zip(&expected) {
                assert!((a - b).abs() < 1e-12, "{x}: {row:?} vs {expected:?}");
            }
        }
    }
}

#[test]
fn across_the_faces_of_the_default_box_the_coordinates_are_continuous() {
    let mut rng = fastrand::Rng::with_seed(6);
    let (lo, hi) = (DVec3::new(-1.0, 0.0, 2.0), DVec3::new(2.0, 1.5, 3.0));
    let mut points = surrounding_points(lo, hi);
    points.extend((0..3).map(|_| lo + (hi - lo) * random(&mut rng)));
    let coordinates = smooth(&points, 2.0);
    let hull = ConvexHull::new(&points).unwrap();
    let diagonal = diagonal(&points);
    let mut hull_row = vec![0.0; coordinates.hull_mvc().columns().len()];
    let mut lme_differs_from_mvc: f64 = 0.0;
    for t in &hull.triangles {
        let [a, b, c] = t.map(|v| points[v as usize]);
        let n = (b - a).cross(c - a).normalize();
        for _ in 0..10 {
            let w = random(&mut rng);
            let on_face = (a * w.x + b * w.y + c * w.z) / (w.x + w.y + w.z);
            let jump = |epsilon: f64| {
                let inside = alpha(&coordinates, on_face - n * epsilon);
                let outside = alpha(&coordinates, on_face + n * epsilon);
                inside
                    .iter()
                    .zip(&outside)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
            };
            let (coarse, fine) = (jump(1e-4 * diagonal), jump(1e-8 * diagonal));
            assert!(
                fine <= 1e-6 && fine <= 1e-3 * coarse + 1e-10,
                "{coarse} then {fine}"
            );
            // What a mean-value extension outside (the paper's) would jump by: half of this.
            let (lme, _) = lme_weights(coordinates.lme(), on_face);
            coordinates.hull_mvc().weights(
                on_face,
                &mut crate::mvc::MvcScratch::default(),
                &mut hull_row,
            );
            for (&column, &mvc) in coordinates.hull_mvc().columns().iter().zip(&hull_row) {
                lme_differs_from_mvc = lme_differs_from_mvc.max((lme[column as usize] - mvc).abs());
            }
        }
    }
    assert!(lme_differs_from_mvc > 0.01, "{lme_differs_from_mvc}");
}

#[test]
fn within_1e_12_of_faces_edges_and_corners_the_solves_converge_finite() {
    let mut rng = fastrand::Rng::with_seed(7);
    let layouts = [
        layout(&mut rng, 5),
        surrounding_points(DVec3::ZERO, DVec3::new(1.0, 2.0, 0.5))
            .into_iter()
            .chain([DVec3::new(0.4, 1.1, 0.3), DVec3::new(0.7, 0.2, 0.1)])
            .collect(),
    ];
    for points in layouts {
        let hull = ConvexHull::new(&points).unwrap();
        let coordinates = smooth(&points, 2.0);
        let diagonal = diagonal(&points);
        let centre = points.iter().sum::<DVec3>() / points.len() as f64;
        for t in &hull.triangles {
            let [a, b, c] = t.map(|v| points[v as usize]);
            for on_boundary in [(a + b + c) / 3.0, (a + b) * 0.5, a] {
                let inward = (centre - on_boundary).normalize();
                for distance in [0.0, 1e-14, 1e-13, 5e-13, 1e-12, 2e-12, 1e-11, 1e-9, 1e-6] {
                    for side in [1.0, -1.0] {
                        let x = on_boundary + inward * (side * distance * diagonal);
                        let (lme, solution) = lme_weights(coordinates.lme(), x);
                        assert!(solution.converged, "{x}: {solution:?}");
                        assert!(
                            solution.residual <= RESIDUAL_TOLERANCE_RELATIVE * diagonal,
                            "{x}: {solution:?}"
                        );
                        assert!(lme.iter().all(|w| w.is_finite() && *w >= 0.0), "{lme:?}");
                        let row = alpha(&coordinates, x);
                        assert!(row.iter().all(|w| w.is_finite()), "{row:?}");
                        assert!((row.iter().sum::<f64>() - 1.0).abs() < 1e-12);
                        // Within the hull's face tolerance the mean value half is the triangle's
                        // barycentric coordinates of the projection: off by the distance.
                        let error = reproduced(&row, &points).distance(x);
                        let tolerance = FACE_TOLERANCE_RELATIVE + RESIDUAL_TOLERANCE_RELATIVE;
                        assert!(error <= tolerance * diagonal, "{x}: {error}");
                    }
                }
            }
        }
    }
}

#[test]
fn at_a_hull_corner_its_coordinate_is_1_and_every_other_0() {
    let mut rng = fastrand::Rng::with_seed(13);
    let points = layout(&mut rng, 5);
    let hull = ConvexHull::new(&points).unwrap();
    let coordinates = smooth(&points, 2.0);
    for (i, &q) in points
        .iter()
        .enumerate()
        .filter(|&(i, _)| hull.is_vertex[i])
    {
        for (j, &w) in alpha(&coordinates, q).iter().enumerate() {
            assert!(
                (w - f64::from(u8::from(i == j))).abs() < 1e-12,
                "point {i}: {w} at {j}"
            );
        }
    }
}

#[test]
fn interpolating_handles_land_each_rest_position_on_its_target() {
    let mut rng = fastrand::Rng::with_seed(9);
    for locality in [1.0, 2.0, 8.0] {
        let points = layout(&mut rng, 5);
        let coordinates = smooth(&points, locality);
        let deformer = Deformer::new(&[], &points).unwrap();
        let interior: Vec<u32> = (0..points.len() as u32)
            .filter(|&i| deformer.point_kind(i as usize) == PointKind::Interior)
            .collect();
        let handles = coordinates.interpolating_handles(&interior).unwrap();
        let targets: Vec<DVec3> = points
            .iter()
            .map(|&p| p + (random(&mut rng) - 0.5) * 0.6)
            .collect();
        let effective = handles.effective_points(&targets);
        for (i, &q) in points.iter().enumerate() {
            let landed = reproduced(&alpha(&coordinates, q), &effective);
            assert!(
                landed.distance(targets[i]) < 1e-9,
                "point {i}: {landed} vs {}",
                targets[i]
            );
        }
        // With the paper's handles instead the interior points miss (the test can fail).
        let missed = interior
            .iter()
            .map(|&k| {
                reproduced(&alpha(&coordinates, points[k as usize]), &targets)
                    .distance(targets[k as usize])
            })
            .fold(0.0, f64::max);
        assert!(missed > 1e-3, "{missed}");
    }
}

#[test]
fn the_extreme_localities_converge() {
    let mut rng = fastrand::Rng::with_seed(11);
    for locality in [0.05, locality::MAX_LOCALITY] {
        let points = layout(&mut rng, 10);
        let coordinates = smooth(&points, locality);
        let diagonal = diagonal(&points);
        for _ in 0..200 {
            let x = (random(&mut rng) - 0.5) * 2.0;
            let (row, solution) = lme_weights(coordinates.lme(), x);
            assert!(solution.converged, "γ = {locality} at {x}: {solution:?}");
            let error = reproduced(&row, &points).distance(coordinates.lme().nearest_point(x));
            assert!(error <= RESIDUAL_TOLERANCE_RELATIVE * diagonal);
        }
    }
}
