//! `eˣ` on [`Lanes`], for the weights of the SIMD Newton kernel: the standard library's `exp` is
//! a scalar call, and the kernel takes one per control point per Newton step.
//!
//! `x = k ln 2 + r` with `k` the nearest integer to `x / ln 2`, so `|r| ≤ ln 2 / 2`; then
//! `eˣ = 2ᵏ eʳ`, `eʳ` from its Chebyshev interpolant on that interval (degree 11 in `f64`,
//! within 1.7e-17 relatively once its coefficients are rounded; degree 6 in `f32`, within
//! 2.1e-8), and `2ᵏ` exactly from the exponent.

use crate::lanes::{Lanes, horner};
use std::f64::consts::{LN_2, LOG2_E};

/// `1 / k!`, the Taylor coefficients of `eˣ` at 0, for arguments so small that a few suffice.
pub const TAYLOR: [f64; 12] = {
    let mut c = [1.0; 12];
    let mut k = 1;
    while k < 12 {
        c[k] = c[k - 1] / k as f64;
        k += 1;
    }
    c
};

/// `eʳ ≈ Σ DOUBLE[k] rᵏ` on `|r| ≤ ln 2 / 2`, lowest degree first: the interpolant at the 12
/// Chebyshev points, computed in 60-digit arithmetic and rounded.
const DOUBLE_COEFFICIENTS: [f64; 12] = [
    1.0,
    1.0,
    0.5000000000000019,
    0.1666666666666668,
    0.0416666666664881,
    0.008333333333319601,
    0.0013888888952314775,
    0.00019841269890047113,
    2.4801485482328494e-05,
    2.755724091857897e-06,
    2.763263963904103e-07,
    2.5110037605963777e-08,
];

/// The same for `f32` lanes at the 7 Chebyshev points.
const SINGLE_COEFFICIENTS: [f64; 7] = [
    1.0,
    1.000000037716214,
    0.5000000047117757,
    0.16666415514653277,
    0.04166635289677516,
    0.008375126398153335,
    0.0013941108433972674,
];

/// The lane type's arguments whose exponential and intermediate `2ᵏ` are normal numbers, and
/// its constants.
struct Range {
    lowest: f64,
    /// `1.5 · 2^(mantissa bits)`: added and subtracted, it rounds to the nearest integer.
    rounder: f64,
    /// `ln 2` in the lane type, and the rest of it.
    ln2_high: f64,
    ln2_low: f64,
    coefficients: &'static [f64],
}

const DOUBLE: Range = Range {
    lowest: -708.0,
    rounder: 6755399441055744.0,
    ln2_high: LN_2,
    ln2_low: 2.319_046_813_846_299_6e-17,
    coefficients: &DOUBLE_COEFFICIENTS,
};

const SINGLE: Range = Range {
    lowest: -87.0,
    rounder: 12582912.0,
    ln2_high: LN_2 as f32 as f64,
    ln2_low: LN_2 - LN_2 as f32 as f64,
    coefficients: &SINGLE_COEFFICIENTS,
};

/// The largest argument [`exp`] takes (callers clamp to it): its exponential is normal in
/// either lane type.
pub const HIGHEST: f64 = 88.0;

/// `eˣ` within 2 ulp for `x` in `[-708, 88]` (`f64` lanes) or `[-87, 88]` (`f32`); below, the
/// value at the lowest argument (a weight of 1e-308 or 1e-38, which adds nothing). Arguments
/// above [`HIGHEST`] are the caller's to avoid.
#[inline(always)]
pub fn exp<V: Lanes>(x: V) -> V {
    let range = if V::EPSILON > 1e-10 { &SINGLE } else { &DOUBLE };
    let t = x.token();
    let clamped = x.max(V::splat(t, range.lowest));
    let rounder = V::splat(t, range.rounder);
    let k = (clamped * V::splat(t, LOG2_E) + rounder) - rounder;
    let r = k.neg_mul_add(V::splat(t, range.ln2_high), clamped);
    let r = k.neg_mul_add(V::splat(t, range.ln2_low), r);
    horner(range.coefficients.iter(), r).times_power_of_two(k)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes::check_each_register_type;

    fn exp_scalar<V: Lanes>(t: V::Token, x: f64) -> f64 {
        let mut out = [V::Element::default(); 16];
        exp(V::splat(t, x)).store(&mut out);
        out[0].into()
    }

    fn within_two_ulps_of_the_standard_library<V: Lanes>(t: V::Token) {
        let single = V::EPSILON > 1e-10;
        let (lowest, highest) = (if single { -87.0 } else { -708.0 }, HIGHEST);
        let mut rng = fastrand::Rng::with_seed(4);
        let mut out = [V::Element::default(); 16];
        for i in 0..200_000 {
            let x = match i % 3 {
                0 => lowest + rng.f64() * (highest - lowest),
                1 => (rng.f64() - 0.5) * 4.0,
                // Next to the multiples of ln 2 / 2, where the range reduction switches.
                _ => (rng.i32(-120..120) as f64 + 0.5) * LN_2 + (rng.f64() - 0.5) * 1e-9,
            };
            // Rounded to the lane type first, so that the exact value is that of the input.
            V::splat(t, x.clamp(lowest, highest)).store(&mut out);
            let x: f64 = out[0].into();
            let (got, exact) = (exp_scalar::<V>(t, x), x.exp());
            assert!(
                (got - exact).abs() <= 2.0 * V::EPSILON * exact,
                "e^{x}: {got} vs {exact}"
            );
        }
        assert_eq!(exp_scalar::<V>(t, 0.0), 1.0);
        let floor = exp_scalar::<V>(t, lowest);
        assert!(floor > 0.0 && floor < 1e-37);
        assert_eq!(exp_scalar::<V>(t, lowest - 100.0), floor);
        assert_eq!(exp_scalar::<V>(t, f64::NEG_INFINITY), floor);
    }

    #[test]
    fn exponentials_are_within_two_ulps() {
        check_each_register_type!(within_two_ulps_of_the_standard_library);
    }
}
