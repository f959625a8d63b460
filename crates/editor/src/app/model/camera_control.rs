//! Moving the orbit camera the way Blender and MeshLab users expect: orbit, pan, zoom, frame
//! all, views along the axes.

use glam::{Vec2, Vec3};

use crate::render::OrbitCamera;

/// Degrees of orbit per point of pointer motion.
const ORBIT_DEG_PER_PT: f32 = 0.35;
/// Zoom factor per point of scrolling: 100 points of wheel zoom in by about e^0.2.
const ZOOM_PER_SCROLL_PT: f32 = 0.002;

/// Rotates around the target; dragging right turns the model right, dragging down tilts it
/// towards the viewer.
pub fn orbit(camera: &mut OrbitCamera, delta_pt: Vec2) {
    camera.yaw_deg = (camera.yaw_deg - delta_pt.x * ORBIT_DEG_PER_PT).rem_euclid(360.0);
    camera.pitch_deg = (camera.pitch_deg + delta_pt.y * ORBIT_DEG_PER_PT).clamp(-90.0, 90.0);
}

/// World units per point of the view at `depth` in front of the eye.
pub fn world_per_pt(camera: &OrbitCamera, view_height_pt: f32, depth: f32) -> f32 {
    2.0 * depth * (0.5 * camera.fov_y_deg.to_radians()).tan() / view_height_pt.max(1.0)
}

/// Slides the view so that the point under the cursor at the target's depth follows it.
pub fn pan(camera: &mut OrbitCamera, delta_pt: Vec2, view_height_pt: f32) {
    let scale = world_per_pt(camera, view_height_pt, camera.distance);
    let rotation = camera.rotation();
    camera.target -= rotation * Vec3::new(delta_pt.x * scale, -delta_pt.y * scale, 0.0);
}

/// Zooms by `factor` (> 1 moves closer).
pub fn zoom(camera: &mut OrbitCamera, factor: f32) {
    if factor.is_finite() && factor > 0.0 {
        camera.distance = (camera.distance / factor).max(1e-6);
    }
}

/// The zoom factor for a wheel or two-finger scroll of `scroll_pt` points (up zooms in).
pub fn scroll_zoom_factor(scroll_pt: f32) -> f32 {
    (scroll_pt * ZOOM_PER_SCROLL_PT).exp()
}

/// Views along the axes, as on Blender's numpad: front looks along -Z, right along -X, top
/// down -Y; their opposites look the other way.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum AxisView {
    Front,
    Back,
    Right,
    Left,
    Top,
    Bottom,
}

impl AxisView {
    pub fn apply(self, camera: &mut OrbitCamera) {
        let (yaw_deg, pitch_deg) = match self {
            Self::Front => (0.0, 0.0),
            Self::Back => (180.0, 0.0),
            Self::Right => (90.0, 0.0),
            Self::Left => (270.0, 0.0),
            Self::Top => (0.0, 90.0),
            Self::Bottom => (0.0, -90.0),
        };
        camera.yaw_deg = yaw_deg;
        camera.pitch_deg = pitch_deg;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pan_keeps_the_point_under_the_cursor() {
        let mut camera = OrbitCamera {
            target: Vec3::new(1.0, 2.0, 3.0),
            yaw_deg: 30.0,
            pitch_deg: 20.0,
            distance: 4.0,
            fov_y_deg: 40.0,
        };
        let size = Vec2::new(600.0, 400.0);
        let anchor = camera.target;
        let before = camera.pixel_from_world(anchor, size).unwrap();
        pan(&mut camera, Vec2::new(25.0, -10.0), size.y);
        let after = camera.pixel_from_world(anchor, size).unwrap();
        assert!(
            (after - before - Vec2::new(25.0, -10.0)).length() < 1e-2,
            "{before} {after}"
        );
    }

    #[test]
    fn orbit_clamps_pitch_and_zoom_ignores_nonsense() {
        let mut camera = OrbitCamera::default();
        orbit(&mut camera, Vec2::new(0.0, 1e6));
        assert_eq!(camera.pitch_deg, 90.0);
        let distance = camera.distance;
        zoom(&mut camera, f32::NAN);
        zoom(&mut camera, 0.0);
        assert_eq!(camera.distance, distance);
        zoom(&mut camera, scroll_zoom_factor(100.0));
        assert!(camera.distance < distance);
    }
}
