//! Points inserted near a face or an edge of partition 1 (issue 19): the partition stays a
//! conforming tiling without slivers, the coordinates stay continuous, incremental edits equal
//! rebuilds, and points in general position keep Algorithm 2's cells and coordinates.

use super::common::{
    assert_conforming, face_counts, jitter, max_abs_difference, random_points, random_vertices,
};
use crate::mvc::{HullMvc, MvcScratch};
use crate::partition::SLIVER_VOLUME_RATIO;
use crate::predicates::orient3d;
use crate::tetrahedron::{quality, volume};
use crate::{ChangedVertices, Deformer};
use glam::{DMat3, DVec3};

/// The relative distances to a face or an edge the insertions are tried at, in diagonals of the
/// control points' bounding box: every decade from 1e-15 to 1e-3.
fn relative_distances() -> impl Iterator<Item = f64> {
    (3..=15).map(|e| 10f64.powi(-e))
}

/// Seeded layouts with hull and interior points interleaved: jittered box corners, or points on
/// a sphere, with a few well-spread interior points, shuffled together.
fn layout(rng: &mut fastrand::Rng, kind: usize) -> Vec<DVec3> {
    let mut points: Vec<DVec3> = match kind % 2 {
        0 => random_points(rng, 0),
        _ => (0..14)
            .map(|_| (jitter(rng, 1.0) + DVec3::splat(1e-3)).normalize() * 1.2)
            .collect(),
    };
    points.extend((0..2 + kind % 3).map(|_| jitter(rng, 0.35)));
    rng.shuffle(&mut points);
    points
}

/// The lowest quality of the cells of partition 1.
fn worst_quality(deformer: &Deformer) -> f64 {
    deformer.worst_cell_quality().unwrap_or(1.0)
}

fn cell_quality(deformer: &Deformer, cell: [u32; 4]) -> f64 {
    quality(cell.map(|i| deformer.normalized_points()[i as usize]))
}

/// Unit vector perpendicular to `axis`, in a seeded direction.
fn perpendicular(rng: &mut fastrand::Rng, axis: DVec3) -> DVec3 {
    let axis = axis.normalize();
    let random = jitter(rng, 1.0);
    (random - axis * random.dot(axis)).normalize()
}

fn diagonal_of(points: &[DVec3]) -> f64 {
    let (lo, hi) = points.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    lo.distance(hi)
}

/// The coordinates of points 1e-7 either side of every face through control point `point`
/// (at its centroid and three points towards its corners) differ by at most 1e-5.
fn assert_continuous_around(deformer: &Deformer, point: u32, context: &str) {
    let points = deformer.points();
    for (face, count) in face_counts(deformer.partition()) {
        if count != 2 || !face.contains(&point) {
            continue;
        }
        let [a, b, c] = face.map(|i| points[i as usize]);
        let normal = (b - a).cross(c - a).normalize();
        for bary in [
            [1.0 / 3.0; 3],
            [0.6, 0.2, 0.2],
            [0.2, 0.6, 0.2],
            [0.2, 0.2, 0.6],
        ] {
            let on_face = a * bary[0] + b * bary[1] + c * bary[2];
            let front = deformer.coordinates_at(on_face + normal * 1e-7);
            let back = deformer.coordinates_at(on_face - normal * 1e-7);
            let jump = max_abs_difference(&front, &back);
            assert!(
                jump <= 1e-5,
                "{context}: coordinates jump by {jump} across face {face:?} at {bary:?}"
            );
        }
    }
}

