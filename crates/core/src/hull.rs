//! Partition 0: the convex hull of the control points, triangulated with outward faces.
//!
//! Built incrementally with exact predicates. A point on the hull boundary that is not a corner
//! (on a hull face or edge) becomes a hull vertex: the faces around it are split so that it is a
//! corner of the triangulation. That way every control point has influence on the mesh, and the
//! boundary triangles of partition 1 are exactly the hull triangles.
//!
//! Everything is decided in the [`NormalizedFrame`] of the points, so that no result depends on
//! their units; the methods take the points in user units and map them.

use crate::error::DeformationError;
use crate::normalized_frame::NormalizedFrame;
use crate::predicates::{InTriangle, collinear, locate_in_triangle, orient3d};
use crate::validation_error::ValidationError;
use glam::DVec3;
use std::collections::HashMap;

/// Points closer than this fraction of their bounding-box diagonal are duplicates: the
/// partitions would get cells too thin to give meaningful coordinates.
pub const DUPLICATE_TOLERANCE_RELATIVE: f64 = 1e-9;

/// The triangulated boundary of the convex hull.
#[derive(Clone, Debug, PartialEq)]
pub struct ConvexHull {
    /// Triangles as control-point indices, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// `true` for control points that are hull vertices (corners or boundary points).
    pub is_vertex: Vec<bool>,
    /// The frame of the points' bounding box, which the hull's vertices span: interior points
    /// added or removed keep it.
    frame: NormalizedFrame,
}

/// Rejects point sets that cannot span a volume, naming the offending points (distances in the
/// points' units).
pub fn validate_points(points: &[DVec3]) -> Result<(), DeformationError> {
    if let Some(index) = points.iter().position(|p| !p.is_finite()) {
        return Err(DeformationError::NonFinitePoint { index });
    }
    if points.len() < 4 {
        return Err(DeformationError::TooFewPoints {
            count: points.len(),
        });
    }
    let frame = NormalizedFrame::of_points(points);
    let points = frame.all_normalized_from_user(points);
    let tolerance = duplicate_tolerance(&points);
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a].x.total_cmp(&points[b].x));
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if points[j].x - points[i].x > tolerance {
                break;
            }
            let distance = points[i].distance(points[j]);
            if distance <= tolerance {
                return Err(DeformationError::DuplicatePoints {
                    first: i.min(j),
                    second: i.max(j),
                    distance: frame.user_length(distance),
                    tolerance: frame.user_length(tolerance),
                });
            }
        }
    }
    Ok(())
}

fn duplicate_tolerance(points: &[DVec3]) -> f64 {
    let (lo, hi) = crate::normalized_frame::bounds(points).unwrap_or_default();
    lo.distance(hi) * DUPLICATE_TOLERANCE_RELATIVE
}

impl ConvexHull {
    /// The hull of `points`, which must pass [`validate_points`] (checked here too).
    pub fn new(points: &[DVec3]) -> Result<Self, DeformationError> {
        validate_points(points)?;
        let frame = NormalizedFrame::of_points(points);
        let points = &frame.all_normalized_from_user(points);
        let simplex = initial_simplex(points)?;
        let mut triangles = simplex_faces(points, simplex);
        for (i, &p) in points.iter().enumerate() {
            if !simplex.contains(&(i as u32)) {
                add_beyond(&mut triangles, points, i as u32, p);
            }
        }
        let mut hull = Self {
            is_vertex: vec![false; points.len()],
            triangles,
            frame,
        };
        hull.refresh_vertices();
        for i in 0..points.len() {
            if !hull.is_vertex[i] {
                hull.split_faces_containing(points, i as u32);
            }
        }
        hull.refresh_vertices();
        Ok(hull)
    }

    /// The frame every computation on these points runs in.
    pub fn frame(&self) -> NormalizedFrame {
        self.frame
    }

    /// `points` (in user units, the ones the hull was built from) in [`ConvexHull::frame`]:
    /// what the partitions and the coordinates are computed on.
    pub fn normalized(&self, points: &[DVec3]) -> Vec<DVec3> {
        self.frame.all_normalized_from_user(points)
    }

    fn refresh_vertices(&mut self) {
        self.is_vertex.fill(false);
        for t in &self.triangles {
            for &v in t {
                self.is_vertex[v as usize] = true;
            }
        }
    }

