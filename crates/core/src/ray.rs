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
}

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
