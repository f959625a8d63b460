//! [`HullMvc::weights`] for a block of [`BLOCK`] points at once, on SIMD registers ([`Lanes`]):
//! AVX-512 or AVX2 with FMA, chosen at run time, and the scalar path elsewhere. Points within
//! the face tolerance of a hull plane also take the scalar path, which owns the special cases.
//!
//! Eq. 2 reads the weights in `f32`, so [`HullMvc::weights_block_f32`] computes them in `f32`
//! lanes on AVX-512 and on AVX2: twice the lanes per instruction, and shorter approximations
//! (on AVX2 also an inverse square root estimate, which it lacks in `f64`).
//! `f32` loses digits near a hull plane, where the determinants vanish, and outside the hull,
//! where the terms of the triangles seen from behind cancel those seen from the front. So points
//! outside or closer than [`SINGLE_PRECISION_FACE_DISTANCE`] to a plane get the `f64` weights,
//! rounded.
//!
//! Divisions and square roots are the slowest instructions, so each point costs one division
//! per pair of triangles and one for the normalisation, and an inverse square root per corner
//! and per edge seen at an obtuse angle (inside [`angle_over_sine`]); except in `f64` on AVX2
//! the latter are Newton-refined estimates.

#[cfg(target_arch = "x86_64")]
use crate::angle_over_sine::angle_over_sine;
use crate::block::{BLOCK, BlockPoints, BlockRow, Register, lanes, used_lanes};
#[cfg(target_arch = "x86_64")]
use crate::lanes::{
    Avx2, Avx2Single, Avx512, Avx512Single, InstructionSet, Lanes, Pair, Vec3s, dot, token_function,
};
use crate::mvc::{HullMvc, HullSide, MvcScratch};
use glam::DVec3;

/// Distance to a hull plane, relative to the hull's diagonal, below which the `f32` kernel
/// leaves a point inside the hull to the `f64` one. Beyond it the `f32` weights stay within
/// [`single_precision_error_bound`] of the `f64` ones (tested), and still were at a hundredth
/// of it; nearer, the heights above the planes lose their digits.
pub const SINGLE_PRECISION_FACE_DISTANCE: f64 = 1e-5;

/// How far a weight of the `f32` kernels (either of them) may be from the `f64` one, for a
/// point they keep (inside the hull, farther than [`SINGLE_PRECISION_FACE_DISTANCE`] from its
/// planes) and a hull of `h` points: `(1.5 h + 22) u` with `u = 2⁻²⁴`, 2.4e-6 for 12 points.
/// Other points get the `f64` weights rounded, within `u |λ|`.
///
/// The count behind it, first order, every rounding (`u` each) and approximation at its worst,
/// adding up along the path of a weight. Inside a convex hull each weight is `W_i / Σ W_j`
/// with `W_i = ρ_i Σ_t μ_ti` (`ρ_i` the inverse distance to corner `i`, `μ_ti` triangle `t`'s
/// part), every term non-negative, so a relative error `β` of the terms is one of the `W_i`,
/// and moves `λ_i` by at most `2 β λ_i (1 − λ_i) <= β / 2`. One term: `c − x` rounded (1), `|d|²`
/// (1.5 on `ρ`), the inverse square root (5: the 14-bit AVX-512 estimate after one Newton step
/// is within 1.6, the AVX2 estimate, within 1.5 · 2⁻¹² by Intel's specification and vendors'
/// differ, within 4.9), the unit vector (1), the cross product (2), `cos θ` and `sin² θ` (3),
/// `θ / sin θ` (16, as [`angle_over_sine`]'s tests bound it), its product (1), the mean vector
/// (2), the projection (3), the determinant (3) and its reciprocal (3), `k` fused additions for
/// the `k <= h − 1` triangles at a corner, the product by `ρ` (1): `β <= 41.5 + h`. The
/// normalisation adds `h − 1` for the sum and 2 for its reciprocal and product, on `λ_i <= 1`:
/// `β / 2 + h + 1 <= 1.5 h + 21.75`.
#[cfg(test)]
pub fn single_precision_error_bound(h: usize) -> f64 {
    (1.5 * h as f64 + 22.0) * f64::from(f32::EPSILON) / 2.0
}

