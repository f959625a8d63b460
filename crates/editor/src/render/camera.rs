//! The orbit camera. All view and projection math lives here so that drawing, picking and the
//! overlay's labels agree on where things are.

use glam::camera::rh::{proj::directx, view};
use glam::{Mat4, Quat, Vec2, Vec3, Vec4Swizzles as _};

/// A sphere enclosing everything the camera should show.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundingSphere {
    pub center: Vec3,
    pub radius: f32,
}

impl BoundingSphere {
    /// The sphere around the axis-aligned bounds of `points`; `None` when there are none.
    pub fn around(points: &[Vec3]) -> Option<Self> {
        let first = *points.first()?;
        let (min, max) = points
            .iter()
            .fold((first, first), |(min, max), &p| (min.min(p), max.max(p)));
        let center = 0.5 * (min + max);
        let radius = points
            .iter()
            .map(|p| p.distance_squared(center))
            .fold(0.0_f32, f32::max)
            .sqrt();
        Some(Self { center, radius })
    }

    /// The sphere around a mesh's `positions` and its control `points`, for framing the camera;
    /// `None` when there are neither.
    pub fn around_mesh_and_points(positions: &[Vec3], points: &[Vec3]) -> Option<Self> {
        match (Self::around(positions), Self::around(points)) {
            (Some(mesh), Some(points)) => Some(mesh.union(points)),
            (mesh, points) => mesh.or(points),
        }
    }

    /// The smallest sphere containing both.
    pub fn union(self, other: Self) -> Self {
        let offset = other.center - self.center;
        let distance = offset.length();
        if distance + other.radius <= self.radius {
            return self;
        }
        if distance + self.radius <= other.radius {
            return other;
        }
        let radius = 0.5 * (distance + self.radius + other.radius);
        let center = self.center + offset * ((radius - self.radius) / distance);
        Self { center, radius }
    }
}

/// A ray in world space in the view's `f32`; `direction` has unit length. Picking on the mesh
/// takes the core's `f64` [`cagefree_core::ray::Ray`] made from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewRay {
    pub origin: Vec3,
    pub direction: Vec3,
}

/// A perspective camera orbiting `target` with world +Y up. These five numbers fully determine the
/// view, so a scene rendered with the same camera looks the same every time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at and orbited around.
    pub target: Vec3,
    /// Rotation about world +Y; 0 looks from +Z towards -Z, 90 looks from +X.
    pub yaw_deg: f32,
    /// Elevation above the target's horizontal plane; positive looks down.
    pub pitch_deg: f32,
    /// From the eye to `target`, in world units.
    pub distance: f32,
    /// Vertical field of view.
    pub fov_y_deg: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self {
            target: Vec3::ZERO,
            yaw_deg: 30.0,
            pitch_deg: 20.0,
            distance: 1.0,
            fov_y_deg: 35.0,
        }
    }
}

impl OrbitCamera {
    /// The default viewing angles, framed on `sphere` for an image of `aspect_ratio` (width / height).
    pub fn framing(sphere: BoundingSphere, aspect_ratio: f32) -> Self {
        let mut camera = Self::default();
        camera.frame(sphere, aspect_ratio);
        camera
    }

    /// Keeps the angles and moves so that `sphere` fills the view with a small margin.
    pub fn frame(&mut self, sphere: BoundingSphere, aspect_ratio: f32) {
        const MARGIN: f32 = 1.08;
        let half_fov_y = 0.5 * self.fov_y_deg.to_radians();
        let half_fov_x = (half_fov_y.tan() * aspect_ratio).atan();
        let half_fov = half_fov_y.min(half_fov_x);
        self.target = sphere.center;
        self.distance = (MARGIN * sphere.radius / half_fov.sin()).max(f32::MIN_POSITIVE);
    }

    /// Orientation of the eye: view space axes (x right, y up, -z forward) in world space.
    pub fn rotation(&self) -> Quat {
        Quat::from_rotation_y(self.yaw_deg.to_radians())
            * Quat::from_rotation_x(-self.pitch_deg.to_radians())
    }

    pub fn eye(&self) -> Vec3 {
        self.target + self.rotation() * Vec3::new(0.0, 0.0, self.distance)
    }

    pub fn world_from_view(&self) -> Mat4 {
        Mat4::from_rotation_translation(self.rotation(), self.eye())
    }

    pub fn view_from_world(&self) -> Mat4 {
        let rotation = self.rotation();
        view::look_to_mat4(self.eye(), rotation * Vec3::NEG_Z, rotation * Vec3::Y)
    }

    /// Near and far clip distances, proportional to the orbit distance so that depth precision
    /// follows zoom.
    pub fn near_far(&self) -> (f32, f32) {
        (0.01 * self.distance, 100.0 * self.distance)
    }

    /// Projection to wgpu clip space (depth in [0, 1], y up).
    pub fn clip_from_view(&self, aspect_ratio: f32) -> Mat4 {
        let (near, far) = self.near_far();
        directx::perspective(self.fov_y_deg.to_radians(), aspect_ratio, near, far)
    }

