//! Bounding volume hierarchy over a mesh's triangles, so that picking a point on a
//! million-triangle surface under the cursor is instant.
//!
//! Built from the Morton codes of the triangle centroids: one sort and one linear pass, so a
//! million triangles build in about a tenth of a second, a small part of opening a file. Each
//! node holds the triangles of one octree cell, which is good enough for the one ray per click
//! the editor casts.
//!
//! Nodes live in one flat array in depth-first order (left child right after its parent, so
//! every subtree is a contiguous range), so [`Bvh::refit`] can follow a deforming mesh by
//! backward sweeps instead of a rebuild.

use glam::DVec3;
use rayon::prelude::*;

use crate::morton::{MORTON_BITS_PER_AXIS, morton_code};
use crate::ray::{Hit, Ray, intersect_triangle};

/// Most triangles in a leaf: small leaves keep the number of triangle tests per ray low.
const MAX_LEAF_TRIANGLES: usize = 4;

/// A hierarchy of axis-aligned boxes over triangles. It stores no geometry: every query takes
/// the positions (rest or deformed) and the same triangle list it was built on.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// Triangle indices, grouped so that each leaf owns a contiguous range.
    order: Vec<u32>,
}

#[derive(Clone, Copy, Debug)]
struct Node {
    min: DVec3,
    max: DVec3,
    /// Leaf: start of its range in `order`. Inner node: index of the right child.
    first: u32,
    /// Number of triangles of a leaf, 0 for an inner node.
    count: u32,
}

impl Node {
    fn is_leaf(&self) -> bool {
        self.count > 0
    }
}

/// The corners of triangle `triangle`, or `None` when it names a vertex that does not exist
/// (such a triangle is treated as absent rather than panicking).
fn corners(positions: &[DVec3], triangle: [u32; 3]) -> Option<[DVec3; 3]> {
    let corner = |i: u32| positions.get(i as usize).copied();
    Some([
        corner(triangle[0])?,
        corner(triangle[1])?,
        corner(triangle[2])?,
    ])
}

fn triangle_bounds(positions: &[DVec3], triangle: [u32; 3]) -> (DVec3, DVec3) {
    match corners(positions, triangle) {
        Some([a, b, c]) => (a.min(b).min(c), a.max(b).max(c)),
        None => (DVec3::INFINITY, DVec3::NEG_INFINITY),
    }
}

/// Subtrees with fewer triangles than this are built or refitted on one thread.
const PARALLEL_MIN_TRIANGLES: usize = 32 * 1024;

fn union(nodes: (&Node, &Node)) -> (DVec3, DVec3) {
    (nodes.0.min.min(nodes.1.min), nodes.0.max.max(nodes.1.max))
}

/// A node whose box [`Bvh::refit`] fills in once the whole tree is linked.
fn unbounded_node(first: usize, count: usize) -> Node {
    Node {
        min: DVec3::INFINITY,
        max: DVec3::NEG_INFINITY,
        first: first as u32,
        count: count as u32,
    }
}

/// Appends the subtree over the sorted `codes` to `nodes`, depth first, with child indices
/// relative to the start of `nodes`; `offset` is where `codes` start in the triangle order.
/// Returns the index of the subtree's root.
fn build_sequential(codes: &[u32], offset: usize, nodes: &mut Vec<Node>) -> usize {
    let index = nodes.len();
    match split_position(codes) {
        None => nodes.push(unbounded_node(offset, codes.len())),
        Some(half) => {
            nodes.push(unbounded_node(0, 0));
            let (left, right) = codes.split_at(half);
            build_sequential(left, offset, nodes);
            let right_index = build_sequential(right, offset + half, nodes);
            nodes[index].first = right_index as u32;
        }
    }
    index
}

/// A part of the tree in depth-first order: the inner nodes over large ranges, laid out by one
/// thread, and the subtrees below them, which are built in parallel and then concatenated once.
enum Piece<'a> {
    /// An inner node whose right child is the first node of piece `right`.
    Inner {
        right: usize,
    },
    Subtree {
        codes: &'a [u32],
        offset: usize,
    },
}

