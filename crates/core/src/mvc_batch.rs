//! [`HullMvc::weights`] for a block of [`BLOCK`] points at once, on SIMD registers ([`Lanes`]):
//! AVX-512 or AVX2 with FMA, chosen at run time, and the scalar path elsewhere. Points within
//! the face tolerance of a hull plane also take the scalar path, which owns the special cases.
//!
//! Eq. 2 reads the weights in `f32`, so [`HullMvc::weights_block_f32`] computes them in `f32`
//! lanes where AVX-512 has them: twice the lanes per instruction, and shorter approximations.
//! `f32` loses digits near a hull plane, where the determinants vanish, and outside the hull,
//! where the terms of the triangles seen from behind cancel those seen from the front. So points
//! outside or closer than [`SINGLE_PRECISION_FACE_DISTANCE`] to a plane get the `f64` weights,
//! rounded.
//!
//! Divisions and square roots are the slowest instructions, so each point costs one division
//! per pair of triangles and one for the normalisation, and an inverse square root per corner
//! and per edge (inside [`angle_over_sine`]); on AVX-512 those are Newton-refined estimates.

#[cfg(target_arch = "x86_64")]
use crate::angle_over_sine::angle_over_sine;
#[cfg(target_arch = "x86_64")]
use crate::lanes::{Avx2, Avx512, Avx512Single, Lanes, Pair};
use crate::mvc::{HullMvc, HullSide, MvcScratch};
use glam::DVec3;

/// Points per block: the unit of the blocked weight layouts of [`crate::Coordinates`], and the
/// kernel's step on AVX-512 (four registers per value: measured 1.6x faster than one, which left
/// the kernel waiting on its dependency chains). At most 32, the bits of a lane mask.
pub const BLOCK: usize = 32;

/// One value per point of a block, aligned so that SIMD loads and stores of it never split a
/// cache line (which made the kernel a third slower).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub struct BlockRow<T>(pub [T; BLOCK]);

impl<T: Copy> BlockRow<T> {
    pub const fn splat(value: T) -> Self {
        Self([value; BLOCK])
    }
}

impl<T> std::ops::Deref for BlockRow<T> {
    type Target = [T; BLOCK];
    fn deref(&self) -> &[T; BLOCK] {
        &self.0
    }
}

impl<T> std::ops::DerefMut for BlockRow<T> {
    fn deref_mut(&mut self) -> &mut [T; BLOCK] {
        &mut self.0
    }
}

/// One block of points, as x, y and z rows.
pub type BlockPoints = [BlockRow<f64>; 3];

/// Distance to a hull plane, relative to the hull's diagonal, below which the `f32` kernel
/// leaves a point inside the hull to the `f64` one. The `f32` weights stay within 2.5e-7 of
/// the `f64` ones beyond it (tested), and still were at a hundredth of it; nearer, the heights
/// above the planes lose their digits.
pub const SINGLE_PRECISION_FACE_DISTANCE: f64 = 1e-5;

/// Per-thread buffers of the block kernels.
#[derive(Clone, Debug, Default)]
pub struct BatchScratch {
    scalar: MvcScratch,
    row: Vec<f64>,
    /// The `f64` weights of a block with lanes the `f32` kernel leaves to them.
    exact_rows: Vec<BlockRow<f64>>,
    /// The kernels' registers, spilled: see [`Registers`].
    #[cfg(target_arch = "x86_64")]
    registers: Vec<Register<f64>>,
    #[cfg(target_arch = "x86_64")]
    single_registers: Vec<Register<f32>>,
}

/// One spilled register, aligned so that its loads and stores never split a cache line.
#[derive(Clone, Copy, Debug)]
#[repr(align(64))]
struct Register<T>([T; BLOCK]);