    /// Makes a boundary point a hull vertex by coning it to the edges of every face that contains
    /// it (three triangles for a face-interior point, two on each side of an edge).
    fn split_faces_containing(&mut self, points: &[DVec3], index: u32) {
        let p = points[index as usize];
        let mut split = Vec::new();
        self.triangles.retain(|&t| {
            let corners = t.map(|v| points[v as usize]);
            if orient3d(corners[0], corners[1], corners[2], p) != 0.0 {
                return true;
            }
            match locate_in_triangle(corners, p) {
                InTriangle::Outside => true,
                InTriangle::Inside { on_edge } => {
                    for e in 0..3 {
                        if !on_edge[e] {
                            split.push([t[e], t[(e + 1) % 3], index]);
                        }
                    }
                    false
                }
            }
        });
        self.triangles.extend(split);
    }

    /// Control points strictly inside the hull, in insertion order: the points partition 1 is
    /// built from.
    pub fn interior_points(&self) -> Vec<u32> {
        (0..self.is_vertex.len() as u32)
            .filter(|&i| !self.is_vertex[i as usize])
            .collect()
    }

    /// Whether `p` is strictly inside the hull of `points` (not on its boundary), decided
    /// exactly in the hull's frame.
    pub fn strictly_contains(&self, points: &[DVec3], p: DVec3) -> bool {
        let p = self.frame.normalized_from_user(p);
        self.triangles.iter().all(|t| {
            let [a, b, c] = t.map(|v| self.frame.normalized_from_user(points[v as usize]));
            orient3d(a, b, c, p) > 0.0
        })
    }

    /// Volume enclosed by the hull of `points`, in their units (infinite beyond `f64`).
    #[cfg(test)]
    pub fn volume(&self, points: &[DVec3]) -> f64 {
        self.frame
            .user_volume(self.normalized_volume(&self.normalized(points)))
    }

    /// Volume enclosed by the hull of `normalized` points, in the frame.
    pub(crate) fn normalized_volume(&self, normalized: &[DVec3]) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|v| normalized[v as usize]);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// Checks the hull against `points` (user units), exactly in its frame: a closed surface of
    /// non-degenerate triangles, each with no point beyond it, `is_vertex` flagging exactly
    /// their corners, and no point on the boundary that is not a corner. Debug builds run it
    /// after every edit.
    #[cfg(test)]
    pub fn validate(&self, points: &[DVec3]) -> Result<(), ValidationError> {
        self.validate_normalized(&self.normalized(points))
    }

    /// [`ConvexHull::validate`] of points already in the frame.
    pub(crate) fn validate_normalized(&self, points: &[DVec3]) -> Result<(), ValidationError> {
        if self.is_vertex.len() != points.len() {
            return Err(ValidationError::PointCount {
                flags: self.is_vertex.len(),
                points: points.len(),
            });
        }
        let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
        for (t, triangle) in self.triangles.iter().enumerate() {
            if let Some(&v) = triangle.iter().find(|&&v| v as usize >= points.len()) {
                return Err(ValidationError::NoSuchCorner { point: v });
            }
            let [a, b, c] = triangle.map(|v| points[v as usize]);
            if collinear(a, b, c) {
                return Err(ValidationError::FlatHullTriangle { triangle: t });
            }
            for e in 0..3 {
                let edge = (triangle[e], triangle[(e + 1) % 3]);
                if directed.insert(edge, t).is_some() {
                    return Err(ValidationError::HullNotClosed {
                        from: edge.0,
                        to: edge.1,
                    });
                }
            }
        }
        if let Some(&(from, to)) = directed
            .keys()
            .find(|&&(a, b)| !directed.contains_key(&(b, a)))
        {
            return Err(ValidationError::HullNotClosed { from, to });
        }
        let mut corners = vec![false; points.len()];
        for &v in self.triangles.iter().flatten() {
            corners[v as usize] = true;
        }
        if let Some(point) = (0..points.len()).find(|&i| corners[i] != self.is_vertex[i]) {
            return Err(ValidationError::HullVertexFlag {
                point: point as u32,
                flagged: self.is_vertex[point],
            });
        }
        // Euler: a closed surface of genus 0 has V - E + F = 2.
        let (v, e, f) = (
            corners.iter().filter(|&&c| c).count() as i64,
            directed.len() as i64 / 2,
            self.triangles.len() as i64,
        );
        if v - e + f != 2 {
            return Err(ValidationError::HullNotASphere {
                euler_characteristic: v - e + f,
            });
        }
        for (t, triangle) in self.triangles.iter().enumerate() {
            let corners = triangle.map(|v| points[v as usize]);
            for (i, &p) in points.iter().enumerate() {
                let i = i as u32;
                if triangle.contains(&i) {
                    continue;
                }
                let side = orient3d(corners[0], corners[1], corners[2], p);
                if side < 0.0 {
                    return Err(ValidationError::PointOutsideHull {
                        point: i,
                        triangle: t,
                    });
                }
                if side == 0.0 && locate_in_triangle(corners, p) != InTriangle::Outside {
                    return Err(ValidationError::BoundaryPointNotCorner {
                        point: i,
                        triangle: t,
                    });
                }
            }
        }
        Ok(())
    }
}

