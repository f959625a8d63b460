//! `cagefree render`: the image formats.

use super::{cagefree, stderr_line, write_args, write_command, write_scene};

#[test]
fn render_writes_jpeg_for_jpg_and_refuses_other_extensions() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "paper");
    let out = dir.path().join("shot.jpg");
    let mut args = write_args("render", &scene, &out);
    args.extend(["--size", "64x48"]);
    let output = cagefree(&args);
    assert!(output.status.success(), "{output:?}");
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(
        &bytes[..3],
        [0xFF, 0xD8, 0xFF],
        "JPEG's start-of-image marker"
    );
    let decoded = image::load_from_memory(&bytes).unwrap();
    assert_eq!((decoded.width(), decoded.height()), (64, 48));

    let output = write_command("render", &scene, &dir.path().join("shot.bmp"));
    let line = stderr_line(&output);
    assert!(line.contains(".png or .jpg or .jpeg"), "{line}");
}
