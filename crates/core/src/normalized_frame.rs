//! The frame the geometry is computed in, so that no result depends on the user's units.
//!
//! Exact predicates multiply three coordinate differences: at 1e110 they overflow, at 1e-110 they
//! underflow to zero (a good box looks flat), and distances square their lengths. So the hull,
//! the partitions and the coordinates are computed on the control points mapped by
//! `(p - origin) · 2^exponent`, which puts their bounding box within a few units of the origin.
//! Mean value and barycentric coordinates are invariant to that map, so the coordinates are the
//! user's; only lengths reported back (tolerances, distances) are mapped back.
//!
//! The map is exact for every control point (barring subnormal results), so the exact predicates
//! decide for the user's points themselves: a scale by a power of two is exact, and `origin` is
//! only non-zero along an axis where the box lies at least its own size away from zero, where
//! every difference of two coordinates inside it is exact (Sterbenz's lemma). A box already of a
//! size the arithmetic handles keeps its scale (exponent 0): scaling by a power of two changes no
//! result there, so such scenes compute bit for bit what they always did.

use glam::DVec3;

/// Boxes whose half extent lies within `2^±MODERATE_EXPONENT` keep their scale. Far from the
/// limits of the predicates, which square and cube lengths: `(2^(40 + 2))^3` is still `2^126`.
const MODERATE_EXPONENT: i32 = 40;

/// `normalized = (user - origin) · 2^exponent`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalizedFrame {
    origin: DVec3,
    exponent: i32,
}

impl Default for NormalizedFrame {
    fn default() -> Self {
        Self::IDENTITY
    }
}

/// `x · 2^exponent`, exact unless the result is subnormal, for any exponent a finite `x` and a
/// finite result allow (`2^exponent` itself may not be a finite `f64`).
fn times_power_of_two(mut x: f64, mut exponent: i32) -> f64 {
    const STEP: i32 = 1000;
    let power = |e: i32| f64::from_bits(((e + 1023) as u64) << 52);
    while exponent > STEP {
        x *= power(STEP);
        exponent -= STEP;
    }
    while exponent < -STEP {
        x *= power(-STEP);
        exponent += STEP;
    }
    x * power(exponent)
}

/// The binary exponent of a positive finite `x`: `2^e <= x < 2^(e + 1)`.
fn binary_exponent(x: f64) -> i32 {
    const SUBNORMAL_LIFT: i32 = 64;
    let biased = ((x.to_bits() >> 52) & 0x7ff) as i32;
    if biased == 0 {
        binary_exponent(times_power_of_two(x, SUBNORMAL_LIFT)) - SUBNORMAL_LIFT
    } else {
        biased - 1023
    }
}

impl NormalizedFrame {
    pub const IDENTITY: Self = Self {
        origin: DVec3::ZERO,
        exponent: 0,
    };

    /// The frame of the bounding box of `points` (finite): it depends on that box alone, so
    /// points added inside the box or removed from inside it keep the frame.
    pub fn of_points(points: &[DVec3]) -> Self {
        let Some((lo, hi)) = bounds(points) else {
            return Self::IDENTITY;
        };
        // Halves, so that the extent of a box spanning most of the `f64` range stays finite.
        let half_extent = (hi * 0.5 - lo * 0.5).max_element();
        let exponent = if half_extent > 0.0 {
            let e = binary_exponent(half_extent);
            if e.abs() <= MODERATE_EXPONENT { 0 } else { -e }
        } else {
            0
        };
        let axis_origin = |lo: f64, hi: f64| {
            // Every coordinate in [lo, hi] is then within a factor 2 of the midpoint.
            let far_from_zero = (lo > 0.0 && hi <= 2.0 * lo) || (hi < 0.0 && lo >= 2.0 * hi);
            if far_from_zero {
                lo * 0.5 + hi * 0.5
            } else {
                0.0
            }
        };
        Self {
            origin: DVec3::new(
                axis_origin(lo.x, hi.x),
                axis_origin(lo.y, hi.y),
                axis_origin(lo.z, hi.z),
            ),
            exponent,
        }
    }

