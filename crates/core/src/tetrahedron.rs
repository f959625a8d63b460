//! Barycentric coordinates in one tetrahedron: the mean value coordinates of a simplex.

use glam::{DMat3, DVec3};

/// Precomputed affine frame of a tetrahedron `[a, b, c, d]`, so that the barycentric
/// coordinates of a point cost one matrix-vector product.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TetFrame {
    origin: DVec3,
    barycentric_from_offset: DMat3,
}

impl TetFrame {
    pub fn new(corners: [DVec3; 4]) -> Self {
        let [a, b, c, d] = corners;
        Self {
            origin: a,
            barycentric_from_offset: DMat3::from_cols(b - a, c - a, d - a).inverse(),
        }
    }

    /// Weights of the four corners; they sum to one and reproduce `x` (linear precision),
    /// negative where `x` is on the far side of the face opposite that corner.
    pub fn barycentric(&self, x: DVec3) -> [f64; 4] {
        let bcd = self.barycentric_from_offset * (x - self.origin);
        [1.0 - bcd.x - bcd.y - bcd.z, bcd.x, bcd.y, bcd.z]
    }
}

/// Clamps tiny negative weights that rounding leaves on cell boundaries and renormalises, so a
/// point on a shared face gets the same weights from both cells.
pub fn clamp_to_simplex(weights: [f64; 4]) -> [f64; 4] {
    let clamped = weights.map(|w| w.max(0.0));
    let sum: f64 = clamped.iter().sum();
    clamped.map(|w| w / sum)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn barycentric_reproduces_the_point() {
        let corners = [
            DVec3::new(0.1, 0.2, 0.3),
            DVec3::new(2.0, 0.1, 0.0),
            DVec3::new(0.3, 1.7, 0.2),
            DVec3::new(0.2, 0.4, 1.9),
        ];
        let frame = TetFrame::new(corners);
        let x = DVec3::new(0.5, 0.6, 0.4);
        let w = frame.barycentric(x);
        let back: DVec3 = (0..4).map(|i| corners[i] * w[i]).sum();
        assert!(back.distance(x) < 1e-14);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        for (i, &c) in corners.iter().enumerate() {
            let w = frame.barycentric(c);
            assert!((w[i] - 1.0).abs() < 1e-14);
        }
    }
}
