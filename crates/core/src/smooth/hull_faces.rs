//! The faces of the hull as the smooth coordinates see them: planar facets (hull triangles in
//! one plane, decided exactly, such as the two triangles of a box's side), the control points on
//! each, and the nearest point of the hull to a point outside it.
//!
//! On the boundary the local maximum-entropy coordinates are those of the smallest face that
//! contains the point, over that face's control points alone: a facet's in its plane, an edge's
//! on its line, a corner's weight 1.

use crate::hull::ConvexHull;
use crate::predicates::orient3d;
use glam::DVec3;

/// Hull triangles in one plane.
#[derive(Clone, Debug)]
struct Facet {
    /// Outward unit normal and offset (`normal · x = offset` on the plane).
    normal: DVec3,
    offset: f64,
    triangles: Vec<[DVec3; 3]>,
    /// The control points on the facet's plane, ascending.
    nodes: Vec<usize>,
}

/// The smallest face of the hull near a point.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct NearFace {
    /// Its control points, ascending.
    pub nodes: Vec<usize>,
    /// The outward normal of a facet containing it.
    pub normal: DVec3,
    /// Its dimension: 2 for a facet, 1 for an edge, 0 for a corner.
    pub dims: usize,
}

#[derive(Clone, Debug, Default)]
pub(crate) struct HullFaces {
    facets: Vec<Facet>,
}

impl HullFaces {
    pub fn new(hull: &ConvexHull, points: &[DVec3]) -> Self {
        let mut facets: Vec<Facet> = Vec::new();
        for t in &hull.triangles {
            let corners = t.map(|v| points[v as usize]);
            let in_plane = |f: &Facet| {
                let [a, b, c] = f.triangles[0];
                corners.iter().all(|&x| orient3d(a, b, c, x) == 0.0)
            };
            match facets.iter_mut().find(|f| in_plane(f)) {
                Some(facet) => facet.triangles.push(corners),
                None => {
                    let [a, b, c] = corners;
                    let normal = (b - a).cross(c - a).normalize();
                    let nodes = (0..points.len())
                        .filter(|&i| hull.is_vertex[i] && orient3d(a, b, c, points[i]) == 0.0)
                        .collect();
                    facets.push(Facet {
                        normal,
                        offset: normal.dot(a),
                        triangles: vec![corners],
                        nodes,
                    });
                }
            }
        }
        Self { facets }
    }

    /// Outward unit normal and offset of each facet's plane.
    pub fn planes(&self) -> impl Iterator<Item = (DVec3, f64)> + '_ {
        self.facets.iter().map(|f| (f.normal, f.offset))
    }

    /// The point of the closed hull nearest to `p`: `p` itself unless it is outside a facet's
    /// plane.
    pub fn nearest_point(&self, p: DVec3) -> DVec3 {
        let mut nearest = p;
        let mut distance = f64::INFINITY;
        // The nearest point lies on a facet that `p` is outside of.
        for facet in self.facets.iter().filter(|f| f.normal.dot(p) > f.offset) {
            for &[a, b, c] in &facet.triangles {
                let x = closest_point_on_triangle(p, a, b, c);
                if x.distance_squared(p) < distance {
                    (nearest, distance) = (x, x.distance_squared(p));
                }
            }
        }
        nearest
    }

    /// The smallest face within `band` of `p` (measured to the facets, not their planes), or
    /// `None` where every facet is farther.
    pub fn near_face(&self, p: DVec3, band: f64) -> Option<NearFace> {
        let distance_to = |f: &Facet| {
            f.triangles
                .iter()
                .map(|&[a, b, c]| closest_point_on_triangle(p, a, b, c).distance(p))
                .fold(f64::INFINITY, f64::min)
        };
        let mut near = self
            .facets
            .iter()
            .filter(|f| (f.normal.dot(p) - f.offset).abs() <= band && distance_to(f) <= band);
        let first = near.next()?;
        let mut nodes = first.nodes.clone();
        let mut facets = 1;
        for facet in near {
            nodes.retain(|n| facet.nodes.binary_search(n).is_ok());
            facets += 1;
        }
        let dims = match (nodes.len(), facets) {
            (0, _) => {
                // Facets near each other without a common point: a hull thinner than the band.
                nodes.clone_from(&first.nodes);
                2
            }
            (1, _) => 0,
            (_, 1) => 2,
            _ => 1,
        };
        Some(NearFace {
            nodes,
            normal: first.normal,
            dims,
        })
    }
}

