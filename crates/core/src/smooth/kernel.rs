//! [`LocalMaxEntropy::weights`] for a block of [`BLOCK`] points on SIMD registers, with the same
//! run-time dispatch as the hull kernel ([`crate::mvc_batch`]): AVX-512 or AVX2 with FMA, the
//! scalar path elsewhere.
//!
//! Each group of lanes runs Newton's method in `f64` with the scalar path's backtracking line
//! search (its floor from the global width bound `W |δ|` rather than the width along `δ`) until
//! every lane is certified: its residual within the tolerance and, by the bound of
//! [`super::newton`], its weights within [`CERTIFIED_L1`] in L1 of the exact ones, either at the
//! evaluation itself or one full step ahead (then the last evaluation computes only the
//! weights). A lane is left to the scalar path, which owns every special case, where it is
//! outside the hull or within its face band of a facet's plane, where anything was not finite,
//! where `J` is too ill-conditioned for its computed inverse to be trusted, or where
//! [`KERNEL_EVALUATIONS`] evaluations did not certify it. So every lane the kernel keeps is
//! certified, and its weights differ from the scalar path's by at most both solves' bounds plus
//! the rounding of their evaluations (derived in `newton` and [`super::lme_batch`]; tested).
//!
//! What makes it fast, measured on bunny-sub2 (single thread, CPU time under load, in turns with
//! the paper mode's build): solves start close to their solution (the block's seeds from the
//! last block's, the other lanes from their seed moved to first order; [`predicted`]), which
//! took the Newton evaluations per group from 9.3 to about 4; after a short step the
//! exponentials are updated by a polynomial instead of evaluated afresh (`evaluate`), and a
//! lane certified one step ahead ends with an evaluation of its weights alone.

use crate::block::{BLOCK, BlockPoints, BlockRow, Register, lanes};
use crate::lanes::{Avx2, Avx512, InstructionSet, Lanes, Pair, Vec3s, dot, horner, token_function};
use crate::smooth::exp::{HIGHEST, TAYLOR, exp};
use crate::smooth::lme::LocalMaxEntropy;
use crate::smooth::lme_batch::{
    KERNEL_EVALUATIONS, Kernel, RegisterFile, SHORT_DEGREE, SHORT_STEP, Start,
};
use crate::smooth::newton::CERTIFIED_L1;

/// Sufficient decrease of a full step that the width bound does not guarantee, as in the
/// scalar line search.
const ARMIJO: f64 = 1e-4;

/// The kernels this CPU runs, fastest first, each with the name of its registers.
#[cfg(test)]
pub(crate) fn kernels() -> impl Iterator<Item = (&'static str, Kernel)> {
    InstructionSet::available().map(|set| match set {
        InstructionSet::Avx512(_) => ("AVX-512 f64", set),
        InstructionSet::Avx2(_) => ("AVX2+FMA f64", set),
    })
}

/// The lanes of `wanted` on `kernel`; see [`Kernel`].
pub(crate) fn weights_on(
    kernel: Kernel,
    lme: &LocalMaxEntropy,
    xs: &BlockPoints,
    wanted: u32,
    registers: &mut RegisterFile,
    rows: &mut [BlockRow<f64>],
) -> u32 {
    match kernel {
        InstructionSet::Avx512(token) => {
            weights_block_avx512(token, lme, xs, wanted, registers, rows)
        }
        InstructionSet::Avx2(token) => weights_block_avx2(token, lme, xs, wanted, registers, rows),
    }
}

/// Defines a kernel entry point for one register type: compiled with the features of its token
/// and entered with the token.
macro_rules! kernel {
    ($name:ident, $token:ident, $lanes:ty) => {
        token_function! {
            fn $name(
                token: $token,
                lme: &LocalMaxEntropy,
                xs: &BlockPoints,
                wanted: u32,
                registers: &mut RegisterFile,
                rows: &mut [BlockRow<f64>],
            ) -> u32 {
                weights_block_with::<$lanes>(token, lme, xs, wanted, registers, rows)
            }
        }
    };
}

kernel!(weights_block_avx512, Avx512Token, Avx512);
kernel!(weights_block_avx2, Avx2Token, Pair<Avx2>);

/// Per lane: `a` where `mask` holds, `b` elsewhere.
#[inline(always)]
fn select3<V: Lanes>(mask: V::Mask, a: Vec3s<V>, b: Vec3s<V>) -> Vec3s<V> {
    [
        V::select(mask, a[0], b[0]),
        V::select(mask, a[1], b[1]),
        V::select(mask, a[2], b[2]),
    ]
}

