//! Bounding volume hierarchy over a mesh's triangles, so that picking a point on a
//! million-triangle surface under the cursor is instant.
//!
//! Built by median splits along the longest axis of the triangle centroids: linear work per
//! level, so a million triangles build in a fraction of a second (the two halves of large
//! subtrees on two threads), and a balanced tree for the one ray per click the editor casts.
//! Nodes live in one flat array in depth-first order (left child right after its parent, so
//! every subtree is a contiguous range), so [`Bvh::refit`] can follow a deforming mesh by
//! backward sweeps instead of a rebuild.

use glam::DVec3;
use rayon::prelude::*;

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

/// A triangle while building: its box, stored next to its index so that the splits move
/// contiguous memory instead of chasing indices.
#[derive(Clone, Copy, Debug)]
struct Item {
    min: DVec3,
    max: DVec3,
    triangle: u32,
}

impl Item {
    /// Twice the centroid's coordinate on `axis` (the factor does not change the order).
    fn centroid2(&self, axis: usize) -> f64 {
        self.min[axis] + self.max[axis]
    }
}

/// Subtrees with fewer triangles than this are built or refitted on one thread.
const PARALLEL_MIN_TRIANGLES: usize = 32 * 1024;

fn union(nodes: (&Node, &Node)) -> (DVec3, DVec3) {
    (nodes.0.min.min(nodes.1.min), nodes.0.max.max(nodes.1.max))
}

/// Appends the subtree over `items` to `nodes`, depth first, with child indices relative to
/// the start of `nodes`; `offset` is where `items` start in the final triangle order. Returns
/// the index of the subtree's root.
fn build_sequential(items: &mut [Item], offset: usize, nodes: &mut Vec<Node>) -> usize {
    let index = nodes.len();
    match split(items, offset) {
        Err(leaf) => nodes.push(leaf),
        Ok((node, half)) => {
            nodes.push(node);
            let (left, right) = items.split_at_mut(half);
            build_sequential(left, offset, nodes);
            let right_index = build_sequential(right, offset + half, nodes);
            nodes[index].first = right_index as u32;
        }
    }
    index
}

/// The subtree over `items` as its own node array (relative indices), the two halves of large
/// subtrees built in parallel.
fn build_parallel(items: &mut [Item], offset: usize) -> Vec<Node> {
    if items.len() < PARALLEL_MIN_TRIANGLES {
        let mut nodes = Vec::with_capacity(items.len());
        build_sequential(items, offset, &mut nodes);
        return nodes;
    }
    match split(items, offset) {
        Err(leaf) => vec![leaf],
        Ok((mut node, half)) => {
            let (left, right) = items.split_at_mut(half);
            let (left, right) = rayon::join(
                || build_parallel(left, offset),
                || build_parallel(right, offset + half),
            );
            node.first = (1 + left.len()) as u32;
            let mut nodes = Vec::with_capacity(1 + left.len() + right.len());
            nodes.push(node);
            let shift = |by: usize| {
                move |mut n: Node| {
                    if !n.is_leaf() {
                        n.first += by as u32;
                    }
                    n
                }
            };
            nodes.extend(left.into_iter().map(shift(1)));
            let right_start = nodes.len();
            nodes.extend(right.into_iter().map(shift(right_start)));
            nodes
        }
    }
}

/// The node over `items`: a leaf (`Err`), or an inner node and the split position after
/// reordering `items` around the median centroid of the longest axis.
fn split(items: &mut [Item], offset: usize) -> Result<(Node, usize), Node> {
    let (mut min, mut max) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    let (mut centroid_min, mut centroid_max) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for item in items.iter() {
        min = min.min(item.min);
        max = max.max(item.max);
        let centroid2 = item.min + item.max;
        centroid_min = centroid_min.min(centroid2);
        centroid_max = centroid_max.max(centroid2);
    }
    let node = Node {
        min,
        max,
        first: offset as u32,
        count: items.len() as u32,
    };
    let extent = centroid_max - centroid_min;
    // All centroids in one spot (or non-finite) cannot be split; keep them in one leaf.
    let splittable = extent.max_element() > 0.0;
    if items.len() <= MAX_LEAF_TRIANGLES || !splittable {
        return Err(node);
    }
    let axis = extent.max_position();
    let half = items.len() / 2;
    items.select_nth_unstable_by(half, |a, b| a.centroid2(axis).total_cmp(&b.centroid2(axis)));
    Ok((Node { count: 0, ..node }, half))
}

impl Bvh {
    /// Builds the hierarchy over `triangles`, whose indices point into `positions`.
    pub fn build(positions: &[DVec3], triangles: &[[u32; 3]]) -> Self {
        let mut items: Vec<Item> = triangles
            .par_iter()
            .enumerate()
            .map(|(index, &t)| {
                let (min, max) = triangle_bounds(positions, t);
                Item {
                    min,
                    max,
                    triangle: index as u32,
                }
            })
            .collect();
        let nodes = if items.is_empty() {
            Vec::new()
        } else {
            build_parallel(&mut items, 0)
        };
        Self {
            nodes,
            order: items.iter().map(|item| item.triangle).collect(),
        }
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
