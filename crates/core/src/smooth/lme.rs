//! Local maximum-entropy coordinates (Arroyo and Ortiz 2006) over all control points, one point
//! at a time: the scalar path, which owns every special case (the hull boundary, points outside
//! it) and is the reference the SIMD kernel ([`super::kernel`]) is tested against.
//!
//! Inside the hull (farther than [`FACE_BAND_RELATIVE`] from it) the weights come from Newton's
//! method ([`super::newton`]). Within that band of the boundary they are the boundary's limit,
//! taken at the nearest point of the smallest face there: on a triangle its barycentric
//! coordinates, on an edge between two control points its linear ones, at a corner 1, and on a
//! facet or edge with more control points (a box's side) the face's own coordinates, solved in
//! its plane or on its line. Outside the hull, the weights are those of the nearest point of the
//! hull ([`super::SmoothPointCoordinates`] extends the coordinates there).

use crate::hull::ConvexHull;
use crate::smooth::error::SmoothError;
use crate::smooth::hull_faces::{HullFaces, NearFace};
use crate::smooth::locality;
use crate::smooth::newton::{self, Problem, RESIDUAL_TOLERANCE_RELATIVE, Solution};
use glam::{DMat3, DVec3};

/// Within this fraction of the control points' bounding-box diagonal of the hull, a point gets
/// the boundary's limit: half the residual tolerance, so that the limit's residual at the point
/// (its distance to the face, and rounding) stays within the tolerance. Farther out Newton's
/// method converges (tested from 1e-12 on).
pub const FACE_BAND_RELATIVE: f64 = 0.5 * RESIDUAL_TOLERANCE_RELATIVE;

/// Per-thread buffers for [`LocalMaxEntropy::weights`].
#[derive(Clone, Debug, Default)]
pub struct LmeScratch {
    offsets: Vec<DVec3>,
    face_weights: Vec<f64>,
    columns: Vec<f64>,
}

/// The control points prepared for evaluating their local maximum-entropy coordinates.
#[derive(Clone, Debug)]
pub struct LocalMaxEntropy {
    pub(crate) nodes: Vec<DVec3>,
    /// The nodes' centroid, and per node its offset `q` from it and the products
    /// `[qx, qy, qz, qx², qy², qz², qx qy, qx qz, qy qz]`: the SIMD kernel's weighted moments.
    pub(crate) origin: DVec3,
    pub(crate) moments: Vec<[f64; 9]>,
    pub(crate) beta: f64,
    lowest: DVec3,
    diagonal: f64,
    pub(crate) faces: HullFaces,
}

impl LocalMaxEntropy {
    /// The coordinates of `points`, whose hull is `hull`, at locality `locality` (γ).
    pub fn new(points: &[DVec3], hull: &ConvexHull, locality: f64) -> Result<Self, SmoothError> {
        let beta = locality::beta(points, locality)?;
        let (lo, hi) = points.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let origin = points.iter().sum::<DVec3>() / points.len() as f64;
        let moments = points
            .iter()
            .map(|&q| {
                let [x, y, z] = (q - origin).to_array();
                [x, y, z, x * x, y * y, z * z, x * y, x * z, y * z]
            })
            .collect();
        Ok(Self {
            nodes: points.to_vec(),
            origin,
            moments,
            beta,
            lowest: lo,
            diagonal: lo.distance(hi),
            faces: HullFaces::new(hull, points),
        })
    }

    /// `β = γ / h̄²`.
    #[cfg(test)]
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// The lowest corner of the control points' bounding box.
    pub fn lowest_corner(&self) -> DVec3 {
        self.lowest
    }

    /// The diagonal of the control points' bounding box, the scale of every tolerance.
    pub fn diagonal(&self) -> f64 {
        self.diagonal
    }

    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The absolute tolerance on `|Σ lme_a (q_a − p)|`.
    pub fn residual_tolerance(&self) -> f64 {
        self.diagonal * RESIDUAL_TOLERANCE_RELATIVE
    }

    /// The distance to the hull below which a point gets the boundary's limit.
    pub fn band(&self) -> f64 {
        self.diagonal * FACE_BAND_RELATIVE
    }

    /// The point of the closed hull nearest to `p` (`p` itself inside).
    pub fn nearest_point(&self, p: DVec3) -> DVec3 {
        self.faces.nearest_point(p)
    }

    /// The weights of the point of the hull nearest to `p`, one per control point, into
    /// `weights`.
    #[cfg(test)]
    pub fn weights(&self, p: DVec3, scratch: &mut LmeScratch, weights: &mut [f64]) -> Solution {
        self.weights_in_hull(self.nearest_point(p), scratch, weights)
    }

    /// [`Self::weights`] of a point `x` of the closed hull.
    pub(crate) fn weights_in_hull(
        &self,
        x: DVec3,
        scratch: &mut LmeScratch,
        weights: &mut [f64],
    ) -> Solution {
        if let Some(face) = self.faces.near_face(x, self.band()) {
            return self.face_weights(x, &face, scratch, weights);
        }
        scratch.offsets.clear();
        scratch.offsets.extend(self.nodes.iter().map(|&q| q - x));
        let problem = self.problem(&scratch.offsets, 3);
        newton::solve(&problem, &DMat3::IDENTITY, weights, &mut scratch.columns)
    }