/// The line search of each lane: where its last Newton step started, the step, the fraction of
/// it tried, `log Z` at the start (as `(max f, Σ exp(f − max f))`) and `ν²` there, and whether
/// the trial must show a decrease (one the width bound guarantees is not tried).
struct Search<V: Lanes> {
    base: Vec3s<V>,
    step: Vec3s<V>,
    /// The fraction of the step the width bound guarantees, `min(1, 1 / (W |δ|))`.
    floor: V,
    t: V,
    highest: V,
    sum: V,
    decrement_squared: V,
    checked: V::Mask,
}

/// The symmetric 3x3 matrix `[a d e; d b f; e f c]` per lane.
#[derive(Clone, Copy)]
struct Symmetric<V> {
    a: V,
    b: V,
    c: V,
    d: V,
    e: V,
    f: V,
}

/// The residual and Hessian at the lanes' `λ`, with `max f` and `Σ exp(f − max f)`; the
/// exponentials are left in the register file. From the weights' moments about the nodes'
/// centroid (`p` is relative to it too): `s = E[q] − p`, `J = E[q qᵀ] − E[q] E[q]ᵀ`, which need
/// no per-lane offsets. The subtraction loses up to `(W / √λ_min(J))²` of `J`'s digits, which
/// the certificate's conditioning guard bounds.
///
/// Without `MOMENTS` only the exponentials and their sum are computed: the weights of a lane
/// whose certificate was established one step ahead.
///
/// After a short step (`moved = Some((Δλ, max f before))`, `W |Δλ| ≤` [`SHORT_STEP`]) each
/// exponential is updated by the factor `exp(Δλ · (q_a − p))`, whose argument is then below
/// `SHORT_STEP` and whose Taylor polynomial of degree 4 is within 1e-17: half the work of an
/// evaluation afresh, and the last steps of every solve are short.
#[inline(always)]
fn evaluate<V: Lanes<Element = f64>, const MOMENTS: bool>(
    lme: &LocalMaxEntropy,
    p: &Vec3s<V>,
    lambda: &Vec3s<V>,
    moved: Option<(Vec3s<V>, V)>,
    r: &mut Spills<'_>,
) -> (V, V, Vec3s<V>, Symmetric<V>) {
    let token = p[0].token();
    let mut moments = Moments::<V>::new(token);
    let highest = match moved {
        Some((by, highest)) => {
            let shift = -dot(&by, p);
            for (m, f) in lme.moments.iter().zip(&mut *r.exponentials) {
                let factor = horner(TAYLOR[..=SHORT_DEGREE].iter(), linear(&by, m, shift));
                let w = V::load(token, &f.0) * factor;
                w.store(&mut f.0);
                moments.add::<MOMENTS>(w, m);
            }
            highest
        }
        None => {
            let shift = -dot(lambda, p);
            let mut highest = V::splat(token, f64::NEG_INFINITY);
            let nodes = lme
                .moments
                .iter()
                .zip(&*r.squared)
                .zip(&mut *r.exponentials);
            for ((m, squared), f) in nodes {
                let value = linear(lambda, m, shift - V::load(token, &squared.0));
                highest = highest.max(value);
                value.store(&mut f.0);
            }
            for (m, f) in lme.moments.iter().zip(&mut *r.exponentials) {
                let w = exp(V::load(token, &f.0) - highest);
                w.store(&mut f.0);
                moments.add::<MOMENTS>(w, m);
            }
            highest
        }
    };
    let Moments { sum, first, second } = moments;
    let inverse = sum.reciprocal();
    let mean = [first[0] * inverse, first[1] * inverse, first[2] * inverse];
    let s = [mean[0] - p[0], mean[1] - p[1], mean[2] - p[2]];
    let [xx, yy, zz, xy, xz, yz] = second;
    let j = Symmetric {
        a: xx.mul_add(inverse, -(mean[0] * mean[0])),
        b: yy.mul_add(inverse, -(mean[1] * mean[1])),
        c: zz.mul_add(inverse, -(mean[2] * mean[2])),
        d: xy.mul_add(inverse, -(mean[0] * mean[1])),
        e: xz.mul_add(inverse, -(mean[0] * mean[2])),
        f: yz.mul_add(inverse, -(mean[1] * mean[2])),
    };
    (highest, sum, s, j)
}

