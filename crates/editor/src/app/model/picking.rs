//! What is under the cursor: a control point's marker (in screen space, like the markers
//! themselves) or the mesh surface (a ray cast through the hierarchy).

use cagefree_core::posing::{Hit, Ray};
use glam::{DVec3, Vec2, Vec3};

use crate::render::OrbitCamera;

/// How far from a marker's centre, in points, a click still grabs it.
pub const MARKER_GRAB_RADIUS_PT: f32 = 9.0;

/// The marker nearest to `pointer_pt` within [`MARKER_GRAB_RADIUS_PT`] (view coordinates,
/// origin top left), the one nearer the eye when two overlap.
pub fn marker_under(
    camera: &OrbitCamera,
    view_size_pt: Vec2,
    pointer_pt: Vec2,
    positions: impl IntoIterator<Item = Vec3>,
) -> Option<usize> {
    let eye = camera.eye();
    positions
        .into_iter()
        .enumerate()
        .filter_map(|(index, position)| {
            let at = camera.pixel_from_world(position, view_size_pt)?;
            let distance_pt = at.distance(pointer_pt);
            (distance_pt <= MARKER_GRAB_RADIUS_PT)
                .then(|| (index, (distance_pt / 2.0).round(), position.distance(eye)))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.2.total_cmp(&b.2)))
        .map(|(index, _, _)| index)
}

/// Where a click inserts a point, given every hit of the ray (nearest first): the first hit,
/// or with `through_thickness` the middle between the first two distinct hits (where the ray
/// enters and leaves the model), so the point lies inside it. Hits closer than `tolerance`
/// are one crossing (a ray through an edge hits both triangles there).
pub fn insertion_point(
    hits: &[Hit],
    ray: &Ray,
    through_thickness: bool,
    tolerance: f64,
) -> Option<DVec3> {
    let first = hits.first()?;
    if !through_thickness {
        return Some(ray.at(first.t));
    }
    let tolerance_t = tolerance / ray.direction.length();
    let exit = hits.iter().find(|h| h.t > first.t + tolerance_t);
    Some(ray.at(exit.map_or(first.t, |exit| 0.5 * (first.t + exit.t))))
}

/// The camera's ray through a point of the view, in the core's double precision.
pub fn ray_through(camera: &OrbitCamera, view_size_pt: Vec2, pointer_pt: Vec2) -> Ray {
    let ray = camera.ray_through_pixel(pointer_pt, view_size_pt);
    Ray::new(ray.origin.as_dvec3(), ray.direction.as_dvec3())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hit(t: f64, triangle: u32) -> Hit {
        Hit {
            t,
            triangle,
            barycentric: DVec3::splat(1.0 / 3.0),
        }
    }

    #[test]
    fn thickness_midpoint_skips_duplicate_hits_on_an_edge() {
        let ray = Ray::new(DVec3::ZERO, DVec3::Z);
        let hits = [hit(1.0, 0), hit(1.0 + 1e-12, 1), hit(3.0, 2), hit(5.0, 3)];
        assert_eq!(insertion_point(&hits, &ray, false, 1e-6), Some(DVec3::Z));
        assert_eq!(
            insertion_point(&hits, &ray, true, 1e-6),
            Some(DVec3::Z * 2.0)
        );
        assert_eq!(
            insertion_point(&hits[..1], &ray, true, 1e-6),
            Some(DVec3::Z)
        );
        assert_eq!(insertion_point(&[], &ray, true, 1e-6), None);
    }

    #[test]
    fn the_marker_under_the_cursor_is_found_and_far_ones_are_not() {
        let camera = OrbitCamera {
            target: Vec3::ZERO,
            yaw_deg: 0.0,
            pitch_deg: 0.0,
            distance: 5.0,
            fov_y_deg: 40.0,
        };
        let size = Vec2::new(400.0, 300.0);
        let points = [
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::ZERO,
            Vec3::new(0.0, 0.0, 1.0),
        ];
        let centre = size / 2.0;
        // Points 1 and 2 both project to the centre; 2 is nearer the eye (which is on +Z).
        assert_eq!(marker_under(&camera, size, centre, points), Some(2));
        let right = camera.pixel_from_world(points[0], size).unwrap();
        assert_eq!(
            marker_under(&camera, size, right + Vec2::new(3.0, 0.0), points),
            Some(0)
        );
        assert_eq!(
            marker_under(&camera, size, right + Vec2::new(0.0, 40.0), points),
            None
        );
    }
}
