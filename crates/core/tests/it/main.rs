//! The mesh files through the public API (`cagefree_core::io`): one test binary for all of
//! them, so that a change to the core links one binary here rather than seven.

mod io_errors;
mod io_formats;
mod io_fuzz_regressions;
mod io_gltf;
mod io_hostile_inputs;
mod io_models;
mod io_roundtrip;
