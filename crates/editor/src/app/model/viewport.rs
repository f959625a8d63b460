//! The 3D view's state: the camera, what is hovered or dragged, the transform or box select
//! under way, where the view is on screen and what the renderer last received. The view itself
//! is `ui::viewport_ui`.

use glam::{Vec2, Vec3};

use super::box_select::BoxSelect;
use super::editor::Editor;
use super::screen_rect::ScreenRect;
use super::transform_modal::TransformModal;
use crate::posed_scene::HeatmapValues;
use crate::render::{BoundingSphere, OrbitCamera};
use cagefree_core::PosedMesh;

/// A control point being dragged.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PointDrag {
    pub(crate) index: usize,
    /// From the cursor's ray hit on the drag plane to the point, so it does not jump to the
    /// cursor when grabbed off-centre.
    pub(crate) grab_offset: Vec3,
}

/// What the renderer last received, to upload only what changed.
#[derive(Debug, Default, PartialEq)]
pub(crate) struct Uploaded {
    pub(crate) topology_revision: Option<u64>,
    pub(crate) vertices_revision: Option<u64>,
    pub(crate) heatmap: Option<HeatmapKey>,
}

/// The hull faces and partition-1 edges drawn, kept while the engine's rest state stays.
#[derive(Debug, Default)]
pub(crate) struct Partitions {
    rest_revision: Option<u64>,
    pub(crate) hull_triangles: Vec<[u32; 3]>,
    pub(crate) partition_edges: Vec<[u32; 2]>,
}

impl Partitions {
    pub(crate) fn of(&mut self, engine: &PosedMesh) -> &Self {
        if self.rest_revision != Some(engine.rest_revision()) {
            *self = Self {
                rest_revision: Some(engine.rest_revision()),
                hull_triangles: engine.hull_triangles().to_vec(),
                partition_edges: engine.partition_edges(),
            };
        }
        self
    }
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct HeatmapKey {
    point: usize,
    solve_serial: u64,
}

/// The heatmap on screen and what it was made from.
#[derive(Debug)]
pub(crate) struct ShownHeatmap {
    pub(crate) key: HeatmapKey,
    pub(crate) values: HeatmapValues,
}

/// The view's own state: camera, what is hovered or dragged, what was uploaded.
#[derive(Debug)]
pub struct Viewport {
    pub camera: OrbitCamera,
    /// Frame everything at the next frame (start, a newly opened mesh, F/Home).
    pub frame_requested: bool,
    pub(crate) hovered: Option<usize>,
    pub(crate) drag: Option<PointDrag>,
    /// The point the open context menu is about (`None`: the menu is about the view).
    pub(crate) context_point: Option<usize>,
    /// G, R or S under way.
    pub transform: Option<TransformModal>,
    pub box_select: BoxSelect,
    pub(crate) uploaded: Uploaded,
    pub(crate) partitions: Partitions,
    pub(crate) heatmap: Option<ShownHeatmap>,
    pub(crate) framed_topology: Option<u64>,
    /// Where the view was on screen at the last frame, in points.
    pub(crate) rect: ScreenRect,
    /// Size of the view in points at the last frame, for framing from the keyboard.
    pub size_pt: Vec2,
    /// Milliseconds spent uploading to the GPU in the last frame.
    pub last_upload_ms: f64,
}

impl Default for Viewport {
    fn default() -> Self {
        Self {
            camera: OrbitCamera::default(),
            frame_requested: true,
            hovered: None,
            drag: None,
            context_point: None,
            transform: None,
            box_select: BoxSelect::default(),
            uploaded: Uploaded::default(),
            partitions: Partitions::default(),
            heatmap: None,
            framed_topology: None,
            rect: ScreenRect {
                min: Vec2::ZERO,
                max: Vec2::new(800.0, 600.0),
            },
            size_pt: Vec2::new(800.0, 600.0),
            last_upload_ms: 0.0,
        }
    }
}

impl Viewport {
    pub fn hovered(&self) -> Option<usize> {
        self.hovered
    }

    /// Fits the camera around the shape and the control points.
    pub fn frame_all(&mut self, editor: &Editor) {
        let points: Vec<Vec3> = editor
            .document()
            .control_points
            .iter()
            .map(|p| p.deformed.as_vec3())
            .collect();
        let Some(sphere) =
            BoundingSphere::around_mesh_and_points(editor.solver().shape().positions(), &points)
        else {
            return;
        };
        self.camera
            .frame(sphere, self.size_pt.x / self.size_pt.y.max(1.0));
    }

    /// The heatmap of `point`'s coordinate, recomputed when the point or the deformer changes.
    pub(crate) fn refresh_heatmap(&mut self, editor: &Editor, point: Option<usize>) {
        let key = point.map(|point| HeatmapKey {
            point,
            solve_serial: editor.solver().solve_serial(),
        });
        if self.heatmap.as_ref().map(|h| &h.key) == key.as_ref() {
            return;
        }
        self.heatmap = key.and_then(|key| {
            // In the engine's vertex order, which is the shape's.
            let engine = editor.solver().engine(editor.document())?;
            let values = HeatmapValues::of_coordinate(engine, key.point)?;
            Some(ShownHeatmap { key, values })
        });
    }
}
