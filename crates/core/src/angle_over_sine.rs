//! `θ / sin θ` for the angle `θ ∈ [0, π)` between two unit vectors, from its cosine and its
//! squared sine, on [`Lanes`], with no division, accurate to a few ulp: the
//! standard library's `atan2` is a scalar call and dominated the cost of mean value coordinates.
//!
//! `g(x) = acos(x) / √(1 − x²)` is analytic on `(−1, 1]`, so on `x = |cos θ| ∈ [0, 1]` one
//! polynomial ([`G`]) gives `θ / sin θ = g(cos θ)` for `θ <= π/2`. Beyond, `θ = π − acos |cos θ|`,
//! so `θ / sin θ = π / sin θ − g(|cos θ|)`, where `1 / sin θ` is an inverse square root. This
//! replaced an arctangent with octant folding, a range reduction, a division and the square root
//! of the sine, which made the hull kernel faster (`hull_weights_*` of benches/kernels.rs times
//! it: `cargo bench -p cagefree-core --bench kernels --features internals`).

use crate::lanes::{Lanes, horner};
use std::f64::consts::PI;

/// `g(x) ≈ Σ G[k] xᵏ` on `[0, 1]`, lowest degree first: a Chebyshev fit of degree 19, within
/// 3.2e-16 relatively, 2.3 ulp once evaluated in `f64`.
const G: [f64; 20] = [
    1.5707963267948963,
    -0.9999999999997452,
    0.7853981633633549,
    -0.6666666648465484,
    0.5890485708743766,
    -0.5333324314776472,
    0.49086329904939113,
    -0.4570551994586855,
    0.4289767141594498,
    -0.40383850954678,
    0.3774498925800644,
    -0.34322535010870775,
    0.29389239651696497,
    -0.22711836100160737,
    0.15106226539241085,
    -0.08222641957298824,
    0.034604054741103105,
    -0.010445714945910622,
    0.0019979827793729183,
    -0.00018101529276480014,
];

/// The same for `f32` lanes: a fit of degree 9, within 1.2e-8 relatively, so that the rounding
/// of an `f32` evaluation (a few ulp) dominates; degree 19 would double the cost for nothing.
const G_SINGLE: [f64; 10] = [
    1.570796251296997,
    -0.9999963045120239,
    0.7852702736854553,
    -0.6649302840232849,
    0.5767775774002075,
    -0.48164376616477966,
    0.3501061201095581,
    -0.19377920031547546,
    0.06875595450401306,
    -0.011356712318956852,
];

/// `θ / sin θ` from `cosine = cos θ` and `sine_squared = sin² θ`; 1 at `θ = 0`. Not finite at
/// `θ = π`, where the point is on an edge, a case callers leave to the scalar path.
#[inline(always)]
pub fn angle_over_sine<V: Lanes>(cosine: V, sine_squared: V) -> V {
    let g: &[f64] = if V::EPSILON > 1e-10 { &G_SINGLE } else { &G };
    let x = cosine.abs();
    let z = x * x;
    // g(x) = E(x²) + x O(x²): two independent chains of Horner's scheme, half as long as one.
    let even = horner(g.iter().step_by(2), z);
    let odd = horner(g.iter().skip(1).step_by(2), z);
    let g = odd.mul_add(x, even);
    let t = cosine.token();
    let is_obtuse = cosine.lt(V::splat(t, 0.0));
    // From inside the hull most edges are acute from every lane of a register; skipping the
    // inverse square root then made the `f32` hull kernel a little faster (`hull_weights_f32`
    // in benches/kernels.rs).
    if V::bits(is_obtuse) == 0 {
        return g;
    }
    // Not finite where the sine is 0, a lane only an obtuse angle would select.
    let obtuse = V::splat(t, PI).mul_add(sine_squared.inverse_sqrt(), -g);
    V::select(is_obtuse, obtuse, g)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes::check_each_register_type;

    fn angle_over_sine_scalar<V: Lanes>(t: V::Token, cosine: f64, sine_squared: f64) -> f64 {
        let mut out = [V::Element::default(); 16];
        angle_over_sine(V::splat(t, cosine), V::splat(t, sine_squared)).store(&mut out);
        out[0].into()
    }

    fn matches_the_standard_library<V: Lanes>(t: V::Token) {
        let mut rng = fastrand::Rng::with_seed(9);
        let mut worst: f64 = 0.0;
        for i in 0..400_000 {
            let angle = match i % 4 {
                0 | 1 => rng.f64() * PI,
                // Near 0, π/2 and π, where the two branches and the limits meet.
                2 => 10f64.powf(-16.0 * rng.f64()),
                _ => PI / 2.0 + (rng.f64() - 0.5) * 10f64.powf(-16.0 * rng.f64()),
            };
            let (sine, cosine) = angle.sin_cos();
            let expected = if sine > 0.0 {
                sine.atan2(cosine) / sine
            } else {
                1.0
            };
            let error = (angle_over_sine_scalar::<V>(t, cosine, sine * sine) - expected).abs();
            worst = worst.max(error / expected);
        }
        assert!(worst < 8.0 * V::EPSILON, "relative error {worst}");
        assert_eq!(angle_over_sine_scalar::<V>(t, 1.0, 0.0), 1.0);
        let right = angle_over_sine_scalar::<V>(t, 0.0, 1.0);
        assert!((right - PI / 2.0).abs() < 2.0 * V::EPSILON, "{right}");
        let near_pi = PI - 1e-6;
        let (sine, cosine) = near_pi.sin_cos();
        let got = angle_over_sine_scalar::<V>(t, cosine, sine * sine);
        assert!(
            (got / (near_pi / sine) - 1.0).abs() < 8.0 * V::EPSILON,
            "{got}"
        );
    }

    #[test]
    fn matches_the_standard_library_to_a_few_ulps() {
        check_each_register_type!(matches_the_standard_library);
    }
}