/// Appends the pieces of the tree over `codes` to `pieces`, depth first.
fn plan<'a>(codes: &'a [u32], offset: usize, pieces: &mut Vec<Piece<'a>>) {
    let half = split_position(codes).filter(|_| codes.len() >= PARALLEL_MIN_TRIANGLES);
    let Some(half) = half else {
        pieces.push(Piece::Subtree { codes, offset });
        return;
    };
    let index = pieces.len();
    pieces.push(Piece::Inner { right: 0 });
    let (left, right) = codes.split_at(half);
    plan(left, offset, pieces);
    let right_piece = pieces.len();
    plan(right, offset + half, pieces);
    pieces[index] = Piece::Inner { right: right_piece };
}

/// The whole tree over the sorted `codes`, its large subtrees built in parallel.
fn build_nodes(codes: &[u32]) -> Vec<Node> {
    let mut pieces = Vec::new();
    plan(codes, 0, &mut pieces);
    let built: Vec<Vec<Node>> = pieces
        .par_iter()
        .map(|piece| match *piece {
            Piece::Inner { .. } => vec![unbounded_node(0, 0)],
            Piece::Subtree { codes, offset } => {
                let mut nodes = Vec::with_capacity(codes.len());
                build_sequential(codes, offset, &mut nodes);
                nodes
            }
        })
        .collect();
    let starts: Vec<usize> = built
        .iter()
        .scan(0, |start, nodes| {
            let this = *start;
            *start += nodes.len();
            Some(this)
        })
        .collect();
    let mut nodes = Vec::with_capacity(built.iter().map(Vec::len).sum());
    for ((piece, piece_nodes), &start) in pieces.iter().zip(built).zip(&starts) {
        nodes.extend(piece_nodes.into_iter().map(|mut node| {
            match *piece {
                Piece::Inner { right } => node.first = starts[right] as u32,
                Piece::Subtree { .. } if !node.is_leaf() => node.first += start as u32,
                Piece::Subtree { .. } => {}
            }
            node
        }));
    }
    nodes
}

/// Where the sorted Morton `codes` split into two children, or `None` for a leaf: at the
/// highest bit in which they differ, so each child is one cell of an octree level (Karras,
/// "Maximizing Parallelism in the Construction of BVHs", 2012). Codes that are all equal
/// (triangles in one grid cell) split in the middle, which keeps leaves small.
fn split_position(codes: &[u32]) -> Option<usize> {
    let (&first, &last) = (codes.first()?, codes.last()?);
    if codes.len() <= MAX_LEAF_TRIANGLES {
        return None;
    }
    if first == last {
        return Some(codes.len() / 2);
    }
    let bit = 31 - (first ^ last).leading_zeros();
    Some(codes.partition_point(|code| code >> bit & 1 == 0))
}

impl Bvh {
    /// Builds the hierarchy over `triangles`, whose indices point into `positions`.
    ///
    /// The triangles are sorted along a Morton curve of their centroids and the tree is read
    /// off the sorted codes; the boxes come last, from one refit. Sorting 8-byte keys moves far
    /// less memory than median splits over 56-byte boxes, which took three times as long.
    pub fn build(positions: &[DVec3], triangles: &[[u32; 3]]) -> Self {
        // The grid spans the vertices' box, which holds every centroid and is cheaper to find.
        let (min, max) = positions
            .par_iter()
            .fold(
                || (DVec3::INFINITY, DVec3::NEG_INFINITY),
                |(lo, hi), &p| (lo.min(p), hi.max(p)),
            )
            .reduce(
                || (DVec3::INFINITY, DVec3::NEG_INFINITY),
                |a, b| (a.0.min(b.0), a.1.max(b.1)),
            );
        let cells = f64::from(1u32 << MORTON_BITS_PER_AXIS);
        let extent = max - min;
        let cells_per_unit = DVec3::select(extent.cmpgt(DVec3::ZERO), cells / extent, DVec3::ZERO);
        let mut keys: Vec<u64> = triangles
            .par_iter()
            .enumerate()
            .map(|(index, &t)| {
                let (lo, hi) = triangle_bounds(positions, t);
                let code = morton_code((lo + hi) * 0.5, min, cells_per_unit);
                u64::from(code) << 32 | index as u64
            })
            .collect();
        keys.par_sort_unstable();
        let codes: Vec<u32> = keys.iter().map(|&key| (key >> 32) as u32).collect();
        let mut bvh = Self {
            nodes: if keys.is_empty() {
                Vec::new()
            } else {
                build_nodes(&codes)
            },
            order: keys.iter().map(|&key| key as u32).collect(),
        };
        bvh.refit(positions, triangles);
        bvh
    }

