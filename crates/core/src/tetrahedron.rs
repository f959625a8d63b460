//! Barycentric coordinates in one tetrahedron: the mean value coordinates of a simplex.

use crate::block::{BLOCK, BlockPoints, BlockRow};
use glam::{DMat3, DVec3};
use multiversion::multiversion;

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

    /// [`TetFrame::barycentric`] of a block of points, across lanes, with the same operations in
    /// the same order: bit for bit the same weights, for a fraction of the time.
    pub fn barycentric_block(&self, xs: &BlockPoints) -> [BlockRow<f64>; 4] {
        barycentric_block(self.origin, self.barycentric_from_offset, xs)
    }
}

/// Safe code that LLVM vectorises; `multiversion` compiles it per target and picks one at the
/// first call (why not the tokens of `lanes`: see `lanes/mod.rs`).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn barycentric_block(origin: DVec3, m: DMat3, xs: &BlockPoints) -> [BlockRow<f64>; 4] {
    let mut w = [BlockRow::splat(0.0); 4];
    for l in 0..BLOCK {
        let (dx, dy, dz) = (
            xs[0][l] - origin.x,
            xs[1][l] - origin.y,
            xs[2][l] - origin.z,
        );
        // `DMat3 * DVec3` as glam computes it: x_axis·dx + y_axis·dy + z_axis·dz, no fused ops.
        let b = m.x_axis.x * dx + m.y_axis.x * dy + m.z_axis.x * dz;
        let c = m.x_axis.y * dx + m.y_axis.y * dy + m.z_axis.y * dz;
        let d = m.x_axis.z * dx + m.y_axis.z * dy + m.z_axis.z * dz;
        (w[0][l], w[1][l], w[2][l], w[3][l]) = (1.0 - b - c - d, b, c, d);
    }
    w
}

/// The shape quality of tetrahedron `corners`, free of scale: `6√2 V / ℓ³` with `V` its volume,
/// signed as [`crate::predicates::orient3d`] (positive for the cells of a partition), and `ℓ`
/// its longest edge. 1 for the regular tetrahedron; about `1.2 d / ℓ` for a sliver
/// of thickness `d` over a face of size `ℓ` (and small for needles and caps too, whose volume
/// vanishes against their longest edge); 0 when flat, negative when inverted. Its gradients
/// are those of the barycentric coordinates inside it: a coordinate ramps from 0 to 1 across
/// the cell's smallest height, which a low quality makes short against the cell's size.
pub fn quality(corners: [DVec3; 4]) -> f64 {
    let [a, b, c, d] = corners;
    let longest = [(a, b), (a, c), (a, d), (b, c), (b, d), (c, d)]
        .iter()
        .map(|&(p, q)| p.distance(q))
        .fold(0.0, f64::max);
    6.0 * std::f64::consts::SQRT_2 * volume(corners) / (longest * longest * longest)
}

/// The volume of tetrahedron `corners`, signed as [`crate::predicates::orient3d`] (rounded).
pub fn volume(corners: [DVec3; 4]) -> f64 {
    let [a, b, c, d] = corners;
    (a - d).dot((b - d).cross(c - d)) / 6.0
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
    fn block_barycentrics_are_bit_for_bit_the_scalar_ones() {
        let mut rng = fastrand::Rng::with_seed(3);
        let mut random = || DVec3::new(rng.f64(), rng.f64(), rng.f64()) * 4.0 - 2.0;
        let frame = TetFrame::new([random(), random(), random(), random()]);
        let xs: Vec<DVec3> = (0..BLOCK).map(|_| random()).collect();
        let mut block = [BlockRow::splat(0.0); 3];
        for (l, x) in xs.iter().enumerate() {
            (block[0][l], block[1][l], block[2][l]) = (x.x, x.y, x.z);
        }
        let rows = frame.barycentric_block(&block);
        for (l, &x) in xs.iter().enumerate() {
            let scalar = frame.barycentric(x);
            for k in 0..4 {
                assert_eq!(
                    rows[k][l].to_bits(),
                    scalar[k].to_bits(),
                    "lane {l}, weight {k}"
                );
            }
        }
    }

    #[test]
    fn quality_is_one_for_the_regular_tetrahedron_and_the_thickness_ratio_for_slivers() {
        let regular = [
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(1.0, -1.0, -1.0),
            DVec3::new(-1.0, 1.0, -1.0),
            DVec3::new(-1.0, -1.0, 1.0),
        ];
        assert!((quality(regular) - 1.0).abs() < 1e-12);
        let scaled = regular.map(|p| p * 1e-3 + DVec3::splat(7.0));
        assert!((quality(scaled) - 1.0).abs() < 1e-9);
        let inverted = [regular[1], regular[0], regular[2], regular[3]];
        assert!((quality(inverted) + 1.0).abs() < 1e-12);
        assert!(crate::predicates::orient3d(regular[0], regular[1], regular[2], regular[3]) > 0.0);
        // A sliver of thickness d below an equilateral face of side 1: 6√2 (√3/4 · d / 3) = 1.22 d.
        let face = [
            DVec3::ZERO,
            DVec3::X,
            DVec3::new(0.5, 3f64.sqrt() / 2.0, 0.0),
        ];
        for d in [1e-3, 1e-9] {
            let apex = DVec3::new(0.5, 0.3, -d);
            let q = quality([face[0], face[1], face[2], apex]);
            assert!((q / d - 6f64.sqrt() / 2.0).abs() < 1e-6, "{d}: {q}");
        }
    }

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