    /// Whether the map changes nothing.
    pub fn is_identity(&self) -> bool {
        *self == Self::IDENTITY
    }

    /// A point in user units mapped into the frame.
    pub fn normalized_from_user(&self, p: DVec3) -> DVec3 {
        (p - self.origin).map(|x| times_power_of_two(x, self.exponent))
    }

    /// [`NormalizedFrame::normalized_from_user`] of every point.
    pub fn all_normalized_from_user(&self, points: &[DVec3]) -> Vec<DVec3> {
        points
            .iter()
            .map(|&p| self.normalized_from_user(p))
            .collect()
    }

    /// A length measured in the frame, in user units.
    pub fn user_length(&self, normalized_length: f64) -> f64 {
        times_power_of_two(normalized_length, -self.exponent)
    }

    /// A volume measured in the frame, in user units (infinite where it exceeds `f64`).
    #[cfg(test)]
    pub fn user_volume(&self, normalized_volume: f64) -> f64 {
        times_power_of_two(normalized_volume, -3 * self.exponent)
    }
}

/// The bounding box of `points`, `None` when there are none.
pub fn bounds(points: &[DVec3]) -> Option<(DVec3, DVec3)> {
    let first = *points.first()?;
    Some(
        points
            .iter()
            .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p))),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powers_of_two_are_exact_across_the_whole_range() {
        assert_eq!(
            times_power_of_two(3.0, 1070),
            3.0 * 2f64.powi(1000) * 2f64.powi(70)
        );
        assert_eq!(
            times_power_of_two(1.5e-300, 1000),
            1.5e-300 * 2f64.powi(1000)
        );
        assert_eq!(
            times_power_of_two(1e300, -1030),
            1e300 * 2f64.powi(-1000) * 2f64.powi(-30)
        );
        assert_eq!(binary_exponent(1.0), 0);
        assert_eq!(binary_exponent(0.75), -1);
        assert_eq!(binary_exponent(1e300), 996);
        assert_eq!(binary_exponent(f64::MIN_POSITIVE / 8.0), -1025);
    }

    #[test]
    fn moderate_boxes_around_the_origin_keep_their_coordinates() {
        let points = [DVec3::splat(-1.0), DVec3::new(2.0, 1e-3, 7.0)];
        assert!(NormalizedFrame::of_points(&points).is_identity());
        let tiny = points.map(|p| p * 1e-100);
        let frame = NormalizedFrame::of_points(&tiny);
        assert_eq!(frame.exponent, -binary_exponent(4.0 * 1e-100));
        assert_eq!(frame.origin, DVec3::ZERO);
    }

    #[test]
    fn far_boxes_are_moved_to_the_origin_exactly() {
        let mut rng = fastrand::Rng::with_seed(1);
        for offset in [3.0, -40.0, 1e9, -1e300] {
            let points: Vec<DVec3> = (0..20)
                .map(|_| {
                    DVec3::new(offset, offset * 2.0, 1.0)
                        + DVec3::new(rng.f64(), rng.f64(), rng.f64())
                            * offset.abs().min(1e290)
                            * 0.4
                })
                .collect();
            let frame = NormalizedFrame::of_points(&points);
            let (lo, hi) = bounds(&points).unwrap();
            for p in &points {
                let n = frame.normalized_from_user(*p);
                let extent = (hi - lo).max_element();
                assert!(
                    n.abs().max_element() <= 2.0 * extent * frame.user_length(1.0).recip(),
                    "{offset}: {n}"
                );
                // Exact: mapping back by hand gives the point itself.
                let back = DVec3::new(
                    times_power_of_two(n.x, -frame.exponent) + frame.origin.x,
                    times_power_of_two(n.y, -frame.exponent) + frame.origin.y,
                    times_power_of_two(n.z, -frame.exponent) + frame.origin.z,
                );
                assert_eq!(back, *p, "{offset}");
            }
        }
    }
}