/// Inserts `p` incrementally and checks everything issue 19 asks of the result; returns the
/// worst quality of the cells it made.
fn insert_and_check(deformer: &Deformer, p: DVec3, context: &str) -> f64 {
    let mut edited = deformer.clone();
    let paper = edited.coordinates().paper();
    let before = paper.expect("the paper's mode").cells().to_vec();
    let change = edited
        .insert_point(p)
        .unwrap_or_else(|e| panic!("{context}: {e}"));
    assert!(!change.hull_changed, "{context}: {p} is not interior");
    let index = edited.points().len() as u32 - 1;
    assert_conforming(&edited, context);
    assert_continuous_around(&edited, index, context);
    let floor = worst_quality(deformer).min(QUALITY_BOUND);
    assert!(
        worst_quality(&edited) >= floor,
        "{context}: a new cell is worse than {floor}"
    );

    // Incremental: only vertices of removed cells were recomputed, and the result is the
    // rebuild's, cell for cell.
    let ChangedVertices::Some(changed) = &change.vertices else {
        panic!("{context}: an interior insertion recomputed every vertex");
    };
    for (v, cell) in before.iter().enumerate() {
        let stale = change.cells.removed.contains(cell);
        assert_eq!(
            changed.contains(&(v as u32)),
            stale && !edited.coordinates().is_outside(v),
            "{context}: vertex {v}"
        );
    }
    let rebuilt = Deformer::new(edited.rest_vertices(), edited.points())
        .expect("points an insertion accepted rebuild");
    assert_eq!(
        edited.partition().cells().collect::<Vec<_>>(),
        rebuilt.partition().cells().collect::<Vec<_>>(),
        "{context}: incremental cells differ from the rebuild's"
    );
    let worst = max_abs_difference(
        &edited.coordinates().to_dense(),
        &rebuilt.coordinates().to_dense(),
    );
    assert!(worst < 1e-12, "{context}: incremental differs by {worst}");
    change
        .cells
        .added
        .iter()
        .filter_map(|&id| edited.partition().cell(id))
        .map(|cell| cell_quality(&edited, cell))
        .fold(f64::INFINITY, f64::min)
}

/// Every cell an insertion below makes has at least this quality, whatever the distance: a
/// tenth of that of the cells around it ([`DECENT`]), which a point on their face a seventh of
/// the way from an edge would give them anyway.
const QUALITY_BOUND: f64 = DECENT / 10.0;

/// The cells a test point is placed next to have at least this quality, so that what is
/// measured is the new point's effect.
const DECENT: f64 = 0.05;

/// ... and heights over the faces the point is near of at least this many diagonals: then even
/// 1e-3 diagonals is within 1% of the cell's height, which the rule counts as near
/// ([`SLIVER_VOLUME_RATIO`]). In smaller cells, proportionally smaller distances are near.
const LARGE: f64 = 0.12;

/// The height of `cell` over its face opposite corner `k`.
fn height(deformer: &Deformer, cell: [u32; 4], k: usize) -> f64 {
    let corners = cell.map(|i| deformer.normalized_points()[i as usize]);
    let [a, b, c] = [1, 2, 3].map(|o| corners[(k + o) % 4]);
    3.0 * volume(corners).abs() / ((b - a).cross(c - a).length() / 2.0)
}

