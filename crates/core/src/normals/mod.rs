//! Area-weighted vertex normals of a deformed mesh, recomputed every frame.
//!
//! Vertex orders from files (subdivision ones especially) scatter each vertex's triangles across
//! memory, so a plain per-triangle scatter or per-vertex gather misses the cache on most accesses.
//! `new` therefore cuts the mesh once into compact patches grown breadth-first. Each frame, each
//! patch copies its positions into a small buffer, adds its face normals there and packs their
//! directions ([`PackedNormal`], the form they are drawn in), and one pass copies the results back
//! into vertex order. A patch owns its vertices, so threads never
//! share an accumulator; a triangle on a patch border is added by every patch owning a corner.
//! A mesh numbered by [`VertexOrder`](crate::vertex_order::VertexOrder) has these patches as runs
//! of consecutive vertices: each patch then writes its normals in place, with no copy back.
//!
//! While a few control points move, the normal sums are polynomial in their displacements
//! ([`drag`]): the same patches sum the coefficients once, and a frame only evaluates them per
//! vertex.

use crate::error::ContractError;
use crate::incidence::Incidence;
use crate::packed_normal::{PACKED_Z, PackedNormal, pack_normals};
use glam::{Vec3, Vec3A};
use rayon::prelude::*;
use std::sync::mpsc::{self, Receiver};

mod drag;
pub(crate) use drag::{DragNormals, MAX_MOVING};

/// Vertices owned by each patch: with its halo, a patch's buffers stay in L2, and the halo (which
/// costs extra copies and triangles) is under a tenth of the vertices on bunny-sub2.
pub(crate) const PATCH_SIZE: usize = 4096;

/// Triangles as indices into their patch's vertex list: `u16` where every patch has at most
/// 65,536 vertices with its halo, which halves the largest array read every frame (14 MB on
/// bunny-sub2); `u32` where a vertex of huge valence gives a patch a larger halo.
#[derive(Clone, Debug)]
enum PatchTriangles {
    Short(Vec<[u16; 3]>),
    Long(Vec<[u32; 3]>),
}

impl Default for PatchTriangles {
    fn default() -> Self {
        Self::Short(Vec::new())
    }
}

/// An index into a patch's vertex list.
trait LocalIndex: Copy + Send + Sync {
    fn index(self) -> usize;
}

impl LocalIndex for u16 {
    fn index(self) -> usize {
        usize::from(self)
    }
}

impl LocalIndex for u32 {
    fn index(self) -> usize {
        self as usize
    }
}

/// The patches of one mesh, built once and reused every frame.
#[derive(Clone, Debug, Default)]
pub struct VertexNormals {
    /// Per patch: the vertices it owns (ascending), then its halo (their neighbours owned elsewhere).
    patch_vertices: Vec<u32>,
    patch_vertex_starts: Vec<usize>,
    /// Per patch: every triangle touching a vertex it owns, as indices into its vertex list.
    patch_triangles: PatchTriangles,
    patch_triangle_starts: Vec<usize>,
    vertex_count: usize,
    /// Where each vertex's normal is in `patch_normals`; both empty where every patch owns the
    /// run of vertices it writes (then a vertex's slot is the vertex itself).
    slot_of_vertex: Vec<u32>,
    /// Normals in patch order, `PATCH_SIZE` per patch.
    patch_normals: Vec<PackedNormal>,
}

impl VertexNormals {
    /// `triangles` must index below `vertex_count` (mesh readers validate this).
    pub fn new(triangles: &[[u32; 3]], vertex_count: usize) -> Self {
        let incidence = &Incidence::new(triangles, vertex_count);
        // One thread grows the patches while another lists each finished patch's triangles and
        // halo (with a one-thread pool the growth simply finishes first). The growth owns the
        // sender, so the channel closes when it returns.
        let (runs, received) = mpsc::channel();
        let ((), patches) = rayon::join(
            move || {
                incidence.breadth_first_runs(triangles, PATCH_SIZE, |run| runs.send(run).is_ok());
            },
            move || Self::from_runs(&received, triangles, incidence, vertex_count),
        );
        patches
    }

