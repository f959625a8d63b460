//! Box select, as Blender's: B and then a drag adds the points inside the box (Shift+drag
//! takes them away); without B, Ctrl+drag on empty space selects the points inside instead of
//! orbiting (Ctrl+Shift+drag adds them). This is its state; `ui::box_select_ui` reads the
//! pointer into it.

use glam::Vec2;

use super::screen_rect::ScreenRect;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoxMode {
    Replace,
    Add,
    Remove,
}

/// A box being drawn, in view points.
#[derive(Clone, Copy, Debug)]
pub struct Dragging {
    pub from: Vec2,
    pub to: Vec2,
    pub mode: BoxMode,
}

#[derive(Clone, Debug, Default)]
pub struct BoxSelect {
    /// B was pressed: the next drag draws a box.
    pub armed: bool,
    pub(crate) dragging: Option<Dragging>,
}

impl BoxSelect {
    /// The box being drawn, in view points.
    pub fn rect(&self) -> Option<ScreenRect> {
        self.dragging
            .map(|d| ScreenRect::from_two_points(d.from, d.to))
    }
}
