//! SIMD registers for the coordinate kernels: one trait, implemented in `f64` and `f32` for
//! AVX-512 (8 and 16 lanes) and for AVX2 with FMA (4 and 8 lanes), and for [`Pair`]s of any of
//! them, so each kernel is written once and compiled for each.
//!
//! The kernel used to be written over plain `[f64; 16]` arrays left to LLVM's vectoriser, which
//! turned parts of it into gathers, scatters and stack traffic; explicit registers keep every
//! operation one instruction. Square roots and divisions share one slow unit, so
//! [`Lanes::inverse_sqrt`] uses the hardware estimate refined by Newton steps on the
//! multiply-add units instead, wherever the lane type has one.
//!
//! # Why the intrinsics' `unsafe` blocks are sound
//! Running an instruction the CPU lacks is undefined behaviour, so the check is part of the
//! types. A token ([`Avx512Token`], [`Avx2Token`], in [`tokens`]) is made only by detecting its
//! features at run time. A register or mask type keeps its field private to its file, and the
//! only methods that make a value from nothing ([`Lanes::splat`], [`Lanes::load`],
//! [`Lanes::difference`]) take the token; every other operation makes values from values. So
//! wherever a value of a lane type exists, its token was detected, and the instructions of that
//! type may run: that is the argument each `SAFETY` comment below gives. The kernels are
//! entered the same way: compiled with a token's features and called with the token
//! ([`token_function`]), once per block with the token that [`InstructionSet::detect`] gave for
//! the whole batch.
//!
//! # Why `multiversion` stays on five other functions
//! Cell location (`take_lanes_inside`), eq. 2 (`deform_block`, `deform_dense_block`), storing
//! located cells, the block barycentrics of a tetrahedron and the normal packing are plain safe
//! loops that LLVM vectorises: no intrinsic, no `unsafe`, no register type. `multiversion`
//! compiles each body once per target with that target's features and picks one at the first
//! call (its own detection, cached in a static): sound without our help, and one detection per
//! process, not per call. Tokens would have to reproduce that with a `#[target_feature]`
//! wrapper per function and set, or with a closure passed into one (as `pulp`'s `vectorize`),
//! which is compiled with the features only where LLVM inlines the closure. The two differ in
//! one choice: `multiversion` 0.9 compiles an AVX-512 clone only for the Ice Lake set (VBMI,
//! IFMA, BITALG, GFNI, ..., its defence against Skylake-X's AVX-512 down-clocking), so on
//! Skylake-X and Cascade Lake those loops run their AVX2 clones while the tokens' kernels run
//! AVX-512; on Zen 4, Zen 5 and Ice Lake and later both use AVX-512.
//!
//! # Why not `pulp` or `fearless_simd`
//! Both give this pattern (tokens from detection, generic code over a `Simd` trait); neither
//! carries these kernels without this trait on top. `fearless_simd` 1.3's AVX-512 level
//! requires the Ice Lake set too, so Skylake-X and Cascade Lake servers would run these kernels
//! on AVX2 and half the lanes; its `Simd` trait has no inverse square root estimate and no
//! `scalef`. `pulp` 0.22's `Simd` trait has neither (only `sqrt`, which shares the divider:
//! see above) and names each operation per element type (`add_f64s`, `add_f32s`), so one
//! kernel over `f32` and `f64` lanes and over [`Pair`]s would still need this trait,
//! implemented on the raw-intrinsic wrappers of its `V3`/`V4` tokens instead of `core::arch`:
//! `pulp` and four crates new to the tree (`paste`, `reborrow`, `raw-cpuid`,
//! `pulp-wasm-simd-flag`) in exchange for the `unsafe` blocks below, whose argument is the one
//! above, and a `V4` that asks for AVX-512 BW, CD, DQ and VL, which these kernels do not use.

use std::ops::{Add, BitAnd, BitOr, BitXor, Mul, Neg, Not, Sub};

