//! Morton codes: a point's cell on a grid, its bits interleaved so that sorting by code walks
//! the grid along a space-filling curve. The picking hierarchy builds from the codes of the
//! triangles' centroids; the smooth weights solve each chunk's vertices in their code order, so
//! that each solve starts next to the one before.

use glam::DVec3;

/// Bits per axis of a Morton code: 30 bits with the triangle index fit one `u64` sort key, and
/// a 1024^3 grid separates the triangles of a million-triangle mesh well enough for picking.
pub(crate) const MORTON_BITS_PER_AXIS: u32 = 10;

/// Spreads the low 10 bits of `value` to every third bit, so that three of them interleave.
fn spread_bits(value: u32) -> u32 {
    let mut v = value & 0x3ff;
    v = (v | (v << 16)) & 0x0300_00ff;
    v = (v | (v << 8)) & 0x0300_f00f;
    v = (v | (v << 4)) & 0x030c_30c3;
    (v | (v << 2)) & 0x0924_9249
}

/// The Morton code of `point` on a grid over the box from `min` with `cells_per_unit` cells
/// per unit along each axis. A non-finite point (a triangle with a dangling index) still gets a
/// cell: `min` drops a NaN and `as` saturates.
pub(crate) fn morton_code(point: DVec3, min: DVec3, cells_per_unit: DVec3) -> u32 {
    let last_cell = f64::from((1u32 << MORTON_BITS_PER_AXIS) - 1);
    let cell = ((point - min) * cells_per_unit).min(DVec3::splat(last_cell));
    (spread_bits(cell.x as u32) << 2)
        | (spread_bits(cell.y as u32) << 1)
        | spread_bits(cell.z as u32)
}