/// `λ · q + constant` for a node's offset `q` from the centroid (`m[..3]`).
#[inline(always)]
fn linear<V: Lanes>(lambda: &Vec3s<V>, m: &[f64; 9], constant: V) -> V {
    let token = constant.token();
    lambda[0].mul_add(
        V::splat(token, m[0]),
        lambda[1].mul_add(
            V::splat(token, m[1]),
            lambda[2].mul_add(V::splat(token, m[2]), constant),
        ),
    )
}

/// Weighted sums of 1, the nodes' offsets and their products.
struct Moments<V> {
    sum: V,
    first: [V; 3],
    second: [V; 6],
}

impl<V: Lanes> Moments<V> {
    #[inline(always)]
    fn new(token: V::Token) -> Self {
        let zero = V::splat(token, 0.0);
        Self {
            sum: zero,
            first: [zero; 3],
            second: [zero; 6],
        }
    }

    /// Adds node `m` with weight `w` (to the sum alone without `MOMENTS`).
    #[inline(always)]
    fn add<const MOMENTS: bool>(&mut self, w: V, m: &[f64; 9]) {
        let token = w.token();
        self.sum = self.sum + w;
        if !MOMENTS {
            return;
        }
        for (moment, &q) in self.first.iter_mut().zip(&m[..3]) {
            *moment = w.mul_add(V::splat(token, q), *moment);
        }
        for (moment, &qq) in self.second.iter_mut().zip(&m[3..]) {
            *moment = w.mul_add(V::splat(token, qq), *moment);
        }
    }
}

/// The register file's per-node values, apart from its other parts.
struct Spills<'a> {
    squared: &'a mut [Register<f64>],
    exponentials: &'a mut [Register<f64>],
}

/// Constants of one block's solves.
struct Tolerances<V> {
    width_squared: V,
    residual_squared: V,
    certified_squared: V,
    /// The bound on the rounding of J's entries, and 1e4 times it.
    rounding: V,
    conditioning: V,
    band: V,
}

/// How one group of lanes ended: the lanes left to the scalar path, `λ`, `dλ/dp` and
/// `Σ exp(f − max f)` there (the exponentials are in the register file).
struct Solved<V: Lanes> {
    failed: V::Mask,
    lambda: Vec3s<V>,
    slope: [V; 6],
    sum: V,
}

/// `λ₀ + S (p − p₀)` from `start` (lanes `offset..` of its rows), where that move is within
/// the Newton region (`W |S (p − p₀)| ≤ 1`), `λ₀` elsewhere: dλ/dp = J⁻¹ − 2βI, from
/// differentiating `s(λ(p), p) = 0`.
#[inline(always)]
fn predicted<V: Lanes<Element = f64>>(
    start: &Start,
    offset: usize,
    p: &Vec3s<V>,
    width_squared: V,
) -> Vec3s<V> {
    let token = width_squared.token();
    let mut moved = [V::splat(token, 0.0); 3];
    let mut origin = [V::splat(token, 0.0); 3];
    for i in 0..3 {
        moved[i] = p[i] - V::load(token, &start.point[i][offset..]);
        origin[i] = V::load(token, &start.lambda[i][offset..]);
    }
    let mut slope = [V::splat(token, 0.0); 6];
    for (s, row) in slope.iter_mut().zip(&start.slope) {
        *s = V::load(token, &row[offset..]);
    }
    let [sa, sb, sc, sd, se, sf] = slope;
    let correction = [
        sa.mul_add(moved[0], sd.mul_add(moved[1], se * moved[2])),
        sd.mul_add(moved[0], sb.mul_add(moved[1], sf * moved[2])),
        se.mul_add(moved[0], sf.mul_add(moved[1], sc * moved[2])),
    ];
    let near = (width_squared * dot(&correction, &correction)).le(V::splat(token, 1.0));
    let zero = V::splat(token, 0.0);
    [
        origin[0] + V::select(near, correction[0], zero),
        origin[1] + V::select(near, correction[1], zero),
        origin[2] + V::select(near, correction[2], zero),
    ]
}