    pub fn clip_from_world(&self, aspect_ratio: f32) -> Mat4 {
        self.clip_from_view(aspect_ratio) * self.view_from_world()
    }

    /// Where `point` lands in an image of `size_px` (origin top left, y down); `None` behind the eye.
    pub fn pixel_from_world(&self, point: Vec3, size_px: Vec2) -> Option<Vec2> {
        let clip = self.clip_from_world(size_px.x / size_px.y) * point.extend(1.0);
        (clip.w > 0.0).then(|| {
            let ndc = clip.xy() / clip.w;
            Vec2::new(0.5 * (ndc.x + 1.0), 0.5 * (1.0 - ndc.y)) * size_px
        })
    }

    /// The ray from the eye through `pixel` of an image of `size_px` (origin top left, y down):
    /// the inverse of [`Self::pixel_from_world`], used for picking.
    pub fn ray_through_pixel(&self, pixel: Vec2, size_px: Vec2) -> ViewRay {
        let ndc = Vec2::new(
            2.0 * pixel.x / size_px.x - 1.0,
            1.0 - 2.0 * pixel.y / size_px.y,
        );
        let half_height = (0.5 * self.fov_y_deg.to_radians()).tan();
        let aspect_ratio = size_px.x / size_px.y;
        let view_direction = Vec3::new(
            ndc.x * half_height * aspect_ratio,
            ndc.y * half_height,
            -1.0,
        );
        ViewRay {
            origin: self.eye(),
            direction: (self.rotation() * view_direction).normalize(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> OrbitCamera {
        OrbitCamera {
            target: Vec3::new(1.0, 2.0, 3.0),
            yaw_deg: 40.0,
            pitch_deg: 25.0,
            distance: 7.0,
            fov_y_deg: 40.0,
        }
    }

    #[test]
    fn view_matrices_are_inverse() {
        let camera = camera();
        let product = camera.view_from_world() * camera.world_from_view();
        assert!(product.abs_diff_eq(Mat4::IDENTITY, 1e-5), "{product}");
    }

    #[test]
    fn target_projects_to_image_centre_and_eye_is_at_distance() {
        let camera = camera();
        let size_px = Vec2::new(640.0, 480.0);
        let pixel = camera.pixel_from_world(camera.target, size_px).unwrap();
        assert!(pixel.abs_diff_eq(size_px / 2.0, 1e-3), "{pixel}");
        assert!((camera.eye().distance(camera.target) - 7.0).abs() < 1e-5);
    }

    #[test]
    fn positive_pitch_looks_down_and_zero_yaw_looks_along_negative_z() {
        let level = OrbitCamera {
            pitch_deg: 0.0,
            yaw_deg: 0.0,
            ..camera()
        };
        assert!(
            (level.eye() - level.target)
                .normalize()
                .abs_diff_eq(Vec3::Z, 1e-6)
        );
        assert!(camera().eye().y > camera().target.y);
    }

    #[test]
    fn ray_through_pixel_hits_the_point_that_projects_there() {
        let camera = camera();
        let size_px = Vec2::new(640.0, 480.0);
        let point = Vec3::new(1.5, 1.2, 2.0);
        let pixel = camera.pixel_from_world(point, size_px).unwrap();
        let ray = camera.ray_through_pixel(pixel, size_px);
        let along = (point - ray.origin).dot(ray.direction);
        let closest = ray.origin + along * ray.direction;
        assert!(closest.distance(point) < 1e-4, "{closest} vs {point}");
    }

    #[test]
    fn framing_keeps_the_sphere_inside_the_view() {
        let sphere = BoundingSphere {
            center: Vec3::new(0.0, 1.0, 0.0),
            radius: 2.0,
        };
        for aspect_ratio in [0.5, 1.0, 2.0] {
            let camera = OrbitCamera::framing(sphere, aspect_ratio);
            let size_px = Vec2::new(400.0 * aspect_ratio, 400.0);
            for direction in [
                Vec3::X,
                Vec3::NEG_X,
                Vec3::Y,
                Vec3::NEG_Y,
                Vec3::Z,
                Vec3::NEG_Z,
            ] {
                let pixel = camera
                    .pixel_from_world(sphere.center + direction * sphere.radius, size_px)
                    .unwrap();
                assert!(pixel.cmpge(Vec2::ZERO).all() && pixel.cmple(size_px).all());
            }
        }
    }

    #[test]
    fn union_contains_both_spheres() {
        let a = BoundingSphere {
            center: Vec3::ZERO,
            radius: 1.0,
        };
        let b = BoundingSphere {
            center: Vec3::new(4.0, 0.0, 0.0),
            radius: 2.0,
        };
        let union = a.union(b);
        assert!((union.radius - 3.5).abs() < 1e-6);
        assert!(union.center.abs_diff_eq(Vec3::new(2.5, 0.0, 0.0), 1e-6));
        assert_eq!(a.union(union), union);
    }
}