    /// Unit normals of `positions`, packed, into `normals` (one per vertex); a vertex on no (or
    /// only degenerate) triangles gets +Z. Checks both lengths before writing anything.
    pub fn compute(
        &mut self,
        positions: &[Vec3],
        normals: &mut [PackedNormal],
    ) -> Result<(), ContractError> {
        ContractError::check_length(
            "positions (one per mesh vertex)",
            self.vertex_count,
            positions.len(),
        )?;
        ContractError::check_length(
            "normals (one per mesh vertex)",
            self.vertex_count,
            normals.len(),
        )?;
        let patches = (&self.patch_vertices[..], &self.patch_vertex_starts[..]);
        let starts = &self.patch_triangle_starts[..];
        let triangles = &self.patch_triangles;
        in_vertex_order(
            &self.slot_of_vertex,
            &mut self.patch_normals,
            normals,
            |out| match triangles {
                PatchTriangles::Short(triangles) => {
                    patch_normals(positions, patches, (triangles, starts), out);
                }
                PatchTriangles::Long(triangles) => {
                    patch_normals(positions, patches, (triangles, starts), out);
                }
            },
        );
        Ok(())
    }

    /// Normals in patch order: `PATCH_SIZE` slots per patch, or the vertices themselves where
    /// every patch owns the run it writes.
    fn slot_count(&self) -> usize {
        if self.slot_of_vertex.is_empty() {
            self.vertex_count
        } else {
            self.patch_normals.len()
        }
    }

    /// Patches from runs of owned vertices: each gets the triangles touching its vertices and the
    /// halo those reach, owned vertices first and each part ascending, so that both the copy of
    /// positions and the copy back read runs of memory.
    fn from_runs(
        runs: &Receiver<Vec<u32>>,
        triangles: &[[u32; 3]],
        incidence: &Incidence,
        vertex_count: usize,
    ) -> Self {
        let mut patches = Self {
            // One allocation each: room for a quarter more vertices and an eighth more triangles.
            patch_vertices: Vec::with_capacity(vertex_count + vertex_count / 4),
            patch_vertex_starts: vec![0],
            patch_triangles: PatchTriangles::default(),
            patch_triangle_starts: vec![0],
            vertex_count,
            slot_of_vertex: vec![0; vertex_count],
            patch_normals: Vec::new(),
        };
        // The last patch that listed each vertex (and the vertex's index there) or took each
        // triangle.
        let mut listed_in = vec![u32::MAX; vertex_count];
        let mut local = vec![0u32; vertex_count];
        let mut taken_by = vec![u32::MAX; triangles.len()];
        let (mut halo, mut taken) = (Vec::new(), Vec::new());
        let mut patch_triangles = Vec::with_capacity(triangles.len() + triangles.len() / 8);
        for (patch, mut owned) in runs.iter().enumerate() {
            let id = patch as u32;
            owned.sort_unstable();
            for (rank, &v) in owned.iter().enumerate() {
                listed_in[v as usize] = id;
                local[v as usize] = rank as u32;
                patches.slot_of_vertex[v as usize] = (patch * PATCH_SIZE + rank) as u32;
            }
            halo.clear();
            taken.clear();
            for &v in &owned {
                for &t in incidence.triangles_of(v) {
                    if std::mem::replace(&mut taken_by[t as usize], id) != id {
                        let triangle = triangles[t as usize];
                        for u in triangle {
                            if std::mem::replace(&mut listed_in[u as usize], id) != id {
                                halo.push(u);
                            }
                        }
                        taken.push(triangle);
                    }
                }
            }
            halo.sort_unstable();
            for (rank, &u) in halo.iter().enumerate() {
                local[u as usize] = (owned.len() + rank) as u32;
            }
            patches.patch_vertices.extend_from_slice(&owned);
            patches.patch_vertices.extend_from_slice(&halo);
            let locals = taken.iter().map(|t| t.map(|u| local[u as usize]));
            patch_triangles.extend(locals);
            patches
                .patch_vertex_starts
                .push(patches.patch_vertices.len());
            patches.patch_triangle_starts.push(patch_triangles.len());
        }
        let starts = &patches.patch_vertex_starts;
        let short = starts.windows(2).all(|s| s[1] - s[0] <= 1 << 16);
        patches.patch_triangles = if short {
            // Every local index is below its patch's vertex count.
            PatchTriangles::Short(
                patch_triangles
                    .iter()
                    .map(|t| t.map(|u| u as u16))
                    .collect(),
            )
        } else {
            PatchTriangles::Long(patch_triangles)
        };
        let in_place = (0..)
            .zip(&patches.slot_of_vertex)
            .all(|(v, &slot)| v == slot);
        if in_place {
            patches.slot_of_vertex = Vec::new();
        } else {
            patches.patch_normals = vec![PACKED_Z; vertex_count];
        }
        patches
    }
}