/// Newton's method with the line search on one group of lanes at `x`, from `lambda`.
#[inline(always)]
fn solve_group<V: Lanes<Element = f64>>(
    lme: &LocalMaxEntropy,
    x: &Vec3s<V>,
    wanted: V::Mask,
    start: &Start,
    offset: usize,
    t: &Tolerances<V>,
    r: &mut Spills<'_>,
) -> Solved<V> {
    let token = x[0].token();
    // Outside or within the face band of a facet's plane: the scalar path's.
    let mut height = V::splat(token, f64::NEG_INFINITY);
    for (n, offset) in lme.faces.planes() {
        let n = [
            V::splat(token, n.x),
            V::splat(token, n.y),
            V::splat(token, n.z),
        ];
        height = height.max(dot(&n, x) - V::splat(token, offset));
    }
    let origin = lme.origin;
    let p = [
        x[0] - V::splat(token, origin.x),
        x[1] - V::splat(token, origin.y),
        x[2] - V::splat(token, origin.z),
    ];
    let mut failed = wanted & height.gt(-t.band);
    let mut done = failed | !wanted;
    for (q, squared) in lme.moments.iter().zip(&mut *r.squared) {
        let u = [
            V::splat(token, q[0]) - p[0],
            V::splat(token, q[1]) - p[1],
            V::splat(token, q[2]) - p[2],
        ];
        (V::splat(token, lme.beta) * dot(&u, &u)).store(&mut squared.0);
    }
    let mut lambda = predicted(start, offset, &p, t.width_squared);
    let nowhere = V::splat(token, 1.0).lt(V::splat(token, 0.0));
    let mut search = Search {
        base: lambda,
        step: lambda,
        floor: V::splat(token, 1.0),
        t: V::splat(token, 1.0),
        highest: V::splat(token, 0.0),
        sum: V::splat(token, 1.0),
        decrement_squared: V::splat(token, 0.0),
        checked: nowhere,
    };
    let two_beta = V::splat(token, 2.0 * lme.beta);
    let mut evaluations = 1;
    let mut moved = None;
    // Lanes certified one step ahead: this evaluation gives their weights.
    let mut finishing = nowhere;
    let mut slope = [V::splat(token, 0.0); 6];
    loop {
        if V::bits(!done & !finishing) == 0 {
            // Only lanes certified ahead are left: their weights, and nothing else.
            let (_, total, _, _) = evaluate::<V, false>(lme, &p, &lambda, moved, r);
            return Solved {
                failed,
                lambda,
                slope,
                sum: total,
            };
        }
        let (highest, total, s, j) = evaluate::<V, true>(lme, &p, &lambda, moved, r);
        done = done | finishing;
        // log Z ≤ log Z(base) − ARMIJO t ν², without a logarithm.
        let decrease = V::splat(token, ARMIJO) * search.t * search.decrement_squared;
        let drop = (search.highest - highest - decrease).min(V::splat(token, HIGHEST));
        let rejected = !done & search.checked & total.gt(search.sum * exp(drop));
        let accepted = !done & !rejected;
        let [ca, cb, cc, cd, ce, cf] = [
            j.b.mul_add(j.c, -(j.f * j.f)),
            j.a.mul_add(j.c, -(j.e * j.e)),
            j.a.mul_add(j.b, -(j.d * j.d)),
            j.e.mul_add(j.f, -(j.c * j.d)),
            j.d.mul_add(j.f, -(j.b * j.e)),
            j.d.mul_add(j.e, -(j.a * j.f)),
        ];
        let determinant = j.a.mul_add(ca, j.d.mul_add(cd, j.e * ce));
        let inverse = determinant.reciprocal();
        let newton = [
            ca.mul_add(s[0], cd.mul_add(s[1], ce * s[2])) * inverse,
            cd.mul_add(s[0], cb.mul_add(s[1], cf * s[2])) * inverse,
            ce.mul_add(s[0], cf.mul_add(s[1], cc * s[2])) * inverse,
        ];
        let decrement_squared = dot(&s, &newton);
        let residual_squared = dot(&s, &s);
        let off_diagonal = cd.mul_add(cd, ce.mul_add(ce, cf * cf));
        let cofactors_squared = ca.mul_add(
            ca,
            cb.mul_add(cb, cc.mul_add(cc, off_diagonal + off_diagonal)),
        );
        // x² = W² |s|² ‖J⁻¹‖²_F ≤ ¼, 4ν² ≤ CERTIFIED_L1², and J well enough conditioned for
        // its computed inverse to be its own.
        let x_squared =
            t.width_squared * residual_squared * cofactors_squared * (inverse * inverse);
        let trace = j.a + j.b + j.c;
        let certified = residual_squared.le(t.residual_squared)
            & x_squared.le(V::splat(token, 0.25))
            & decrement_squared.le(t.certified_squared)
            & determinant.gt(t.conditioning * trace * trace);
        let finite = (newton[0] + newton[1] + newton[2] + x_squared).is_finite();
        failed = failed | (accepted & !finite);
        done = done | failed | (accepted & certified);
        // Certified one step ahead (see `newton` for the notation): along the step, with
        // ρ = W |δ| ≤ 0.01, J changes by at most e^{±ρ}, so the full step leaves a decrement of
        // at most ν' = e^{ρ/2} ((e^ρ − 1 − ρ)/ρ + η) ν ≤ 1.0152 (ρ/2 + η) ν, where η bounds
        // the relative error of the computed step (J's rounding over its smallest eigenvalue,
        // at least det / trace²); then |s'| ≤ √trace ν' and ‖J'⁻¹‖ ≤ e^ρ ‖J⁻¹‖_F.
        let rho_squared = t.width_squared * dot(&newton, &newton);
        let rho = rho_squared * (rho_squared + V::splat(token, 1e-300)).inverse_sqrt();
        let eta = t.rounding * trace * trace * inverse;
        let half_rho_eta = rho.mul_add(V::splat(token, 0.5), eta);
        let ahead_squared =
            V::splat(token, 1.0307) * half_rho_eta * half_rho_eta * decrement_squared;
        let ahead = rho_squared.le(V::splat(token, 1e-4))
            & ahead_squared.le(t.certified_squared)
            & (trace * ahead_squared).le(t.residual_squared)
            & (V::splat(token, 1.0203)
                * t.width_squared
                * trace
                * ahead_squared
                * cofactors_squared
                * (inverse * inverse))
                .le(V::splat(token, 0.25))
            & determinant.gt(t.conditioning * trace * trace);
        finishing = accepted & !done & finite & ahead;
        slope = [
            ca.mul_add(inverse, -two_beta),
            cb.mul_add(inverse, -two_beta),
            cc.mul_add(inverse, -two_beta),
            cd * inverse,
            ce * inverse,
            cf * inverse,
        ];
        if V::bits(!done) == 0 || evaluations == KERNEL_EVALUATIONS {
            failed = failed | !done;
            return Solved {
                failed,
                lambda,
                slope,
                sum: total,
            };
        }
        evaluations += 1;
        // Accepted lanes take a new Newton step, whole; rejected ones half their trial, down to
        // the fraction `1 / (W |δ|)` that decreases log Z by the width bound (see `newton`),
        // which is taken untried. A whole step longer than that is tried.
        let halved = search.t * V::splat(token, 0.5);
        let tried = halved.gt(search.floor);
        // The global width bound W |δ| for the width along δ: one operation instead of one per
        // node, and at γ = 16 the exact width saved no evaluation.
        let bound_squared = t.width_squared * dot(&newton, &newton);
        let long = bound_squared.gt(V::splat(token, 1.0));
        let floor = V::select(long, bound_squared.inverse_sqrt(), V::splat(token, 1.0));
        search = Search {
            base: select3(accepted, lambda, search.base),
            step: select3(accepted, newton, search.step),
            floor: V::select(accepted, floor, search.floor),
            t: V::select(
                accepted,
                V::splat(token, 1.0),
                V::select(tried, halved, search.floor),
            ),
            highest: V::select(accepted, highest, search.highest),
            sum: V::select(accepted, total, search.sum),
            decrement_squared: V::select(accepted, decrement_squared, search.decrement_squared),
            checked: (accepted & long) | (rejected & tried),
        };
        let going = !done;
        let before = lambda;
        for ((l, base), step) in lambda.iter_mut().zip(search.base).zip(search.step) {
            *l = V::select(going, step.neg_mul_add(search.t, base), *l);
        }
        let by = [
            lambda[0] - before[0],
            lambda[1] - before[1],
            lambda[2] - before[2],
        ];
        let short = (t.width_squared * dot(&by, &by)).le(V::splat(token, SHORT_STEP * SHORT_STEP));
        // The exponentials are this evaluation's, at `before`, whether it was accepted or not.
        moved = (V::bits(!short) == 0).then_some((by, highest));
    }
}

