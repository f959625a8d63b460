//! SIMD registers for the coordinate kernel: one trait, implemented in `f64` and `f32` for
//! AVX-512 (8 and 16 lanes) and for AVX2 with FMA (4 and 8 lanes), and for [`Pair`]s of any of
//! them, so the kernel is written once and compiled for each.
//!
//! The kernel used to be written over plain `[f64; 16]` arrays left to LLVM's vectoriser, which
//! turned parts of it into gathers, scatters and stack traffic; explicit registers keep every
//! operation one instruction. Square roots and divisions share one slow unit, so
//! [`Lanes::inverse_sqrt`] uses the hardware estimate refined by Newton steps on the
//! multiply-add units instead, wherever the lane type has one.
//!
//! A value of these types may only exist inside a function compiled with its target features,
//! entered after checking them at run time ([`Avx512::is_available`], which covers
//! [`Avx512Single`] too, and [`Avx2::is_available`], which covers [`Avx2Single`]):
//! that is what makes the `unsafe` intrinsic calls below sound.

use std::arch::x86_64::*;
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

    const COUNT: usize;
    /// The lane type's machine epsilon, which sets how accurate the kernel's approximations
    /// need to be.
    const EPSILON: f64;

    fn splat(value: f64) -> Self;
    /// The first [`Lanes::COUNT`] values of `values`.
    fn load(values: &[Self::Element]) -> Self;
    /// Into the first [`Lanes::COUNT`] values of `values`.
    fn store(self, values: &mut [Self::Element]);
    /// `minuend − subtrahends[l]` per lane, subtracted in `f64` and then rounded: the small
    /// difference of two large coordinates keeps the precision of the lane type.
    fn difference(minuend: f64, subtrahends: &[f64]) -> Self;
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

impl Avx512 {
    pub fn is_available() -> bool {
        is_x86_feature_detected!("avx512f") && Avx2::is_available()
    }
}

impl Avx2 {
    pub fn is_available() -> bool {
        is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")
    }
}

