//! Area-weighted vertex normals of a deformed mesh, recomputed every frame.
//!
//! A gather per vertex over its incident triangles (adjacency built once) parallelises without
//! atomics, unlike the usual scatter over triangles.

use glam::Vec3;
use rayon::prelude::*;

/// Which triangles touch each vertex (compressed rows), built once per mesh.
#[derive(Clone, Debug, Default)]
pub struct VertexNormals {
    offsets: Vec<u32>,
    incident: Vec<u32>,
    triangles: Vec<[u32; 3]>,
    /// Unnormalised face normals, reused between frames.
    face_normals: Vec<Vec3>,
}

impl VertexNormals {
    /// `triangles` must index below `vertex_count` (mesh readers validate this).
    pub fn new(triangles: &[[u32; 3]], vertex_count: usize) -> Self {
        let mut offsets = vec![0u32; vertex_count + 1];
        for t in triangles {
            for &v in t {
                offsets[v as usize + 1] += 1;
            }
        }
        for i in 0..vertex_count {
            offsets[i + 1] += offsets[i];
        }
        let mut fill = offsets.clone();
        let mut incident = vec![0u32; offsets[vertex_count] as usize];
        for (t, tri) in triangles.iter().enumerate() {
            for &v in tri {
                incident[fill[v as usize] as usize] = t as u32;
                fill[v as usize] += 1;
            }
        }
        Self {
            offsets,
            incident,
            triangles: triangles.to_vec(),
            face_normals: vec![Vec3::ZERO; triangles.len()],
        }
    }

    /// Unit normals of `positions`; a vertex on no (or only degenerate) triangles gets +Z.
    pub fn compute(&mut self, positions: &[Vec3], normals: &mut [Vec3]) {
        let triangles = &self.triangles;
        self.face_normals
            .par_iter_mut()
            .zip(triangles.par_iter())
            .for_each(|(n, &[a, b, c])| {
                let (a, b, c) = (
                    positions[a as usize],
                    positions[b as usize],
                    positions[c as usize],
                );
                *n = (b - a).cross(c - a);
            });
        let (offsets, incident, faces) = (&self.offsets, &self.incident, &self.face_normals);
        normals.par_iter_mut().enumerate().for_each(|(v, n)| {
            let range = offsets[v] as usize..offsets[v + 1] as usize;
            let sum: Vec3 = incident[range].iter().map(|&t| faces[t as usize]).sum();
            *n = sum.try_normalize().unwrap_or(Vec3::Z);
        });
    }
}

/// One-off normals, for callers that deform once (exports, headless renders).
pub fn vertex_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    let mut normals = vec![Vec3::ZERO; positions.len()];
    VertexNormals::new(triangles, positions.len()).compute(positions, &mut normals);
    normals
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_quad_normals_point_up() {
        let positions = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::Y,
            Vec3::splat(5.0),
        ];
        let mut normals = VertexNormals::new(&[[0, 1, 2], [0, 2, 3]], positions.len());
        let mut out = vec![Vec3::ZERO; positions.len()];
        normals.compute(&positions, &mut out);
        for n in &out[..4] {
            assert!((*n - Vec3::Z).length() < 1e-6);
        }
        assert_eq!(out[4], Vec3::Z);
    }
}
