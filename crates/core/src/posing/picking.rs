//! Rays against the shape a frame shows, through a hierarchy refitted only when the frame
//! changed since the last ray.

use crate::bvh::Bvh;
use crate::ray::{Hit, Ray};
use glam::{DVec3, Vec3};

#[derive(Clone, Debug, Default)]
pub(crate) struct Picking {
    /// Built on the rest mesh, or by the first ray; its tree stays valid for any positions of
    /// the same triangles, only its boxes follow them.
    bvh: Option<Bvh>,
    /// The positions the boxes were fitted to, and the serial of the frame they came from.
    positions: Vec<DVec3>,
    fitted_to: Option<u64>,
}

impl Picking {
    /// A hierarchy over the rest positions, ready before the first ray.
    pub(crate) fn built(rest: &[DVec3], triangles: &[[u32; 3]]) -> Self {
        Self {
            bvh: Some(Bvh::build(rest, triangles)),
            positions: Vec::new(),
            fitted_to: None,
        }
    }

    /// The positions moved (a new rest mesh with the same triangles): refit at the next ray.
    pub(crate) fn moved(&mut self) {
        self.fitted_to = None;
    }

    /// Every hit of `ray` with `triangles` at `positions` (a frame's, with `serial`), nearest
    /// first.
    pub(crate) fn hits(
        &mut self,
        triangles: &[[u32; 3]],
        (positions, serial): (&[Vec3], u64),
        ray: &Ray,
    ) -> Vec<Hit> {
        if self.fitted_to != Some(serial) || self.positions.len() != positions.len() {
            self.positions.clear();
            self.positions
                .extend(positions.iter().map(|p| p.as_dvec3()));
            match &mut self.bvh {
                Some(bvh) => bvh.refit(&self.positions, triangles),
                None => self.bvh = Some(Bvh::build(&self.positions, triangles)),
            }
            self.fitted_to = Some(serial);
        }
        self.bvh
            .as_ref()
            .map(|bvh| bvh.hits(&self.positions, triangles, ray))
            .unwrap_or_default()
    }
}