/// Four affinely independent points, or the reason there are none.
fn initial_simplex(points: &[DVec3]) -> Result<[u32; 4], DeformationError> {
    let coplanar = DeformationError::Coplanar {
        count: points.len(),
    };
    let (a, b) = (0, 1);
    let c = (2..points.len())
        .find(|&i| !collinear(points[a], points[b], points[i]))
        .ok_or_else(|| coplanar.clone())?;
    let d = (c + 1..points.len())
        .find(|&i| orient3d(points[a], points[b], points[c], points[i]) != 0.0)
        .ok_or(coplanar)?;
    Ok([a as u32, b as u32, c as u32, d as u32])
}

fn simplex_faces(points: &[DVec3], [a, b, c, d]: [u32; 4]) -> Vec<[u32; 3]> {
    let p = |i: u32| points[i as usize];
    let (a, b) = if orient3d(p(a), p(b), p(c), p(d)) > 0.0 {
        (a, b)
    } else {
        (b, a)
    };
    vec![[a, b, c], [a, d, b], [b, d, c], [c, d, a]]
}

/// Beneath-beyond step: faces that `p` sees strictly are replaced by a cone from `p` to their
/// horizon. Faces coplanar with `p` are kept, so no flat triangle is ever created.
fn add_beyond(triangles: &mut Vec<[u32; 3]>, points: &[DVec3], index: u32, p: DVec3) {
    let sees = |t: &[u32; 3]| {
        let [a, b, c] = t.map(|v| points[v as usize]);
        orient3d(a, b, c, p) < 0.0
    };
    let (visible, kept): (Vec<[u32; 3]>, Vec<[u32; 3]>) = triangles.iter().partition(|t| sees(t));
    if visible.is_empty() {
        return;
    }
    let has_edge = |from: u32, to: u32| {
        visible
            .iter()
            .any(|t| (0..3).any(|e| t[e] == from && t[(e + 1) % 3] == to))
    };
    let mut cone = Vec::new();
    for t in &visible {
        for e in 0..3 {
            let (from, to) = (t[e], t[(e + 1) % 3]);
            if !has_edge(to, from) {
                cone.push([from, to, index]);
            }
        }
    }
    *triangles = kept;
    triangles.extend(cone);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> Vec<DVec3> {
        (0..8)
            .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
            .collect()
    }

    fn assert_closed_and_outward(hull: &ConvexHull, points: &[DVec3]) {
        use std::collections::HashMap;
        let mut edges: HashMap<(u32, u32), usize> = HashMap::new();
        for t in &hull.triangles {
            for e in 0..3 {
                *edges.entry((t[e], t[(e + 1) % 3])).or_default() += 1;
            }
        }
        for (&(a, b), &n) in &edges {
            assert_eq!(n, 1, "edge {a}-{b} used twice in one direction");
            assert_eq!(edges.get(&(b, a)), Some(&1), "edge {a}-{b} has no twin");
        }
        let centroid = points.iter().sum::<DVec3>() / points.len() as f64;
        assert!(hull.strictly_contains(points, centroid));
    }

    #[test]
    fn cube_hull_has_twelve_outward_triangles() {
        let points = cube();
        let hull = ConvexHull::new(&points).unwrap();
        assert_eq!(hull.triangles.len(), 12);
        assert!(hull.is_vertex.iter().all(|&v| v));
        assert_closed_and_outward(&hull, &points);
        assert!((hull.volume(&points) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn boundary_points_become_vertices_and_interior_points_do_not() {
        let mut points = cube();
        points.push(DVec3::new(0.5, 0.5, 0.0)); // face centre
        points.push(DVec3::new(0.5, 0.0, 1.0)); // edge midpoint
        points.push(DVec3::new(0.5, 0.5, 0.5)); // interior
        let hull = ConvexHull::new(&points).unwrap();
        assert!(hull.is_vertex[8] && hull.is_vertex[9]);
        assert!(!hull.is_vertex[10]);
        // Face centre: its square gets 4 triangles instead of 2; edge midpoint: both adjacent
        // squares get 3 instead of 2.
        assert_eq!(hull.triangles.len(), 12 + 2 + 2);
        assert_closed_and_outward(&hull, &points);
        assert!((hull.volume(&points) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn boundary_point_listed_first_still_becomes_a_vertex() {
        let mut points = vec![DVec3::new(0.5, 0.5, 0.0)];
        points.extend(cube());
        let hull = ConvexHull::new(&points).unwrap();
        assert!(hull.is_vertex.iter().all(|&v| v));
        assert_eq!(hull.triangles.len(), 14);
        assert_closed_and_outward(&hull, &points);
    }

    #[test]
    fn degenerate_sets_are_rejected_with_the_points_named() {
        assert_eq!(
            ConvexHull::new(&cube()[..3]),
            Err(DeformationError::TooFewPoints { count: 3 })
        );
        let flat: Vec<DVec3> = cube().into_iter().filter(|p| p.z == 0.0).collect();
        assert_eq!(
            ConvexHull::new(&flat),
            Err(DeformationError::Coplanar { count: 4 })
        );
        let line: Vec<DVec3> = (0..5).map(|i| DVec3::X * i as f64).collect();
        assert_eq!(
            ConvexHull::new(&line),
            Err(DeformationError::Coplanar { count: 5 })
        );
        let mut dup = cube();
        dup.push(dup[3] + DVec3::splat(1e-12));
        assert!(matches!(
            ConvexHull::new(&dup),
            Err(DeformationError::DuplicatePoints {
                first: 3,
                second: 8,
                ..
            })
        ));
        let mut nan = cube();
        nan[5].y = f64::NAN;
        assert_eq!(
            ConvexHull::new(&nan),
            Err(DeformationError::NonFinitePoint { index: 5 })
        );
    }

    #[test]
    fn validate_accepts_built_hulls_and_names_what_a_broken_one_breaks() {
        let mut points = cube();
        points.push(DVec3::new(0.5, 0.5, 0.0));
        points.push(DVec3::splat(0.5));
        let hull = ConvexHull::new(&points).unwrap();
        assert_eq!(hull.validate(&points), Ok(()));

        let mut flipped = hull.clone();
        flipped.triangles[0].swap(0, 1);
        assert!(matches!(
            flipped.validate(&points),
            Err(ValidationError::HullNotClosed { .. })
        ));
        let mut open = hull.clone();
        open.triangles.pop();
        assert!(matches!(
            open.validate(&points),
            Err(ValidationError::HullNotClosed { .. })
        ));
        let mut flag = hull.clone();
        flag.is_vertex[9] = true;
        assert_eq!(
            flag.validate(&points),
            Err(ValidationError::HullVertexFlag {
                point: 9,
                flagged: true
            })
        );
        // The face-centre point left out of the triangulation, its square not split.
        let unsplit = ConvexHull::new(&[&cube()[..], &[DVec3::splat(0.5)]].concat()).unwrap();
        let mut missing = unsplit.clone();
        missing.is_vertex.insert(8, false);
        for t in &mut missing.triangles {
            *t = t.map(|v| if v >= 8 { v + 1 } else { v });
        }
        assert!(matches!(
            missing.validate(&points),
            Err(ValidationError::BoundaryPointNotCorner { point: 8, .. })
        ));
        let mut beyond = points.clone();
        beyond[9] = DVec3::splat(2.0);
        assert!(matches!(
            hull.validate(&beyond),
            Err(ValidationError::PointOutsideHull { point: 9, .. })
        ));
        assert!(matches!(
            hull.validate(&points[..9]),
            Err(ValidationError::PointCount { .. })
        ));
    }

    #[test]
    fn seeded_random_clouds_give_closed_hulls_with_every_point_inside() {
        let mut rng = fastrand::Rng::with_seed(7);
        for _ in 0..200 {
            let n = rng.usize(4..40);
            let points: Vec<DVec3> = (0..n)
                .map(|_| DVec3::new(rng.f64(), rng.f64(), rng.f64()))
                .collect();
            let hull = ConvexHull::new(&points).unwrap();
            assert_closed_and_outward(&hull, &points);
            assert_eq!(hull.validate(&points), Ok(()));
            for (i, &p) in points.iter().enumerate() {
                assert_eq!(!hull.is_vertex[i], hull.strictly_contains(&points, p));
            }
        }
    }
}
