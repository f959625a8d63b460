//! Vertex normals while a few control points move: polynomial in their displacements, summed
//! once, evaluated per frame without visiting a triangle.
//!
//! During a drag the positions are `F + Σ_j w_j d_j`: `F` the frame the drag started from, `w_j`
//! the coordinate column of moving point `j`, `d_j` its displacement since the start. With
//! `E1 = F_b − F_a`, `E2 = F_c − F_a` a triangle's edges in `F` and `δ1_j = w_jb − w_ja`,
//! `δ2_j = w_jc − w_ja` the differences of the columns along them, its edges are
//! `e1 = E1 + Σ_j δ1_j d_j` and `e2 = E2 + Σ_j δ2_j d_j`, and since the cross product is bilinear
//! and antisymmetric (`d × d = 0`, `d_j × d_i = −d_i × d_j`),
//!
//! ```text
//! e1 × e2 = E1 × E2 + Σ_j (δ2_j E1 − δ1_j E2) × d_j + Σ_{i<j} (δ1_i δ2_j − δ1_j δ2_i) (d_i × d_j).
//! ```
//!
//! A vertex's area-weighted sum is therefore `A + Σ_j B_j × d_j + Σ_{i<j} C_ij (d_i × d_j)`, with
//! vectors `A`, `B_j` and scalars `C_ij` fixed while the points move: `3 + 3k + k(k−1)/2` numbers
//! per vertex for `k` moving points. A frame streams them once (24 bytes per vertex for one
//! point, 40 for two, 60 for three); beyond [`MAX_MOVING`] points that stream costs more than
//! the patches' pass over the triangles ([`VertexNormals::compute`]), which the drag takes then.

use super::{LocalIndex, PATCH_SIZE, PatchTriangles, VertexNormals, in_vertex_order};
use crate::packed_normal::{PackedNormal, pack_normals};
use glam::{Vec3, Vec3A};
use rayon::prelude::*;

/// The most moving points whose normals are summed as a polynomial (see the module
/// documentation for the cost per vertex).
pub(crate) const MAX_MOVING: usize = 3;

/// The sums of one drag: per slot of the [`VertexNormals`] that summed them (its patch order),
/// `A`, then each `B_j`, then each `C_ij` (`i < j`, in lexicographic order), as `f32`.
#[derive(Clone, Debug, Default)]
pub(crate) struct DragNormals {
    moving: usize,
    terms: Vec<f32>,
}

/// Numbers per slot for `moving` points.
const fn stride(moving: usize) -> usize {
    3 + 3 * moving + moving * moving.saturating_sub(1) / 2
}

impl VertexNormals {
    /// Sums the [`DragNormals`] of positions `start + Σ_j columns[j] d_j` into `sums`, reusing
    /// its memory. Returns `false` (and leaves `sums` empty) for more than [`MAX_MOVING`]
    /// columns, none, or lengths other than the mesh's vertex count.
    pub(crate) fn start_drag(
        &self,
        start: &[Vec3],
        columns: &[Vec<f32>],
        sums: &mut DragNormals,
    ) -> bool {
        let moving = columns.len();
        sums.moving = 0;
        sums.terms.clear();
        let fits = start.len() == self.vertex_count
            && columns.iter().all(|c| c.len() == self.vertex_count);
        if !fits || !(1..=MAX_MOVING).contains(&moving) {
            return false;
        }
        sums.moving = moving;
        sums.terms.resize(self.slot_count() * stride(moving), 0.0);
        let patches = (&self.patch_vertices[..], &self.patch_vertex_starts[..]);
        let starts = &self.patch_triangle_starts[..];
        let terms = &mut sums.terms[..];
        macro_rules! sum_with {
            ($triangles:expr) => {
                match moving {
                    1 => {
                        patch_sums::<1, 0, _>(start, columns, patches, ($triangles, starts), terms)
                    }
                    2 => {
                        patch_sums::<2, 1, _>(start, columns, patches, ($triangles, starts), terms)
                    }
                    _ => {
                        patch_sums::<3, 3, _>(start, columns, patches, ($triangles, starts), terms)
                    }
                }
            };
        }
        match &self.patch_triangles {
            PatchTriangles::Short(triangles) => sum_with!(triangles),
            PatchTriangles::Long(triangles) => sum_with!(triangles),
        }
        true
    }