/// Implements a binary operator trait with one intrinsic.
macro_rules! binary {
    ($ty:ident, $trait:ident, $method:ident, $intrinsic:ident) => {
        impl $trait for $ty {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                // SAFETY: a value of this type exists only where its features are enabled.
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
        $element:ty, $count:expr, $epsilon:expr,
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

        // SAFETY (every `unsafe` block): see the module documentation.
        impl Lanes for $ty {
            type Element = $element;
            type Mask = $mask;
            const COUNT: usize = $count;
            const EPSILON: f64 = $epsilon;

            #[inline(always)]
            fn splat(value: f64) -> Self {
                Self(unsafe { $set1(value as $element) })
            }

            #[inline(always)]
            fn load(values: &[$element]) -> Self {
                let values = &values[..Self::COUNT];
                Self(unsafe { $loadu(values.as_ptr()) })
            }

            #[inline(always)]
            fn store(self, values: &mut [$element]) {
                let values = &mut values[..Self::COUNT];
                unsafe { $storeu(values.as_mut_ptr(), self.0) }
            }

            #[inline(always)]
            fn mul_add(self, b: Self, c: Self) -> Self {
                Self(unsafe { $fmadd(self.0, b.0, c.0) })
            }

            #[inline(always)]
            fn neg_mul_add(self, b: Self, c: Self) -> Self {
                Self(unsafe { $fnmadd(self.0, b.0, c.0) })
            }

            /// A division. On AVX-512 the estimate refined by Newton steps, as
            /// [`Lanes::inverse_sqrt`] does, measured no faster, in `f64` and in `f32`
            /// (`hull_weights_*` in benches/kernels.rs): the kernel divides seven times per step.
            #[inline(always)]
            fn reciprocal(self) -> Self {
                Self(unsafe { $div($set1(1.0), self.0) })
            }

            #[inline(always)]
            fn min(self, other: Self) -> Self {
                Self(unsafe { $min(self.0, other.0) })
            }

            #[inline(always)]
            fn max(self, other: Self) -> Self {
                Self(unsafe { $max(self.0, other.0) })
            }

            #[inline(always)]
            fn lt(self, other: Self) -> $mask {
                $mask(unsafe { $cmp::<_CMP_LT_OQ>(self.0, other.0) })
            }

            #[inline(always)]
            fn gt(self, other: Self) -> $mask {
                $mask(unsafe { $cmp::<_CMP_GT_OQ>(self.0, other.0) })
            }

            #[inline(always)]
            fn le(self, other: Self) -> $mask {
                $mask(unsafe { $cmp::<_CMP_LE_OQ>(self.0, other.0) })
            }

            #[inline(always)]
            fn is_finite(self) -> $mask {
                self.abs().lt(Self::splat(f64::INFINITY))
            }

            $($methods)*
        }
    };
}

/// Defines an AVX-512 lane type and its mask. The `f64` and `f32` ones differ only in their
/// intrinsics' suffix and the integer lanes that hold their sign bits, passed in, and in the
/// methods `$methods`.
macro_rules! avx512_lanes {
    (
        $(#[$doc:meta])* $ty:ident($register:ty), $(#[$mask_doc:meta])* $mask:ident($bits:ty),
        $element:ty, $count:expr, $epsilon:expr,
        [$set1:ident, $loadu:ident, $storeu:ident, $add:ident, $sub:ident, $mul:ident,
         $fmadd:ident, $fnmadd:ident, $div:ident, $abs:ident, $min:ident, $max:ident,
         $cmp_mask:ident, $blend:ident, $to_integer_bits:ident, $from_integer_bits:ident,
         $set1_integer:ident, $sign_bit:expr, $mask_xor_integer:ident, $scalef:ident],
        $($methods:tt)*
    ) => {
        integer_mask!($mask);

        impl Neg for $ty {
            type Output = Self;
            #[inline(always)]
            fn neg(self) -> Self {
                self.flip_sign($mask(!0))
            }
        }

        lanes_type! {
            $(#[$doc])* $ty($register), $(#[$mask_doc])* $mask($bits),
            $element, $count, $epsilon,
            [$set1, $loadu, $storeu, $add, $sub, $mul, $fmadd, $fnmadd, $div, $min, $max,
             $cmp_mask],

            #[inline(always)]
            fn abs(self) -> Self {
                Self(unsafe { $abs(self.0) })
            }

            #[inline(always)]
            fn select(mask: $mask, yes: Self, no: Self) -> Self {
                Self(unsafe { $blend(mask.0, no.0, yes.0) })
            }

            #[inline(always)]
            fn flip_sign(self, mask: $mask) -> Self {
                Self(unsafe {
                    let bits = $to_integer_bits(self.0);
                    let sign = $set1_integer($sign_bit);
                    $from_integer_bits($mask_xor_integer(bits, mask.0, bits, sign))
                })
            }

            #[inline(always)]
            fn bits(mask: $mask) -> u32 {
                u32::from(mask.0)
            }

            #[inline(always)]
            fn times_power_of_two(self, k: Self) -> Self {
                Self(unsafe { $scalef(self.0, k.0) })
            }

            $($methods)*
        }
    };
}

avx512_lanes! {
    /// One AVX-512 register of 8 `f64` lanes.
    Avx512(__m512d),
    /// The 8 lane flags of an AVX-512 `f64` comparison.
    Mask8(__mmask8),
    f64, 8, f64::EPSILON,
    [_mm512_set1_pd, _mm512_loadu_pd, _mm512_storeu_pd, _mm512_add_pd, _mm512_sub_pd,
     _mm512_mul_pd, _mm512_fmadd_pd, _mm512_fnmadd_pd, _mm512_div_pd, _mm512_abs_pd,
     _mm512_min_pd, _mm512_max_pd, _mm512_cmp_pd_mask, _mm512_mask_blend_pd,
     _mm512_castpd_si512, _mm512_castsi512_pd, _mm512_set1_epi64, i64::MIN,
     _mm512_mask_xor_epi64, _mm512_scalef_pd],

    #[inline(always)]
    fn difference(minuend: f64, subtrahends: &[f64]) -> Self {
        Self::splat(minuend) - Self::load(subtrahends)
    }

    /// A 14-bit estimate and two Newton steps: 2⁻¹⁴ → 2⁻²⁷ → below 2⁻⁵³.
    #[inline(always)]
    fn inverse_sqrt(self) -> Self {
        let estimate = Self(unsafe { _mm512_rsqrt14_pd(self.0) });
        refine_inverse_sqrt(self, refine_inverse_sqrt(self, estimate))
    }
}

avx512_lanes! {
    /// One AVX-512 register of 16 `f32` lanes: half the precision, twice the lanes per
    /// instruction and shorter approximations, for weights that are stored in `f32` anyway.
    Avx512Single(__m512),
    /// The 16 lane flags of an AVX-512 `f32` comparison.
    Mask16(__mmask16),
    f32, 16, f32::EPSILON as f64,
    [_mm512_set1_ps, _mm512_loadu_ps, _mm512_storeu_ps, _mm512_add_ps, _mm512_sub_ps,
     _mm512_mul_ps, _mm512_fmadd_ps, _mm512_fnmadd_ps, _mm512_div_ps, _mm512_abs_ps,
     _mm512_min_ps, _mm512_max_ps, _mm512_cmp_ps_mask, _mm512_mask_blend_ps,
     _mm512_castps_si512, _mm512_castsi512_ps, _mm512_set1_epi32, i32::MIN,
     _mm512_mask_xor_epi32, _mm512_scalef_ps],

    #[inline(always)]
    fn difference(minuend: f64, subtrahends: &[f64]) -> Self {
        let low = Avx512::difference(minuend, subtrahends);
        let high = Avx512::difference(minuend, &subtrahends[Avx512::COUNT..]);
        Self(unsafe {
            let low = _mm512_castps256_ps512(_mm512_cvtpd_ps(low.0));
            let high = _mm256_castps_pd(_mm512_cvtpd_ps(high.0));
            _mm512_castpd_ps(_mm512_insertf64x4::<1>(_mm512_castps_pd(low), high))
        })
    }

    /// The 14-bit estimate and one Newton step: 2⁻¹⁴ → 2⁻²⁷, below `f32`'s 2⁻²⁴.
    #[inline(always)]
    fn inverse_sqrt(self) -> Self {
        refine_inverse_sqrt(self, Self(unsafe { _mm512_rsqrt14_ps(self.0) }))
    }
}

/// Defines an AVX2 lane type and its mask. The `f64` and `f32` ones differ only in their
/// intrinsics' suffix, passed in, and in the methods `$methods`.
macro_rules! avx2_lanes {
    (
        $(#[$doc:meta])* $ty:ident($register:ty), $(#[$mask_doc:meta])* $mask:ident,
        $element:ty, $count:expr, $epsilon:expr,
        [$set1:ident, $loadu:ident, $storeu:ident, $add:ident, $sub:ident, $mul:ident,
         $fmadd:ident, $fnmadd:ident, $div:ident, $min:ident, $max:ident, $cmp:ident,
         $blendv:ident, $and:ident, $andnot:ident, $or:ident, $xor:ident, $movemask:ident,
         $from_integer_bits:ident],
        $($methods:tt)*
    ) => {
        binary!($mask, BitAnd, bitand, $and);
        binary!($mask, BitOr, bitor, $or);
        binary!($mask, BitXor, bitxor, $xor);

        impl Neg for $ty {
            type Output = Self;
            #[inline(always)]
            fn neg(self) -> Self {
                // SAFETY: see the module documentation.
                Self(unsafe { $xor(self.0, $set1(-0.0)) })
            }
        }

        impl Not for $mask {
            type Output = Self;
            #[inline(always)]
            fn not(self) -> Self {
                // SAFETY: see the module documentation.
                Self(unsafe { $xor(self.0, $from_integer_bits(_mm256_set1_epi32(-1))) })
            }
        }

        lanes_type! {
            $(#[$doc])* $ty($register), $(#[$mask_doc])* $mask($register),
            $element, $count, $epsilon,
            [$set1, $loadu, $storeu, $add, $sub, $mul, $fmadd, $fnmadd, $div, $min, $max, $cmp],

            #[inline(always)]
            fn abs(self) -> Self {
                Self(unsafe { $andnot($set1(-0.0), self.0) })
            }

            #[inline(always)]
            fn select(mask: $mask, yes: Self, no: Self) -> Self {
                Self(unsafe { $blendv(no.0, yes.0, mask.0) })
            }

            #[inline(always)]
            fn flip_sign(self, mask: $mask) -> Self {
                Self(unsafe { $xor(self.0, $and(mask.0, $set1(-0.0))) })
            }

            #[inline(always)]
            fn bits(mask: $mask) -> u32 {
                (unsafe { $movemask(mask.0) }) as u32
            }

            $($methods)*
        }
    };
}

avx2_lanes! {
    /// One AVX2 register of 4 `f64` lanes.
    Avx2(__m256d),
    /// The 4 lane flags of an AVX2 `f64` comparison, as all-ones / all-zeros lanes.
    Mask4,
    f64, 4, f64::EPSILON,
    [_mm256_set1_pd, _mm256_loadu_pd, _mm256_storeu_pd, _mm256_add_pd, _mm256_sub_pd,
     _mm256_mul_pd, _mm256_fmadd_pd, _mm256_fnmadd_pd, _mm256_div_pd, _mm256_min_pd,
     _mm256_max_pd, _mm256_cmp_pd, _mm256_blendv_pd, _mm256_and_pd, _mm256_andnot_pd,
     _mm256_or_pd, _mm256_xor_pd, _mm256_movemask_pd, _mm256_castsi256_pd],

    #[inline(always)]
    fn difference(minuend: f64, subtrahends: &[f64]) -> Self {
        Self::splat(minuend) - Self::load(subtrahends)
    }

    /// AVX2 has no `f64` estimate, so this is the exact square root and a division.
    #[inline(always)]
    fn inverse_sqrt(self) -> Self {
        Self(unsafe { _mm256_sqrt_pd(self.0) }).reciprocal()
    }

    #[inline(always)]
    fn times_power_of_two(self, k: Self) -> Self {
        Self(unsafe {
            let k = _mm256_cvtepi32_epi64(_mm256_cvtpd_epi32(k.0));
            let bits = _mm256_add_epi64(_mm256_castpd_si256(self.0), _mm256_slli_epi64::<52>(k));
            _mm256_castsi256_pd(bits)
        })
    }
}

avx2_lanes! {
    /// One AVX2 register of 8 `f32` lanes, for the same reason as [`Avx512Single`]; where
    /// AVX-512 is missing, it replaces 4 `f64` lanes whose inverse square root is a square
    /// root and a division.
    Avx2Single(__m256),
    /// The 8 lane flags of an AVX2 `f32` comparison, as all-ones / all-zeros lanes.
    Mask8Single,
    f32, 8, f32::EPSILON as f64,
    [_mm256_set1_ps, _mm256_loadu_ps, _mm256_storeu_ps, _mm256_add_ps, _mm256_sub_ps,
     _mm256_mul_ps, _mm256_fmadd_ps, _mm256_fnmadd_ps, _mm256_div_ps, _mm256_min_ps,
     _mm256_max_ps, _mm256_cmp_ps, _mm256_blendv_ps, _mm256_and_ps, _mm256_andnot_ps,
     _mm256_or_ps, _mm256_xor_ps, _mm256_movemask_ps, _mm256_castsi256_ps],

    #[inline(always)]
    fn difference(minuend: f64, subtrahends: &[f64]) -> Self {
        let low = Avx2::difference(minuend, subtrahends);
        let high = Avx2::difference(minuend, &subtrahends[Avx2::COUNT..]);
        Self(unsafe { _mm256_set_m128(_mm256_cvtpd_ps(high.0), _mm256_cvtpd_ps(low.0)) })
    }

    /// The 12-bit estimate (relative error below 1.5 · 2⁻¹²) and one Newton step, which
    /// squares it to about 2⁻²³.
    #[inline(always)]
    fn inverse_sqrt(self) -> Self {
        refine_inverse_sqrt(self, Self(unsafe { _mm256_rsqrt_ps(self.0) }))
    }

    #[inline(always)]
    fn times_power_of_two(self, k: Self) -> Self {
        Self(unsafe {
            let k = _mm256_cvtps_epi32(k.0);
            let bits = _mm256_add_epi32(_mm256_castps_si256(self.0), _mm256_slli_epi32::<23>(k));
            _mm256_castsi256_ps(bits)
        })
    }
}

/// `Σ cₖ zᵏ` for the coefficients `cₖ`, lowest degree first, by Horner's scheme.
#[inline(always)]
pub fn horner<'a, V: Lanes>(coefficients: impl DoubleEndedIterator<Item = &'a f64>, z: V) -> V {
    let mut highest_first = coefficients.rev();
    let last = V::splat(highest_first.next().copied().unwrap_or(0.0));
    highest_first.fold(last, |sum, &c| sum.mul_add(z, V::splat(c)))
}

/// One Newton step `y += y (½ − ½ x y²)` towards `1 / √x` from the estimate `y`: it squares
/// the estimate's relative error, on the multiply-add units.
#[inline(always)]
fn refine_inverse_sqrt<V: Lanes>(x: V, y: V) -> V {
    let e = (-(x * V::splat(0.5) * y)).mul_add(y, V::splat(0.5));
    y.mul_add(e, y)
}

/// Two registers used as one: twice the independent work per instruction stream, which hides
/// the latency of the kernel's long dependency chains (square root, division, polynomial).
#[derive(Clone, Copy, Debug)]
pub struct Pair<V>(V, V);

macro_rules! pair_binary {
    ($trait:ident, $method:ident, $($bound:tt)*) => {
        impl<V: $($bound)*> $trait for Pair<V> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                Self(self.0.$method(other.0), self.1.$method(other.1))
            }
        }
    };
}
pair_binary!(Add, add, Lanes);
pair_binary!(Sub, sub, Lanes);
pair_binary!(Mul, mul, Lanes);
pair_binary!(BitAnd, bitand, Copy + BitAnd<Output = V>);
pair_binary!(BitOr, bitor, Copy + BitOr<Output = V>);
pair_binary!(BitXor, bitxor, Copy + BitXor<Output = V>);

impl<V: Lanes> Neg for Pair<V> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self(-self.0, -self.1)
    }
}