#[test]
fn points_near_a_face_or_an_edge_are_inserted_as_if_on_it() {
    let mut rng = fastrand::Rng::with_seed(19);
    let mut tried = [0; 2];
    let mut lowest: f64 = 1.0;
    for kind in 0..6 {
        let points = layout(&mut rng, kind);
        let vertices = random_vertices(&mut rng, &points, 200);
        let deformer = Deformer::new(&vertices, &points).unwrap();
        assert_conforming(&deformer, "layout");
        let diagonal = diagonal_of(&points);
        let normalized_diagonal = diagonal_of(deformer.normalized_points());
        // Decent, and large over the faces of `cell` that contain all of `near`.
        let suitable = |cell: [u32; 4], near: &[u32]| {
            cell_quality(&deformer, cell) >= DECENT
                && (0..4)
                    .filter(|&k| !near.contains(&cell[k]))
                    .all(|k| height(&deformer, cell, k) >= LARGE * normalized_diagonal)
        };
        let cells: Vec<[u32; 4]> = deformer.partition().cells().map(|(_, c)| c).collect();

        // Faces shared by two suitable cells, and interior edges whose whole ring is suitable.
        let faces: Vec<[u32; 3]> = face_counts(deformer.partition())
            .into_iter()
            .filter(|&(face, n)| {
                n == 2
                    && cells
                        .iter()
                        .filter(|c| face.iter().all(|v| c.contains(v)))
                        .all(|&c| suitable(c, &face))
            })
            .map(|(face, _)| face)
            .collect();
        let hull_edges: Vec<[u32; 2]> = deformer
            .hull_triangles()
            .iter()
            .flat_map(|t| (0..3).map(move |e| [t[e].min(t[(e + 1) % 3]), t[e].max(t[(e + 1) % 3])]))
            .collect();
        let edges: Vec<[u32; 2]> = deformer
            .partition()
            .edges()
            .into_iter()
            .filter(|e| !hull_edges.contains(e))
            .filter(|e| {
                cells
                    .iter()
                    .filter(|c| c.contains(&e[0]) && c.contains(&e[1]))
                    .all(|&c| suitable(c, e))
            })
            .collect();
        assert!(
            !faces.is_empty() && !edges.is_empty(),
            "layout {kind}: {} faces, {} edges",
            faces.len(),
            edges.len()
        );

        for distance in relative_distances() {
            let side = if rng.bool() { 1.0 } else { -1.0 };
            let offset = distance * diagonal * side;

            let face = faces[rng.usize(..faces.len())];
            let [a, b, c] = face.map(|i| points[i as usize]);
            let weights = DVec3::new(rng.f64(), rng.f64(), rng.f64()) * 0.4 + 0.2;
            let weights = weights / weights.element_sum();
            let normal = (b - a).cross(c - a).normalize();
            let p = a * weights.x + b * weights.y + c * weights.z + normal * offset;
            let context = format!("layout {kind}, {distance:e} from face {face:?}");
            lowest = lowest.min(insert_and_check(&deformer, p, &context));
            tried[0] += 1;

            let [u, v] = edges[rng.usize(..edges.len())].map(|i| points[i as usize]);
            let t = 0.3 + 0.4 * rng.f64();
            let p = u + (v - u) * t + perpendicular(&mut rng, v - u) * offset.abs();
            let context = format!("layout {kind}, {distance:e} from edge {u}-{v}");
            lowest = lowest.min(insert_and_check(&deformer, p, &context));
            tried[1] += 1;
        }
    }
    assert_eq!(tried, [6 * 13; 2]);
    assert!(
        lowest >= QUALITY_BOUND,
        "an insertion made a cell of quality {lowest}"
    );
}

#[test]
fn the_issue_box_gets_sixteen_cells_and_no_tear() {
    let mut points: Vec<DVec3> = (0..8)
        .map(|i| {
            DVec3::new(
                if i & 1 == 0 { -1.0 } else { 1.0 },
                if i & 2 == 0 { -1.0 } else { 1.0 },
                if i & 4 == 0 { -1.0 } else { 1.0 },
            )
        })
        .collect();
    points.push(DVec3::ZERO);
    for (p, cells) in [
        (DVec3::new(0.5, 0.5, 0.0), 16),
        (DVec3::new(0.5, 0.5 + 1e-12, 0.0), 16),
        (DVec3::new(0.5, 0.5 - 1e-9, 0.0), 16),
    ] {
        let mut with_point = points.clone();
        with_point.push(p);
        let deformer = Deformer::new(&[], &with_point).unwrap();
        let context = format!("point {p}");
        assert_eq!(deformer.partition().convex_count(), cells, "{context}");
        assert_conforming(&deformer, &context);
        assert_continuous_around(&deformer, 9, &context);
        // Across the plane x = y of the face (0,0,0), (1,1,1), (1,1,-1), away from the point
        // too: 0.48 apart before.
        let across = DVec3::new(1.0, -1.0, 0.0).normalize() * 1e-7;
        for on_face in [
            DVec3::new(0.55, 0.55, 0.05),
            DVec3::new(0.6, 0.6, -0.2),
            DVec3::new(0.4, 0.4, 0.0),
        ] {
            let jump = max_abs_difference(
                &deformer.coordinates_at(on_face + across),
                &deformer.coordinates_at(on_face - across),
            );
            assert!(jump <= 1e-5, "{context}: jump {jump} at {on_face}");
        }
        assert!(worst_quality(&deformer) >= QUALITY_BOUND, "{context}");
    }
}

