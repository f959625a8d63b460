//! The AVX-512 register types, 8 `f64` and 16 `f32` lanes, with bit masks: built from an
//! [`Avx512Token`].

use super::tokens::Avx512Token;
use super::{Lanes, refine_inverse_sqrt};
use std::arch::x86_64::*;
use std::ops::{BitAnd, BitOr, BitXor, Neg, Not};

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
            Avx512Token, $element, $count, $epsilon,
            [$set1, $loadu, $storeu, $add, $sub, $mul, $fmadd, $fnmadd, $div, $min, $max,
             $cmp_mask],

            #[inline(always)]
            fn abs(self) -> Self {
                // SAFETY: `self` exists, so its token was detected (see the module documentation).
                Self(unsafe { $abs(self.0) })
            }

            #[inline(always)]
            fn select(mask: $mask, yes: Self, no: Self) -> Self {
                // SAFETY: `yes` exists, so its token was detected.
                Self(unsafe { $blend(mask.0, no.0, yes.0) })
            }

            #[inline(always)]
            fn flip_sign(self, mask: $mask) -> Self {
                // SAFETY: `self` exists, so its token was detected (see the module documentation).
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
                // SAFETY: `self` exists, so its token was detected (see the module documentation).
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
    fn difference(token: Avx512Token, minuend: f64, subtrahends: &[f64]) -> Self {
        Self::splat(token, minuend) - Self::load(token, subtrahends)
    }

    /// A 14-bit estimate and two Newton steps: 2⁻¹⁴ → 2⁻²⁷ → below 2⁻⁵³.
    #[inline(always)]
    fn inverse_sqrt(self) -> Self {
        // SAFETY: `self` exists, so its token was detected (see the module documentation).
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
    fn difference(token: Avx512Token, minuend: f64, subtrahends: &[f64]) -> Self {
        let low = Avx512::difference(token, minuend, subtrahends);
        let high = Avx512::difference(token, minuend, &subtrahends[Avx512::COUNT..]);
        // SAFETY: `token` was made by detecting this type's features.
        Self(unsafe {
            let low = _mm512_castps256_ps512(_mm512_cvtpd_ps(low.0));
            let high = _mm256_castps_pd(_mm512_cvtpd_ps(high.0));
            _mm512_castpd_ps(_mm512_insertf64x4::<1>(_mm512_castps_pd(low), high))
        })
    }

    /// The 14-bit estimate and one Newton step: 2⁻¹⁴ → 2⁻²⁷, below `f32`'s 2⁻²⁴.
    #[inline(always)]
    fn inverse_sqrt(self) -> Self {
        // SAFETY: `self` exists, so its token was detected (see the module documentation).
        refine_inverse_sqrt(self, Self(unsafe { _mm512_rsqrt14_ps(self.0) }))
    }
}
