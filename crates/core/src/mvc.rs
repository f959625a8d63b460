//! Mean value coordinates with respect to the triangulated hull (Ju, Schaefer, Warren 2005), in a
//! numerically stable vector form.
//!
//! For each hull triangle with unit vectors `u_i` from `x` to its corners, the spherical
//! triangle's mean vector is `m = ½ Σ_e θ_e ĉ_e` (edges `e = (j, k)`, `c_e = u_j × u_k`,
//! `θ_e` the angle between `u_j` and `u_k`) and the corner weights are `λ_i = (m · c_jk) / D`
//! with `D = det(u_1, u_2, u_3)`. Unlike the classic `c_i, s_i` form, nothing here cancels
//! catastrophically as `x` approaches a face: `1/D` is common to the three corners of a triangle,
//! and the ratio between them converges to the triangle's barycentric coordinates.
//! Within [`FACE_TOLERANCE_RELATIVE`] of a hull triangle the weights *are* that triangle's
//! barycentric coordinates (of the projection of `x`), exactly as the limit demands.

use crate::hull::ConvexHull;
use glam::DVec3;
use std::collections::HashMap;

/// A point closer than this fraction of the control points' bounding-box diagonal to a hull
/// triangle is on that triangle.
pub const FACE_TOLERANCE_RELATIVE: f64 = 1e-9;

/// Where a point lies relative to the hull, as seen while computing its weights. A point on a
/// hull triangle (within the face tolerance) is inside: its weights are that triangle's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HullSide {
    Inside,
    Outside,
}

/// Per-thread buffers for [`HullMvc::weights`], so evaluating many points allocates once.
#[derive(Clone, Debug, Default)]
pub struct MvcScratch {
    to_corner: Vec<DVec3>,
    inverse_distance: Vec<f64>,
    edge_terms: Vec<(DVec3, f64)>,
}

/// The hull prepared for evaluating mean value coordinates at many points.
#[derive(Clone, Debug, Default)]
pub struct HullMvc {
    /// Control-point index of each weight column.
    columns: Vec<u32>,
    pub(crate) corners: Vec<DVec3>,
    /// Undirected edges as local corner indices, smaller first.
    pub(crate) edges: Vec<[usize; 2]>,
    /// Triangles as local corner indices, counter-clockwise from outside.
    pub(crate) triangles: Vec<[usize; 3]>,
    /// For corner `i` of each triangle: the edge `(i+1, i+2)` opposite it, and `1.0` when the
    /// triangle runs along it from its smaller to its larger corner, `-1.0` otherwise.
    pub(crate) opposite_edges: Vec<[(usize, f64); 3]>,
    /// Outward unit normal and plane offset (`n · x = offset`) of each triangle.
    pub(crate) planes: Vec<(DVec3, f64)>,
    /// Per corner, the outward normals of the triangles that have it as their first corner:
    /// a height above each plane measured from a corner keeps its digits far from the origin.
    pub(crate) normals_at_corner: Vec<Vec<DVec3>>,
    /// Of the corners' bounding box, the scale of every distance tolerance.
    diagonal: f64,
}

impl HullMvc {
    pub fn new(hull: &ConvexHull, points: &[DVec3]) -> Self {
        let columns: Vec<u32> = (0..points.len() as u32)
            .filter(|&i| hull.is_vertex[i as usize])
            .collect();
        let local: HashMap<u32, usize> = columns.iter().enumerate().map(|(k, &i)| (i, k)).collect();
        let corners: Vec<DVec3> = columns.iter().map(|&i| points[i as usize]).collect();
        let triangles: Vec<[usize; 3]> = hull
            .triangles
            .iter()
            .map(|t| t.map(|v| local[&v]))
            .collect();
        let mut edge_ids: HashMap<[usize; 2], usize> = HashMap::new();
        let mut edges = Vec::new();
        let opposite_edges = triangles
            .iter()
            .map(|t| {
                std::array::from_fn(|i| {
                    let (j, k) = (t[(i + 1) % 3], t[(i + 2) % 3]);
                    let key = [j.min(k), j.max(k)];
                    let id = *edge_ids.entry(key).or_insert_with(|| {
                        edges.push(key);
                        edges.len() - 1
                    });
                    (id, if j < k { 1.0 } else { -1.0 })
                })
            })
            .collect();
        let planes = triangles
            .iter()
            .map(|&[a, b, c]| {
                let n = (corners[b] - corners[a])
                    .cross(corners[c] - corners[a])
                    .normalize();
                (n, n.dot(corners[a]))
            })
            .collect();
        let mut normals_at_corner = vec![Vec::new(); corners.len()];
        for (t, &(n, _)) in triangles.iter().zip(&planes) {
            normals_at_corner[t[0]].push(n);
        }
        let (lo, hi) = corners.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        Self {
            columns,
            corners,
            edges,
            triangles,
            opposite_edges,
            planes,
            normals_at_corner,
            diagonal: lo.distance(hi),
        }
    }

