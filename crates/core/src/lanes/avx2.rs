//! The AVX2 register types, 4 `f64` and 8 `f32` lanes, with FMA; masks are lanes of all-ones
//! or all-zeros: built from an [`Avx2Token`].

use super::tokens::Avx2Token;
use super::{Lanes, refine_inverse_sqrt};
use std::arch::x86_64::*;
use std::ops::{Neg, Not};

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
                // SAFETY: `self` exists, so its token was detected (see the module documentation).
                Self(unsafe { $xor(self.0, $set1(-0.0)) })
            }
        }

        impl Not for $mask {
            type Output = Self;
            #[inline(always)]
            fn not(self) -> Self {
                // SAFETY: `self` was made by comparing registers, whose existence proves that
                // their token was detected (see the module documentation).
                Self(unsafe { $xor(self.0, $from_integer_bits(_mm256_set1_epi32(-1))) })
            }
        }

        lanes_type! {
            $(#[$doc])* $ty($register), $(#[$mask_doc])* $mask($register),
            Avx2Token, $element, $count, $epsilon,
            [$set1, $loadu, $storeu, $add, $sub, $mul, $fmadd, $fnmadd, $div, $min, $max, $cmp],

            #[inline(always)]
            fn abs(self) -> Self {
                // SAFETY: `self` exists, so its token was detected (see the module documentation).
                Self(unsafe { $andnot($set1(-0.0), self.0) })
            }

            #[inline(always)]
            fn select(mask: $mask, yes: Self, no: Self) -> Self {
                // SAFETY: `yes` exists, so its token was detected.
                Self(unsafe { $blendv(no.0, yes.0, mask.0) })
            }

            #[inline(always)]
            fn flip_sign(self, mask: $mask) -> Self {
                // SAFETY: `self` exists, so its token was detected (see the module documentation).
                Self(unsafe { $xor(self.0, $and(mask.0, $set1(-0.0))) })
            }

            #[inline(always)]
            fn bits(mask: $mask) -> u32 {
                // SAFETY: `mask` exists, so the registers it was compared from did.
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
    fn difference(token: Avx2Token, minuend: f64, subtrahends: &[f64]) -> Self {
        Self::splat(token, minuend) - Self::load(token, subtrahends)
    }

    /// AVX2 has no `f64` estimate, so this is the exact square root and a division.
    #[inline(always)]
    fn inverse_sqrt(self) -> Self {
        // SAFETY: `self` exists, so its token was detected (see the module documentation).
        Self(unsafe { _mm256_sqrt_pd(self.0) }).reciprocal()
    }

    #[inline(always)]
    fn times_power_of_two(self, k: Self) -> Self {
        // SAFETY: `self` exists, so its token was detected (see the module documentation).
        Self(unsafe {
            let k = _mm256_cvtepi32_epi64(_mm256_cvtpd_epi32(k.0));
            let bits = _mm256_add_epi64(_mm256_castpd_si256(self.0), _mm256_slli_epi64::<52>(k));
            _mm256_castsi256_pd(bits)
        })
    }
}

avx2_lanes! {
    /// One AVX2 register of 8 `f32` lanes, for the same reason as [`super::Avx512Single`]; where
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
    fn difference(token: Avx2Token, minuend: f64, subtrahends: &[f64]) -> Self {
        let low = Avx2::difference(token, minuend, subtrahends);
        let high = Avx2::difference(token, minuend, &subtrahends[Avx2::COUNT..]);
        // SAFETY: `token` was made by detecting this type's features.
        Self(unsafe { _mm256_set_m128(_mm256_cvtpd_ps(high.0), _mm256_cvtpd_ps(low.0)) })
    }

    /// The 12-bit estimate (relative error below 1.5 · 2⁻¹²) and one Newton step, which
    /// squares it to about 2⁻²³.
    #[inline(always)]
    fn inverse_sqrt(self) -> Self {
        // SAFETY: `self` exists, so its token was detected (see the module documentation).
        refine_inverse_sqrt(self, Self(unsafe { _mm256_rsqrt_ps(self.0) }))
    }

    #[inline(always)]
    fn times_power_of_two(self, k: Self) -> Self {
        // SAFETY: `self` exists, so its token was detected (see the module documentation).
        Self(unsafe {
            let k = _mm256_cvtps_epi32(k.0);
            let bits = _mm256_add_epi32(_mm256_castps_si256(self.0), _mm256_slli_epi32::<23>(k));
            _mm256_castsi256_ps(bits)
        })
    }
}
