//! [`HullMvc::weights`] for many points at once: [`LANES`] points per step, every quantity
//! one [`F64s`], compiled for AVX-512 and AVX2+FMA and chosen at run time. Points within the
//! face tolerance of a hull plane take the scalar path, which owns the special cases.
//!
//! Divisions are the slowest instructions, so each point costs one square root per hull corner
//! and edge, one division per edge ([`angle_over_sine`]), half a division per corner and
//! triangle (pairs share one) and one for the normalisation.

use crate::fast_atan::angle_over_sine;
use crate::lanes::{F64s, LANES, Mask, fused_multiply_add_is_fast};
use crate::mvc::{HullMvc, HullSide, MvcScratch};
use glam::DVec3;
use multiversion::multiversion;

/// A vector per lane, as x, y and z lanes.
type Vec3s = [F64s; 3];

/// Per-thread buffers of the batch kernel.
#[derive(Clone, Debug, Default)]
pub struct BatchScratch {
    scalar: MvcScratch,
    to_corner: Vec<Vec3s>,
    inverse_distance: Vec<F64s>,
    edge_cross: Vec<Vec3s>,
    /// `½ θ/sin θ` times the edge's cross product.
    edge_mean_term: Vec<Vec3s>,
    inverse_determinant: Vec<F64s>,
    weights: Vec<F64s>,
}

impl HullMvc {
    /// Weights of every point of `xs` into `weights` (`xs.len()` rows of one weight per column)
    /// and whether each point is outside the hull.
    pub fn weights_batch(
        &self,
        xs: &[DVec3],
        scratch: &mut BatchScratch,
        weights: &mut [f64],
        outside: &mut [bool],
    ) {
        let h = self.columns().len();
        let blocks = if fused_multiply_add_is_fast() {
            xs.len() / LANES
        } else {
            0
        };
        for b in 0..blocks {
            let range = b * LANES..(b + 1) * LANES;
            let block: [DVec3; LANES] = std::array::from_fn(|l| xs[range.start + l]);
            let near = weights_block(
                self,
                &block,
                scratch,
                &mut weights[range.start * h..range.end * h],
                &mut outside[range.clone()],
            );
            for l in 0..LANES {
                if near.test(l) {
                    let i = range.start + l;
                    outside[i] =
                        self.weights(xs[i], &mut scratch.scalar, &mut weights[i * h..(i + 1) * h])
                            == HullSide::Outside;
                }
            }
        }
        for i in blocks * LANES..xs.len() {
            outside[i] = self.weights(xs[i], &mut scratch.scalar, &mut weights[i * h..(i + 1) * h])
                == HullSide::Outside;
        }
    }
}

#[inline(always)]
fn dot(a: &Vec3s, b: &Vec3s) -> F64s {
    a[0].mul_add(b[0], a[1].mul_add(b[1], a[2] * b[2]))
}

#[inline(always)]
fn cross(a: &Vec3s, b: &Vec3s) -> Vec3s {
    [
        a[1].mul_add(b[2], -(a[2] * b[1])),
        a[2].mul_add(b[0], -(a[0] * b[2])),
        a[0].mul_add(b[1], -(a[1] * b[0])),
    ]
}

/// The cross product of unit vectors `j` and `k`, the sine and the cosine of their angle.
#[inline(always)]
fn cross_sine_cosine(units: &[Vec3s], [j, k]: [usize; 2]) -> (Vec3s, [F64s; 2]) {
    let (a, b) = (&units[j], &units[k]);
    let c = cross(a, b);
    (c, [dot(&c, &c).sqrt(), dot(a, b)])
}

