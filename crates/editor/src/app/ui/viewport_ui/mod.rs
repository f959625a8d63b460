//! The 3D view: camera navigation, hovering, inserting points on the surface, dragging them,
//! the context menu, and handing the shape to the renderer.
//!
//! The parts: this module holds the view's state, draws it and hands the shape to the renderer;
//! `pointer_input` turns the pointer into camera moves, clicks, point drags and the context
//! menu.

mod pointer_input;

use pointer_input::{PointDrag, handle_input};

use cagefree_core::PointKind;
use egui::{Rect, Sense};
use glam::{Vec2, Vec3};

use super::posing_ui::paint_posing;
use crate::app::model::box_select::BoxSelect;
use crate::app::model::editor::Editor;
use crate::app::model::mirror::Partner;
use crate::app::model::screen_rect::ScreenRect;
use crate::app::model::transform_modal::TransformModal;
use crate::app::model::view_settings::ViewSettings;
use crate::posed_scene::HeatmapValues;
use crate::render::{
    BoundingSphere, Marker, MarkerKind, OrbitCamera, RenderOptions, SceneGeometry,
    ViewportCallback, ViewportRenderer,
};
impl From<Rect> for ScreenRect {
    fn from(rect: Rect) -> Self {
        Self {
            min: Vec2::new(rect.min.x, rect.min.y),
            max: Vec2::new(rect.max.x, rect.max.y),
        }
    }
}

impl From<ScreenRect> for Rect {
    fn from(rect: ScreenRect) -> Self {
        Self {
            min: egui::pos2(rect.min.x, rect.min.y),
            max: egui::pos2(rect.max.x, rect.max.y),
        }
    }
}

/// What the renderer last received, to upload only what changed.
#[derive(Debug, Default, PartialEq)]
struct Uploaded {
    topology_revision: Option<u64>,
    vertices_revision: Option<u64>,
    heatmap: Option<HeatmapKey>,
}

#[derive(Clone, Debug, PartialEq)]
struct HeatmapKey {
    point: usize,
    solve_serial: u64,
}

/// The heatmap on screen and what it was made from.
#[derive(Debug)]
struct ShownHeatmap {
    key: HeatmapKey,
    values: HeatmapValues,
}

/// The view's own state: camera, what is hovered or dragged, what was uploaded.
#[derive(Debug)]
pub struct Viewport {
    pub camera: OrbitCamera,
    /// Frame everything at the next frame (start, a newly opened mesh, F/Home).
    pub frame_requested: bool,
    hovered: Option<usize>,
    drag: Option<PointDrag>,
    /// The point the open context menu is about (`None`: the menu is about the view).
    context_point: Option<usize>,
    /// G, R or S under way.
    pub transform: Option<TransformModal>,
    pub box_select: BoxSelect,
    uploaded: Uploaded,
    heatmap: Option<ShownHeatmap>,
    framed_topology: Option<u64>,
    /// Where the view was on screen at the last frame, in points.
    rect: Rect,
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
            heatmap: None,
            framed_topology: None,
            rect: Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(800.0, 600.0)),
            size_pt: Vec2::new(800.0, 600.0),
            last_upload_ms: 0.0,
        }
    }
}

impl Viewport {
    pub fn hovered(&self) -> Option<usize> {
        self.hovered
    }

    pub fn rect(&self) -> Rect {
        self.rect
    }

    /// Where `point` appears on screen, in points; `None` behind the eye.
    pub fn screen_position(&self, point: Vec3) -> Option<egui::Pos2> {
        let at = self.camera.pixel_from_world(point, self.size_pt)?;
        Some(self.rect.min + egui::vec2(at.x, at.y))
    }

