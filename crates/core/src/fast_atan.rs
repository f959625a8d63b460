//! A branch-free `atan2` for non-negative `y`, accurate to about one ulp, that vectorises: the
//! standard library's `atan2` is a scalar call and dominates the cost of mean value coordinates.
//!
//! Range reduction to `|t| <= tan(π/8)`, then the rational approximation
//! `atan t ≈ t + t³ P(t²)/Q(t²)` with Cephes' coefficients (Moshier, Cephes Math Library).

const P: [f64; 5] = [
    -8.750_608_600_031_904e-1,
    -1.615_753_718_733_365e1,
    -7.500_855_792_314_705e1,
    -1.228_866_684_490_136e2,
    -6.485_021_904_942_025e1,
];
const Q: [f64; 5] = [
    2.485_846_490_142_306e1,
    1.650_270_098_316_988e2,
    4.328_810_604_912_903e2,
    4.853_903_996_359_137e2,
    1.945_506_571_482_614e2,
];
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;

/// `atan(a)` for `a` in `[0, 1]`.
#[inline(always)]
fn atan_unit(a: f64) -> f64 {
    let reduce = a > TAN_PI_8;
    let t = if reduce { (a - 1.0) / (a + 1.0) } else { a };
    let z = t * t;
    let p = (((P[0] * z + P[1]) * z + P[2]) * z + P[3]) * z + P[4];
    let q = ((((z + Q[0]) * z + Q[1]) * z + Q[2]) * z + Q[3]) * z + Q[4];
    let r = t + t * z * p / q;
    if reduce {
        r + std::f64::consts::FRAC_PI_4
    } else {
        r
    }
}

/// The angle in `[0, π]` of the vector `(x, y)` with `y >= 0`.
#[inline(always)]
pub fn atan2_nonnegative(y: f64, x: f64) -> f64 {
    let ax = x.abs();
    let swap = y > ax;
    let (num, den) = if swap { (ax, y) } else { (y, ax) };
    let a = if den > 0.0 { num / den } else { 0.0 };
    let r = atan_unit(a);
    let r = if swap {
        std::f64::consts::FRAC_PI_2 - r
    } else {
        r
    };
    if x < 0.0 { std::f64::consts::PI - r } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_standard_library_to_a_few_ulps() {
        let mut rng = fastrand::Rng::with_seed(9);
        let mut worst: f64 = 0.0;
        for i in 0..200_000 {
            let angle = if i < 100_000 {
                rng.f64() * std::f64::consts::PI
            } else {
                // Near 0 and π, where θ/sin θ is evaluated.
                10f64.powf(-16.0 * rng.f64()) * if i % 2 == 0 { 1.0 } else { -1.0 }
                    + if i % 2 == 0 {
                        0.0
                    } else {
                        std::f64::consts::PI
                    }
            };
            let scale = 10f64.powf(rng.f64() * 6.0 - 3.0);
            let (y, x) = (angle.sin().abs() * scale, angle.cos() * scale);
            let expected = y.atan2(x);
            let error = (atan2_nonnegative(y, x) - expected).abs() / expected.abs().max(1e-300);
            worst = worst.max(error);
        }
        assert!(worst < 4.0 * f64::EPSILON, "relative error {worst}");
        assert_eq!(atan2_nonnegative(0.0, 1.0), 0.0);
        assert_eq!(atan2_nonnegative(0.0, -1.0), std::f64::consts::PI);
        assert_eq!(atan2_nonnegative(1.0, 0.0), std::f64::consts::FRAC_PI_2);
    }
}
