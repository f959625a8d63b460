//! Golden-image regression tests of the renderer, rendered headless with Mesa's software Vulkan
//! driver (lavapipe) so that every machine produces the same pixels; [`crate::golden`] compares
//! them and says how to update them.

use cagefree_core::io::read_mesh;
use cagefree_core::posing::vertex_normals;
use cagefree_core::posing::{BuildOptions, PosedMesh};
use cagefree_core::scene::surrounding_points;
use cagefree_core::{CoordinateMode, HandleMode, Mesh, Scene};
use cagefree_editor::default_model::teapot;
use cagefree_editor::posed_scene::PosedScene;
use cagefree_editor::render::{
    Antialiasing, HeadlessRenderer, OrbitCamera, RenderOptions, SOFTWARE_VULKAN_PACKAGE,
    SceneGeometry, ViewportCallback, ViewportRenderer, overlay,
};
use glam::{DQuat, DVec3, Vec3};
use image::RgbaImage;
use std::sync::Arc;

use crate::golden::{MAX_CHANGED_PIXELS, PIXEL_THRESHOLD, check_golden, repo_root};
use crate::gpu::{self, renderer};

/// Size of every golden image: small keeps the suite fast, large enough to judge by eye.
const SIZE_PX: [u32; 2] = [480, 360];

#[path = "../common/large_mesh.rs"]
mod large_mesh;

/// Control points around `mesh`: the 8 points a new mesh gets in the editor (the hull), then
/// the given mesh vertices (interior points, in that order).
fn cage_points(mesh: &Mesh, interior_vertices: &[usize]) -> Vec<DVec3> {
    let (low, high) = mesh.bounds().unwrap();
    let mut points = surrounding_points(low, high);
    points.extend(interior_vertices.iter().map(|&v| mesh.positions[v]));
    points
}

/// The vertex farthest along `direction`: a spout tip, a lid knob, an ear.
fn extreme_vertex(mesh: &Mesh, direction: DVec3) -> usize {
    (0..mesh.positions.len())
        .max_by(|&a, &b| {
            mesh.positions[a]
                .dot(direction)
                .total_cmp(&mesh.positions[b].dot(direction))
        })
        .unwrap()
}

/// The teapot with its hull corners and two interior points, the spout tip (8) and the lid knob
/// (9), in the paper's coordinates.
fn teapot_cage() -> (PosedMesh, Vec<DVec3>) {
    teapot_cage_in(CoordinateMode::Paper)
}

/// [`teapot_cage`] in coordinate mode `coordinates`.
fn teapot_cage_in(coordinates: CoordinateMode) -> (PosedMesh, Vec<DVec3>) {
    let mesh = teapot();
    let interior = [
        extreme_vertex(&mesh, DVec3::X),
        extreme_vertex(&mesh, DVec3::Y),
    ];
    let points = cage_points(&mesh, &interior);
    let scene = Scene {
        coordinates,
        ..Scene::new(Arc::new(mesh), &points)
    };
    let engine = PosedMesh::for_scene(&scene, &BuildOptions::default()).unwrap();
    (engine, points)
}

/// The top of the teapot's cage twisted and raised, the spout pulled out and up.
fn teapot_targets(points: &[DVec3]) -> Vec<DVec3> {
    let twist = DQuat::from_rotation_y(40_f64.to_radians());
    points
        .iter()
        .enumerate()
        .map(|(index, &p)| match index {
            0..8 if p.y > 0.0 => twist * p + DVec3::new(0.0, 6.0, 0.0),
            8 => p + DVec3::new(8.0, 10.0, 0.0),
            _ => p,
        })
        .collect()
}

fn options_framing(geometry: &SceneGeometry<'_>) -> RenderOptions {
    let aspect_ratio = SIZE_PX[0] as f32 / SIZE_PX[1] as f32;
    let camera = OrbitCamera::framing(geometry.bounding_sphere().unwrap(), aspect_ratio);
    RenderOptions::new(SIZE_PX, camera)
}

fn render(scene: &PosedScene, adjust: impl FnOnce(&mut RenderOptions)) -> RgbaImage {
    let geometry = scene.geometry();
    let mut options = options_framing(&geometry);
    adjust(&mut options);
    renderer().render(&geometry, &options).unwrap()
}

#[test]
fn teapot_rest() {
    let (mut engine, points) = teapot_cage();
    let scene = PosedScene::deformed(&mut engine, &points, HandleMode::Paper).unwrap();
    check_golden("teapot_rest", &render(&scene, |_| {}));
}

#[test]
fn teapot_deformed() {
    let (mut engine, points) = teapot_cage();
    let targets = teapot_targets(&points);
    let scene = PosedScene::deformed(&mut engine, &targets, HandleMode::Paper).unwrap();
    check_golden("teapot_deformed", &render(&scene, |_| {}));
}

