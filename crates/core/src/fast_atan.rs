//! `θ / sin θ` from the sine and cosine of an angle in `[0, π]`, on [`Lanes`], with one
//! division and accurate to a few ulp: the standard library's `atan2` is a scalar call and
//! dominates the cost of mean value coordinates, and the divider is the bottleneck of the
//! vectorised kernel.
//!
//! Octant folding maps the ratio to `a ∈ [0, 1]`; then `atan a = c₀ + atan t` with
//! `t = (a − c)/(1 + a c)` for the nearest `c ∈ {0, tan π/8, 1}`, so `|t| <= tan π/16`, where an
//! odd polynomial `t + t³ P(t²)` (Chebyshev fit, 8 terms) is within 0.5 ulp. The divisions by
//! `1 + a c` and by the sine share one reciprocal.

use crate::lanes::Lanes;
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
pub fn angle_over_sine<V: Lanes>(sine: V, cosine: V) -> V {
    let (zero, one) = (V::splat(0.0), V::splat(1.0));
    let ax = cosine.abs();
    let swap = sine.gt(ax);
    let (num, den) = (V::select(swap, ax, sine), V::select(swap, sine, ax));
    // a = num / den ∈ [0, 1], folded onto [-tan π/16, tan π/16] around c: atan a = offset + atan t.
    let upper = num.gt(den * V::splat(TAN_3PI_16));
    let middle = num.gt(den * V::splat(TAN_PI_16));
    let c = V::select(upper, one, V::select(middle, V::splat(TAN_PI_8), zero));
    let offset = V::select(
        upper,
        V::splat(FRAC_PI_4),
        V::select(middle, V::splat(FRAC_PI_8), zero),
    );
    // t = n / d; θ = base ± (offset + atan t), minus where `flip` holds.
    let (n, d) = ((-c).mul_add(den, num), c.mul_add(num, den));
    let negative = cosine.lt(zero);
    let base = V::select(
        swap,
        V::splat(FRAC_PI_2),
        V::select(negative, V::splat(PI), zero),
    );
    let flip = swap ^ negative;
    let positive = sine.gt(zero);
    // One division gives both 1 / d and 1 / sin θ; infinite where the sine is 0, a lane the last line replaces (selecting before the
    // division instead made it wait on the previous edge's result).
    let reciprocal = (d * sine).reciprocal();
    let t = n * sine * reciprocal;
    let z = t * t;
    // Estrin's scheme: half the dependency chain of Horner's.
    let [p0, p1, p2, p3, p4, p5, p6, p7] = P;
    let (z2, z4) = (z * z, (z * z) * (z * z));
    let low = V::splat(p4)
        .mul_add(z, V::splat(p5))
        .mul_add(z2, V::splat(p6).mul_add(z, V::splat(p7)));
    let high = V::splat(p0)
        .mul_add(z, V::splat(p1))
        .mul_add(z2, V::splat(p2).mul_add(z, V::splat(p3)));
    let p = high.mul_add(z4, low);
    let series = (n * z).mul_add(p, n);
    let angle_times_d = (base + offset.flip_sign(flip)).mul_add(d, series.flip_sign(flip));
    V::select(positive, angle_times_d * reciprocal, one)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes::{Avx2, Avx512};

    fn angle_over_sine_scalar<V: Lanes>(sine: f64, cosine: f64) -> f64 {
        let mut out = [0.0; 8];
        angle_over_sine(V::splat(sine), V::splat(cosine)).store(&mut out);
        out[0]
    }

    fn matches_the_standard_library<V: Lanes>() {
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
            let error = (angle_over_sine_scalar::<V>(sine, cosine) - expected).abs() / expected;
            worst = worst.max(error);
        }
        assert!(worst < 4.0 * f64::EPSILON, "relative error {worst}");
        assert_eq!(angle_over_sine_scalar::<V>(0.0, 1.0), 1.0);
        assert_eq!(angle_over_sine_scalar::<V>(1.0, 0.0), FRAC_PI_2);
    }

    /// Each register type the CPU has (the CI machines have both).
    #[test]
    fn matches_the_standard_library_to_a_few_ulps() {
        if Avx2::is_available() {
            matches_the_standard_library::<Avx2>();
        }
        if Avx512::is_available() {
            matches_the_standard_library::<Avx512>();
        }
    }
}
