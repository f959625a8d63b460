//! `cagefree render`: a scene's deformed pose as a PNG or JPEG, without a window or display.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use cagefree_core::io::write_atomically;
use image::ImageEncoder as _;

use super::loaded_scene::LoadedScene;
use super::output_file::require_extension;

use super::animate::animation_of;
use crate::posed_scene::PosedScene;
use crate::render::{AdapterChoice, HeadlessRenderer, OrbitCamera, RenderOptions};

#[derive(Clone, Debug, clap::Args)]
pub struct RenderArgs {
    /// The scene file (JSON) to render in its deformed pose.
    #[arg(long, value_name = "S.json")]
    pub scene: PathBuf,
    /// Where to write the image: .png, or .jpg / .jpeg for JPEG.
    #[arg(long, value_name = "shot.png")]
    pub out: PathBuf,
    /// Image size in pixels.
    #[arg(long, value_name = "WxH", default_value = "1280x960", value_parser = parse_size)]
    pub size: [u32; 2],
    /// Colour the mesh by the coordinate of control point I (numbered from 0), with a legend.
    #[arg(long, value_name = "I")]
    pub heatmap: Option<usize>,
    /// Show the hull faces and the partition-1 cell edges.
    #[arg(long)]
    pub partitions: bool,
    /// Draw the mesh's edges.
    #[arg(long)]
    pub wireframe: bool,
    /// Write each control point's number next to it.
    #[arg(long)]
    pub labels: bool,
    /// Camera angles in degrees and distance in scene units; by default the scene is framed from
    /// yaw 30, pitch 20.
    #[arg(long, value_name = "yaw,pitch,distance", value_parser = parse_camera)]
    pub camera: Option<CameraPlacement>,
    /// Render the pose of the scene's animation at this time in seconds instead of its deformed
    /// pose (before the first key or after the last, that key's pose).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true, value_parser = parse_time)]
    pub time: Option<f64>,
}

/// The `--camera` argument: where the camera orbits, looking at the scene's centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraPlacement {
    pub yaw_deg: f32,
    pub pitch_deg: f32,
    pub distance: f32,
}

pub fn run(args: &RenderArgs) -> anyhow::Result<()> {
    let format = image_format(&args.out)?;
    let LoadedScene {
        scene, mut engine, ..
    } = LoadedScene::open_to_write(&args.scene, &args.out)?;
    let targets = match args.time {
        None => scene.deformed_points(),
        Some(time_s) => animation_of(&scene, &args.scene)?.sample(time_s),
    };
    let mut posed = PosedScene::deformed(&mut engine, &targets, scene.handles)?;
    if let Some(point) = args.heatmap {
        posed = posed
            .with_coordinate_heatmap(&engine, point)
            .context("--heatmap")?;
    }
    let geometry = posed.geometry();
    let sphere = geometry
        .bounding_sphere()
        .context("the scene has neither mesh vertices nor control points to show")?;
    let aspect_ratio = args.size[0] as f32 / args.size[1] as f32;
    let mut camera = OrbitCamera::framing(sphere, aspect_ratio);
    if let Some(placement) = args.camera {
        camera.yaw_deg = placement.yaw_deg;
        camera.pitch_deg = placement.pitch_deg;
        camera.distance = placement.distance;
    }
    let options = RenderOptions {
        wireframe: args.wireframe,
        partitions: args.partitions,
        marker_labels: args.labels,
        ..RenderOptions::new(args.size, camera)
    };
    let image = HeadlessRenderer::new(AdapterChoice::Fastest)?.render(&geometry, &options)?;
    write_image(&image, format, &args.out)
        .with_context(|| format!("cannot write {}", args.out.display()))?;
    Ok(())
}

/// The image format `--out` names by its extension: PNG or JPEG.
fn image_format(out: &Path) -> anyhow::Result<image::ImageFormat> {
    const EXTENSIONS: [&str; 3] = ["png", "jpg", "jpeg"];
    require_extension(out, &EXTENSIONS, "the image")?;
    Ok(image::ImageFormat::from_path(out)?)
}

/// JPEG quality: high enough that the mesh's edges and the legend's text stay clean.
const JPEG_QUALITY: u8 = 92;

/// Encodes the image in `format` and writes it atomically (an interrupted render keeps the old
/// image). JPEG has no alpha, so the image is flattened to RGB, as the background is opaque.
fn write_image(
    image: &image::RgbaImage,
    format: image::ImageFormat,
    out: &Path,
) -> anyhow::Result<()> {
    let (width, height) = image.dimensions();
    write_atomically(out, |file| -> anyhow::Result<()> {
        if format == image::ImageFormat::Jpeg {
            let rgb = image::DynamicImage::ImageRgba8(image.clone()).into_rgb8();
            image::codecs::jpeg::JpegEncoder::new_with_quality(file, JPEG_QUALITY).write_image(
                &rgb,
                width,
                height,
                image::ExtendedColorType::Rgb8,
            )?;
        } else {
            image::codecs::png::PngEncoder::new(file).write_image(
                image,
                width,
                height,
                image::ExtendedColorType::Rgba8,
            )?;
        }
        Ok(())
    })
}

fn parse_size(text: &str) -> Result<[u32; 2], String> {
    let parse = |side: &str| side.trim().parse::<u32>().ok().filter(|&px| px > 0);
    text.split_once(['x', 'X'])
        .and_then(|(width, height)| Some([parse(width)?, parse(height)?]))
        .ok_or_else(|| format!("expected WIDTHxHEIGHT in pixels, e.g. 1280x960, not `{text}`"))
}

fn parse_time(text: &str) -> Result<f64, String> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|time_s| time_s.is_finite())
        .ok_or_else(|| format!("expected a time in seconds, e.g. 1.5, not `{text}`"))
}

fn parse_camera(text: &str) -> Result<CameraPlacement, String> {
    let values: Vec<f32> = text
        .split(',')
        .map(|v| v.trim().parse::<f32>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("expected yaw,pitch,distance as numbers, e.g. 30,20,5: {e}"))?;
    match values[..] {
        [yaw_deg, pitch_deg, distance]
            if values.iter().all(|v| v.is_finite()) && distance > 0.0 =>
        {
            Ok(CameraPlacement {
                yaw_deg,
                pitch_deg,
                distance,
            })
        }
        _ => Err(format!(
            "expected yaw,pitch,distance (degrees, degrees, a positive distance), e.g. 30,20,5, \
             not `{text}`"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn size_parses_width_by_height() {
        assert_eq!(parse_size("480x360"), Ok([480, 360]));
        assert!(parse_size("480").is_err());
        assert!(parse_size("0x360").is_err());
        assert!(parse_size("axb").is_err());
    }

    #[test]
    fn time_parses_finite_seconds() {
        assert_eq!(parse_time("1.25"), Ok(1.25));
        assert_eq!(parse_time("-2"), Ok(-2.0));
        assert!(parse_time("inf").is_err());
        assert!(parse_time("NaN").is_err());
        assert!(parse_time("1s").is_err());
    }

    #[test]
    fn camera_parses_three_numbers_with_positive_distance() {
        assert_eq!(
            parse_camera("30,-10,4.5"),
            Ok(CameraPlacement {
                yaw_deg: 30.0,
                pitch_deg: -10.0,
                distance: 4.5
            })
        );
        assert!(parse_camera("30,10").is_err());
        assert!(parse_camera("30,10,0").is_err());
        assert!(parse_camera("30,10,nan").is_err());
    }
}
