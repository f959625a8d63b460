//! A rectangle on screen, in points: where the 3D view is, the box a box select draws.

use glam::Vec2;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenRect {
    pub min: Vec2,
    pub max: Vec2,
}

impl ScreenRect {
    /// The rectangle with corners `a` and `b`, in either order.
    pub fn from_two_points(a: Vec2, b: Vec2) -> Self {
        Self {
            min: Vec2::new(a.x.min(b.x), a.y.min(b.y)),
            max: Vec2::new(a.x.max(b.x), a.y.max(b.y)),
        }
    }

    /// Whether `p` is inside, its border included.
    pub fn contains(&self, p: Vec2) -> bool {
        self.min.x <= p.x && p.x <= self.max.x && self.min.y <= p.y && p.y <= self.max.y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_in_any_order_make_the_same_box_and_its_border_is_inside() {
        let a = Vec2::new(10.0, 40.0);
        let b = Vec2::new(30.0, 20.0);
        let area = ScreenRect::from_two_points(a, b);
        assert_eq!(area, ScreenRect::from_two_points(b, a));
        assert_eq!(area.min, Vec2::new(10.0, 20.0));
        assert!(area.contains(Vec2::new(10.0, 40.0)));
        assert!(area.contains(Vec2::new(20.0, 30.0)));
        assert!(!area.contains(Vec2::new(31.0, 30.0)));
    }
}