/// Algorithm 2 of the paper as written, by brute force over all cells: the first interior
/// point cones the hull triangles, every later one splits each cell whose closed tetrahedron
/// contains it into the cones to the faces it is not on. Also returns the lowest ratio of a
/// cell's volume to that of the cell it was cut from, over the later insertions.
fn algorithm_2(deformer: &Deformer) -> (Vec<[u32; 4]>, f64) {
    let points = deformer.normalized_points();
    let mut cells: Vec<[u32; 4]> = Vec::new();
    let mut worst_new: f64 = 1.0;
    for (n, i) in deformer.hull().interior_points().into_iter().enumerate() {
        let p = points[i as usize];
        if n == 0 {
            cells = deformer
                .hull_triangles()
                .iter()
                .map(|&[a, b, c]| [a, b, c, i])
                .collect();
            continue;
        }
        let mut next = Vec::new();
        for cell in cells {
            let signs: [f64; 4] = std::array::from_fn(|k| {
                let mut t = cell.map(|v| points[v as usize]);
                t[k] = p;
                orient3d(t[0], t[1], t[2], t[3])
            });
            if signs.iter().all(|&s| s >= 0.0) {
                for (k, &s) in signs.iter().enumerate() {
                    if s > 0.0 {
                        let mut split = cell;
                        split[k] = i;
                        let ratio = volume(split.map(|v| points[v as usize]))
                            / volume(cell.map(|v| points[v as usize]));
                        worst_new = worst_new.min(ratio);
                        next.push(split);
                    }
                }
            } else {
                next.push(cell);
            }
        }
        cells = next;
    }
    cells.sort_unstable();
    (cells, worst_new)
}

/// Eq. 6 for vertex `x`, from `cells` found by brute force: half the hull's mean value
/// coordinates and half the barycentric coordinates in the cell containing `x` (the hull's
/// alone outside it or without cells).
fn reference_row(deformer: &Deformer, cells: &[[u32; 4]], x: DVec3) -> Vec<f64> {
    let points = deformer.normalized_points();
    let x = deformer.hull().frame().normalized_from_user(x);
    let mvc = HullMvc::new(deformer.hull(), points);
    let mut hull = vec![0.0; mvc.columns().len()];
    mvc.weights(x, &mut MvcScratch::default(), &mut hull);
    let barycentric = |cell: &[u32; 4]| {
        let [a, b, c, d] = cell.map(|v| points[v as usize]);
        let l = DMat3::from_cols(b - a, c - a, d - a).inverse() * (x - a);
        [1.0 - l.x - l.y - l.z, l.x, l.y, l.z]
    };
    let inside = cells
        .iter()
        .map(|cell| (cell, barycentric(cell)))
        .max_by(|a, b| {
            let low = |w: &[f64; 4]| w.iter().copied().fold(f64::INFINITY, f64::min);
            low(&a.1).total_cmp(&low(&b.1))
        })
        .filter(|(_, w)| w.iter().all(|&w| w >= -1e-12));
    let mut row = vec![0.0; points.len()];
    let hull_share = if inside.is_some() { 0.5 } else { 1.0 };
    for (&column, w) in mvc.columns().iter().zip(hull) {
        row[column as usize] += hull_share * w;
    }
    if let Some((cell, weights)) = inside {
        for (&v, w) in cell.iter().zip(weights) {
            row[v as usize] += 0.5 * w.max(0.0);
        }
    }
    row
}

#[test]
fn points_in_general_position_keep_algorithm_2s_cells_and_coordinates() {
    let mut rng = fastrand::Rng::with_seed(20);
    let mut general = 0;
    for attempt in 0..40 {
        let mut points = random_points(&mut rng, 2 + attempt % 6);
        rng.shuffle(&mut points);
        let vertices = random_vertices(&mut rng, &points, 300);
        let deformer = Deformer::new(&vertices, &points).unwrap();
        let (expected, worst_new) = algorithm_2(&deformer);
        // General position: no cell of Algorithm 2 is a sliver.
        if worst_new < SLIVER_VOLUME_RATIO {
            continue;
        }
        general += 1;
        let mut cells: Vec<[u32; 4]> = deformer.partition().cells().map(|(_, c)| c).collect();
        cells.sort_unstable();
        assert_eq!(cells, expected, "attempt {attempt}");
        let dense = deformer.coordinates().to_dense();
        let m = points.len();
        for (v, &x) in vertices.iter().enumerate() {
            let expected = reference_row(&deformer, &cells, x);
            let difference = max_abs_difference(&dense[v * m..(v + 1) * m], &expected);
            assert!(
                difference < 1e-9,
                "attempt {attempt}, vertex {v}: {difference}"
            );
        }
    }
    assert!(general >= 20, "only {general} layouts in general position");
}