#[inline(always)]
fn scale(a: &Vec3s, s: F64s) -> Vec3s {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// Returns the lanes left for the scalar path (their outputs here are garbage): those within the
/// face tolerance of a hull plane, and any whose weights came out non-finite (a degenerate
/// configuration that the shared divisions do not survive).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn weights_block(
    mvc: &HullMvc,
    xs: &[DVec3; LANES],
    scratch: &mut BatchScratch,
    weights: &mut [f64],
    outside: &mut [bool],
) -> Mask {
    let h = mvc.corners.len();
    let mut x: Vec3s = [F64s::ZERO; 3];
    for (l, p) in xs.iter().enumerate() {
        x[0].0[l] = p.x;
        x[1].0[l] = p.y;
        x[2].0[l] = p.z;
    }

    let mut nearest = F64s::splat(f64::INFINITY);
    let mut farthest_out = F64s::splat(f64::NEG_INFINITY);
    for &(n, offset) in &mvc.planes {
        let d = dot(&x, &[F64s::splat(n.x), F64s::splat(n.y), F64s::splat(n.z)]) - offset;
        nearest = nearest.min(d.abs());
        farthest_out = farthest_out.max(d);
    }
    let tolerance = F64s::splat(mvc.tolerance());

    scratch.to_corner.clear();
    scratch.inverse_distance.clear();
    for c in &mvc.corners {
        let d = [
            F64s::splat(c.x) - x[0],
            F64s::splat(c.y) - x[1],
            F64s::splat(c.z) - x[2],
        ];
        scratch.inverse_distance.push(dot(&d, &d).sqrt());
        scratch.to_corner.push(d);
    }
    F64s::invert_all(&mut scratch.inverse_distance);
    for (u, &inverse) in scratch.to_corner.iter_mut().zip(&scratch.inverse_distance) {
        *u = scale(u, inverse);
    }

    scratch.edge_cross.clear();
    scratch.edge_mean_term.clear();
    for &edge in &mvc.edges {
        let (c, [sine, cosine]) = cross_sine_cosine(&scratch.to_corner, edge);
        let s = angle_over_sine(sine, cosine);
        scratch.edge_cross.push(c);
        scratch.edge_mean_term.push(scale(&c, s * 0.5));
    }

    scratch.inverse_determinant.clear();
    for (t, &[(e0, s0), _, _]) in mvc.triangles.iter().zip(&mvc.opposite_edges) {
        let determinant = dot(&scratch.to_corner[t[0]], &scratch.edge_cross[e0]) * s0;
        scratch.inverse_determinant.push(determinant);
    }
    F64s::invert_all(&mut scratch.inverse_determinant);

    scratch.weights.clear();
    scratch.weights.resize(h, F64s::ZERO);
    for ((t, opposite), &inverse) in mvc
        .triangles
        .iter()
        .zip(&mvc.opposite_edges)
        .zip(&scratch.inverse_determinant)
    {
        let [(e0, s0), (e1, s1), (e2, s2)] = *opposite;
        let (m0, m1, m2) = (
            &scratch.edge_mean_term[e0],
            &scratch.edge_mean_term[e1],
            &scratch.edge_mean_term[e2],
        );
        let signs = [F64s::splat(s0), F64s::splat(s1), F64s::splat(s2)];
        let mean: Vec3s = std::array::from_fn(|a| dot(&[m0[a], m1[a], m2[a]], &signs));
        for (&corner, (e, sign)) in t.iter().zip(*opposite) {
            let scale = (inverse * sign) * scratch.inverse_distance[corner];
            let w = &mut scratch.weights[corner];
            *w = dot(&mean, &scratch.edge_cross[e]).mul_add(scale, *w);
        }
    }

    let mut sum = F64s::ZERO;
    for &w in &scratch.weights {
        sum = sum + w;
    }
    let inverse = F64s::splat(1.0) / sum;
    for (v, &w) in scratch.weights.iter().enumerate() {
        let w = w * inverse;
        for l in 0..LANES {
            weights[l * h + v] = w.0[l];
        }
    }
    let out = farthest_out.gt(tolerance);
    for (l, o) in outside.iter_mut().enumerate() {
        *o = out.test(l);
    }
    nearest.le(tolerance) | !inverse.is_finite()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hull::ConvexHull;

    #[test]
    fn batch_equals_scalar_inside_outside_and_next_to_faces() {
        let mut rng = fastrand::Rng::with_seed(21);
        let mut random = || DVec3::new(rng.f64(), rng.f64(), rng.f64());
        let points: Vec<DVec3> = (0..12).map(|_| random() * 2.0 - 1.0).collect();
        let hull = ConvexHull::new(&points).unwrap();
        let mvc = HullMvc::new(&hull, &points);
        let mut xs: Vec<DVec3> = (0..203).map(|_| random() * 2.4 - 1.2).collect();
        // Points on hull triangles take the scalar path from inside a block.
        for t in hull.triangles.iter().take(5) {
            let at = 3 * xs.len() / 7;
            xs[at] = (points[t[0] as usize] + points[t[1] as usize] + points[t[2] as usize]) / 3.0;
            xs.rotate_left(11);
        }
        let h = mvc.columns().len();
        let mut batch = vec![0.0; xs.len() * h];
        let mut outside = vec![false; xs.len()];
        mvc.weights_batch(&xs, &mut BatchScratch::default(), &mut batch, &mut outside);
        let mut scratch = MvcScratch::default();
        let mut row = vec![0.0; h];
        for (i, &x) in xs.iter().enumerate() {
            let side = mvc.weights(x, &mut scratch, &mut row);
            assert_eq!(outside[i], side == HullSide::Outside, "point {i}");
            for (a, b) in row.iter().zip(&batch[i * h..(i + 1) * h]) {
                assert!(
                    (a - b).abs() < 1e-12 * a.abs().max(1.0),
                    "point {i}: {a} vs {b}"
                );
            }
        }
        assert!(outside.iter().any(|&o| o) && outside.iter().any(|&o| !o));
    }
}
