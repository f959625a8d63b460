//! X-mirror for symmetric characters, as Blender's mesh symmetry: control points that mirror
//! each other across a plane are paired automatically; an insertion adds the mirror image too,
//! and a transform of one side moves the partners by the mirrored transform.

use std::sync::{Arc, Weak};

use cagefree_core::Mesh;
use glam::{DQuat, DVec3};

/// Points pair when one's mirror image lies this close to the other, relative to the rest
/// mesh's bounding-box diagonal; a point this close to the plane lies on it.
pub const PAIR_TOLERANCE: f64 = 1e-4;

pub const AXIS_NAMES: [&str; 3] = ["X", "Y", "Z"];

/// Where the mirror plane is, across its axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MirrorPlane {
    /// Through the centre of the rest mesh's bounding box.
    BoundsCentre,
    /// At this coordinate of the axis.
    At(f64),
}

/// The user's mirror settings, and the rest mesh's bounds they were last resolved on.
#[derive(Clone, Debug)]
pub struct Mirror {
    pub enabled: bool,
    /// 0, 1, 2: the plane is perpendicular to X, Y or Z.
    pub axis: usize,
    pub plane: MirrorPlane,
    /// The bounds' centre and diagonal of the mesh last seen, so a frame does not pass over
    /// every vertex.
    bounds: Option<(Weak<Mesh>, DVec3, f64)>,
}

impl Default for Mirror {
    fn default() -> Self {
        Self {
            enabled: false,
            axis: 0,
            plane: MirrorPlane::BoundsCentre,
            bounds: None,
        }
    }
}

impl Mirror {
    /// Takes the bounds of `mesh` if it is not the mesh seen last.
    pub fn update(&mut self, mesh: &Arc<Mesh>) {
        if self.bounds.as_ref().is_some_and(|(seen, _, _)| {
            seen.strong_count() > 0 && std::ptr::eq(seen.as_ptr(), Arc::as_ptr(mesh))
        }) {
            return;
        }
        let (lo, hi) = mesh.bounds().unwrap_or((DVec3::ZERO, DVec3::ONE));
        self.bounds = Some((Arc::downgrade(mesh), 0.5 * (lo + hi), lo.distance(hi)));
    }

    /// The plane's coordinate on its axis.
    pub fn offset(&self) -> f64 {
        match self.plane {
            MirrorPlane::At(offset) => offset,
            MirrorPlane::BoundsCentre => self
                .bounds
                .as_ref()
                .map_or(0.0, |(_, centre, _)| centre[self.axis]),
        }
    }

    /// The reflection to use, when mirroring is on.
    pub fn reflection(&self) -> Option<Reflection> {
        if !self.enabled {
            return None;
        }
        let diagonal = self.bounds.as_ref().map_or(1.0, |(_, _, d)| *d);
        Some(Reflection {
            axis: self.axis,
            offset: self.offset(),
            tolerance: PAIR_TOLERANCE * diagonal.max(f64::MIN_POSITIVE),
        })
    }
}

/// What a control point mirrors to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Partner {
    /// It lies on the plane: its own mirror image.
    OnPlane,
    Point(usize),
    /// Nothing lies at its mirror image: shown as such.
    Unpaired,
}

/// A reflection across the plane `x[axis] = offset`, with the pairing tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reflection {
    pub axis: usize,
    pub offset: f64,
    pub tolerance: f64,
}

impl Reflection {
    pub fn reflect(&self, mut p: DVec3) -> DVec3 {
        p[self.axis] = 2.0 * self.offset - p[self.axis];
        p
    }

    /// The mirror image of a rotation: the same angle about the mirrored axis, turning the
    /// other way (an axis is a pseudovector: the reflection flips the components in the plane).
    pub fn reflect_rotation(&self, q: DQuat) -> DQuat {
        let mut axis = -q.xyz();
        axis[self.axis] = -axis[self.axis];
        DQuat::from_xyzw(axis.x, axis.y, axis.z, q.w)
    }

    pub fn on_plane(&self, p: DVec3) -> bool {
        (p[self.axis] - self.offset).abs() <= self.tolerance
    }

    /// Each point's partner among `rest` (the pairing is found at rest, where a symmetric
    /// character is symmetric): the nearest point to its mirror image within the tolerance.
    pub fn partners(&self, rest: &[DVec3]) -> Vec<Partner> {
        rest.iter()
            .enumerate()
            .map(|(index, &p)| {
                if self.on_plane(p) {
                    return Partner::OnPlane;
                }
                let image = self.reflect(p);
                rest.iter()
                    .enumerate()
                    .filter(|&(other, q)| other != index && q.distance(image) <= self.tolerance)
                    .min_by(|a, b| a.1.distance(image).total_cmp(&b.1.distance(image)))
                    .map_or(Partner::Unpaired, |(other, _)| Partner::Point(other))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_pair_across_the_plane_within_the_tolerance() {
        let reflection = Reflection {
            axis: 0,
            offset: 1.0,
            tolerance: 1e-3,
        };
        let rest = [
            DVec3::new(0.0, 1.0, 2.0),
            DVec3::new(2.0005, 1.0, 2.0),
            DVec3::new(1.0, 5.0, 5.0),
            DVec3::new(3.0, 0.0, 0.0),
        ];
        assert_eq!(reflection.reflect(rest[0]), DVec3::new(2.0, 1.0, 2.0));
        assert_eq!(
            reflection.partners(&rest),
            [
                Partner::Point(1),
                Partner::Point(0),
                Partner::OnPlane,
                Partner::Unpaired
            ]
        );
    }

    #[test]
    fn the_plane_goes_through_the_bounds_centre_or_where_it_is_set() {
        let mesh = Arc::new(Mesh {
            positions: vec![DVec3::new(-1.0, 0.0, 0.0), DVec3::new(3.0, 2.0, 4.0)],
            triangles: Vec::new(),
        });
        let mut mirror = Mirror::default();
        assert_eq!(mirror.reflection(), None, "off by default");
        mirror.enabled = true;
        mirror.update(&mesh);
        assert_eq!(mirror.offset(), 1.0);
        mirror.axis = 2;
        assert_eq!(mirror.offset(), 2.0);
        mirror.plane = MirrorPlane::At(-0.5);
        let reflection = mirror.reflection().unwrap();
        assert_eq!(reflection.reflect(DVec3::ZERO), DVec3::new(0.0, 0.0, -1.0));
        assert!((reflection.tolerance - PAIR_TOLERANCE * 6.0).abs() < 1e-15);
    }
}