    /// Control-point index of each weight column (the hull vertices, ascending).
    pub fn columns(&self) -> &[u32] {
        &self.columns
    }

    /// The diagonal of the hull's bounding box.
    pub fn diagonal(&self) -> f64 {
        self.diagonal
    }

    /// The distance below which a point counts as on a hull triangle.
    pub fn tolerance(&self) -> f64 {
        self.diagonal * FACE_TOLERANCE_RELATIVE
    }

    /// Writes the normalised weights of `x` (one per column) into `weights`.
    pub fn weights(&self, x: DVec3, scratch: &mut MvcScratch, weights: &mut [f64]) -> HullSide {
        weights.fill(0.0);
        let mut outside = false;
        for (f, &(normal, offset)) in self.planes.iter().enumerate() {
            let distance = normal.dot(x) - offset;
            if distance.abs() <= self.tolerance()
                && let Some(bary) = self.projected_barycentric(f, x - normal * distance)
            {
                for (&corner, w) in self.triangles[f].iter().zip(bary) {
                    weights[corner] = w;
                }
                return HullSide::Inside;
            }
            outside |= distance > self.tolerance();
        }
        scratch.to_corner.clear();
        scratch.inverse_distance.clear();
        for &p in &self.corners {
            let offset = p - x;
            let inverse = 1.0 / offset.length();
            scratch.to_corner.push(offset * inverse);
            scratch.inverse_distance.push(inverse);
        }
        let (to_corner, inverse_distance) = (&scratch.to_corner, &scratch.inverse_distance);
        scratch.edge_terms.clear();
        scratch.edge_terms.extend(self.edges.iter().map(|&[j, k]| {
            let cross = to_corner[j].cross(to_corner[k]);
            let sine = cross.length();
            let angle = sine.atan2(to_corner[j].dot(to_corner[k]));
            // θ/sin θ → 1 as the angle closes; an open angle (π) means x is on the edge,
            // which the on-face test above has already handled.
            let angle_over_sine = if sine > 0.0 { angle / sine } else { 1.0 };
            (cross, angle_over_sine)
        }));
        let edge_terms = &scratch.edge_terms;
        for (t, opposite) in self.triangles.iter().zip(&self.opposite_edges) {
            let crosses = opposite.map(|(e, sign)| edge_terms[e].0 * sign);
            let mean = 0.5
                * opposite
                    .iter()
                    .zip(&crosses)
                    .map(|(&(e, _), &c)| c * edge_terms[e].1)
                    .sum::<DVec3>();
            let determinant = to_corner[t[0]].dot(crosses[0]);
            if determinant == 0.0 {
                continue;
            }
            for (&corner, c) in t.iter().zip(crosses) {
                weights[corner] += mean.dot(c) / determinant;
            }
        }
        // Each corner's distance divides the sum of its terms once.
        for (w, inverse) in weights.iter_mut().zip(inverse_distance) {
            *w *= inverse;
        }
        let sum: f64 = weights.iter().sum();
        for w in weights.iter_mut() {
            *w /= sum;
        }
        if outside {
            HullSide::Outside
        } else {
            HullSide::Inside
        }
    }

    /// Barycentric coordinates of `y` (in the plane of triangle `f`) if it lies on the closed
    /// triangle up to the tolerance, clamped onto it.
    fn projected_barycentric(&self, f: usize, y: DVec3) -> Option<[f64; 3]> {
        let [a, b, c] = self.triangles[f].map(|i| self.corners[i]);
        let normal = (b - a).cross(c - a);
        let area2 = normal.length_squared();
        let bary = [
            (b - y).cross(c - y).dot(normal) / area2,
            (c - y).cross(a - y).dot(normal) / area2,
            (a - y).cross(b - y).dot(normal) / area2,
        ];
        if bary.iter().any(|&w| w < -FACE_TOLERANCE_RELATIVE) {
            return None;
        }
        let clamped = bary.map(|w| w.max(0.0));
        let sum: f64 = clamped.iter().sum();
        Some(clamped.map(|w| w / sum))
    }
}
