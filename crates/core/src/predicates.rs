//! Exact geometric predicates (Shewchuk's adaptive arithmetic through the `robust` crate), so the
//! hull and the partitions never disagree with themselves on which side of a plane a point is.

use glam::DVec3;
use robust::{Coord, Coord3D};

fn coord3(p: DVec3) -> Coord3D<f64> {
    Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

/// `det[a-d, b-d, c-d]`: positive when `d` lies on the inner side of the triangle `a, b, c`
/// oriented counter-clockwise as seen from outside (that is, `d` is *below* it), zero when the
/// four points are coplanar. Exact sign.
pub fn orient3d(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> f64 {
    robust::orient3d(coord3(a), coord3(b), coord3(c), coord3(d))
}

/// Exact 2D orientation of the projections of `a, b, c` that drop coordinate `drop_axis`.
pub fn orient2d_projected(a: DVec3, b: DVec3, c: DVec3, drop_axis: usize) -> f64 {
    let project = |p: DVec3| {
        let (x, y) = match drop_axis {
            0 => (p.y, p.z),
            1 => (p.z, p.x),
            _ => (p.x, p.y),
        };
        Coord { x, y }
    };
    robust::orient2d(project(a), project(b), project(c))
}

/// Exactly whether three points lie on one line: all three axis projections are degenerate.
pub fn collinear(a: DVec3, b: DVec3, c: DVec3) -> bool {
    (0..3).all(|axis| orient2d_projected(a, b, c, axis) == 0.0)
}

/// The axis along which the normal of the plane through `a, b, c` is largest: dropping it
/// projects the plane onto a coordinate plane without degenerating the triangle.
pub fn dominant_axis(a: DVec3, b: DVec3, c: DVec3) -> usize {
    let n = (b - a).cross(c - a).abs();
    if n.x >= n.y && n.x >= n.z {
        0
    } else if n.y >= n.z {
        1
    } else {
        2
    }
}

/// Where a point coplanar with a triangle lies relative to it, decided exactly.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InTriangle {
    Outside,
    /// Strictly inside, or on the edges whose flag is `true` (edge `i` joins corners `i` and `i+1`).
    Inside {
        on_edge: [bool; 3],
    },
}

/// Classifies `p`, assumed coplanar with triangle `t`, against the closed triangle.
pub fn locate_in_triangle(t: [DVec3; 3], p: DVec3) -> InTriangle {
    let axis = dominant_axis(t[0], t[1], t[2]);
    let area = orient2d_projected(t[0], t[1], t[2], axis);
    let side = |i: usize| orient2d_projected(t[i], t[(i + 1) % 3], p, axis) * area.signum();
    let sides = [side(0), side(1), side(2)];
    if sides.iter().any(|&s| s < 0.0) {
        InTriangle::Outside
    } else {
        InTriangle::Inside {
            on_edge: sides.map(|s| s == 0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orient3d_sign_convention() {
        let a = DVec3::ZERO;
        let b = DVec3::X;
        let c = DVec3::Y;
        // a, b, c counter-clockwise seen from +z: a point below (-z) is positive.
        assert!(orient3d(a, b, c, -DVec3::Z) > 0.0);
        assert!(orient3d(a, b, c, DVec3::Z) < 0.0);
        assert_eq!(orient3d(a, b, c, DVec3::new(0.3, 0.3, 0.0)), 0.0);
    }

    #[test]
    fn triangle_location_is_exact_on_edges() {
        let t = [
            DVec3::ZERO,
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(0.0, 1.0, 1.0),
        ];
        assert_eq!(
            locate_in_triangle(t, (t[0] + t[1]) * 0.5),
            InTriangle::Inside {
                on_edge: [true, false, false]
            }
        );
        assert!(matches!(
            locate_in_triangle(t, (t[0] + t[1] + t[2]) / 3.0),
            InTriangle::Inside {
                on_edge: [false, false, false]
            }
        ));
        assert_eq!(locate_in_triangle(t, t[1] * 2.0), InTriangle::Outside);
        assert!(collinear(t[0], t[1], t[1] * 3.0));
        assert!(!collinear(t[0], t[1], t[2]));
    }
}
