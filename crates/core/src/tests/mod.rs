//! Tests of the core's internals through several modules at once: seeded property tests of the
//! partitions and coordinates, incremental edits, near-degenerate insertions, unit independence,
//! animation keys and the animation export. Unit tests rather than integration tests, so that
//! they reach the modules that are not public and add no test binary of their own.

mod animation_keys;
mod common;
mod coordinates_properties;
mod incremental_edits;
mod io_gltf_animation;
mod near_degenerate_insertion;
mod unit_independence;