/// A SIMD kernel for one block, in lanes of `T`: `(lanes nearer than the given distance to a
/// hull plane or otherwise left to a more precise path, lanes outside the hull)`. Unsafe to
/// call on a CPU without the kernel's features; [`kernels`] and [`single_kernel`] only give
/// those it has.
type Kernel<T> =
    unsafe fn(&HullMvc, &BlockPoints, &mut Vec<Register<T>>, f64, &mut [BlockRow<T>]) -> (u32, u32);

/// The `f64` kernels this CPU runs, fastest first.
#[cfg(target_arch = "x86_64")]
fn kernels() -> impl Iterator<Item = Kernel<f64>> {
    let avx512 = Avx512::is_available().then_some(weights_block_avx512 as Kernel<f64>);
    let avx2 = Avx2::is_available().then_some(weights_block_avx2 as Kernel<f64>);
    avx512.into_iter().chain(avx2)
}

#[cfg(not(target_arch = "x86_64"))]
fn kernels() -> impl Iterator<Item = Kernel<f64>> {
    std::iter::empty()
}

/// The `f32` kernel, where this CPU runs one.
#[cfg(target_arch = "x86_64")]
fn single_kernel() -> Option<Kernel<f32>> {
    Avx512::is_available().then_some(weights_block_avx512_single as Kernel<f32>)
}

#[cfg(not(target_arch = "x86_64"))]
fn single_kernel() -> Option<Kernel<f32>> {
    None
}

/// The lanes whose bit is set, ascending.
pub(crate) fn lanes(mut bits: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (bits != 0).then(|| {
            let l = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            l
        })
    })
}