/// The point of triangle `a, b, c` nearest to `p` (Ericson, "Real-Time Collision Detection",
/// 5.1.5): the Voronoi region of `p` among the triangle's corners, edges and inside.
pub(crate) fn closest_point_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denominator = 1.0 / (va + vb + vc);
    a + ab * (vb * denominator) + ac * (vc * denominator)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> Vec<DVec3> {
        (0..8)
            .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
            .collect()
    }

    #[test]
    fn a_box_has_six_facets_of_four_points() {
        let mut points = unit_box();
        points.push(DVec3::splat(0.5));
        let hull = ConvexHull::new(&points).unwrap();
        let faces = HullFaces::new(&hull, &points);
        assert_eq!(faces.facets.len(), 6);
        assert!(faces.facets.iter().all(|f| f.nodes.len() == 4));
        assert!(faces.facets.iter().all(|f| f.triangles.len() == 2));
    }

    #[test]
    fn the_nearest_point_and_the_near_face_of_the_box() {
        let points = unit_box();
        let hull = ConvexHull::new(&points).unwrap();
        let faces = HullFaces::new(&hull, &points);
        let inside = DVec3::new(0.3, 0.6, 0.5);
        assert_eq!(faces.nearest_point(inside), inside);
        assert_eq!(faces.near_face(inside, 1e-12), None);
        // Beyond a face, an edge and a corner.
        let cases = [
            (DVec3::new(0.3, 0.6, 1.5), DVec3::new(0.3, 0.6, 1.0), 2, 4),
            (DVec3::new(0.3, 1.2, 1.5), DVec3::new(0.3, 1.0, 1.0), 1, 2),
            (DVec3::new(2.0, 1.2, 1.5), DVec3::ONE, 0, 1),
        ];
        for (p, nearest, dims, nodes) in cases {
            let x = faces.nearest_point(p);
            assert!(x.distance(nearest) < 1e-15, "{p}: {x}");
            let face = faces.near_face(x, 1e-12).unwrap();
            assert_eq!((face.dims, face.nodes.len()), (dims, nodes), "{p}");
        }
        // Within the band inside, on the diagonal of a side's two triangles.
        let face = faces
            .near_face(DVec3::new(0.5, 0.5, 1.0 - 1e-13), 1e-12)
            .unwrap();
        assert_eq!((face.dims, face.nodes.len()), (2, 4));
    }

    #[test]
    fn closest_points_on_a_triangle_in_every_region() {
        let (a, b, c) = (DVec3::ZERO, DVec3::X, DVec3::Y);
        let cases = [
            (DVec3::new(0.2, 0.3, 5.0), DVec3::new(0.2, 0.3, 0.0)),
            (DVec3::new(-1.0, -1.0, 1.0), a),
            (DVec3::new(2.0, -0.5, 0.0), b),
            (DVec3::new(-0.5, 2.0, 0.0), c),
            (DVec3::new(0.5, -1.0, 0.0), DVec3::new(0.5, 0.0, 0.0)),
            (DVec3::new(-1.0, 0.5, 0.0), DVec3::new(0.0, 0.5, 0.0)),
            (DVec3::new(1.0, 1.0, 0.0), DVec3::new(0.5, 0.5, 0.0)),
        ];
        for (p, expected) in cases {
            let x = closest_point_on_triangle(p, a, b, c);
            assert!(x.distance(expected) < 1e-15, "{p}: {x}");
        }
    }
}