    /// The normals for displacements `d` of the moving points, from `sums`
    /// ([`Self::start_drag`]): no pass over the triangles. Returns `false` and leaves `normals`
    /// alone where `sums` are not this mesh's or `d` has another length.
    pub(crate) fn compute_drag(
        &mut self,
        sums: &DragNormals,
        d: &[Vec3],
        normals: &mut [PackedNormal],
    ) -> bool {
        let fits = normals.len() == self.vertex_count
            && d.len() == sums.moving
            && sums.terms.len() == self.slot_count() * stride(sums.moving);
        if !fits {
            return false;
        }
        let d: Vec<Vec3A> = d.iter().map(|&d| Vec3A::from(d)).collect();
        let terms = &sums.terms[..];
        in_vertex_order(
            &self.slot_of_vertex,
            &mut self.patch_normals,
            normals,
            |out| match sums.moving {
                1 => evaluate::<1, 0>(terms, &d, out),
                2 => evaluate::<2, 1>(terms, &d, out),
                _ => evaluate::<3, 3>(terms, &d, out),
            },
        );
        true
    }
}

/// `A + Σ_j B_j × d_j + Σ_{i<j} C_ij (d_i × d_j)` per slot, packed into `out`, in parallel;
/// `K` moving points, `P = K(K−1)/2` pairs.
fn evaluate<const K: usize, const P: usize>(terms: &[f32], d: &[Vec3A], out: &mut [PackedNormal]) {
    let stride = stride(K);
    let d: [Vec3A; K] = std::array::from_fn(|j| d[j]);
    let mut crossed = [Vec3A::ZERO; P];
    for ((i, j), x) in pairs::<K>().zip(&mut crossed) {
        *x = d[i].cross(d[j]);
    }
    out.par_chunks_mut(PATCH_SIZE)
        .zip(terms.par_chunks(PATCH_SIZE * stride))
        .for_each_init(Vec::new, |sums, (out, terms)| {
            sums.clear();
            sums.extend(terms.chunks_exact(stride).map(|t| {
                let vector = |at: usize| Vec3A::new(t[at], t[at + 1], t[at + 2]);
                let mut n = vector(0);
                for (j, d) in d.iter().enumerate() {
                    n += vector(3 + 3 * j).cross(*d);
                }
                for (p, x) in crossed.iter().enumerate() {
                    n += t[3 + 3 * K + p] * *x;
                }
                n
            }));
            pack_normals(sums, out);
        });
}

/// The pairs `(i, j)`, `i < j < K`, in lexicographic order.
fn pairs<const K: usize>() -> impl Iterator<Item = (usize, usize)> {
    (0..K).flat_map(|i| (i + 1..K).map(move |j| (i, j)))
}

/// Each patch's sums into its chunk of `terms` (`PATCH_SIZE` slots each), in parallel.
fn patch_sums<const K: usize, const P: usize, I: LocalIndex>(
    start: &[Vec3],
    columns: &[Vec<f32>],
    (vertices, vertex_starts): (&[u32], &[usize]),
    (triangles, triangle_starts): (&[[I; 3]], &[usize]),
    terms: &mut [f32],
) {
    let stride = stride(K);
    terms
        .par_chunks_mut(PATCH_SIZE * stride)
        .enumerate()
        .for_each_init(Scratch::default, |scratch, (patch, terms)| {
            let ids = &vertices[vertex_starts[patch]..vertex_starts[patch + 1]];
            let triangles = &triangles[triangle_starts[patch]..triangle_starts[patch + 1]];
            scratch.sums::<K, P, I>(start, columns, ids, triangles);
            // The patch's own vertices come first in its list: their sums fill its slots.
            for (slot, terms) in terms.chunks_exact_mut(stride).enumerate() {
                let vector = |v: Vec3A, to: &mut [f32]| to.copy_from_slice(&v.to_array());
                vector(scratch.constant[slot], &mut terms[..3]);
                for j in 0..K {
                    vector(
                        scratch.linear[slot * K + j],
                        &mut terms[3 + 3 * j..6 + 3 * j],
                    );
                }
                terms[3 + 3 * K..].copy_from_slice(&scratch.quadratic[slot * P..][..P]);
            }
        });
}

/// Per-thread buffers of one patch, reused from patch to patch.
#[derive(Default)]
struct Scratch {
    start: Vec<Vec3A>,
    /// `K` weights per vertex of the patch.
    weights: Vec<f32>,
    constant: Vec<Vec3A>,
    /// `K` per vertex.
    linear: Vec<Vec3A>,
    /// `P` per vertex.
    quadratic: Vec<f32>,
}