/// The same pose in the smooth mode (default locality): the spout bends without the paper
/// mode's creases along partition 1's faces.
#[test]
fn teapot_deformed_smooth() {
    let (mut engine, points) = teapot_cage_in(CoordinateMode::SMOOTH);
    let targets = teapot_targets(&points);
    let scene = PosedScene::deformed(&mut engine, &targets, HandleMode::Paper).unwrap();
    check_golden("teapot_deformed_smooth", &render(&scene, |_| {}));
}

#[test]
fn teapot_wireframe() {
    let (mut engine, points) = teapot_cage();
    let scene = PosedScene::deformed(&mut engine, &points, HandleMode::Paper).unwrap();
    check_golden(
        "teapot_wireframe",
        &render(&scene, |options| options.wireframe = true),
    );
}

/// The coordinate of the spout's control point: hot at the spout, fading towards the body.
fn teapot_heatmap_scene() -> PosedScene {
    let (mut engine, points) = teapot_cage();
    PosedScene::deformed(&mut engine, &points, HandleMode::Paper)
        .unwrap()
        .with_coordinate_heatmap(&engine, 8)
        .unwrap()
}

#[test]
fn teapot_heatmap() {
    check_golden("teapot_heatmap", &render(&teapot_heatmap_scene(), |_| {}));
}

#[test]
fn teapot_partitions() {
    let (mut engine, points) = teapot_cage();
    let scene = PosedScene::deformed(&mut engine, &points, HandleMode::Paper).unwrap();
    check_golden(
        "teapot_partitions",
        &render(&scene, |options| {
            options.partitions = true;
            options.marker_labels = true;
        }),
    );
}

/// The Stanford bunny of tests/data (3,485 vertices, see its README).
#[test]
fn bunny_deformed() {
    let mesh = read_mesh(&repo_root().join("tests/data/bunny.ply")).unwrap();
    let ear = extreme_vertex(&mesh, DVec3::Y);
    let points = cage_points(&mesh, &[ear]);
    let scene = Scene::new(Arc::new(mesh), &points);
    let mut engine = PosedMesh::for_scene(&scene, &BuildOptions::default()).unwrap();
    // The ear pulled up and back, the top of the cage sheared forwards.
    let targets: Vec<DVec3> = points
        .iter()
        .enumerate()
        .map(|(index, &p)| match index {
            0..8 if p.y > 0.0 => p + DVec3::new(0.35, 0.0, 0.0),
            8 => p + DVec3::new(-0.25, 0.35, 0.0),
            _ => p,
        })
        .collect();
    let scene = PosedScene::deformed(&mut engine, &targets, HandleMode::Interpolating).unwrap();
    check_golden("bunny_deformed", &render(&scene, |_| {}));
}

#[test]
fn same_scene_and_options_give_identical_bytes() {
    let scene = teapot_heatmap_scene();
    let geometry = scene.geometry();
    let options = RenderOptions {
        wireframe: true,
        partitions: true,
        marker_labels: true,
        ..options_framing(&geometry)
    };
    let mut renderer = renderer();
    let first = renderer.render(&geometry, &options).unwrap();
    let again = renderer.render(&geometry, &options).unwrap();
    // On a device of its own, as each `cagefree render` has.
    let fresh = HeadlessRenderer::on(gpu::software_device())
        .render(&geometry, &options)
        .unwrap();
    assert!(first.as_raw() == again.as_raw(), "a second render differs");
    assert!(
        first.as_raw() == fresh.as_raw(),
        "a new renderer's render differs"
    );
}

/// Multisampling (the editor's mode) only smooths edges: most pixels stay as in the deterministic
/// render, and some along the silhouettes change.
#[test]
fn msaa_changes_only_edges() {
    let (mut engine, points) = teapot_cage();
    let scene = PosedScene::deformed(&mut engine, &points, HandleMode::Paper).unwrap();
    let geometry = scene.geometry();
    let deterministic = options_framing(&geometry);
    let msaa = RenderOptions {
        antialiasing: Antialiasing::Msaa4x,
        ..deterministic
    };
    let mut renderer = renderer();
    let sharp = renderer.render(&geometry, &deterministic).unwrap();
    let smooth = renderer.render(&geometry, &msaa).unwrap();
    let (changed, _) =
        dify::diff::get_results(sharp, smooth, PIXEL_THRESHOLD, false, None, &None, &None)
            .unwrap_or_default();
    let pixel_count = (SIZE_PX[0] * SIZE_PX[1]) as i32;
    assert!(
        changed > 200 && changed < pixel_count / 20,
        "{changed} of {pixel_count} pixels changed"
    );
}

