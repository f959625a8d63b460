//! The integration tests of `cagefree-editor`, in one test binary: eframe, wgpu and egui_kittest
//! are linked once, and every test that draws shares one lavapipe device ([`gpu`]).
//!
//! - [`app`]: the editor driven like a user through egui_kittest (and its `Editor` model);
//! - [`cli`]: the `cagefree` subcommands, run as processes as a user runs them;
//! - [`golden_images`]: the renderer's images against the golden images of `tests/golden/`;
//! - [`shaders`]: every WGSL file of `shaders/` validated by naga.
//!
//! `cargo test -p cagefree-editor --test editor cli::` runs one module. Every golden image (the
//! renderer's and the editor's panels) is checked by [`golden::check_golden`]; after an intended
//! change, `UPDATE_SNAPSHOTS=1 cargo test -p cagefree-editor --test editor` rewrites the ones that
//! fail (`UPDATE_SNAPSHOTS=force`: all of them); look at them before committing.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers: a panic is the test failing"
)]

mod app;
mod cli;
mod golden;
mod golden_images;
mod gpu;
mod shaders;