    /// Recomputes every box for moved `positions`, keeping the tree. A subtree occupies a
    /// contiguous range of the array with children after their parent, so large subtrees are
    /// refitted in parallel and small ones by one backward sweep.
    pub fn refit(&mut self, positions: &[DVec3], triangles: &[[u32; 3]]) {
        let order = &self.order;
        refit_subtree(&mut self.nodes, 0, &|leaf: &Node| {
            order[leaf.first as usize..(leaf.first + leaf.count) as usize]
                .iter()
                .map(|&t| triangle_bounds(positions, triangles[t as usize]))
                .fold(
                    (DVec3::INFINITY, DVec3::NEG_INFINITY),
                    |(a, b), (lo, hi)| (a.min(lo), b.max(hi)),
                )
        });
    }

    fn leaf_triangles(&self, leaf: &Node) -> &[u32] {
        &self.order[leaf.first as usize..(leaf.first + leaf.count) as usize]
    }

    /// The nearest hit of `ray` with the mesh, if any.
    #[cfg(test)]
    pub fn first_hit(&self, positions: &[DVec3], triangles: &[[u32; 3]], ray: &Ray) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        self.traverse(ray, |triangle, max_t| {
            let Some(hit) = hit_triangle(positions, triangles, ray, triangle) else {
                return;
            };
            if best.is_none_or(|b| (hit.t, hit.triangle) < (b.t, b.triangle)) {
                best = Some(hit);
                *max_t = hit.t;
            }
        });
        best
    }

    /// Every hit of `ray` with the mesh, nearest first. A ray through an edge or a vertex hits
    /// each triangle there, so equal distances may repeat.
    pub fn hits(&self, positions: &[DVec3], triangles: &[[u32; 3]], ray: &Ray) -> Vec<Hit> {
        let mut hits = Vec::new();
        self.traverse(ray, |triangle, _| {
            hits.extend(hit_triangle(positions, triangles, ray, triangle));
        });
        hits.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.triangle.cmp(&b.triangle)));
        hits
    }

    /// Visits, near to far, the triangles of every leaf whose box the ray enters before `max_t`.
    /// `visit` may lower `max_t`, so a nearest-hit search prunes the boxes beyond its best hit.
    fn traverse(&self, ray: &Ray, mut visit: impl FnMut(u32, &mut f64)) {
        if self.nodes.is_empty() {
            return;
        }
        let inverse_direction = ray.direction.recip();
        let mut max_t = f64::INFINITY;
        let mut stack = vec![0usize];
        while let Some(index) = stack.pop() {
            let node = &self.nodes[index];
            match slab_entry(node, ray, inverse_direction) {
                Some(entry_t) if entry_t <= max_t => {}
                _ => continue,
            }
            if node.is_leaf() {
                for &triangle in self.leaf_triangles(node) {
                    visit(triangle, &mut max_t);
                }
                continue;
            }
            let (left, right) = (index + 1, node.first as usize);
            let left_t = slab_entry(&self.nodes[left], ray, inverse_direction);
            let right_t = slab_entry(&self.nodes[right], ray, inverse_direction);
            // Push the farther child first so the nearer one is searched first.
            let (near, far) = match (left_t, right_t) {
                (Some(l), Some(r)) if r < l => (right, left),
                _ => (left, right),
            };
            stack.push(far);
            stack.push(near);
        }
    }
}