/// Element-wise arithmetic on one register of `f64` or `f32` lanes. Constants come in as `f64`
/// and are rounded to the lane type.
pub trait Lanes:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// What one lane holds in memory.
    type Element: Copy + Default + Into<f64>;
    /// Per lane all bits set (true) or clear (false).
    type Mask: Copy
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + BitXor<Output = Self::Mask>
        + Not<Output = Self::Mask>;

    /// The proof of the features this type's instructions need: what a value is made from.
    type Token: Copy;

    const COUNT: usize;
    /// The lane type's machine epsilon, which sets how accurate the kernel's approximations
    /// need to be.
    const EPSILON: f64;

    /// The token this value was made from (it exists, so one was).
    fn token(self) -> Self::Token;
    fn splat(token: Self::Token, value: f64) -> Self;
    /// The first [`Lanes::COUNT`] values of `values`.
    fn load(token: Self::Token, values: &[Self::Element]) -> Self;
    /// Into the first [`Lanes::COUNT`] values of `values`.
    fn store(self, values: &mut [Self::Element]);
    /// `minuend − subtrahends[l]` per lane, subtracted in `f64` and then rounded: the small
    /// difference of two large coordinates keeps the precision of the lane type.
    fn difference(token: Self::Token, minuend: f64, subtrahends: &[f64]) -> Self;
    /// `self * b + c`, rounded once.
    fn mul_add(self, b: Self, c: Self) -> Self;
    /// `c − self * b`, rounded once.
    fn neg_mul_add(self, b: Self, c: Self) -> Self;
    /// `1 / self`, a division; infinite where `self` is 0 (callers mask those).
    fn reciprocal(self) -> Self;
    /// `1 / √self` within a few ulp; NaN or infinite where `self` is 0 (callers mask those).
    fn inverse_sqrt(self) -> Self;
    /// `self · 2^k`, exactly, for integer-valued `k`, where `self` and the result are normal
    /// numbers (callers clamp: on AVX2 this adds `k` to the exponent bits).
    fn times_power_of_two(self, k: Self) -> Self;
    fn abs(self) -> Self;
    fn min(self, other: Self) -> Self;
    fn max(self, other: Self) -> Self;
    fn lt(self, other: Self) -> Self::Mask;
    fn gt(self, other: Self) -> Self::Mask;
    fn le(self, other: Self) -> Self::Mask;
    fn is_finite(self) -> Self::Mask;
    /// `yes` where `mask` holds, `no` elsewhere.
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self;
    /// The sign of `self` flipped where `mask` holds.
    fn flip_sign(self, mask: Self::Mask) -> Self;
    /// Bit `l` set where lane `l` of `mask` holds.
    fn bits(mask: Self::Mask) -> u32;
}

/// Implements a binary operator trait with one intrinsic.
macro_rules! binary {
    ($ty:ident, $trait:ident, $method:ident, $intrinsic:ident) => {
        impl ::std::ops::$trait for $ty {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                // SAFETY: `self` exists, so the token of its lane type was detected (see the
                // module documentation), and the intrinsic is of that type's instruction set.
                Self(unsafe { $intrinsic(self.0, other.0) })
            }
        }
    };
}

/// The bitwise operators of an AVX-512 mask, one bit per lane.
macro_rules! integer_mask {
    ($ty:ident) => {
        impl BitAnd for $ty {
            type Output = Self;
            #[inline(always)]
            fn bitand(self, other: Self) -> Self {
                Self(self.0 & other.0)
            }
        }

        impl BitOr for $ty {
            type Output = Self;
            #[inline(always)]
            fn bitor(self, other: Self) -> Self {
                Self(self.0 | other.0)
            }
        }

        impl BitXor for $ty {
            type Output = Self;
            #[inline(always)]
            fn bitxor(self, other: Self) -> Self {
                Self(self.0 ^ other.0)
            }
        }

        impl Not for $ty {
            type Output = Self;
            #[inline(always)]
            fn not(self) -> Self {
                Self(!self.0)
            }
        }
    };
}