/// The editor's viewport (an egui paint callback compositing the renderer's target) shows the
/// same image as headless rendering.
#[test]
fn editor_viewport_matches_headless_render() {
    let scene = teapot_heatmap_scene();
    let geometry = scene.geometry();
    let options = options_framing(&geometry);
    let render_state = gpu::render_state();
    ViewportRenderer::install(&render_state, &egui_wgpu::RendererOptions::PREDICTABLE);
    ViewportRenderer::update(&render_state, |scene, device, queue| {
        scene.upload(device, queue, &geometry)
    })
    .unwrap()
    .unwrap();
    let mut harness = egui_kittest::Harness::builder()
        .with_size(egui::vec2(SIZE_PX[0] as f32, SIZE_PX[1] as f32))
        .with_pixels_per_point(1.0)
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            render_state.clone(),
        ))
        .build_ui(|ui| {
            let rect = ui.ctx().content_rect();
            let painter = ui.painter().with_clip_rect(rect);
            painter.add(ViewportCallback::paint_callback(
                rect,
                ui.ctx().pixels_per_point(),
                options,
            ));
            overlay::paint_overlay(&painter, rect, &geometry, &options);
        });
    let in_window = harness.render().unwrap();
    assert!(ViewportRenderer::take_error(&render_state).is_none());
    gpu::assert_no_error();
    let headless = renderer().render(&geometry, &options).unwrap();
    assert_eq!(in_window.dimensions(), headless.dimensions());
    let (changed, diff) = dify::diff::get_results(
        headless,
        in_window.clone(),
        PIXEL_THRESHOLD,
        true,
        None,
        &None,
        &None,
    )
    .unwrap_or_default();
    if changed as usize > MAX_CHANGED_PIXELS {
        // Not a golden image: what the two renders were is left in the build's scratch folder.
        let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
        let (new, diff_path) = (
            dir.join("editor_viewport.new.png"),
            dir.join("editor_viewport.diff.png"),
        );
        in_window.save(&new).unwrap();
        diff.save(&diff_path).unwrap();
        panic!(
            "{changed} pixels differ between the viewport and headless rendering (at most \
             {MAX_CHANGED_PIXELS} may): the viewport's image is {}, the changes in red in {}",
            new.display(),
            diff_path.display()
        );
    }
}

/// The editor's largest case, at rest: a mesh of bunny-sub2's size (557,330 vertices, 1,114,656
/// triangles; generated, the suite reads nothing outside the repository) rendered headless on the
/// software driver, and updated frame by frame through the viewport's renderer as while
/// dragging. `cagefree bench` times both (`render_ms`, `upload_ms`) on any mesh.
#[test]
fn a_mesh_of_bunny_sub2s_size_renders_and_updates() {
    let mesh = large_mesh::large_sphere();
    let positions: Vec<Vec3> = mesh.positions.iter().map(|p| p.as_vec3()).collect();
    let normals = vertex_normals(&positions, &mesh.triangles);
    let geometry = SceneGeometry {
        positions: &positions,
        normals: &normals,
        triangles: &mesh.triangles,
        control_points: &[],
        hull_triangles: &[],
        partition_edges: &[],
        heatmap: None,
    };
    let image = renderer()
        .render(&geometry, &options_framing(&geometry))
        .unwrap();
    let lit = image.pixels().filter(|p| p[0] > 60).count();
    assert!(
        lit > 10_000,
        "the sphere should cover much of the image, {lit} bright pixels"
    );
    update_vertices_as_while_dragging(&geometry);
}

/// The editor's per-frame work while dragging: `update_vertices` through the viewport's scene
/// renderer, then waiting for the GPU to take the data; any error fails the test.
fn update_vertices_as_while_dragging(geometry: &SceneGeometry<'_>) {
    let render_state = gpu::render_state();
    ViewportRenderer::install(&render_state, &egui_wgpu::RendererOptions::PREDICTABLE);
    ViewportRenderer::update(&render_state, |renderer, device, queue| {
        renderer.upload(device, queue, geometry)
    })
    .unwrap()
    .unwrap();
    for _ in 0..3 {
        ViewportRenderer::update(&render_state, |renderer, device, queue| {
            renderer.update_vertices(device, queue, geometry.positions, geometry.normals)
        })
        .unwrap()
        .unwrap();
        render_state.queue.submit([]);
    }
    render_state
        .device
        .poll(wgpu::PollType::wait_indefinitely())
        .unwrap();
    assert!(ViewportRenderer::take_error(&render_state).is_none());
    gpu::assert_no_error();
}

/// Without a Vulkan driver the tests must fail and say what to install. The child process runs
/// one golden test with the Vulkan loader pointed at no driver at all.
#[test]
fn without_a_vulkan_driver_the_failure_names_the_package() {
    if std::env::var_os("CAGEFREE_CHILD_WITHOUT_VULKAN").is_some() {
        return;
    }
    let output = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "golden_images::teapot_rest",
            "--test-threads",
            "1",
        ])
        .env("CAGEFREE_CHILD_WITHOUT_VULKAN", "1")
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .env("WGPU_BACKEND", "vulkan")
        .env_remove("UPDATE_SNAPSHOTS")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&output.stdout) + String::from_utf8_lossy(&output.stderr);
    assert!(
        !output.status.success(),
        "the child passed without a driver:\n{text}"
    );
    assert!(text.contains(SOFTWARE_VULKAN_PACKAGE), "{text}");
}