    fn problem<'a>(&self, offsets: &'a [DVec3], dims: usize) -> Problem<'a> {
        Problem {
            offsets,
            beta: self.beta,
            dims,
            width: self.diagonal,
            tolerance: self.residual_tolerance(),
        }
    }

    /// The limit on `face` at its point nearest to `x`.
    fn face_weights(
        &self,
        x: DVec3,
        face: &NearFace,
        scratch: &mut LmeScratch,
        weights: &mut [f64],
    ) -> Solution {
        weights.fill(0.0);
        let corners: Vec<DVec3> = face.nodes.iter().map(|&i| self.nodes[i]).collect();
        let frame = face_frame(&corners, face);
        // The point's coordinates in the face's frame, clamped onto the face where closed forms
        // exist; the offsets have 0 on the axes the face does not span.
        let local = |q: DVec3| {
            let v = frame.transpose() * (q - x);
            DVec3::new(v.x, if face.dims == 2 { v.y } else { 0.0 }, 0.0)
        };
        scratch.offsets.clear();
        scratch.offsets.extend(corners.iter().map(|&q| local(q)));
        scratch.face_weights.resize(corners.len(), 0.0);
        let simplex = face.dims + 1 == corners.len();
        let mut solution = if simplex {
            simplex_weights(&scratch.offsets, face.dims, &mut scratch.face_weights);
            Solution {
                lambda: DVec3::ZERO,
                iterations: 0,
                residual: 0.0,
                error_bound: Some(0.0),
                converged: true,
                on_boundary: true,
            }
        } else {
            let problem = self.problem(&scratch.offsets, face.dims);
            newton::solve(
                &problem,
                &frame,
                &mut scratch.face_weights,
                &mut scratch.columns,
            )
        };
        for (&i, &w) in face.nodes.iter().zip(&scratch.face_weights) {
            weights[i] = w;
        }
        solution.residual = weights
            .iter()
            .zip(&self.nodes)
            .map(|(&w, &q)| (q - x) * w)
            .sum::<DVec3>()
            .length();
        solution.on_boundary = true;
        solution
    }
}

/// An orthonormal frame whose first `face.dims` axes span the face: along its longest extent
/// from its first corner, then (for a facet) in its plane.
fn face_frame(corners: &[DVec3], face: &NearFace) -> DMat3 {
    let origin = corners[0];
    let far = corners
        .iter()
        .copied()
        .max_by(|a, b| {
            a.distance_squared(origin)
                .total_cmp(&b.distance_squared(origin))
        })
        .unwrap_or(origin);
    let first = (far - origin).try_normalize().unwrap_or(DVec3::X);
    let third = if face.dims == 2 {
        face.normal
    } else {
        first.any_orthonormal_vector()
    };
    let second = third.cross(first);
    DMat3::from_cols(first, second, third)
}

/// Barycentric coordinates at the origin of a simplex of `dims + 1` corners (given by their
/// offsets from the point, 0 beyond `dims`), clamped onto it: the limit of every coordinates
/// that are linear on the boundary.
fn simplex_weights(offsets: &[DVec3], dims: usize, weights: &mut [f64]) {
    match dims {
        0 => weights[0] = 1.0,
        1 => {
            let (a, b) = (offsets[0].x, offsets[1].x);
            let t = (a / (a - b)).clamp(0.0, 1.0);
            weights[..2].copy_from_slice(&[1.0 - t, t]);
        }
        _ => {
            let area = |u: DVec3, v: DVec3| u.x * v.y - u.y * v.x;
            let [a, b, c] = [offsets[0], offsets[1], offsets[2]];
            let signed = [area(b, c), area(c, a), area(a, b)];
            let total: f64 = signed.iter().sum();
            let clamped = signed.map(|s| (s / total).max(0.0));
            let sum: f64 = clamped.iter().sum();
            for (w, c) in weights.iter_mut().zip(clamped) {
                *w = c / sum;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lme(points: &[DVec3], locality: f64) -> LocalMaxEntropy {
        let hull = ConvexHull::new(points).unwrap();
        LocalMaxEntropy::new(points, &hull, locality).unwrap()
    }

    #[test]
    fn on_a_triangle_the_weights_are_its_barycentric_coordinates() {
        let points = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::splat(0.2)];
        let coordinates = lme(&points, 2.0);
        let mut weights = [0.0; 5];
        let x = DVec3::new(0.2, 0.3, 0.0);
        let solution = coordinates.weights(x, &mut LmeScratch::default(), &mut weights);
        assert!(solution.on_boundary);
        for (w, expected) in weights.iter().zip([0.5, 0.2, 0.3, 0.0, 0.0]) {
            assert!((w - expected).abs() < 1e-15, "{weights:?}");
        }
        // On an edge, and beyond a corner.
        coordinates.weights(
            DVec3::new(0.0, 0.0, 0.25),
            &mut LmeScratch::default(),
            &mut weights,
        );
        assert!((weights[0] - 0.75).abs() < 1e-15 && (weights[3] - 0.25).abs() < 1e-15);
        coordinates.weights(
            DVec3::new(2.0, -1.0, -1.0),
            &mut LmeScratch::default(),
            &mut weights,
        );
        assert_eq!(weights, [0.0, 1.0, 0.0, 0.0, 0.0]);
    }
}
