//! A numbering of a mesh's vertices in which the corners of a triangle are close in memory.
//!
//! Files list vertices in the order their tools made them: a subdivision mesh such as bunny-sub2
//! lists each level's new vertices after the old ones, so the corners of one triangle lie far
//! apart. Every per-frame pass over the mesh (eq. 2 by blocks of consecutive vertices, normals by
//! patches, the upload) then misses the cache, and a block of vertices spans many cells.
//! Renumbering the vertices breadth-first over the triangles keeps neighbours together; the
//! editor works in this order and goes back to the file's for everything it writes.

use crate::incidence::Incidence;
use crate::mesh::Mesh;
use crate::normals::PATCH_SIZE;

/// A renumbering of a mesh's vertices, with the way back to the file's numbering.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexOrder {
    /// Per vertex in this order, its index in the file.
    file_index: Vec<u32>,
}

impl VertexOrder {
    /// Compact runs of vertices, each grown breadth-first over the triangles from the frontier of
    /// the run before, one after the other. The runs are the patches of
    /// `VertexNormals`: on a mesh renumbered this way each patch
    /// is a run of consecutive vertices, whose normals it writes in place. `triangles` must index
    /// below `vertex_count` (mesh readers validate this).
    pub fn breadth_first(triangles: &[[u32; 3]], vertex_count: usize) -> Self {
        let incidence = Incidence::new(triangles, vertex_count);
        let mut file_index = Vec::with_capacity(vertex_count);
        incidence.breadth_first_runs(triangles, PATCH_SIZE, |run| {
            file_index.extend(run);
            true
        });
        Self { file_index }
    }

    pub fn vertex_count(&self) -> usize {
        self.file_index.len()
    }

    /// `values`, one per vertex in file order, in this order.
    pub fn apply<T: Copy>(&self, values: &[T]) -> Vec<T> {
        assert_eq!(values.len(), self.vertex_count(), "one value per vertex");
        self.file_index
            .iter()
            .map(|&f| values[f as usize])
            .collect()
    }

    /// `values`, one per vertex in this order, back in file order.
    pub fn restore<T: Copy + Default>(&self, values: &[T]) -> Vec<T> {
        self.restore_rows(values, 1)
    }

    /// `rows`, `row_len` values per vertex in this order (row-major), back in file order.
    pub fn restore_rows<T: Copy + Default>(&self, rows: &[T], row_len: usize) -> Vec<T> {
        assert_eq!(
            rows.len(),
            self.vertex_count() * row_len,
            "one row per vertex"
        );
        let mut restored = vec![T::default(); rows.len()];
        if row_len > 0 {
            for (&f, row) in self.file_index.iter().zip(rows.chunks_exact(row_len)) {
                restored[f as usize * row_len..][..row_len].copy_from_slice(row);
            }
        }
        restored
    }

    /// `mesh` renumbered: its positions in this order, and its triangles (in their own order)
    /// on the new vertex indices.
    pub fn mesh(&self, mesh: &Mesh) -> Mesh {
        let numbers: Vec<u32> = (0..self.vertex_count() as u32).collect();
        let new_index = self.restore(&numbers);
        Mesh {
            positions: self.apply(&mesh.positions),
            triangles: mesh
                .triangles
                .iter()
                .map(|t| t.map(|v| new_index[v as usize]))
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// A grid of `columns` × `rows` vertices listed in shuffled order, and 3 vertices on no
    /// triangle.
    fn shuffled_grid(columns: usize, rows: usize, rng: &mut fastrand::Rng) -> Mesh {
        let vertex_count = columns * rows + 3;
        let mut file_index: Vec<u32> = (0..vertex_count as u32).collect();
        rng.shuffle(&mut file_index);
        let mut positions = vec![DVec3::ZERO; vertex_count];
        for (i, &f) in file_index.iter().enumerate() {
            positions[f as usize] = DVec3::new((i % columns) as f64, (i / columns) as f64, 0.0);
        }
        let at = |x: usize, y: usize| file_index[y * columns + x];
        let mut triangles = Vec::new();
        for y in 0..rows - 1 {
            for x in 0..columns - 1 {
                triangles.push([at(x, y), at(x + 1, y), at(x + 1, y + 1)]);
                triangles.push([at(x, y), at(x + 1, y + 1), at(x, y + 1)]);
            }
        }
        Mesh {
            positions,
            triangles,
        }
    }

    /// Mean distance in memory between the corners of each triangle edge.
    fn mean_edge_span(mesh: &Mesh) -> f64 {
        let spans = mesh
            .triangles
            .iter()
            .flat_map(|&[a, b, c]| [(a, b), (b, c), (c, a)])
            .map(|(a, b)| a.abs_diff(b) as f64);
        spans.sum::<f64>() / (3 * mesh.triangles.len()) as f64
    }

    #[test]
    fn breadth_first_renumbers_every_vertex_once_and_keeps_the_geometry() {
        let mut rng = fastrand::Rng::with_seed(7);
        let mesh = shuffled_grid(90, 60, &mut rng);
        let order = VertexOrder::breadth_first(&mesh.triangles, mesh.vertex_count());
        let mut seen = order.file_index.clone();
        seen.sort_unstable();
        assert!(seen.iter().copied().eq(0..mesh.vertex_count() as u32));

        let renumbered = order.mesh(&mesh);
        assert_eq!(renumbered.triangles.len(), mesh.triangles.len());
        for (new, old) in renumbered.triangles.iter().zip(&mesh.triangles) {
            let corners = |m: &Mesh, t: &[u32; 3]| t.map(|v| m.positions[v as usize]);
            assert_eq!(corners(&renumbered, new), corners(&mesh, old));
        }
        assert_eq!(order.restore(&renumbered.positions), mesh.positions);
        let values: Vec<u32> = (0..mesh.vertex_count() as u32).map(|v| v * 7).collect();
        assert_eq!(order.restore(&order.apply(&values)), values);
        // Rows of two values per vertex go back as whole rows.
        let rows: Vec<u32> = values.iter().flat_map(|&v| [v, v + 1]).collect();
        let ordered: Vec<u32> = order
            .apply(&values)
            .iter()
            .flat_map(|&v| [v, v + 1])
            .collect();
        assert_eq!(order.restore_rows(&ordered, 2), rows);
    }

    #[test]
    fn neighbours_end_up_close_in_memory() {
        let mut rng = fastrand::Rng::with_seed(8);
        let mesh = shuffled_grid(200, 150, &mut rng);
        let order = VertexOrder::breadth_first(&mesh.triangles, mesh.vertex_count());
        let (before, after) = (mean_edge_span(&mesh), mean_edge_span(&order.mesh(&mesh)));
        // On this grid of 30,003 vertices: about 10,000 shuffled, about 140 in runs.
        assert!(after * 20.0 < before, "{before} -> {after}");
    }
}