/// Runs `fill` on normals in patch order and leaves them in vertex order in `normals`: in place
/// where every patch owns the run it writes (no `slot_of_vertex`), else through `patch_normals`.
fn in_vertex_order(
    slot_of_vertex: &[u32],
    patch_normals: &mut [PackedNormal],
    normals: &mut [PackedNormal],
    fill: impl FnOnce(&mut [PackedNormal]),
) {
    if slot_of_vertex.is_empty() {
        fill(normals);
        return;
    }
    fill(patch_normals);
    let patch_normals = &*patch_normals;
    normals
        .par_iter_mut()
        .zip(slot_of_vertex.par_iter())
        .with_min_len(4096)
        .for_each(|(n, &slot)| *n = patch_normals[slot as usize]);
}

/// Each patch's normals into its chunk of `out` (`PATCH_SIZE` each), in parallel.
fn patch_normals<I: LocalIndex>(
    positions: &[Vec3],
    (vertices, vertex_starts): (&[u32], &[usize]),
    (triangles, triangle_starts): (&[[I; 3]], &[usize]),
    out: &mut [PackedNormal],
) {
    out.par_chunks_mut(PATCH_SIZE).enumerate().for_each_init(
        Scratch::default,
        |scratch, (patch, out)| {
            let ids = &vertices[vertex_starts[patch]..vertex_starts[patch + 1]];
            let triangles = &triangles[triangle_starts[patch]..triangle_starts[patch + 1]];
            scratch.normals(positions, ids, triangles, out);
        },
    );
}

/// One-off normals, for callers that deform once (exports, headless renders).
pub fn vertex_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<PackedNormal> {
    let mut normals = vec![PACKED_Z; positions.len()];
    VertexNormals::new(triangles, positions.len())
        .compute(positions, &mut normals)
        .expect("one normal per position, by construction");
    normals
}

/// Per-thread buffers of one patch, reused from patch to patch.
#[derive(Default)]
struct Scratch {
    positions: Vec<Vec3A>,
    sums: Vec<Vec3A>,
}

impl Scratch {
    fn normals<I: LocalIndex>(
        &mut self,
        positions: &[Vec3],
        ids: &[u32],
        triangles: &[[I; 3]],
        out: &mut [PackedNormal],
    ) {
        self.positions.clear();
        self.positions
            .extend(ids.iter().map(|&v| Vec3A::from(positions[v as usize])));
        self.sums.clear();
        self.sums.resize(ids.len(), Vec3A::ZERO);
        let p = &self.positions[..];
        // As long as `p`, so that one bounds check per corner covers both.
        let sums = &mut self.sums[..p.len()];
        for &[a, b, c] in triangles {
            let (a, b, c) = (a.index(), b.index(), c.index());
            let n = (p[b] - p[a]).cross(p[c] - p[a]);
            sums[a] += n;
            sums[b] += n;
            sums[c] += n;
        }
        pack_normals(sums, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::packed_normal::unpack_normal;

    /// Packing costs under 1e-4 radians (see `packed_normal`).
    pub(super) fn assert_normals_match(got: &[PackedNormal], expected: &[Vec3]) {
        assert_eq!(got.len(), expected.len());
        for (&got, want) in got.iter().zip(expected) {
            let got = unpack_normal(got);
            assert!((got - *want).abs().max_element() < 1e-4, "{got} != {want}");
        }
    }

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
        let mut out = vec![[1, 1]; positions.len()];
        normals.compute(&positions, &mut out).unwrap();
        assert_eq!(out, vec![PACKED_Z; positions.len()]);
    }

    /// The straightforward scatter over triangles that the patches must reproduce.
    pub(super) fn scatter_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
        let mut sums = vec![Vec3::ZERO; positions.len()];
        for &[a, b, c] in triangles {
            let [pa, pb, pc] = [a, b, c].map(|v| positions[v as usize]);
            let n = (pb - pa).cross(pc - pa);
            for v in [a, b, c] {
                sums[v as usize] += n;
            }
        }
        sums.iter()
            .map(|s| s.try_normalize().unwrap_or(Vec3::Z))
            .collect()
    }

