//! The 3D view: camera navigation, hovering, inserting points on the surface, dragging them,
//! the context menu, and handing the shape to the renderer.
//!
//! The parts: this module draws the view and hands the shape to the renderer (the view's state
//! is `model::viewport`); `pointer_input` turns the pointer into camera moves, clicks, point
//! drags and the context menu.

mod pointer_input;

use pointer_input::handle_input;

use egui::{Rect, Sense};
use glam::{Vec2, Vec3};

use super::posing_ui::paint_posing;
use crate::app::model::editor::Editor;
use crate::app::model::mirror::Partner;
use crate::app::model::screen_rect::ScreenRect;
use crate::app::model::view_settings::ViewSettings;
use crate::app::model::viewport::{HeatmapKey, Partitions, Uploaded, Viewport};
use crate::posed_scene::point_markers;
use crate::render::{
    Marker, MarkerKind, RenderOptions, SceneGeometry, ViewportCallback, ViewportRenderer,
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

/// Where the view is on screen, in egui's types.
impl Viewport {
    pub fn rect(&self) -> Rect {
        Rect::from(self.rect)
    }

    /// Where `point` appears on screen, in points; `None` behind the eye.
    pub fn screen_position(&self, point: Vec3) -> Option<egui::Pos2> {
        let at = self.camera.pixel_from_world(point, self.size_pt)?;
        Some(self.rect().min + egui::vec2(at.x, at.y))
    }
}

/// Markers for the document's points: kind from the engine (or unpaired, with the mirror on),
/// selection and hover on top.
fn markers(editor: &Editor, hovered: Option<usize>) -> Vec<Marker> {
    let document = editor.document();
    let engine = editor.solver().engine(document);
    let partners = editor
        .tools()
        .mirror
        .reflection()
        .map(|reflection| reflection.partners(&document.rest_points()));
    let mut markers = point_markers(engine, &document.deformed_points());
    for (index, marker) in markers.iter_mut().enumerate() {
        if editor.selected().contains(index) {
            marker.kind = MarkerKind::Selected;
        } else if hovered == Some(index) {
            marker.kind = MarkerKind::Hovered;
        } else if partners.as_ref().map(|p| p[index]) == Some(Partner::Unpaired) {
            marker.kind = MarkerKind::Unpaired;
        }
    }
    markers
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
    viewport.rect = ScreenRect::from(rect);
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
    let engine = editor.solver().engine(editor.document());
    let partitions = match engine {
        Some(engine) if settings.partitions => viewport.partitions.of(engine),
        _ => &Partitions::default(),
    };
    let shape = editor.solver().shape();
    let geometry = SceneGeometry {
        positions: shape.positions(),
        normals: shape.normals(),
        triangles: &shape.triangles,
        control_points: &markers,
        hull_triangles: &partitions.hull_triangles,
        partition_edges: &partitions.partition_edges,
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