    /// Fits the camera around the shape and the control points.
    pub fn frame_all(&mut self, editor: &Editor) {
        let points: Vec<Vec3> = editor
            .document()
            .points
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
    fn refresh_heatmap(&mut self, editor: &Editor, point: Option<usize>) {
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

/// Markers for the document's points: kind from the deformer (or unpaired, with the mirror
/// on), selection and hover on top.
fn markers(editor: &Editor, hovered: Option<usize>) -> Vec<Marker> {
    let deformer = editor
        .solver()
        .engine(editor.document())
        .map(|engine| engine.deformer());
    let partners = editor
        .tools()
        .mirror
        .reflection()
        .map(|reflection| reflection.partners(&editor.document().rest_points()));
    editor
        .document()
        .points
        .iter()
        .enumerate()
        .map(|(index, point)| Marker {
            position: point.deformed.as_vec3(),
            kind: if editor.selected().contains(index) {
                MarkerKind::Selected
            } else if hovered == Some(index) {
                MarkerKind::Hovered
            } else if partners.as_ref().map(|p| p[index]) == Some(Partner::Unpaired) {
                MarkerKind::Unpaired
            } else {
                match deformer.map(|d| d.point_kind(index)) {
                    Some(PointKind::Interior) => MarkerKind::Interior,
                    _ => MarkerKind::Hull,
                }
            },
            label: index as u32,
        })
        .collect()
}

/// Shows the 3D view in the remaining space of `ui` and handles its input.
pub fn viewport_ui(
    ui: &mut egui::Ui,
    editor: &mut Editor,
    viewport: &mut Viewport,
    settings: &ViewSettings,
    render_state: Option<&egui_wgpu::RenderState>,
) {
    let rect = ui.available_rect_before_wrap();
    let response = ui.allocate_rect(rect, Sense::click_and_drag());
    viewport.rect = rect;
    viewport.size_pt = Vec2::new(rect.width(), rect.height());
    let topology = editor.solver().shape().topology_revision;
    if viewport.framed_topology != Some(topology) && !editor.solver().shape().positions().is_empty()
    {
        viewport.framed_topology = Some(topology);
        viewport.frame_requested = true;
    }
    if std::mem::take(&mut viewport.frame_requested) {
        viewport.frame_all(editor);
    }
    handle_input(ui, &response, rect, editor, viewport);
    // A drag moved a point: eq. 2 runs now, so the mesh follows in this very frame.
    editor.poll();

    let heatmap_point = settings
        .heatmap
        .then(|| editor.selection().or(viewport.hovered))
        .flatten();
    viewport.refresh_heatmap(editor, heatmap_point);
    let markers = markers(editor, viewport.hovered);
    let deformer = editor
        .solver()
        .engine(editor.document())
        .map(|engine| engine.deformer());
    let (hull_triangles, partition_edges) = match deformer {
        Some(d) if settings.partitions => (d.hull_triangles().to_vec(), d.partition_edges()),
        _ => (Vec::new(), Vec::new()),
    };
    let shape = editor.solver().shape();
    let geometry = SceneGeometry {
        positions: shape.positions(),
        normals: shape.normals(),
        triangles: &shape.triangles,
        control_points: &markers,
        hull_triangles: &hull_triangles,
        partition_edges: &partition_edges,
        heatmap: viewport.heatmap.as_ref().map(|h| h.values.as_heatmap()),
    };
    let mut options = RenderOptions::new([1, 1], viewport.camera);
    options.wireframe = settings.wireframe;
    options.partitions = settings.partitions;
    options.marker_labels = settings.labels;
    options.antialiasing = crate::render::Antialiasing::Msaa4x;
    let painter = ui.painter_at(rect);
    let mut render_error = None;
    match render_state {
        Some(render_state) => {
            let start = std::time::Instant::now();
            let heatmap_key = viewport.heatmap.as_ref().map(|h| h.key.clone());
            let uploaded = &mut viewport.uploaded;
            if let Some(Err(error)) =
                ViewportRenderer::update(render_state, |renderer, device, queue| {
                    upload(
                        renderer,
                        device,
                        queue,
                        &geometry,
                        uploaded,
                        shape,
                        heatmap_key,
                    )
                })
            {
                render_error = Some(format!("The 3D view cannot show this scene: {error}"));
            }
            viewport.last_upload_ms = start.elapsed().as_secs_f64() * 1e3;
            painter.add(ViewportCallback::paint_callback(
                rect,
                ui.ctx().pixels_per_point(),
                options,
            ));
            if let Some(error) = ViewportRenderer::take_error(render_state) {
                render_error = Some(format!("The 3D view failed: {error}"));
            }
        }
        None => {
            painter.text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "No GPU renderer: the 3D view is off (editing still works)",
                egui::FontId::proportional(14.0),
                ui.visuals().weak_text_color(),
            );
        }
    }
    crate::render::overlay::paint_overlay(&painter, rect, &geometry, &options);
    let hover = response
        .hover_pos()
        .map(|p| Vec2::new(p.x - rect.min.x, p.y - rect.min.y));
    paint_posing(&painter, editor, viewport, hover);
    if let Some(message) = render_error {
        editor.fail(message);
    }
}

/// Sends the renderer what changed since the last frame.
fn upload(
    renderer: &mut crate::render::SceneRenderer,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    geometry: &SceneGeometry<'_>,
    uploaded: &mut Uploaded,
    shape: &crate::app::model::solver::Shape,
    heatmap_key: Option<HeatmapKey>,
) -> Result<(), crate::render::RenderError> {
    if uploaded.topology_revision != Some(shape.topology_revision) {
        renderer.set_mesh(
            device,
            queue,
            geometry.positions,
            geometry.normals,
            geometry.triangles,
        )?;
        uploaded.topology_revision = Some(shape.topology_revision);
        uploaded.vertices_revision = Some(shape.vertices_revision());
        uploaded.heatmap = None;
    } else if uploaded.vertices_revision != Some(shape.vertices_revision()) {
        renderer.update_vertices(device, queue, geometry.positions, geometry.normals)?;
        uploaded.vertices_revision = Some(shape.vertices_revision());
    }
    if uploaded.heatmap != heatmap_key {
        renderer.set_heatmap(device, queue, geometry.heatmap.as_ref())?;
        uploaded.heatmap = heatmap_key;
    }
    renderer.set_control_points(
        device,
        queue,
        geometry.control_points,
        geometry.hull_triangles,
        geometry.partition_edges,
    )
}