/// A bit per lane of the first `count` points of a block.
fn used_lanes(count: usize) -> u32 {
    ((1u64 << count) - 1) as u32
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
        self.weights_block_using(kernels().next(), xs, count, scratch, rows)
    }

    /// [`HullMvc::weights_block`] rounded to `f32`, for eq. 2: computed in `f32` where the CPU
    /// has the kernel and the point is inside, within 2.5e-7 of the `f64` weights; returns a bit
    /// per point outside.
    pub fn weights_block_f32(
        &self,
        xs: &BlockPoints,
        count: usize,
        scratch: &mut BatchScratch,
        rows: &mut [BlockRow<f32>],
    ) -> u32 {
        self.weights_block_f32_using(single_kernel(), xs, count, scratch, rows)
    }

    fn weights_block_f32_using(
        &self,
        kernel: Option<Kernel<f32>>,
        xs: &BlockPoints,
        count: usize,
        scratch: &mut BatchScratch,
        rows: &mut [BlockRow<f32>],
    ) -> u32 {
        let near = self.diagonal() * SINGLE_PRECISION_FACE_DISTANCE;
        #[cfg(target_arch = "x86_64")]
        let registers = &mut scratch.single_registers;
        #[cfg(not(target_arch = "x86_64"))]
        let registers = &mut Vec::new();
        // SAFETY: `single_kernel` gives only a kernel whose features this CPU has.
        let (near_bits, outside_bits) = kernel.map_or((u32::MAX, 0), |k| unsafe {
            k(self, xs, registers, near, rows)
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

    fn weights_block_using(
        &self,
        kernel: Option<Kernel<f64>>,
        xs: &BlockPoints,
        count: usize,
        scratch: &mut BatchScratch,
        rows: &mut [BlockRow<f64>],
    ) -> u32 {
        #[cfg(target_arch = "x86_64")]
        let registers = &mut scratch.registers;
        #[cfg(not(target_arch = "x86_64"))]
        let registers = &mut Vec::new();
        // SAFETY: `kernels` lists only kernels whose features this CPU has.
        let (mut scalar_bits, outside_bits) = kernel.map_or((u32::MAX, 0), |k| unsafe {
            k(self, xs, registers, self.tolerance(), rows)
        });
        let used = used_lanes(count);
        scalar_bits &= used;
        let mut outside_bits = outside_bits & used & !scalar_bits;
        scratch.row.resize(self.columns().len(), 0.0);
        while scalar_bits != 0 {
            let l = scalar_bits.trailing_zeros() as usize;
            scalar_bits &= scalar_bits - 1;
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
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
fn weights_block_avx512(
    mvc: &HullMvc,
    xs: &BlockPoints,
    registers: &mut Vec<Register<f64>>,
    near: f64,
    rows: &mut [BlockRow<f64>],
) -> (u32, u32) {
    weights_block_with::<Pair<Pair<Avx512>>>(mvc, xs, registers, near, rows)
}

/// Two registers per value, 32 lanes: one step per block.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
fn weights_block_avx512_single(
    mvc: &HullMvc,
    xs: &BlockPoints,
    registers: &mut Vec<Register<f32>>,
    near: f64,
    rows: &mut [BlockRow<f32>],
) -> (u32, u32) {
    weights_block_with::<Pair<Avx512Single>>(mvc, xs, registers, near, rows)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn weights_block_avx2(
    mvc: &HullMvc,
    xs: &BlockPoints,
    registers: &mut Vec<Register<f64>>,
    near: f64,
    rows: &mut [BlockRow<f64>],
) -> (u32, u32) {
    weights_block_with::<Pair<Avx2>>(mvc, xs, registers, near, rows)
}

/// Where each quantity of one step lives in [`BatchScratch::registers`]: `h` corners, `e`
/// edges and `t` triangles.
#[cfg(target_arch = "x86_64")]
struct Registers {
    /// Unit vectors to the corners, 3 per corner.
    to_corner: usize,
    inverse_distance: usize,
    /// `u_j × u_k` per edge, 3 each.
    edge_cross: usize,
    /// `½ θ/sin θ` times the edge's cross product, 3 each.
    edge_mean_term: usize,
    inverse_determinant: usize,
    weights: usize,
    len: usize,
}

#[cfg(target_arch = "x86_64")]
impl Registers {
    fn new(h: usize, e: usize, t: usize) -> Self {
        let to_corner = 0;
        let inverse_distance = to_corner + 3 * h;
        let edge_cross = inverse_distance + h;
        let edge_mean_term = edge_cross + 3 * e;
        let inverse_determinant = edge_mean_term + 3 * e;
        let weights = inverse_determinant + t;
        Self {
            to_corner,
            inverse_distance,
            edge_cross,
            edge_mean_term,
            inverse_determinant,
            weights,
            len: weights + h,
        }
    }
}

/// A vector per lane, as x, y and z registers.
#[cfg(target_arch = "x86_64")]
type Vec3s<V> = [V; 3];

#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn dot<V: Lanes>(a: &Vec3s<V>, b: &Vec3s<V>) -> V {
    a[0].mul_add(b[0], a[1].mul_add(b[1], a[2] * b[2]))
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
fn load3<V: Lanes>(registers: &[Register<V::Element>], at: usize) -> Vec3s<V> {
    [
        V::load(&registers[at].0),
        V::load(&registers[at + 1].0),
        V::load(&registers[at + 2].0),
    ]
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn store3<V: Lanes>(registers: &mut [Register<V::Element>], at: usize, [x, y, z]: Vec3s<V>) {
    x.store(&mut registers[at].0);
    y.store(&mut registers[at + 1].0);
    z.store(&mut registers[at + 2].0);
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn scale<V: Lanes>([x, y, z]: Vec3s<V>, s: V) -> Vec3s<V> {
    [x * s, y * s, z * s]
}

/// `det(u_0, u_1, u_2)` of triangle `f`, from the cross product of its edge opposite corner 0.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn determinant<V: Lanes>(mvc: &HullMvc, at: &Registers, r: &[Register<V::Element>], f: usize) -> V {
    let (e0, s0) = mvc.opposite_edges[f][0];
    let u: Vec3s<V> = load3(r, at.to_corner + 3 * mvc.triangles[f][0]);
    dot(&u, &load3(r, at.edge_cross + 3 * e0)) * V::splat(s0)
}

/// The block in steps of `V::COUNT` lanes; see [`HullMvc::weights_block`] and [`Kernel`].
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn weights_block_with<V: Lanes>(
    mvc: &HullMvc,
    xs: &BlockPoints,
    registers: &mut Vec<Register<V::Element>>,
    near: f64,
    rows: &mut [BlockRow<V::Element>],
) -> (u32, u32) {
    let (h, e, t) = (mvc.corners.len(), mvc.edges.len(), mvc.triangles.len());
    let at = Registers::new(h, e, t);
    registers.resize(at.len, Register([V::Element::default(); BLOCK]));
    let r = &mut registers[..at.len];
    let (mut scalar_bits, mut outside_bits) = (0, 0);
    for step in 0..BLOCK / V::COUNT {
        let lanes = step * V::COUNT..(step + 1) * V::COUNT;
        let mut nearest = V::splat(f64::INFINITY);
        let mut farthest_out = V::splat(f64::NEG_INFINITY);
        for (k, c) in mvc.corners.iter().enumerate() {
            let d = [
                V::difference(c.x, &xs[0][lanes.clone()]),
                V::difference(c.y, &xs[1][lanes.clone()]),
                V::difference(c.z, &xs[2][lanes.clone()]),
            ];
            // `x` is `n · (x − c)` above the plane of each triangle with `c` as first corner.
            for n in &mvc.normals_at_corner[k] {
                let height = -dot(&d, &[V::splat(n.x), V::splat(n.y), V::splat(n.z)]);
                nearest = nearest.min(height.abs());
                farthest_out = farthest_out.max(height);
            }
            let inverse = dot(&d, &d).inverse_sqrt();
            inverse.store(&mut r[at.inverse_distance + k].0);
            store3(r, at.to_corner + 3 * k, scale(d, inverse));
        }

        for (i, &[j, k]) in mvc.edges.iter().enumerate() {
            let a: Vec3s<V> = load3(r, at.to_corner + 3 * j);
            let b: Vec3s<V> = load3(r, at.to_corner + 3 * k);
            let c = cross(&a, &b);
            let s = angle_over_sine(dot(&a, &b), dot(&c, &c)) * V::splat(0.5);
            store3(r, at.edge_cross + 3 * i, c);
            store3(r, at.edge_mean_term + 3 * i, scale(c, s));
        }

        // Reciprocal determinants, two per division.
        for f in (0..t).step_by(2) {
            let a: V = determinant(mvc, &at, r, f);
            if f + 1 < t {
                let b: V = determinant(mvc, &at, r, f + 1);
                let reciprocal = (a * b).reciprocal();
                (reciprocal * b).store(&mut r[at.inverse_determinant + f].0);
                (reciprocal * a).store(&mut r[at.inverse_determinant + f + 1].0);
            } else {
                a.reciprocal().store(&mut r[at.inverse_determinant + f].0);
            }
        }

        for k in 0..h {
            V::splat(0.0).store(&mut r[at.weights + k].0);
        }
        // Per triangle, its mean vector `m = Σ ± ½ θ/sin θ (u_j × u_k)` over its edges, and per
        // corner `m · (u_j × u_k)` of the opposite edge over the determinant: the corner's
        // weight before the division by its distance, which comes once at the end. The signs
        // of those terms are the same in every step: they pick a negated fused product instead
        // of costing a multiplication.
        for (f, (corners, opposite)) in mvc.triangles.iter().zip(&mvc.opposite_edges).enumerate() {
            let mut mean = [V::splat(0.0); 3];
            for &(edge, sign) in opposite {
                let m: Vec3s<V> = load3(r, at.edge_mean_term + 3 * edge);
                let sign = V::splat(sign);
                mean = [
                    m[0].mul_add(sign, mean[0]),
                    m[1].mul_add(sign, mean[1]),
                    m[2].mul_add(sign, mean[2]),
                ];
            }
            let inverse = V::load(&r[at.inverse_determinant + f].0);
            for (&corner, &(edge, sign)) in corners.iter().zip(opposite) {
                let c: Vec3s<V> = load3(r, at.edge_cross + 3 * edge);
                let w = V::load(&r[at.weights + corner].0);
                let projection = dot(&mean, &c);
                let w = if sign > 0.0 {
                    projection.mul_add(inverse, w)
                } else {
                    (-projection).mul_add(inverse, w)
                };
                w.store(&mut r[at.weights + corner].0);
            }
        }

        let mut sum = V::splat(0.0);
        for k in 0..h {
            let w = V::load(&r[at.weights + k].0) * V::load(&r[at.inverse_distance + k].0);
            w.store(&mut r[at.weights + k].0);
            sum = sum + w;
        }
        let inverse = sum.reciprocal();
        for (k, row) in rows.iter_mut().enumerate().take(h) {
            (V::load(&r[at.weights + k].0) * inverse).store(&mut row[lanes.clone()]);
        }
        let scalar = nearest.le(V::splat(near)) | !inverse.is_finite();
        scalar_bits |= V::bits(scalar) << lanes.start;
        outside_bits |= V::bits(farthest_out.gt(V::splat(mvc.tolerance()))) << lanes.start;
    }
    (scalar_bits, outside_bits)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hull::ConvexHull;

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
        let every_path = kernels().map(Some).chain([None]);
        for (kernel, block) in every_path.flat_map(|k| xs.chunks(BLOCK).map(move |b| (k, b))) {
            let mut points = [BlockRow::splat(0.0); 3];
            for (l, p) in block.iter().enumerate() {
                (points[0][l], points[1][l], points[2][l]) = (p.x, p.y, p.z);
            }
            let mut rows = vec![BlockRow::splat(f64::NAN); h];
            let outside_bits =
                mvc.weights_block_using(kernel, &points, block.len(), &mut scratch, &mut rows);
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

    #[test]
    fn single_precision_weights_are_within_a_few_f32_ulps_everywhere() {
        let mut rng = fastrand::Rng::with_seed(22);
        let mut random = || DVec3::new(rng.f64(), rng.f64(), rng.f64());
        // Far from the origin, where `f32` coordinates alone would lose the shape.
        let origin = DVec3::new(1e4, -3e3, 2e3);
        let points: Vec<DVec3> = (0..12).map(|_| origin + random() * 2.0 - 1.0).collect();
        let hull = ConvexHull::new(&points).unwrap();
        let mvc = HullMvc::new(&hull, &points);
        let mut xs: Vec<DVec3> = (0..4000).map(|_| origin + random() * 2.4 - 1.2).collect();
        // On every hull triangle, at distances from 1e-12 to 0.1 diagonals on both sides, and
        // at its corners and edges.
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
        let h = mvc.columns().len();
        let mut scratch = BatchScratch::default();
        let mut scalar_scratch = MvcScratch::default();
        let mut exact = vec![0.0; h];
        for kernel in [single_kernel(), None] {
            let mut worst: f64 = 0.0;
            for block in xs.chunks(BLOCK) {
                let mut points = [BlockRow::splat(0.0); 3];
                for (l, p) in block.iter().enumerate() {
                    (points[0][l], points[1][l], points[2][l]) = (p.x, p.y, p.z);
                }
                let mut rows = vec![BlockRow::splat(f32::NAN); h];
                let outside_bits = mvc.weights_block_f32_using(
                    kernel,
                    &points,
                    block.len(),
                    &mut scratch,
                    &mut rows,
                );
                for (l, &x) in block.iter().enumerate() {
                    let side = mvc.weights(x, &mut scalar_scratch, &mut exact);
                    assert_eq!(outside_bits >> l & 1 == 1, side == HullSide::Outside, "{x}");
                    for (a, b) in exact.iter().zip(&rows) {
                        worst = worst.max((a - f64::from(b[l])).abs());
                    }
                }
            }
            assert!(worst < 2.5e-7, "{worst}");
        }
    }
}