impl<M: Not<Output = M>> Not for Pair<M> {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        Self(!self.0, !self.1)
    }
}

impl<V: Lanes> Lanes for Pair<V> {
    type Element = V::Element;
    type Mask = Pair<V::Mask>;
    const COUNT: usize = 2 * V::COUNT;
    const EPSILON: f64 = V::EPSILON;

    #[inline(always)]
    fn splat(value: f64) -> Self {
        Self(V::splat(value), V::splat(value))
    }

    #[inline(always)]
    fn load(values: &[V::Element]) -> Self {
        Self(V::load(values), V::load(&values[V::COUNT..]))
    }

    #[inline(always)]
    fn store(self, values: &mut [V::Element]) {
        self.0.store(values);
        self.1.store(&mut values[V::COUNT..]);
    }

    #[inline(always)]
    fn difference(minuend: f64, subtrahends: &[f64]) -> Self {
        Self(
            V::difference(minuend, subtrahends),
            V::difference(minuend, &subtrahends[V::COUNT..]),
        )
    }

    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        Self(self.0.mul_add(b.0, c.0), self.1.mul_add(b.1, c.1))
    }

    #[inline(always)]
    fn neg_mul_add(self, b: Self, c: Self) -> Self {
        Self(self.0.neg_mul_add(b.0, c.0), self.1.neg_mul_add(b.1, c.1))
    }

    #[inline(always)]
    fn reciprocal(self) -> Self {
        Self(self.0.reciprocal(), self.1.reciprocal())
    }

    #[inline(always)]
    fn inverse_sqrt(self) -> Self {
        Self(self.0.inverse_sqrt(), self.1.inverse_sqrt())
    }

    #[inline(always)]
    fn times_power_of_two(self, k: Self) -> Self {
        Self(
            self.0.times_power_of_two(k.0),
            self.1.times_power_of_two(k.1),
        )
    }

    #[inline(always)]
    fn abs(self) -> Self {
        Self(self.0.abs(), self.1.abs())
    }

    #[inline(always)]
    fn min(self, other: Self) -> Self {
        Self(self.0.min(other.0), self.1.min(other.1))
    }

    #[inline(always)]
    fn max(self, other: Self) -> Self {
        Self(self.0.max(other.0), self.1.max(other.1))
    }

    #[inline(always)]
    fn lt(self, other: Self) -> Self::Mask {
        Pair(self.0.lt(other.0), self.1.lt(other.1))
    }

    #[inline(always)]
    fn gt(self, other: Self) -> Self::Mask {
        Pair(self.0.gt(other.0), self.1.gt(other.1))
    }

    #[inline(always)]
    fn le(self, other: Self) -> Self::Mask {
        Pair(self.0.le(other.0), self.1.le(other.1))
    }

    #[inline(always)]
    fn is_finite(self) -> Self::Mask {
        Pair(self.0.is_finite(), self.1.is_finite())
    }

    #[inline(always)]
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self {
        Self(
            V::select(mask.0, yes.0, no.0),
            V::select(mask.1, yes.1, no.1),
        )
    }

    #[inline(always)]
    fn flip_sign(self, mask: Self::Mask) -> Self {
        Self(self.0.flip_sign(mask.0), self.1.flip_sign(mask.1))
    }

    #[inline(always)]
    fn bits(mask: Self::Mask) -> u32 {
        V::bits(mask.0) | V::bits(mask.1) << V::COUNT
    }
}