/// Defines a lane type, its mask type and its arithmetic, and implements [`Lanes`] for it: the
/// methods written alike for every register type, from the intrinsics passed in, and
/// `$methods`, which differ between AVX-512 (whose comparisons give bit masks) and AVX2 (whose
/// comparisons give lanes of all-ones or all-zeros). The mask's operators come from the caller.
macro_rules! lanes_type {
    (
        $(#[$doc:meta])* $ty:ident($register:ty), $(#[$mask_doc:meta])* $mask:ident($bits:ty),
        $token:ident, $element:ty, $count:expr, $epsilon:expr,
        [$set1:ident, $loadu:ident, $storeu:ident, $add:ident, $sub:ident, $mul:ident,
         $fmadd:ident, $fnmadd:ident, $div:ident, $min:ident, $max:ident, $cmp:ident],
        $($methods:tt)*
    ) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug)]
        pub struct $ty($register);

        $(#[$mask_doc])*
        #[derive(Clone, Copy, Debug)]
        pub struct $mask($bits);

        binary!($ty, Add, add, $add);
        binary!($ty, Sub, sub, $sub);
        binary!($ty, Mul, mul, $mul);

        impl Lanes for $ty {
            type Element = $element;
            type Mask = $mask;
            type Token = $token;
            const COUNT: usize = $count;
            const EPSILON: f64 = $epsilon;

            #[inline(always)]
            fn token(self) -> $token {
                // SAFETY: `self` exists, so its token was detected (see the module documentation),
                // which is what `already_detected` requires.
                unsafe { $token::already_detected() }
            }

            #[inline(always)]
            fn splat(_token: $token, value: f64) -> Self {
                // SAFETY: `_token` was made by detecting this type's features.
                Self(unsafe { $set1(value as $element) })
            }

            #[inline(always)]
            fn load(_token: $token, values: &[$element]) -> Self {
                let values = &values[..Self::COUNT];
                // SAFETY: `_token` was made by detecting this type's features; `values` holds
                // the `COUNT` elements read (sliced above).
                Self(unsafe { $loadu(values.as_ptr()) })
            }

            #[inline(always)]
            fn store(self, values: &mut [$element]) {
                let values = &mut values[..Self::COUNT];
                // SAFETY: `self` exists, so its token was detected; `values` holds the `COUNT`
                // elements written (sliced above).
                unsafe { $storeu(values.as_mut_ptr(), self.0) }
            }

            #[inline(always)]
            fn mul_add(self, b: Self, c: Self) -> Self {
                // SAFETY: `self` exists, so its token was detected (see the module documentation).
                Self(unsafe { $fmadd(self.0, b.0, c.0) })
            }

            #[inline(always)]
            fn neg_mul_add(self, b: Self, c: Self) -> Self {
                // SAFETY: `self` exists, so its token was detected (see the module documentation).
                Self(unsafe { $fnmadd(self.0, b.0, c.0) })
            }

            /// A division. On AVX-512 the estimate refined by Newton steps, as
            /// [`Lanes::inverse_sqrt`] does, measured no faster, in `f64` and in `f32`
            /// (`hull_weights_*` in benches/kernels.rs): the kernel divides seven times per step.
            #[inline(always)]
            fn reciprocal(self) -> Self {
                // SAFETY: `self` exists, so its token was detected (see the module documentation).
                Self(unsafe { $div($set1(1.0), self.0) })
            }

            #[inline(always)]
            fn min(self, other: Self) -> Self {
                // SAFETY: `self` exists, so its token was detected (see the module documentation).
                Self(unsafe { $min(self.0, other.0) })
            }

            #[inline(always)]
            fn max(self, other: Self) -> Self {
                // SAFETY: `self` exists, so its token was detected (see the module documentation).
                Self(unsafe { $max(self.0, other.0) })
            }

            #[inline(always)]
            fn lt(self, other: Self) -> $mask {
                // SAFETY: `self` exists, so its token was detected (see the module documentation).
                $mask(unsafe { $cmp::<_CMP_LT_OQ>(self.0, other.0) })
            }

            #[inline(always)]
            fn gt(self, other: Self) -> $mask {
                // SAFETY: `self` exists, so its token was detected (see the module documentation).
                $mask(unsafe { $cmp::<_CMP_GT_OQ>(self.0, other.0) })
            }

            #[inline(always)]
            fn le(self, other: Self) -> $mask {
                // SAFETY: `self` exists, so its token was detected (see the module documentation).
                $mask(unsafe { $cmp::<_CMP_LE_OQ>(self.0, other.0) })
            }

            #[inline(always)]
            fn is_finite(self) -> $mask {
                self.abs().lt(Self::splat(self.token(), f64::INFINITY))
            }

            $($methods)*
        }
    };
}

mod avx2;
mod avx512;
mod pair;
mod tokens;

pub use avx2::{Avx2, Avx2Single};
pub use avx512::{Avx512, Avx512Single};
pub use pair::Pair;
pub(crate) use tokens::token_function;

/// A vector per lane, as x, y and z registers: what both kernels compute with.
pub(crate) type Vec3s<V> = [V; 3];

/// Per lane, `a · b`, with the multiply-adds in a fixed order (the same bits on every CPU).
#[inline(always)]
pub(crate) fn dot<V: Lanes>(a: &Vec3s<V>, b: &Vec3s<V>) -> V {
    a[0].mul_add(b[0], a[1].mul_add(b[1], a[2] * b[2]))
}
pub use tokens::{Avx2Token, Avx512Token, InstructionSet};

/// `Σ cₖ zᵏ` for the coefficients `cₖ`, lowest degree first, by Horner's scheme.
#[inline(always)]
pub fn horner<'a, V: Lanes>(coefficients: impl DoubleEndedIterator<Item = &'a f64>, z: V) -> V {
    let mut highest_first = coefficients.rev();
    let t = z.token();
    let last = V::splat(t, highest_first.next().copied().unwrap_or(0.0));
    highest_first.fold(last, |sum, &c| sum.mul_add(z, V::splat(t, c)))
}

