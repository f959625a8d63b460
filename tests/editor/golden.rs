//! The one golden-image check of the suite, for the renderer's images and the editor's panels
//! alike: egui_kittest's snapshot comparison (dify's perceptual per-pixel diff, anti-aliasing
//! aware) against `tests/golden/<name>.png`.
//!
//! A failing comparison leaves `<name>.new.png` (this run's image) and `<name>.diff.png` (the
//! changed pixels in red) beside the golden image. After checking that a change is intended,
//! `UPDATE_SNAPSHOTS=1 cargo test -p cagefree-editor --test editor` replaces the golden images
//! that fail (`UPDATE_SNAPSHOTS=force` rewrites all of them); look at them before committing.

use std::path::{Path, PathBuf};

use egui_kittest::SnapshotOptions;
use image::RgbaImage;

/// dify's per-pixel perceptual (YIQ) difference above which a pixel counts as changed; the value
/// egui's own snapshot tests use.
pub const PIXEL_THRESHOLD: f32 = 0.6;

/// Changed pixels tolerated in a 480 x 360 golden image (0.1% of it), for another Mesa or LLVM
/// version rounding a few edge pixels differently. A real regression changes far more.
pub const MAX_CHANGED_PIXELS: usize = 172;

pub fn repo_root() -> PathBuf {
    let editor_crate = Path::new(env!("CARGO_MANIFEST_DIR"));
    editor_crate.ancestors().nth(2).unwrap().to_path_buf()
}

pub fn golden_dir() -> PathBuf {
    repo_root().join("tests/golden")
}

/// Compares `image` with the golden image `name`, tolerating [`MAX_CHANGED_PIXELS`].
#[track_caller]
pub fn check_golden(name: &str, image: &RgbaImage) {
    check_golden_within(name, image, MAX_CHANGED_PIXELS);
}

/// Compares `image` with the golden image `name`, tolerating `max_changed_pixels`; under
/// `UPDATE_SNAPSHOTS` replaces the golden image instead when it fails.
#[track_caller]
pub fn check_golden_within(name: &str, image: &RgbaImage, max_changed_pixels: usize) {
    let dir = golden_dir();
    let options = SnapshotOptions::new()
        .threshold(PIXEL_THRESHOLD)
        .max_failed_pixels(max_changed_pixels)
        .output_path(&dir);
    if let Err(error) = egui_kittest::try_image_snapshot_options(image, name, &options) {
        let left: Vec<String> = [("new", "this run's image"), ("diff", "changes in red")]
            .into_iter()
            .map(|(kind, what)| (dir.join(format!("{name}.{kind}.png")), what))
            .filter(|(path, _)| path.exists())
            .map(|(path, what)| format!("{} ({what})", path.display()))
            .collect();
        // libtest names each test's thread after the test: the filter that reruns just it.
        let thread = std::thread::current();
        let test = thread
            .name()
            .filter(|name| name.contains("::"))
            .unwrap_or(name);
        panic!(
            "{error}\n  Left to look at: {}. If the change is intended, update the golden image \
             with `UPDATE_SNAPSHOTS=1 cargo test -p cagefree-editor --test editor -- {test}` and \
             look at it before committing.",
            left.join(", "),
        );
    }
}