/// Runs the generic check `$check::<V>()` for each register type `V` this CPU has (every CI
/// machine has AVX2; some have AVX-512), and prints which ran and which were skipped, so that
/// a run on a CPU without AVX-512 says it did not test it (`cargo test -- --nocapture`).
#[cfg(test)]
macro_rules! check_each_register_type {
    ($check:ident) => {{
        use $crate::lanes::{Avx2, Avx2Single, Avx512, Avx512Single};
        let checks: [(&str, fn() -> bool, fn()); 4] = [
            ("AVX2+FMA f64", Avx2::is_available, $check::<Avx2>),
            ("AVX2+FMA f32", Avx2::is_available, $check::<Avx2Single>),
            ("AVX-512 f64", Avx512::is_available, $check::<Avx512>),
            ("AVX-512 f32", Avx512::is_available, $check::<Avx512Single>),
        ];
        for (name, available, check) in checks {
            $crate::lanes::run_where_available(stringify!($check), name, available(), check);
        }
    }};
}
#[cfg(test)]
pub(crate) use check_each_register_type;

/// Runs `check` on the register type `registers` if this CPU has it (`available`); either way
/// prints what happened, so a skipped type is visible in the test output.
#[cfg(test)]
pub(crate) fn run_where_available(
    test: &str,
    registers: &str,
    available: bool,
    check: impl FnOnce(),
) {
    if available {
        check();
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

    fn inverse_sqrt_within_its_specified_bound<V: SpecifiedInverseSqrtError>() {
        let mut rng = fastrand::Rng::with_seed(3);
        let mut out = [V::Element::default(); 16];
        for _ in 0..100_000 {
            // Rounded to the lane type first, so that the exact value is that of the input.
            V::splat((1.0 + rng.f64()) * 2f64.powi(rng.i32(-100..100))).store(&mut out);
            let x: f64 = out[0].into();
            V::splat(x).inverse_sqrt().store(&mut out);
            let (got, exact): (f64, f64) = (out[0].into(), 1.0 / x.sqrt());
            assert!((got - exact).abs() <= V::BOUND * exact, "1 / √{x}: {got}");
        }
    }

    #[test]
    fn inverse_square_roots_are_within_their_specified_bounds() {
        check_each_register_type!(inverse_sqrt_within_its_specified_bound);
    }
}