/// Per-thread buffers of the block kernels, and the instruction set they run on: detected once
/// when the buffers are made, for every block of the batch they serve.
#[derive(Clone, Debug)]
pub struct BatchScratch {
    /// `None`: the scalar path.
    instruction_set: Option<InstructionSet>,
    scalar: MvcScratch,
    row: Vec<f64>,
    /// The `f64` weights of a block with lanes the `f32` kernel leaves to them.
    exact_rows: Vec<BlockRow<f64>>,
    registers: RegisterFile<f64>,
    single_registers: RegisterFile<f32>,
}

impl Default for BatchScratch {
    fn default() -> Self {
        Self {
            instruction_set: InstructionSet::detect(),
            scalar: MvcScratch::default(),
            row: Vec::new(),
            exact_rows: Vec::new(),
            registers: RegisterFile::default(),
            single_registers: RegisterFile::default(),
        }
    }
}

/// No SIMD kernels off x86-64: every block takes the scalar path.
#[cfg(not(target_arch = "x86_64"))]
#[derive(Clone, Copy, Debug)]
pub(crate) enum InstructionSet {}

#[cfg(not(target_arch = "x86_64"))]
impl InstructionSet {
    pub(crate) fn all() -> [(&'static str, Option<Self>); 0] {
        []
    }

    pub(crate) fn detect() -> Option<Self> {
        None
    }

    pub(crate) fn available() -> impl Iterator<Item = Self> {
        std::iter::empty()
    }
}

/// The `f64` kernel of `set` for one block: `(lanes nearer than `near` to a hull plane or
/// otherwise left to the scalar path, lanes outside the hull)`.
fn weights_on(
    set: InstructionSet,
    mvc: &HullMvc,
    xs: &BlockPoints,
    registers: &mut RegisterFile<f64>,
    near: f64,
    rows: &mut [BlockRow<f64>],
) -> (u32, u32) {
    match set {
        #[cfg(target_arch = "x86_64")]
        InstructionSet::Avx512(token) => {
            weights_block_avx512(token, mvc, xs, registers, near, rows)
        }
        #[cfg(target_arch = "x86_64")]
        InstructionSet::Avx2(token) => weights_block_avx2(token, mvc, xs, registers, near, rows),
    }
}

/// The same in `f32`: the second bits are lanes left to the `f64` path.
fn single_weights_on(
    set: InstructionSet,
    mvc: &HullMvc,
    xs: &BlockPoints,
    registers: &mut RegisterFile<f32>,
    near: f64,
    rows: &mut [BlockRow<f32>],
) -> (u32, u32) {
    match set {
        #[cfg(target_arch = "x86_64")]
        InstructionSet::Avx512(token) => {
            weights_block_avx512_single(token, mvc, xs, registers, near, rows)
        }
        #[cfg(target_arch = "x86_64")]
        InstructionSet::Avx2(token) => {
            weights_block_avx2_single(token, mvc, xs, registers, near, rows)
        }
    }
}

/// What [`HullMvc::weights_block_f32`] computes on, on this CPU: the registers picked at run
/// time, which set its speed (`cagefree bench` reports it, so figures from different machines
/// are compared knowing it).
pub fn single_precision_kernel() -> &'static str {
    match InstructionSet::detect() {
        #[cfg(target_arch = "x86_64")]
        Some(InstructionSet::Avx512(_)) => "AVX-512 f32",
        #[cfg(target_arch = "x86_64")]
        Some(InstructionSet::Avx2(_)) => "AVX2+FMA f32",
        None => "scalar f64",
    }
}

