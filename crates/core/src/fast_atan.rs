//! `θ / sin θ` from the sine and cosine of an angle in `[0, π]`, on [`F64s`] lanes, with one
//! division and accurate to a few ulp: the standard library's `atan2` is a scalar call and
//! dominates the cost of mean value coordinates, and the divider is the bottleneck of the
//! vectorised kernel.
//!
//! Octant folding maps the ratio to `a ∈ [0, 1]`; then `atan a = c₀ + atan t` with
//! `t = (a − c)/(1 + a c)` for the nearest `c ∈ {0, tan π/8, 1}`, so `|t| <= tan π/16`, where an
//! odd polynomial `t + t³ P(t²)` (Chebyshev fit, 8 terms) is within 0.5 ulp. The divisions by
//! `1 + a c` and by the sine share one reciprocal.

use crate::lanes::F64s;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, FRAC_PI_8, PI};

/// `P` of `atan t ≈ t + t³ P(t²)` on `|t| <= tan π/16`, highest degree first.
const P: [f64; 8] = [
    0.05115745967981171,
    -0.06618732486766733,
    0.07690724472468718,
    -0.0909087995193466,
    0.11111110818998077,
    -0.1428571428427355,
    0.1999999999999729,
    -0.3333333333333333,
];
const TAN_PI_16: f64 = 0.198912367379658;
const TAN_3PI_16: f64 = 0.6681786379192989;
/// Rounds to a `c` whose arctangent rounds to π/8.
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;

/// `θ / sin θ` for `θ ∈ [0, π]` from `sine = sin θ >= 0` and `cosine = cos θ`; 1 where the
/// sine is 0 (its limit at 0; at π the point is on an edge, a case callers avoid).
#[inline(always)]
pub fn angle_over_sine(sine: F64s, cosine: F64s) -> F64s {
    let (zero, one) = (F64s::ZERO, F64s::splat(1.0));
    let ax = cosine.abs();
    let swap = sine.gt(ax);
    let (num, den) = (swap.select(ax, sine), swap.select(sine, ax));
    // a = num / den ∈ [0, 1], folded onto [-tan π/16, tan π/16] around c: atan a = offset + atan t.
    let upper = num.gt(den * TAN_3PI_16);
    let middle = num.gt(den * TAN_PI_16);
    let c = upper.select(one, middle.select(F64s::splat(TAN_PI_8), zero));
    let offset = upper.select(
        F64s::splat(FRAC_PI_4),
        middle.select(F64s::splat(FRAC_PI_8), zero),
    );
    // t = n / d; θ = base ± (offset + atan t), minus where `flip` holds.
    let (n, d) = ((-c).mul_add(den, num), c.mul_add(num, den));
    let negative = cosine.lt(zero);
    let base = swap.select(
        F64s::splat(FRAC_PI_2),
        negative.select(F64s::splat(PI), zero),
    );
    let flip = swap ^ negative;
    let positive = sine.gt(zero);
    // One division gives both 1 / d and 1 / sin θ.
    let reciprocal = one / positive.select(d * sine, one);
    let t = n * sine * reciprocal;
    let z = t * t;
    let mut p = F64s::splat(P[0]);
    for &coefficient in &P[1..] {
        p = p.mul_add(z, F64s::splat(coefficient));
    }
    let series = (n * z).mul_add(p, n);
    let angle_times_d = (base + offset.flip_sign(flip)).mul_add(d, series.flip_sign(flip));
    positive.select(angle_times_d * reciprocal, one)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn angle_over_sine_scalar(sine: f64, cosine: f64) -> f64 {
        angle_over_sine(F64s::splat(sine), F64s::splat(cosine)).0[0]
    }

    #[test]
    fn matches_the_standard_library_to_a_few_ulps() {
        let mut rng = fastrand::Rng::with_seed(9);
        let mut worst: f64 = 0.0;
        for i in 0..400_000 {
            let angle = if i < 200_000 {
                rng.f64() * PI
            } else {
                // Near 0 and π, where θ/sin θ is evaluated.
                let small = 10f64.powf(-16.0 * rng.f64());
                if i % 2 == 0 { small } else { PI - small }
            };
            let (sine, cosine) = angle.sin_cos();
            let sine = sine.abs();
            if sine == 0.0 {
                continue;
            }
            let expected = sine.atan2(cosine) / sine;
            let error = (angle_over_sine_scalar(sine, cosine) - expected).abs() / expected;
            worst = worst.max(error);
        }
        assert!(worst < 4.0 * f64::EPSILON, "relative error {worst}");
        assert_eq!(angle_over_sine_scalar(0.0, 1.0), 1.0);
        assert_eq!(angle_over_sine_scalar(1.0, 0.0), FRAC_PI_2);
    }
}
