//! Unit normals in four bytes: the octahedral encoding (Cigolle et al., "A Survey of Efficient
//! Representations for Independent Unit Vectors", JCGT 2014) with 16 signed bits per
//! coordinate, which a GPU reads directly with the `snorm16x2` vertex format.
//!
//! A dragging frame writes and uploads one normal per vertex; four bytes instead of twelve cut
//! that traffic by two thirds, for an angular error under 1e-4 radians, far below what shading
//! shows.

use glam::{Vec2, Vec3, Vec3A};
use multiversion::multiversion;

/// An octahedral normal: the unit vector projected onto the octahedron |x| + |y| + |z| = 1, the
/// lower half folded over the upper, both coordinates scaled to `i16`.
pub type PackedNormal = [i16; 2];

/// +Z, the normal given to a vertex on no (or only degenerate) triangles.
pub const PACKED_Z: PackedNormal = [0, 0];

/// The packed direction of each of `vectors` into `out`, as far as both reach. The vectors need
/// not be unit length; one without a direction (zero or not finite) becomes +Z. Compiled for
/// wide registers, so that it runs in many lanes at once.
///
/// Safe code that LLVM vectorises; `multiversion` compiles it per target and picks one at the
/// first call (why not the tokens of `lanes`: see `lanes/mod.rs`).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512bw+avx2+fma", "x86_64+avx2+fma"))]
pub fn pack_normals(vectors: &[Vec3A], out: &mut [PackedNormal]) {
    for (packed, vector) in out.iter_mut().zip(vectors) {
        // Coordinates read one by one: a whole `Vec3A` is a SIMD value, which stops the
        // compiler from vectorising the loop across normals.
        *packed = pack_components(vector.x, vector.y, vector.z);
    }
}

#[inline(always)]
fn pack_components(x: f32, y: f32, z: f32) -> PackedNormal {
    let inverse_l1 = 1.0 / (x.abs() + y.abs() + z.abs());
    // False for NaN, so vectors with a non-finite coordinate have no direction either. `&`
    // instead of `&&`, and choices between two computed values, keep the loop branch-free.
    let has_direction = (inverse_l1 < f32::INFINITY) & (inverse_l1 > 0.0);
    let scale = if has_direction { inverse_l1 } else { 0.0 };
    let (u, v) = (x * scale, y * scale);
    let lower = (z < 0.0) & has_direction;
    let folded_u = (1.0 - v.abs()).copysign(u);
    let folded_v = (1.0 - u.abs()).copysign(v);
    let (u, v) = if lower { (folded_u, folded_v) } else { (u, v) };
    [to_snorm16(u), to_snorm16(v)]
}

/// The unit vector `packed` stands for, as the shader decodes it.
pub fn unpack_normal(packed: PackedNormal) -> Vec3 {
    let [u, v] = packed.map(|c| (f32::from(c) / f32::from(i16::MAX)).max(-1.0));
    let z = 1.0 - u.abs() - v.abs();
    // Below the equator the fold moved each coordinate by -z towards the rim.
    let unfold = (-z).max(0.0);
    let xy = Vec2::new(u, v) - Vec2::new(unfold.copysign(u), unfold.copysign(v));
    Vec3::new(xy.x, xy.y, z).normalize()
}

/// `value` in [-1, 1] to the nearest step of 1/32767. Adding 1.5 * 2^23 leaves the rounded
/// integer in the low bits of the sum's mantissa, in two's complement: a float addition and a
/// bit cast, which vectorise, where a saturating `as` cast keeps the loop scalar.
#[inline(always)]
fn to_snorm16(value: f32) -> i16 {
    const ROUNDING_BIAS: f32 = 12_582_912.0;
    (value * f32::from(i16::MAX) + ROUNDING_BIAS).to_bits() as i16
}

#[cfg(test)]
mod tests {
    use super::*;

    /// In f64 and from atan2: the f32 `acos` of a dot product cannot resolve angles below 5e-4.
    fn angle(a: Vec3, b: Vec3) -> f64 {
        let (a, b) = (a.as_dvec3(), b.as_dvec3());
        a.cross(b).length().atan2(a.dot(b))
    }

    /// `vectors` packed in one call, so that the wide loop body runs, not only its remainder.
    fn pack_all(vectors: &[Vec3]) -> Vec<PackedNormal> {
        let vectors: Vec<Vec3A> = vectors.iter().map(|&v| v.into()).collect();
        let mut packed = vec![[1, 1]; vectors.len()];
        pack_normals(&vectors, &mut packed);
        packed
    }

    #[test]
    fn seeded_random_directions_come_back_within_1e_4_radians() {
        let mut rng = fastrand::Rng::with_seed(5);
        let directions: Vec<Vec3> = (0..100_000)
            .map(|_| Vec3::new(rng.f32(), rng.f32(), rng.f32()) * 2.0 - 1.0)
            .filter(|v| v.length() >= 1e-3)
            .collect();
        let worst = directions
            .iter()
            .zip(pack_all(&directions))
            .map(|(&v, packed)| angle(unpack_normal(packed), v))
            .fold(0.0, f64::max);
        assert!(worst < 1e-4, "worst angle {worst} rad");
    }

    #[test]
    fn axes_diagonals_and_scaled_vectors_survive_the_fold() {
        let mut directions = vec![Vec3::X, Vec3::Y, Vec3::Z, -Vec3::X, -Vec3::Y, -Vec3::Z];
        for x in [-1.0, 1.0] {
            for y in [-1.0, 1.0] {
                directions.extend([Vec3::new(x, y, 0.0), Vec3::new(x, 0.0, -1.0)]);
                directions.push(Vec3::new(x, y, -1.0));
            }
        }
        for scale in [1e-30, 1.0, 1e30] {
            let scaled: Vec<Vec3> = directions.iter().map(|&d| d * scale).collect();
            for (&direction, packed) in directions.iter().zip(pack_all(&scaled)) {
                let back = unpack_normal(packed);
                assert!(
                    angle(back, direction) < 1e-4,
                    "{direction} x {scale} -> {back}"
                );
            }
        }
    }

    #[test]
    fn vectors_without_a_direction_become_plus_z() {
        let without = [
            Vec3::ZERO,
            Vec3::new(f32::NAN, 0.0, 1.0),
            Vec3::new(f32::INFINITY, 1.0, -1.0),
        ];
        // Repeated past one register's width, so that the wide loop body sees them too.
        let vectors: Vec<Vec3> = without.iter().copied().cycle().take(99).collect();
        assert_eq!(pack_all(&vectors), vec![PACKED_Z; vectors.len()]);
        assert_eq!(unpack_normal(PACKED_Z), Vec3::Z);
    }
}