impl HullMvc {
    /// Weights of the first `count` points of `xs` (the rest is padding) into `rows` (one row of
    /// [`BLOCK`] per column); returns a bit per point outside the hull.
    pub fn weights_block(
        &self,
        xs: &BlockPoints,
        count: usize,
        scratch: &mut BatchScratch,
        rows: &mut [BlockRow<f64>],
    ) -> u32 {
        let registers = &mut scratch.registers;
        let (scalar_bits, outside_bits) = scratch.instruction_set.map_or((u32::MAX, 0), |set| {
            weights_on(set, self, xs, registers, self.tolerance(), rows)
        });
        let used = used_lanes(count);
        let mut outside_bits = outside_bits & used & !scalar_bits;
        scratch.row.resize(self.columns().len(), 0.0);
        for l in lanes(scalar_bits & used) {
            let x = DVec3::new(xs[0][l], xs[1][l], xs[2][l]);
            if self.weights(x, &mut scratch.scalar, &mut scratch.row) == HullSide::Outside {
                outside_bits |= 1 << l;
            }
            for (row, &w) in rows.iter_mut().zip(&scratch.row) {
                row[l] = w;
            }
        }
        outside_bits
    }

    /// [`HullMvc::weights_block`] rounded to `f32`, for eq. 2: computed in `f32` where the CPU
    /// has the kernel and the point is inside, within [`single_precision_error_bound`] of the
    /// `f64` weights; returns a bit per point outside.
    pub fn weights_block_f32(
        &self,
        xs: &BlockPoints,
        count: usize,
        scratch: &mut BatchScratch,
        rows: &mut [BlockRow<f32>],
    ) -> u32 {
        let near = self.diagonal() * SINGLE_PRECISION_FACE_DISTANCE;
        let registers = &mut scratch.single_registers;
        let (near_bits, outside_bits) = scratch.instruction_set.map_or((u32::MAX, 0), |set| {
            single_weights_on(set, self, xs, registers, near, rows)
        });
        let exact_lanes = (near_bits | outside_bits) & used_lanes(count);
        if exact_lanes == 0 {
            return 0;
        }
        let mut exact = std::mem::take(&mut scratch.exact_rows);
        exact.resize(self.columns().len(), BlockRow::splat(0.0));
        let exact_outside = self.weights_block(xs, count, scratch, &mut exact);
        for (row, exact) in rows.iter_mut().zip(&exact) {
            for l in lanes(exact_lanes) {
                row[l] = exact[l] as f32;
            }
        }
        scratch.exact_rows = exact;
        exact_outside & exact_lanes
    }
}

