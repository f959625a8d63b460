//! The cotangent weights of a triangle mesh's edges, `w_ij = ½ (cot α + cot β)` over the two
//! angles opposite edge `ij`: the weights of the discrete Laplacian that make the energy of a
//! one-ring's deviation from a rotation independent of how the surface is triangulated.

use glam::DVec3;

/// A triangle's cotangent is clamped to this size: a sliver's angle near 0 or 180 degrees gives
/// an unbounded one (a weight that dwarfs its neighbours' and makes the system ill-conditioned).
const COT_LIMIT: f64 = 1e4;

/// Edge weights are raised to this fraction of the mean weight: obtuse triangles make
/// cotangent weights small or negative, and a negative one can make the system indefinite.
const WEIGHT_FLOOR: f64 = 1e-3;

/// Each vertex's neighbours with the weight of the edge to them, in compressed rows.
#[derive(Clone, Debug)]
pub(super) struct EdgeWeights {
    /// `offsets[i]..offsets[i + 1]` are vertex `i`'s entries of `neighbors`.
    offsets: Vec<usize>,
    neighbors: Vec<(u32, f64)>,
}

impl EdgeWeights {
    /// The weights of the edges of `triangles` on `positions`.
    pub(super) fn cotangent(positions: &[DVec3], triangles: &[[u32; 3]]) -> Self {
        let mut edges: Vec<(u32, u32, f64)> = Vec::with_capacity(6 * triangles.len());
        for &[a, b, c] in triangles {
            for (i, j, opposite) in [(a, b, c), (b, c, a), (c, a, b)] {
                let o = positions[opposite as usize];
                let (u, v) = (positions[i as usize] - o, positions[j as usize] - o);
                let sine = u.cross(v).length();
                let cot = (u.dot(v) / sine).clamp(-COT_LIMIT, COT_LIMIT);
                let cot = if cot.is_nan() { COT_LIMIT } else { cot };
                edges.push((i, j, 0.5 * cot));
                edges.push((j, i, 0.5 * cot));
            }
        }
        edges.sort_unstable_by_key(|&(i, j, _)| (i, j));
        let mut merged: Vec<(u32, u32, f64)> = Vec::with_capacity(edges.len());
        for (i, j, w) in edges {
            match merged.last_mut() {
                Some(last) if (last.0, last.1) == (i, j) => last.2 += w,
                _ if i != j => merged.push((i, j, w)),
                _ => {}
            }
        }
        let mean = merged.iter().map(|e| e.2.abs()).sum::<f64>() / merged.len().max(1) as f64;
        let floor = WEIGHT_FLOOR * mean;
        let mut offsets = vec![0; positions.len() + 1];
        for &(i, _, _) in &merged {
            offsets[i as usize + 1] += 1;
        }
        for k in 0..positions.len() {
            offsets[k + 1] += offsets[k];
        }
        let neighbors = merged
            .into_iter()
            .map(|(_, j, w)| (j, w.max(floor)))
            .collect();
        Self { offsets, neighbors }
    }

    /// Vertex `i`'s neighbours and the weights of the edges to them.
    pub(super) fn of(&self, i: usize) -> &[(u32, f64)] {
        &self.neighbors[self.offsets[i]..self.offsets[i + 1]]
    }
}
