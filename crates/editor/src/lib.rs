//! The cagefree editor and command line.

pub mod app;
pub mod cli;
pub mod default_model;
pub mod posed_scene;
pub mod render;
pub mod runtime_dir;