/// One Newton step `y += y (½ − ½ x y²)` towards `1 / √x` from the estimate `y`: it squares
/// the estimate's relative error, on the multiply-add units.
#[inline(always)]
fn refine_inverse_sqrt<V: Lanes>(x: V, y: V) -> V {
    let half = V::splat(x.token(), 0.5);
    let e = (-(x * half * y)).mul_add(y, half);
    y.mul_add(e, y)
}

/// Runs the generic check `$check::<V>(token)` for each register type `V` this CPU has (every
/// CI machine has AVX2; some have AVX-512), and prints which ran and which were skipped, so
/// that a run on a CPU without AVX-512 says it did not test it (`cargo test -- --nocapture`).
#[cfg(test)]
macro_rules! check_each_register_type {
    ($check:ident) => {{
        use $crate::lanes::{
            Avx2, Avx2Single, Avx2Token, Avx512, Avx512Single, Avx512Token, run_where_available,
        };
        let test = stringify!($check);
        let (avx2, avx512) = (Avx2Token::detect(), Avx512Token::detect());
        run_where_available(test, "AVX2+FMA f64", avx2, $check::<Avx2>);
        run_where_available(test, "AVX2+FMA f32", avx2, $check::<Avx2Single>);
        run_where_available(test, "AVX-512 f64", avx512, $check::<Avx512>);
        run_where_available(test, "AVX-512 f32", avx512, $check::<Avx512Single>);
    }};
}
#[cfg(test)]
pub(crate) use check_each_register_type;

/// Runs `check` on the register type `registers` if this CPU has it (`token`); either way
/// prints what happened, so a skipped type is visible in the test output.
#[cfg(test)]
pub(crate) fn run_where_available<T>(
    test: &str,
    registers: &str,
    token: Option<T>,
    check: impl FnOnce(T),
) {
    if let Some(token) = token {
        check(token);
        println!("{test}: ran on {registers}");
    } else {
        println!("{test}: SKIPPED {registers}: this CPU lacks it, so it is not tested here");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bound on [`Lanes::inverse_sqrt`]'s relative error, derived from the estimate
    /// instruction's *specified* accuracy: vendors' estimates differ, and this CPU's may be
    /// better than another's (u = 2⁻²⁴ below).
    trait SpecifiedInverseSqrtError: Lanes {
        const BOUND: f64;
    }

    impl SpecifiedInverseSqrtError for Avx512 {
        /// Two Newton steps leave `1.5 (1.5 · 2⁻²⁸)²`, far below the last step's roundings.
        const BOUND: f64 = 2.0 * f64::EPSILON;
    }

    impl SpecifiedInverseSqrtError for Avx512Single {
        /// One step from `2⁻¹⁴` leaves `1.5 · 2⁻²⁸` (0.1 u) and rounds twice (1.5 u).
        const BOUND: f64 = 2.0 * f32::EPSILON as f64;
    }

    impl SpecifiedInverseSqrtError for Avx2 {
        /// A correctly rounded square root and division.
        const BOUND: f64 = 2.0 * f64::EPSILON;
    }

    impl SpecifiedInverseSqrtError for Avx2Single {
        /// A Newton step from a relative error `e` leaves `1.5 e² + 0.5 e³`: 3.4 u from the
        /// specified `e = 1.5 · 2⁻¹²`, plus 1.5 u of rounding, below 5 u (the figure
        /// `mvc_batch::single_precision_error_bound` counts). This CPU's estimate may be better
        /// (1.06 · 2⁻¹² on the Zen 5 it was written on, 3.2 u): the bound is the specification's.
        const BOUND: f64 = 2.5 * f32::EPSILON as f64;
    }

    fn inverse_sqrt_within_its_specified_bound<V: SpecifiedInverseSqrtError>(t: V::Token) {
        let mut rng = fastrand::Rng::with_seed(3);
        let mut out = [V::Element::default(); 16];
        for _ in 0..100_000 {
            // Rounded to the lane type first, so that the exact value is that of the input.
            V::splat(t, (1.0 + rng.f64()) * 2f64.powi(rng.i32(-100..100))).store(&mut out);
            let x: f64 = out[0].into();
            V::splat(t, x).inverse_sqrt().store(&mut out);
            let (got, exact): (f64, f64) = (out[0].into(), 1.0 / x.sqrt());
            assert!((got - exact).abs() <= V::BOUND * exact, "1 / √{x}: {got}");
        }
    }

    #[test]
    fn inverse_square_roots_are_within_their_specified_bounds() {
        check_each_register_type!(inverse_sqrt_within_its_specified_bound);
    }
}