/// Refits the subtree stored in `nodes`, whose root has index `base` in the whole array.
fn refit_subtree(
    nodes: &mut [Node],
    base: usize,
    leaf_bounds: &(impl Fn(&Node) -> (DVec3, DVec3) + Sync),
) {
    let Some(&root) = nodes.first() else {
        return;
    };
    if root.is_leaf() || nodes.len() < PARALLEL_MIN_TRIANGLES / 2 {
        for index in (0..nodes.len()).rev() {
            let node = nodes[index];
            let (min, max) = if node.is_leaf() {
                leaf_bounds(&node)
            } else {
                union((&nodes[index + 1], &nodes[node.first as usize - base]))
            };
            nodes[index].min = min;
            nodes[index].max = max;
        }
        return;
    }
    let right_offset = root.first as usize - base;
    let (head, children) = nodes.split_at_mut(1);
    let (left, right) = children.split_at_mut(right_offset - 1);
    rayon::join(
        || refit_subtree(left, base + 1, leaf_bounds),
        || refit_subtree(right, base + right_offset, leaf_bounds),
    );
    let (min, max) = union((&left[0], &right[0]));
    head[0].min = min;
    head[0].max = max;
}

fn hit_triangle(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    ray: &Ray,
    triangle: u32,
) -> Option<Hit> {
    let corners = corners(positions, *triangles.get(triangle as usize)?)?;
    let (t, barycentric) = intersect_triangle(ray, corners)?;
    Some(Hit {
        t,
        triangle,
        barycentric,
    })
}