impl Scratch {
    fn sums<const K: usize, const P: usize, I: LocalIndex>(
        &mut self,
        start: &[Vec3],
        columns: &[Vec<f32>],
        ids: &[u32],
        triangles: &[[I; 3]],
    ) {
        let n = ids.len();
        self.start.clear();
        self.start
            .extend(ids.iter().map(|&v| Vec3A::from(start[v as usize])));
        self.weights.clear();
        self.weights.extend(
            ids.iter()
                .flat_map(|&v| columns.iter().map(move |c| c[v as usize])),
        );
        self.constant.clear();
        self.constant.resize(n, Vec3A::ZERO);
        self.linear.clear();
        self.linear.resize(n * K, Vec3A::ZERO);
        self.quadratic.clear();
        self.quadratic.resize(n * P, 0.0);
        // All sliced to their length for `n` vertices, so that one bounds check per corner
        // covers each.
        let f = &self.start[..n];
        let w = &self.weights[..n * K];
        let constant = &mut self.constant[..n];
        let linear = &mut self.linear[..n * K];
        let quadratic = &mut self.quadratic[..n * P];
        for &[a, b, c] in triangles {
            let (a, b, c) = (a.index(), b.index(), c.index());
            let (e1, e2) = (f[b] - f[a], f[c] - f[a]);
            let d1: [f32; K] = std::array::from_fn(|j| w[b * K + j] - w[a * K + j]);
            let d2: [f32; K] = std::array::from_fn(|j| w[c * K + j] - w[a * K + j]);
            let normal = e1.cross(e2);
            let m: [Vec3A; K] = std::array::from_fn(|j| e1 * d2[j] - e2 * d1[j]);
            let mut q = [0.0; P];
            for ((i, j), q) in pairs::<K>().zip(&mut q) {
                *q = d1[i] * d2[j] - d1[j] * d2[i];
            }
            for v in [a, b, c] {
                constant[v] += normal;
                for (sum, m) in linear[v * K..v * K + K].iter_mut().zip(&m) {
                    *sum += *m;
                }
                for (sum, q) in quadratic[v * P..v * P + P].iter_mut().zip(&q) {
                    *sum += *q;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{assert_normals_match, renumbered, scatter_normals, shuffled_grid};
    use super::*;

    /// A bump of weights over the grid around `(x, y)`.
    fn bump(positions: &[Vec3], x: f32, y: f32) -> Vec<f32> {
        positions
            .iter()
            .map(|p| (-(p.x - x).powi(2) / 400.0 - (p.y - y).powi(2) / 200.0).exp())
            .collect()
    }

    #[test]
    fn drag_normals_match_the_positions_they_stand_for() {
        let mut rng = fastrand::Rng::with_seed(13);
        // Its vertices on no triangle must get +Z, as the scatter's do.
        let (rest, triangles, _) = shuffled_grid(&mut rng);
        // Shuffled (normals copied back to vertex order) and renumbered (in place).
        let in_place = renumbered(&rest, &triangles);
        for (start, triangles) in [(rest, triangles), in_place] {
            let mut normals = VertexNormals::new(&triangles, start.len());
            // Overlapping bumps pulled out of the grid in different directions, so that every
            // term (constant, linear, and each product of two displacements) matters.
            let all = [
                bump(&start, 60.0, 30.0),
                bump(&start, 70.0, 35.0),
                bump(&start, 50.0, 25.0),
            ];
            let moves = [
                Vec3::new(0.0, 0.0, 8.0),
                Vec3::new(3.0, -2.0, 5.0),
                Vec3::new(-4.0, 6.0, -3.0),
            ];
            for moving in 1..=MAX_MOVING {
                let columns = &all[..moving];
                let mut sums = DragNormals::default();
                assert!(normals.start_drag(&start, columns, &mut sums));
                let mut out = vec![[1, 1]; start.len()];
                for scale in [0.0, 0.5, 1.0] {
                    let d: Vec<Vec3> = moves[..moving].iter().map(|&m| m * scale).collect();
                    assert!(normals.compute_drag(&sums, &d, &mut out));
                    let positions: Vec<Vec3> = (0..start.len())
                        .map(|v| start[v] + (0..moving).map(|j| d[j] * columns[j][v]).sum::<Vec3>())
                        .collect();
                    assert_normals_match(&out, &scatter_normals(&positions, &triangles));
                }
            }
        }
    }

    #[test]
    fn sums_of_another_size_are_refused() {
        let mut rng = fastrand::Rng::with_seed(14);
        let (start, triangles, _) = shuffled_grid(&mut rng);
        let mut normals = VertexNormals::new(&triangles, start.len());
        let column = bump(&start, 60.0, 30.0);
        let mut sums = DragNormals::default();
        let too_many = vec![column.clone(); MAX_MOVING + 1];
        assert!(!normals.start_drag(&start, &too_many, &mut sums));
        assert!(!normals.start_drag(&start, &[], &mut sums));
        assert!(!normals.start_drag(&start[1..], std::slice::from_ref(&column), &mut sums));
        assert!(normals.start_drag(&start, &[column], &mut sums));
        let mut out = vec![[1, 1]; start.len()];
        assert!(!normals.compute_drag(&sums, &[Vec3::X, Vec3::Y], &mut out));
        assert!(!normals.compute_drag(&sums, &[Vec3::X], &mut out[1..]));
        assert_eq!(
            out,
            vec![[1, 1]; start.len()],
            "a refused frame writes nothing"
        );
    }
}