    /// A bumpy grid spanning three patches, with shuffled vertex and triangle order, a degenerate
    /// triangle and vertices on no triangle (whose indices come third).
    pub(super) fn shuffled_grid(rng: &mut fastrand::Rng) -> (Vec<Vec3>, Vec<[u32; 3]>, Vec<u32>) {
        let (columns, rows, isolated) = (130, 70, 5);
        let vertex_count = columns * rows + isolated;
        let mut new_index: Vec<u32> = (0..vertex_count as u32).collect();
        rng.shuffle(&mut new_index);
        let mut positions = vec![Vec3::ZERO; vertex_count];
        for (i, &n) in new_index.iter().enumerate() {
            let (x, y) = ((i % columns) as f32, (i / columns) as f32);
            positions[n as usize] = Vec3::new(x, y, 0.2 * (x * 0.3).sin() + 0.1 * rng.f32());
        }
        let at = |x: usize, y: usize| new_index[y * columns + x];
        let mut triangles = vec![[at(0, 0), at(0, 0), at(1, 1)]];
        for y in 0..rows - 1 {
            for x in 0..columns - 1 {
                triangles.push([at(x, y), at(x + 1, y), at(x + 1, y + 1)]);
                triangles.push([at(x, y), at(x + 1, y + 1), at(x, y + 1)]);
            }
        }
        rng.shuffle(&mut triangles);
        let isolated = new_index[columns * rows..].to_vec();
        (positions, triangles, isolated)
    }

    /// The mesh renumbered as the editor does ([`VertexOrder`](crate::vertex_order::VertexOrder)).
    pub(super) fn renumbered(
        positions: &[Vec3],
        triangles: &[[u32; 3]],
    ) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let order = crate::vertex_order::VertexOrder::breadth_first(triangles, positions.len());
        let local = order.mesh(&crate::Mesh {
            positions: positions.iter().map(|p| p.as_dvec3()).collect(),
            triangles: triangles.to_vec(),
        });
        (order.apply(positions), local.triangles)
    }

    #[test]
    fn a_mesh_in_vertex_order_gets_its_normals_in_place_and_the_same() {
        let mut rng = fastrand::Rng::with_seed(12);
        let (positions, triangles, _) = shuffled_grid(&mut rng);
        let (local_positions, local_triangles) = renumbered(&positions, &triangles);
        let mut normals = VertexNormals::new(&local_triangles, positions.len());
        assert!(normals.slot_of_vertex.is_empty(), "each patch is a run");
        let mut out = vec![PACKED_Z; positions.len()];
        normals.compute(&local_positions, &mut out).unwrap();
        assert_normals_match(&out, &scatter_normals(&local_positions, &local_triangles));
    }

    #[test]
    fn a_vertex_of_huge_valence_gets_wide_local_indices_and_the_same_normals() {
        // A cone: its apex is on every triangle, so its patch's halo is the whole rim.
        let rim = 70_000;
        let mut positions = vec![Vec3::new(0.0, 0.0, 1.0)];
        positions.extend((0..rim).map(|i| {
            let angle = i as f32 / rim as f32 * std::f32::consts::TAU;
            Vec3::new(angle.cos(), angle.sin(), 0.1 * (7.0 * angle).sin())
        }));
        let triangles: Vec<[u32; 3]> = (0..rim).map(|i| [0, 1 + i, 1 + (i + 1) % rim]).collect();
        let mut normals = VertexNormals::new(&triangles, positions.len());
        assert!(matches!(normals.patch_triangles, PatchTriangles::Long(_)));
        let mut out = vec![PACKED_Z; positions.len()];
        normals.compute(&positions, &mut out).unwrap();
        assert_normals_match(&out, &scatter_normals(&positions, &triangles));
    }

    #[test]
    fn patches_match_a_plain_scatter_frame_after_frame() {
        let mut rng = fastrand::Rng::with_seed(11);
        let (rest, triangles, isolated) = shuffled_grid(&mut rng);
        let mut normals = VertexNormals::new(&triangles, rest.len());
        assert!(
            !normals.slot_of_vertex.is_empty(),
            "shuffled, patches are not runs"
        );
        assert!(matches!(normals.patch_triangles, PatchTriangles::Short(_)));
        let mut out = vec![PACKED_Z; rest.len()];
        for frame in 0..3 {
            let twist = frame as f32 * 0.01;
            let positions: Vec<Vec3> = rest
                .iter()
                .map(|p| Vec3::new(p.x, p.y + twist * p.x * p.z, p.z * (1.0 + twist)))
                .collect();
            normals.compute(&positions, &mut out).unwrap();
            assert_normals_match(&out, &scatter_normals(&positions, &triangles));
            for &v in &isolated {
                assert_eq!(out[v as usize], PACKED_Z);
            }
        }
        normals.compute(&rest, &mut out).unwrap();
        assert_eq!(vertex_normals(&rest, &triangles), out);
    }
}