/// Keeps the seeds' solutions (0 where they failed) and points (relative to the nodes'
/// centroid, as [`predicted`] moves them), each row's last lane copied once past its end.
#[inline(always)]
fn store_seeds<V: Lanes<Element = f64>>(
    seeds: &mut Start,
    solved: &Solved<V>,
    x: &Vec3s<V>,
    origin: glam::DVec3,
) {
    let token = x[0].token();
    let zero = V::splat(token, 0.0);
    for i in 0..3 {
        V::select(solved.failed, zero, solved.lambda[i]).store(&mut seeds.lambda[i][..]);
        (x[i] - V::splat(token, origin[i])).store(&mut seeds.point[i][..]);
    }
    for (row, &slope) in seeds.slope.iter_mut().zip(&solved.slope) {
        V::select(solved.failed, zero, slope).store(&mut row[..]);
    }
    let rows = seeds
        .lambda
        .iter_mut()
        .chain(&mut seeds.point)
        .chain(&mut seeds.slope);
    for row in rows {
        row[V::COUNT] = row[V::COUNT - 1];
    }
}

/// The lanes of `wanted`; see [`Kernel`]. Mesh vertices in file order are spatially coherent,
/// so the block is solved in two stages: first one group of seeds, every `g`-th lane (`g` the
/// number of groups), from where the seeds of the block before ended; then each other lane
/// from its nearest seed, at most `g / 2` lanes away, moved to first order ([`predicted`]).
/// From a seed a lane takes about 3 evaluations instead of 6.
#[inline(always)]
fn weights_block_with<V: Lanes<Element = f64>>(
    token: V::Token,
    lme: &LocalMaxEntropy,
    xs: &BlockPoints,
    wanted: u32,
    r: &mut RegisterFile,
    rows: &mut [BlockRow<f64>],
) -> u32 {
    let m = lme.nodes.len();
    let zero = Register::splat(0.0);
    r.squared.resize(m, zero);
    r.exponentials.resize(m, zero);
    r.permuted.resize(m, BlockRow::splat(0.0));
    let groups = BLOCK / V::COUNT;
    // Lane `k` of group `g` is the block's lane `k · groups + g`.
    let lane = |at: usize| at % V::COUNT * groups + at / V::COUNT;
    let mut points = [BlockRow::splat(0.0); 3];
    let mut flags = BlockRow::splat(0.0);
    for at in 0..BLOCK {
        for (to, from) in points.iter_mut().zip(xs) {
            to[at] = from[lane(at)];
        }
        flags[at] = f64::from(u8::from(wanted >> lane(at) & 1 == 1));
    }
    let width = lme.diagonal();
    let rounding = 3.0 * (m as f64 + 3.0) * f64::EPSILON / 2.0 * width * width;
    let tolerances = Tolerances {
        width_squared: V::splat(token, width * width),
        residual_squared: V::splat(token, lme.residual_tolerance().powi(2)),
        certified_squared: V::splat(token, CERTIFIED_L1 * CERTIFIED_L1 / 4.0),
        // J's entries are off by at most 3 (m + 3) u W² (see `evaluate`); with λ_min ≥ 1e4
        // times that, its computed inverse is within 1e-4 of the exact one, and
        // λ_min ≥ det / trace².
        rounding: V::splat(token, rounding),
        conditioning: V::splat(token, 1e4 * rounding),
        band: V::splat(token, lme.band()),
    };
    let mut left = 0;
    for g in 0..groups {
        let range = g * V::COUNT..(g + 1) * V::COUNT;
        let wanted = V::load(token, &flags[range.clone()]).gt(V::splat(token, 0.5));
        let x = [
            V::load(token, &points[0][range.clone()]),
            V::load(token, &points[1][range.clone()]),
            V::load(token, &points[2][range.clone()]),
        ];
        // The seeds start from the last block's seeds, the others from the nearest seed: the
        // one before them in the block, or after (the last lane's copy past the end).
        let offset = usize::from(2 * g > groups);
        let mut spills = Spills {
            squared: &mut r.squared,
            exponentials: &mut r.exponentials,
        };
        let solved = solve_group(lme, &x, wanted, &r.start, offset, &tolerances, &mut spills);
        let inverse = solved.sum.reciprocal();
        for (f, row) in r.exponentials.iter().zip(r.permuted.iter_mut()) {
            (V::load(token, &f.0) * inverse).store(&mut row[range.clone()]);
        }
        if g == 0 {
            store_seeds(&mut r.start, &solved, &x, lme.origin);
        }
        for k in lanes(V::bits(solved.failed & wanted)) {
            left |= 1 << lane(g * V::COUNT + k);
        }
    }
    for (row, permuted) in rows.iter_mut().zip(&r.permuted) {
        for (at, &w) in permuted.iter().enumerate() {
            row[lane(at)] = w;
        }
    }
    left
}
