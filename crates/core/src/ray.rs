//! Rays and ray-triangle intersection, for picking points on a mesh surface.

use glam::DVec3;

/// A half-line `origin + t * direction`, `t >= 0`. The direction need not be unit length; hit
/// distances `t` are in units of its length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: DVec3,
    pub direction: DVec3,
}

impl Ray {
    pub fn new(origin: DVec3, direction: DVec3) -> Self {
        Self { origin, direction }
    }

    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + t * self.direction
    }

    /// Where the ray meets the plane through `point` with normal `normal` (any length), ahead of
    /// its origin. `None` behind the origin, and where the ray runs within [`PARALLEL_COSINE`]
    /// of parallel to the plane: there the hit is so far away, and moves so fast with the
    /// pointer, that no drag or placement means it.
    pub fn plane_hit(&self, point: DVec3, normal: DVec3) -> Option<DVec3> {
        let denominator = self.direction.dot(normal);
        if denominator.abs() <= PARALLEL_COSINE * self.direction.length() * normal.length() {
            return None;
        }
        let t = (point - self.origin).dot(normal) / denominator;
        (t > 0.0).then(|| self.at(t))
    }
}

/// The cosine of the angle between a ray and a plane's normal below which [`Ray::plane_hit`]
/// takes them for parallel: about 0.06 millidegrees from the plane.
pub const PARALLEL_COSINE: f64 = 1e-6;

/// Where a ray meets a triangle of a mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter of the hit point.
    pub t: f64,
    /// Index into the mesh's triangle list.
    pub triangle: u32,
    /// Barycentric coordinates of the hit point w.r.t. the triangle's three corners.
    pub barycentric: DVec3,
}

/// Möller–Trumbore intersection of a ray with the triangle `abc`, both sides counted (meshes
/// such as the teapot are open, so back faces are as pickable as front faces). Returns the ray
/// parameter and the barycentric coordinates, or `None` for a miss, a hit behind the origin, or a
/// degenerate triangle or one seen exactly edge-on.
pub fn intersect_triangle(ray: &Ray, [a, b, c]: [DVec3; 3]) -> Option<(f64, DVec3)> {
    let ab = b - a;
    let ac = c - a;
    let p = ray.direction.cross(ac);
    let det = ab.dot(p);
    // Relative to the sizes involved, so that tiny and huge models behave alike.
    let scale = ab.length() * ac.length() * ray.direction.length();
    if det.abs() <= 1e-14 * scale || scale == 0.0 {
        return None;
    }
    let inv_det = 1.0 / det;
    let s = ray.origin - a;
    let u = s.dot(p) * inv_det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(ab);
    let v = ray.direction.dot(q) * inv_det;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = ac.dot(q) * inv_det;
    (t >= 0.0).then(|| (t, DVec3::new(1.0 - u - v, u, v)))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRIANGLE: [DVec3; 3] = [DVec3::ZERO, DVec3::X, DVec3::Y];

    #[test]
    fn a_plane_is_met_ahead_and_not_when_parallel_or_behind() {
        let ray = Ray::new(DVec3::new(0.0, 0.0, 5.0), DVec3::new(0.0, 0.0, -2.0));
        let hit = ray.plane_hit(DVec3::new(3.0, 1.0, 1.0), DVec3::new(0.0, 0.0, 7.0));
        assert_eq!(hit, Some(DVec3::new(0.0, 0.0, 1.0)));
        let behind = ray.plane_hit(DVec3::new(0.0, 0.0, 6.0), DVec3::Z);
        assert_eq!(behind, None);
        let grazing = Ray::new(DVec3::Z, DVec3::new(1.0, 0.0, -1e-7));
        assert_eq!(grazing.plane_hit(DVec3::ZERO, DVec3::Z), None);
        let steep_enough = Ray::new(DVec3::Z, DVec3::new(1.0, 0.0, -1e-5));
        assert!(steep_enough.plane_hit(DVec3::ZERO, DVec3::Z).is_some());
    }

    #[test]
    fn hits_inside_from_both_sides() {
        let from_above = Ray::new(DVec3::new(0.25, 0.25, 2.0), DVec3::NEG_Z);
        let (t, bary) = intersect_triangle(&from_above, TRIANGLE).unwrap();
        assert!((t - 2.0).abs() < 1e-15);
        assert!((bary - DVec3::new(0.5, 0.25, 0.25)).length() < 1e-15);
        let from_below = Ray::new(DVec3::new(0.25, 0.25, -1.0), DVec3::Z * 0.5);
        let (t, _) = intersect_triangle(&from_below, TRIANGLE).unwrap();
        assert!(
            (t - 2.0).abs() < 1e-15,
            "t is in units of the direction's length"
        );
    }

    #[test]
    fn misses_outside_behind_and_edge_on() {
        let outside = Ray::new(DVec3::new(0.8, 0.8, 1.0), DVec3::NEG_Z);
        assert_eq!(intersect_triangle(&outside, TRIANGLE), None);
        let behind = Ray::new(DVec3::new(0.25, 0.25, 1.0), DVec3::Z);
        assert_eq!(intersect_triangle(&behind, TRIANGLE), None);
        let edge_on = Ray::new(DVec3::new(-1.0, 0.25, 0.0), DVec3::X);
        assert_eq!(intersect_triangle(&edge_on, TRIANGLE), None);
        let degenerate = [DVec3::ZERO, DVec3::X, DVec3::X * 2.0];
        assert_eq!(intersect_triangle(&outside, degenerate), None);
    }
}