/// Defines a kernel entry point: `weights_block_with` for one register type, compiled with the
/// features of its token and entered with the token.
macro_rules! kernel {
    ($(#[$doc:meta])* $name:ident, $token:ident, $element:ty, $lanes:ty) => {
        #[cfg(target_arch = "x86_64")]
        token_function! {
            $(#[$doc])*
            fn $name(
                token: $token,
                mvc: &HullMvc,
                xs: &BlockPoints,
                registers: &mut RegisterFile<$element>,
                near: f64,
                rows: &mut [BlockRow<$element>],
            ) -> (u32, u32) {
                weights_block_with::<$lanes>(token, mvc, xs, registers, near, rows)
            }
        }
    };
}

kernel!(weights_block_avx512, Avx512Token, f64, Pair<Pair<Avx512>>);
kernel!(
    /// Two registers per value, 32 lanes: one step per block.
    weights_block_avx512_single, Avx512Token, f32, Pair<Avx512Single>
);
kernel!(weights_block_avx2, Avx2Token, f64, Pair<Avx2>);
kernel!(
    /// Four registers per value, 32 lanes: one step per block, as on AVX-512. One and two
    /// registers were slower, the kernel waiting on its dependency chains (`hull_weights_f32`
    /// in benches/kernels.rs times this one).
    weights_block_avx2_single, Avx2Token, f32, Pair<Pair<Avx2Single>>
);

/// The values of one step of a kernel, for `h` corners, `e` edges and `t` triangles: far more
/// than the CPU has registers, so they live in memory (in L1), typed so that each access is
/// one bounds check.
#[derive(Clone, Debug, Default)]
struct RegisterFile<T> {
    /// Unit vectors to the corners.
    to_corner: Vec<[Register<T>; 3]>,
    inverse_distance: Vec<Register<T>>,
    /// `u_j × u_k` per edge `(j, k)`.
    edge_cross: Vec<[Register<T>; 3]>,
    /// `θ/sin θ` times the edge's cross product.
    edge_mean_term: Vec<[Register<T>; 3]>,
    inverse_determinant: Vec<Register<T>>,
    weights: Vec<Register<T>>,
}

impl<T: Copy + Default> RegisterFile<T> {
    fn resize(&mut self, h: usize, e: usize, t: usize) {
        let zero = Register::splat(T::default());
        self.to_corner.resize(h, [zero; 3]);
        self.inverse_distance.resize(h, zero);
        self.edge_cross.resize(e, [zero; 3]);
        self.edge_mean_term.resize(e, [zero; 3]);
        self.inverse_determinant.resize(t, zero);
        self.weights.resize(h, zero);
    }
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn cross<V: Lanes>(a: &Vec3s<V>, b: &Vec3s<V>) -> Vec3s<V> {
    [
        a[1].mul_add(b[2], -(a[2] * b[1])),
        a[2].mul_add(b[0], -(a[0] * b[2])),
        a[0].mul_add(b[1], -(a[1] * b[0])),
    ]
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn load3<V: Lanes>(token: V::Token, [x, y, z]: &[Register<V::Element>; 3]) -> Vec3s<V> {
    [
        V::load(token, &x.0),
        V::load(token, &y.0),
        V::load(token, &z.0),
    ]
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn store3<V: Lanes>(to: &mut [Register<V::Element>; 3], [x, y, z]: Vec3s<V>) {
    x.store(&mut to[0].0);
    y.store(&mut to[1].0);
    z.store(&mut to[2].0);
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn scale<V: Lanes>([x, y, z]: Vec3s<V>, s: V) -> Vec3s<V> {
    [x * s, y * s, z * s]
}

/// `det(u_0, u_1, u_2)` of triangle `f`, from the cross product of its edge opposite corner 0.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn determinant<V: Lanes>(
    token: V::Token,
    mvc: &HullMvc,
    r: &RegisterFile<V::Element>,
    f: usize,
) -> V {
    let (e0, s0) = mvc.opposite_edges[f][0];
    let u: Vec3s<V> = load3(token, &r.to_corner[mvc.triangles[f][0]]);
    let determinant = dot(&u, &load3(token, &r.edge_cross[e0]));
    if s0 > 0.0 { determinant } else { -determinant }
}

/// The block in steps of `V::COUNT` lanes; see [`HullMvc::weights_block`] and [`weights_on`].
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn weights_block_with<V: Lanes>(
    token: V::Token,
    mvc: &HullMvc,
    xs: &BlockPoints,
    r: &mut RegisterFile<V::Element>,
    near: f64,
    rows: &mut [BlockRow<V::Element>],
) -> (u32, u32) {
    let (h, e, t) = (mvc.corners.len(), mvc.edges.len(), mvc.triangles.len());
    r.resize(h, e, t);
    let (mut scalar_bits, mut outside_bits) = (0, 0);
    for step in 0..BLOCK / V::COUNT {
        let lanes = step * V::COUNT..(step + 1) * V::COUNT;
        let mut nearest = V::splat(token, f64::INFINITY);
        let mut farthest_out = V::splat(token, f64::NEG_INFINITY);
        let corners = mvc.corners.iter().zip(&mvc.normals_at_corner);
        let spills = r.to_corner.iter_mut().zip(&mut r.inverse_distance);
        for ((c, normals), (to_corner, inverse_distance)) in corners.zip(spills) {
            let d = [
                V::difference(token, c.x, &xs[0][lanes.clone()]),
                V::difference(token, c.y, &xs[1][lanes.clone()]),
                V::difference(token, c.z, &xs[2][lanes.clone()]),
            ];
            // `x` is `n · (x − c)` above the plane of each triangle with `c` as first corner.
            for n in normals {
                let height = -dot(
                    &d,
                    &[
                        V::splat(token, n.x),
                        V::splat(token, n.y),
                        V::splat(token, n.z),
                    ],
                );
                nearest = nearest.min(height.abs());
                farthest_out = farthest_out.max(height);
            }
            let inverse = dot(&d, &d).inverse_sqrt();
            inverse.store(&mut inverse_distance.0);
            store3(to_corner, scale(d, inverse));
        }

        // The mean vectors below are twice those of the formula: the factor cancels in the
        // normalisation.
        let spills = r.edge_cross.iter_mut().zip(&mut r.edge_mean_term);
        for (&[j, k], (edge_cross, edge_mean_term)) in mvc.edges.iter().zip(spills) {
            let a: Vec3s<V> = load3(token, &r.to_corner[j]);
            let b: Vec3s<V> = load3(token, &r.to_corner[k]);
            let c = cross(&a, &b);
            let s = angle_over_sine(dot(&a, &b), dot(&c, &c));
            store3(edge_cross, c);
            store3(edge_mean_term, scale(c, s));
        }

        // Reciprocal determinants, two per division.
        for f in (0..t).step_by(2) {
            let a: V = determinant(token, mvc, r, f);
            if f + 1 < t {
                let b: V = determinant(token, mvc, r, f + 1);
                let reciprocal = (a * b).reciprocal();
                (reciprocal * b).store(&mut r.inverse_determinant[f].0);
                (reciprocal * a).store(&mut r.inverse_determinant[f + 1].0);
            } else {
                a.reciprocal().store(&mut r.inverse_determinant[f].0);
            }
        }

        for w in &mut r.weights {
            V::splat(token, 0.0).store(&mut w.0);
        }
        // Per triangle, its mean vector `m = Σ ± θ/sin θ (u_j × u_k)` over its edges, and per
        // corner `m · (u_j × u_k)` of the opposite edge over the determinant: the corner's
        // weight before the division by its distance, which comes once at the end. The signs
        // are the same in every step: they pick a subtraction instead of costing a
        // multiplication or a negation.
        let triangles = mvc.triangles.iter().zip(&mvc.opposite_edges);
        for ((corners, opposite), inverse) in triangles.zip(&r.inverse_determinant) {
            let mut mean = [V::splat(token, 0.0); 3];
            for &(edge, sign) in opposite {
                let m: Vec3s<V> = load3(token, &r.edge_mean_term[edge]);
                mean = if sign > 0.0 {
                    [mean[0] + m[0], mean[1] + m[1], mean[2] + m[2]]
                } else {
                    [mean[0] - m[0], mean[1] - m[1], mean[2] - m[2]]
                };
            }
            let inverse = V::load(token, &inverse.0);
            for (&corner, &(edge, sign)) in corners.iter().zip(opposite) {
                let projection = dot(&mean, &load3(token, &r.edge_cross[edge]));
                let w = &mut r.weights[corner].0;
                let weight = if sign > 0.0 {
                    projection.mul_add(inverse, V::load(token, w))
                } else {
                    projection.neg_mul_add(inverse, V::load(token, w))
                };
                weight.store(w);
            }
        }

        let mut sum = V::splat(token, 0.0);
        for (w, inverse_distance) in r.weights.iter_mut().zip(&r.inverse_distance) {
            let weight = V::load(token, &w.0) * V::load(token, &inverse_distance.0);
            weight.store(&mut w.0);
            sum = sum + weight;
        }
        let inverse = sum.reciprocal();
        for (w, row) in r.weights.iter().zip(rows.iter_mut()) {
            (V::load(token, &w.0) * inverse).store(&mut row[lanes.clone()]);
        }
        let scalar = nearest.le(V::splat(token, near)) | !inverse.is_finite();
        scalar_bits |= V::bits(scalar) << lanes.start;
        outside_bits |= V::bits(farthest_out.gt(V::splat(token, mvc.tolerance()))) << lanes.start;
    }
    (scalar_bits, outside_bits)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hull::ConvexHull;

    /// Prints which of the kernels in `element` this CPU runs for `test` and which it skips, so
    /// that a run on a CPU without AVX-512 says it did not test it (`cargo test -- --nocapture`).
    fn report_kernels(test: &str, element: &str) {
        for (name, set) in InstructionSet::all() {
            if set.is_some() {
                println!("{test}: runs {name} {element}");
            } else {
                println!(
                    "{test}: SKIPPED {name} {element}: this CPU lacks it, so it is not tested here"
                );
            }
        }
    }

    #[test]
    fn every_kernel_equals_scalar_inside_outside_and_next_to_faces() {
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
        let mut scratch = BatchScratch::default();
        let mut scalar_scratch = MvcScratch::default();
        let mut row = vec![0.0; h];
        let (mut inside, mut outside) = (0, 0);
        report_kernels("every_kernel_equals_scalar", "f64");
        let every_path = InstructionSet::available().map(Some).chain([None]);
        for (kernel, block) in every_path.flat_map(|k| xs.chunks(BLOCK).map(move |b| (k, b))) {
            let mut points = [BlockRow::splat(0.0); 3];
            for (l, p) in block.iter().enumerate() {
                (points[0][l], points[1][l], points[2][l]) = (p.x, p.y, p.z);
            }
            let mut rows = vec![BlockRow::splat(f64::NAN); h];
            scratch.instruction_set = kernel;
            let outside_bits = mvc.weights_block(&points, block.len(), &mut scratch, &mut rows);
            for (l, &x) in block.iter().enumerate() {
                let side = mvc.weights(x, &mut scalar_scratch, &mut row);
                let is_outside = side == HullSide::Outside;
                assert_eq!(outside_bits >> l & 1 == 1, is_outside, "point {x}");
                if is_outside {
                    outside += 1;
                } else {
                    inside += 1;
                }
                for (a, b) in row.iter().zip(&rows) {
                    let b = b[l];
                    assert!((a - b).abs() < 1e-12 * a.abs().max(1.0), "{x}: {a} vs {b}");
                }
            }
            let padding = u32::MAX.checked_shl(block.len() as u32).unwrap_or(0);
            assert_eq!(outside_bits & padding, 0, "padding lanes are not reported");
        }
        assert!(inside > 0 && outside > 0);
    }

    /// Points inside and around `points`' hull, on every hull triangle at distances from 1e-12
    /// to 0.1 diagonals on both sides, and at its corners and edges.
    fn points_around(points: &[DVec3], rng: &mut fastrand::Rng) -> (HullMvc, Vec<DVec3>) {
        let hull = ConvexHull::new(points).unwrap();
        let mvc = HullMvc::new(&hull, points);
        let (lo, hi) = points.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        let mut random = || DVec3::new(rng.f64(), rng.f64(), rng.f64());
        let (centre, size) = ((lo + hi) / 2.0, hi - lo);
        let mut xs: Vec<DVec3> = (0..4000)
            .map(|_| centre + (random() - 0.5) * 1.2 * size)
            .collect();
        for (t, &(n, _)) in hull.triangles.iter().zip(&mvc.planes) {
            let [a, b, c] = t.map(|i| points[i as usize]);
            for k in 1..=12 {
                for side in [-1.0, 1.0] {
                    let w = [
                        random(),
                        DVec3::new(1.0, 0.0, 0.0),
                        DVec3::new(0.5, 0.5, 0.0),
                    ][k % 3];
                    let w = w / (w.x + w.y + w.z);
                    let on_face = a * w.x + b * w.y + c * w.z;
                    xs.push(on_face + n * side * mvc.diagonal() * 1.5 * 10f64.powi(-(k as i32)));
                }
            }
        }
        (mvc, xs)
    }

    /// The largest difference between the `f64` weights and those the program computes in
    /// `f32` on `set` (its `f32` kernel, with its `f64` kernel where the `f32` one leaves lanes;
    /// `None`: the scalar `f64` weights rounded), checking the outside bits on the way.
    fn worst_single_precision_error(
        mvc: &HullMvc,
        xs: &[DVec3],
        set: Option<InstructionSet>,
    ) -> f64 {
        let h = mvc.columns().len();
        let mut scratch = BatchScratch {
            instruction_set: set,
            ..BatchScratch::default()
        };
        let mut scalar_scratch = MvcScratch::default();
        let mut exact = vec![0.0; h];
        let mut worst: f64 = 0.0;
        for block in xs.chunks(BLOCK) {
            let mut points = [BlockRow::splat(0.0); 3];
            for (l, p) in block.iter().enumerate() {
                (points[0][l], points[1][l], points[2][l]) = (p.x, p.y, p.z);
            }
            let mut rows = vec![BlockRow::splat(f32::NAN); h];
            let outside_bits = mvc.weights_block_f32(&points, block.len(), &mut scratch, &mut rows);
            for (l, &x) in block.iter().enumerate() {
                let side = mvc.weights(x, &mut scalar_scratch, &mut exact);
                assert_eq!(outside_bits >> l & 1 == 1, side == HullSide::Outside, "{x}");
                for (a, b) in exact.iter().zip(&rows) {
                    worst = worst.max((a - f64::from(b[l])).abs());
                }
            }
        }
        worst
    }

    /// Every kernel this CPU has, and the rounded `f64` weights, within the bound derived for
    /// all of them, on a small hull far from the origin (where `f32` coordinates alone would
    /// lose the shape) and on a hull of 40 points. Prints which kernels ran, and which this CPU
    /// could not check.
    #[test]
    fn single_precision_weights_are_within_the_derived_bound_on_every_kernel() {
        let mut rng = fastrand::Rng::with_seed(22);
        let origin = DVec3::new(1e4, -3e3, 2e3);
        let small: Vec<DVec3> = (0..12)
            .map(|_| origin + DVec3::new(rng.f64(), rng.f64(), rng.f64()) * 2.0 - 1.0)
            .collect();
        let sphere: Vec<DVec3> = (0..40)
            .map(|_| {
                let (z, azimuth) = (rng.f64() * 2.0 - 1.0, rng.f64() * std::f64::consts::TAU);
                let r = (1.0 - z * z).sqrt();
                DVec3::new(r * azimuth.cos(), r * azimuth.sin(), z)
            })
            .collect();
        report_kernels("single_precision_within_bound", "f32");
        for points in [small, sphere] {
            let (mvc, xs) = points_around(&points, &mut rng);
            let h = mvc.columns().len();
            let bound = single_precision_error_bound(h);
            let every_path = InstructionSet::all()
                .into_iter()
                .filter(|(_, set)| set.is_some())
                .map(|(name, set)| (format!("{name} f32"), set))
                .chain([("scalar f64 rounded".to_owned(), None)]);
            for (name, set) in every_path {
                let worst = worst_single_precision_error(&mvc, &xs, set);
                println!(
                    "{name}, hull of {h} points: worst {worst:.3e} = {:.2} u, {:.0}% of the \
                     bound {bound:.3e}",
                    worst / (f64::from(f32::EPSILON) / 2.0),
                    100.0 * worst / bound
                );
                assert!(
                    worst < bound,
                    "{name}, hull of {h} points: {worst} >= {bound}"
                );
            }
        }
    }
}
