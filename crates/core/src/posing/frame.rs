//! What a pose drew: positions and normals in the engine's vertex order, and what they show.
//!
//! The caller owns the frame (it stays on screen while the engine is edited on a worker
//! thread); the engine reads what a frame shows to skip a pose that is already drawn and to
//! start a drag from it.

use crate::packed_normal::{PACKED_Z, PackedNormal};
use glam::{DVec3, Vec3};
use std::sync::atomic::{AtomicU64, Ordering};

/// A fresh number, never handed out before in this process (never 0): engine states and drawn
/// frames are told apart by these.
pub(crate) fn next_serial() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// Positions and packed normals of every mesh vertex, in the vertex order of the engine that
/// drew them ([`super::PosedMesh::triangles`] index them).
#[derive(Debug, Default)]
pub struct Frame {
    pub(crate) positions: Vec<Vec3>,
    pub(crate) normals: Vec<PackedNormal>,
    pub(crate) shown: Option<Shown>,
    serial: u64,
}

/// The pose a frame shows.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Shown {
    /// The engine state it was drawn on.
    pub(crate) state: u64,
    /// The effective control points (after the handle mode).
    pub(crate) effective: Vec<DVec3>,
    /// Drawn by the full sum of eq. 2 in its fixed order, not by a drag.
    pub(crate) full_sum: bool,
}

impl Frame {
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    pub fn normals(&self) -> &[PackedNormal] {
        &self.normals
    }

    /// Changes whenever the frame is drawn (0 before the first time), e.g. to upload it.
    pub fn serial(&self) -> u64 {
        self.serial
    }

    /// Whether the last drawing was a drag's, which rounds eq. 2 in another order than the
    /// full sum.
    pub fn drawn_by_drag(&self) -> bool {
        self.shown.as_ref().is_some_and(|shown| !shown.full_sum)
    }

    /// The positions and normals, for callers that keep them.
    pub fn into_parts(self) -> (Vec<Vec3>, Vec<PackedNormal>) {
        (self.positions, self.normals)
    }

    /// Room for `vertex_count` vertices, keeping the memory when the count is already right.
    pub(crate) fn fit(&mut self, vertex_count: usize) {
        if self.positions.len() != vertex_count {
            self.positions = vec![Vec3::ZERO; vertex_count];
            self.normals = vec![PACKED_Z; vertex_count];
            self.shown = None;
        }
    }

    /// Records that the frame now shows `shown`.
    pub(crate) fn drew(&mut self, shown: Shown) {
        self.shown = Some(shown);
        self.serial = next_serial();
    }

    /// The effective points this frame shows on engine state `state`, if it shows one.
    pub(crate) fn shows(&self, state: u64) -> Option<&Shown> {
        self.shown.as_ref().filter(|shown| shown.state == state)
    }
}
