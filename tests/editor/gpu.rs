//! The one lavapipe device of the test binary. Creating a Vulkan device costs time and memory
//! (lavapipe starts its rasterizer threads per device), so the headless renderer of the golden
//! images and the egui_kittest harnesses that draw all run on this one, from any test thread.
//!
//! The device keeps the first wgpu error in one slot whoever caused it ([`assert_no_error`]):
//! a test that checks may see an error of a test running beside it, which fails the run
//! either way.

use std::sync::OnceLock;

use cagefree_editor::render::{
    AdapterChoice, GpuContext, HeadlessRenderer, SOFTWARE_VULKAN_PACKAGE,
};

/// The shared device, created by the first test that needs it. Without lavapipe every test that
/// draws fails naming the package that provides it: never a skip.
pub fn gpu() -> &'static GpuContext {
    static GPU: OnceLock<GpuContext> = OnceLock::new();
    GPU.get_or_init(software_device)
}

/// A device of its own, for the test that checks that a new device renders the same bytes.
pub fn software_device() -> GpuContext {
    GpuContext::new(AdapterChoice::Software).unwrap_or_else(|error| {
        panic!("the tests render with lavapipe ({SOFTWARE_VULKAN_PACKAGE}): {error}")
    })
}

/// A headless renderer (its own pipelines and buffers) on the shared device.
pub fn renderer() -> HeadlessRenderer {
    HeadlessRenderer::on(gpu().clone())
}

/// The shared device as egui_wgpu is handed an existing one.
pub fn wgpu_setup() -> egui_wgpu::WgpuSetup {
    let gpu = gpu();
    egui_wgpu::WgpuSetup::Existing(egui_wgpu::WgpuSetupExisting {
        instance: gpu.instance.clone(),
        adapter: gpu.adapter.clone(),
        device: gpu.device.clone(),
        queue: gpu.queue.clone(),
    })
}

/// A fresh egui render state (its own egui renderer and textures) on the shared device, for one
/// harness: `WgpuTestRenderer::from_render_state` refuses one that drew before.
pub fn render_state() -> egui_wgpu::RenderState {
    egui_kittest::wgpu::create_render_state(wgpu_setup(), egui_wgpu::RendererOptions::PREDICTABLE)
}

/// Fails if wgpu reported an error on the shared device since the last look; wgpu's errors go
/// to the device's slot instead of panicking, so a test that drew through a harness looks.
pub fn assert_no_error() {
    if let Some(error) = gpu().take_error() {
        panic!("wgpu reported an error on the shared device: {error}");
    }
}
