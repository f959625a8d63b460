//! [`HullMvc::weights`] for many points at once: eight points per step in struct-of-arrays form,
//! branch-free so that LLVM vectorises every loop over the lanes, compiled for AVX-512 and AVX2
//! and chosen at run time. Points within the face tolerance of the hull take the scalar path,
//! which owns the special cases.

use crate::fast_atan::atan2_nonnegative;
use crate::mvc::{HullMvc, HullSide, MvcScratch};
use glam::DVec3;
use multiversion::multiversion;

const LANES: usize = 8;
type Lanes = [f64; LANES];

/// Per-thread buffers of the batch kernel.
#[derive(Clone, Debug, Default)]
pub struct BatchScratch {
    scalar: MvcScratch,
    to_corner: Vec<[Lanes; 3]>,
    inverse_distance: Vec<Lanes>,
    edge_cross: Vec<[Lanes; 3]>,
    edge_scale: Vec<Lanes>,
    weights: Vec<Lanes>,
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
        let blocks = xs.len() / LANES;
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
                if near[l] {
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

/// Returns the lanes that are within the face tolerance (left for the scalar path).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn weights_block(
    mvc: &HullMvc,
    xs: &[DVec3; LANES],
    scratch: &mut BatchScratch,
    weights: &mut [f64],
    outside: &mut [bool],
) -> [bool; LANES] {
    let h = mvc.corners.len();
    let px: Lanes = std::array::from_fn(|l| xs[l].x);
    let py: Lanes = std::array::from_fn(|l| xs[l].y);
    let pz: Lanes = std::array::from_fn(|l| xs[l].z);
    let tolerance = mvc.tolerance();

    let mut near = [false; LANES];
    let mut out = [false; LANES];
    for &(n, offset) in &mvc.planes {
        for l in 0..LANES {
            let d = n.x * px[l] + n.y * py[l] + n.z * pz[l] - offset;
            near[l] |= d.abs() <= tolerance;
            out[l] |= d > tolerance;
        }
    }

    scratch.to_corner.resize(h, [[0.0; LANES]; 3]);
    scratch.inverse_distance.resize(h, [0.0; LANES]);
    for ((u, inv), c) in scratch
        .to_corner
        .iter_mut()
        .zip(&mut scratch.inverse_distance)
        .zip(&mvc.corners)
    {
        for l in 0..LANES {
            let (dx, dy, dz) = (c.x - px[l], c.y - py[l], c.z - pz[l]);
            let i = 1.0 / (dx * dx + dy * dy + dz * dz).sqrt();
            inv[l] = i;
            u[0][l] = dx * i;
            u[1][l] = dy * i;
            u[2][l] = dz * i;
        }
    }

    let edges = mvc.edges.len();
    scratch.edge_cross.resize(edges, [[0.0; LANES]; 3]);
    scratch.edge_scale.resize(edges, [0.0; LANES]);
    for ((c, t), &[j, k]) in scratch
        .edge_cross
        .iter_mut()
        .zip(&mut scratch.edge_scale)
        .zip(&mvc.edges)
    {
        let (a, b) = (&scratch.to_corner[j], &scratch.to_corner[k]);
        for l in 0..LANES {
            let cx = a[1][l] * b[2][l] - a[2][l] * b[1][l];
            let cy = a[2][l] * b[0][l] - a[0][l] * b[2][l];
            let cz = a[0][l] * b[1][l] - a[1][l] * b[0][l];
            let dot = a[0][l] * b[0][l] + a[1][l] * b[1][l] + a[2][l] * b[2][l];
            let sine = (cx * cx + cy * cy + cz * cz).sqrt();
            let angle = atan2_nonnegative(sine, dot);
            t[l] = if sine > 0.0 { angle / sine } else { 1.0 };
            c[0][l] = cx;
            c[1][l] = cy;
            c[2][l] = cz;
        }
    }

    scratch.weights.resize(h, [0.0; LANES]);
    scratch.weights.iter_mut().for_each(|w| *w = [0.0; LANES]);
    for (t, opposite) in mvc.triangles.iter().zip(&mvc.opposite_edges) {
        let [(e0, s0), (e1, s1)] = [opposite[0], opposite[1]];
        let (e2, s2) = opposite[2];
        let (c0, c1, c2) = (
            &scratch.edge_cross[e0],
            &scratch.edge_cross[e1],
            &scratch.edge_cross[e2],
        );
        let (t0, t1, t2) = (
            &scratch.edge_scale[e0],
            &scratch.edge_scale[e1],
            &scratch.edge_scale[e2],
        );
        let u0 = &scratch.to_corner[t[0]];
        let mut lambda = [[0.0; LANES]; 3];
        for l in 0..LANES {
            let c = [
                [c0[0][l] * s0, c0[1][l] * s0, c0[2][l] * s0],
                [c1[0][l] * s1, c1[1][l] * s1, c1[2][l] * s1],
                [c2[0][l] * s2, c2[1][l] * s2, c2[2][l] * s2],
            ];
            let m: [f64; 3] = std::array::from_fn(|a| {
                0.5 * (c[0][a] * t0[l] + c[1][a] * t1[l] + c[2][a] * t2[l])
            });
            let determinant = u0[0][l] * c[0][0] + u0[1][l] * c[0][1] + u0[2][l] * c[0][2];
            let inverse = if determinant != 0.0 {
                1.0 / determinant
            } else {
                0.0
            };
            for i in 0..3 {
                lambda[i][l] = (m[0] * c[i][0] + m[1] * c[i][1] + m[2] * c[i][2]) * inverse;
            }
        }
        for i in 0..3 {
            let (w, inv) = (&mut scratch.weights[t[i]], &scratch.inverse_distance[t[i]]);
            for l in 0..LANES {
                w[l] += lambda[i][l] * inv[l];
            }
        }
    }

    let mut sum = [0.0; LANES];
    for w in &scratch.weights {
        for l in 0..LANES {
            sum[l] += w[l];
        }
    }
    for l in 0..LANES {
        let inverse = 1.0 / sum[l];
        for (v, w) in scratch.weights.iter().enumerate() {
            weights[l * h + v] = w[l] * inverse;
        }
    }
    outside.copy_from_slice(&out);
    near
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