/// Ray parameter where the ray enters the node's box (0 if it starts inside), or `None` when it
/// misses. The exit distance is widened by a few ulps (Ize, "Robust BVH Ray Traversal", 2013) so
/// that rounding never drops a triangle lying in a box face, as flat boxes of axis-aligned
/// triangles do.
fn slab_entry(node: &Node, ray: &Ray, inverse_direction: DVec3) -> Option<f64> {
    let t0 = (node.min - ray.origin) * inverse_direction;
    let t1 = (node.max - ray.origin) * inverse_direction;
    // `f64::min`/`max` ignore a NaN (0 * inf for an origin on a slab plane), keeping the other.
    let (mut entry, mut exit) = (0.0f64, f64::INFINITY);
    for axis in 0..3 {
        entry = entry.max(t0[axis].min(t1[axis]));
        exit = exit.min(t0[axis].max(t1[axis]));
    }
    (entry <= exit * (1.0 + 4.0 * f64::EPSILON)).then_some(entry)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// SplitMix64: a seeded, dependency-free source of test geometry.
    struct Rng(u64);

    impl Rng {
        fn unit(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            (z ^ (z >> 31)) as f64 / u64::MAX as f64
        }

        fn point(&mut self, scale: f64) -> DVec3 {
            DVec3::new(self.unit(), self.unit(), self.unit()) * 2.0 * scale - scale
        }
    }

    /// A soup of random small triangles in the cube [-1, 1]^3 plus a few axis-aligned ones,
    /// whose boxes are flat.
    fn soup(rng: &mut Rng, count: usize) -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let mut positions = Vec::new();
        let mut triangles = Vec::new();
        for i in 0..count {
            let center = rng.point(1.0);
            let corners = if i % 10 == 0 {
                [center, center + DVec3::X * 0.2, center + DVec3::Y * 0.2]
            } else {
                [
                    center + rng.point(0.15),
                    center + rng.point(0.15),
                    center + rng.point(0.15),
                ]
            };
            let base = positions.len() as u32;
            positions.extend(corners);
            triangles.push([base, base + 1, base + 2]);
        }
        (positions, triangles)
    }

    fn random_ray(rng: &mut Rng) -> Ray {
        let origin = rng.point(3.0);
        let target = rng.point(0.8);
        Ray::new(origin, target - origin)
    }

    fn brute_force(positions: &[DVec3], triangles: &[[u32; 3]], ray: &Ray) -> Vec<Hit> {
        let mut hits: Vec<Hit> = (0..triangles.len() as u32)
            .filter_map(|t| hit_triangle(positions, triangles, ray, t))
            .collect();
        hits.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.triangle.cmp(&b.triangle)));
        hits
    }

    fn assert_matches_brute_force(
        bvh: &Bvh,
        positions: &[DVec3],
        triangles: &[[u32; 3]],
        rng: &mut Rng,
        rays: usize,
    ) {
        let mut rays_that_hit = 0;
        for _ in 0..rays {
            let ray = random_ray(rng);
            let expected = brute_force(positions, triangles, &ray);
            assert_eq!(bvh.hits(positions, triangles, &ray), expected);
            assert_eq!(
                bvh.first_hit(positions, triangles, &ray),
                expected.first().copied()
            );
            rays_that_hit += usize::from(!expected.is_empty());
        }
        assert!(
            rays_that_hit > rays / 4,
            "the rays must mostly hit for the test to mean something"
        );
    }

    #[test]
    fn matches_brute_force_on_seeded_random_rays() {
        let mut rng = Rng(7);
        let (positions, triangles) = soup(&mut rng, 3000);
        let bvh = Bvh::build(&positions, &triangles);
        assert_matches_brute_force(&bvh, &positions, &triangles, &mut rng, 400);
    }

    #[test]
    fn refit_follows_moved_positions() {
        let mut rng = Rng(11);
        let (positions, triangles) = soup(&mut rng, 2000);
        let mut bvh = Bvh::build(&positions, &triangles);
        let twisted: Vec<DVec3> = positions
            .iter()
            .map(|p| DVec3::new(p.x + 0.5 * p.y * p.z, p.y * 1.5, p.z - 0.3 * p.x))
            .collect();
        bvh.refit(&twisted, &triangles);
        assert_matches_brute_force(&bvh, &twisted, &triangles, &mut rng, 400);
    }

    #[test]
    fn parallel_build_and_refit_of_large_meshes_match_brute_force() {
        let mut rng = Rng(13);
        let (positions, triangles) = soup(&mut rng, 2 * PARALLEL_MIN_TRIANGLES);
        let mut bvh = Bvh::build(&positions, &triangles);
        assert_matches_brute_force(&bvh, &positions, &triangles, &mut rng, 40);
        let moved: Vec<DVec3> = positions
            .iter()
            .map(|p| *p * DVec3::new(1.2, 0.8, 1.0))
            .collect();
        bvh.refit(&moved, &triangles);
        assert_matches_brute_force(&bvh, &moved, &triangles, &mut rng, 40);
    }

    #[test]
    fn hits_through_a_closed_box_come_in_pairs() {
        // A unit cube: a ray through its middle enters and leaves it.
        let positions: Vec<DVec3> = (0..8)
            .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
            .collect();
        let faces = [
            [0, 1, 3, 2],
            [4, 6, 7, 5],
            [0, 4, 5, 1],
            [2, 3, 7, 6],
            [0, 2, 6, 4],
            [1, 5, 7, 3],
        ];
        let triangles: Vec<[u32; 3]> = faces
            .iter()
            .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
            .collect();
        let bvh = Bvh::build(&positions, &triangles);
        let ray = Ray::new(DVec3::new(0.3, 0.4, -2.0), DVec3::Z);
        let hits = bvh.hits(&positions, &triangles, &ray);
        let ts: Vec<f64> = hits.iter().map(|h| h.t).collect();
        assert_eq!(ts, vec![2.0, 3.0]);
        let first = bvh.first_hit(&positions, &triangles, &ray).unwrap();
        assert_eq!(ray.at(first.t), DVec3::new(0.3, 0.4, 0.0));
    }

    #[test]
    fn triangles_in_one_grid_cell_still_split_into_small_leaves() {
        // 500 copies of one triangle share one Morton code; every copy is still found.
        let positions = [DVec3::ZERO, DVec3::X, DVec3::Y];
        let triangles = vec![[0, 1, 2]; 500];
        let bvh = Bvh::build(&positions, &triangles);
        assert!(
            bvh.nodes
                .iter()
                .all(|n| n.count as usize <= MAX_LEAF_TRIANGLES)
        );
        let ray = Ray::new(DVec3::new(0.25, 0.25, 1.0), DVec3::NEG_Z);
        let hits = bvh.hits(&positions, &triangles, &ray);
        let mut found: Vec<u32> = hits.iter().map(|h| h.triangle).collect();
        found.sort_unstable();
        assert_eq!(found, (0..500).collect::<Vec<u32>>());
    }

    #[test]
    fn empty_and_invalid_meshes_are_never_hit() {
        let ray = Ray::new(DVec3::NEG_Z, DVec3::Z);
        let empty = Bvh::build(&[], &[]);
        assert_eq!(empty.first_hit(&[], &[], &ray), None);
        let positions = [DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, -1.0, 0.0)];
        let dangling = [[0, 1, 7]];
        let bvh = Bvh::build(&positions, &dangling);
        assert!(bvh.hits(&positions, &dangling, &ray).is_empty());
    }
}
