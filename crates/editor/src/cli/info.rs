//! `cagefree info`: the structure of a scene's partitions.

use super::loaded_scene::LoadedScene;
use cagefree_core::posing::{POOR_CELL_QUALITY, PointKind};
use serde::Serialize;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct InfoArgs {
    /// Scene file (JSON).
    #[arg(long)]
    pub scene: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Serialize)]
pub struct SceneInfo {
    pub mesh: String,
    pub mesh_vertices: usize,
    pub control_points: usize,
    pub hull_points: Vec<usize>,
    pub interior_points: Vec<usize>,
    /// Convexes of partition 0 (the hull) and partition 1.
    pub convexes_per_partition: [usize; 2],
    pub vertices_outside_hull: usize,
    /// The lowest shape quality of partition 1's cells (1 for a regular tetrahedron, 0 for a
    /// flat one); `null` while partition 1 is the hull itself.
    pub worst_cell_quality: Option<f64>,
    pub coordinates_bytes: usize,
    pub handles: &'static str,
    /// `"paper"` or `"smooth"`, as the scene's `"coordinates"`.
    pub coordinates: &'static str,
    /// The smooth mode's γ (absent in the paper's mode).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub locality: Option<f64>,
}

impl SceneInfo {
    pub fn of(loaded: &LoadedScene) -> Self {
        let engine = &loaded.engine;
        let points = 0..engine.points().len();
        let of_kind = |kind| {
            points
                .clone()
                .filter(|&i| engine.point_kind(i) == kind)
                .collect()
        };
        Self {
            mesh: loaded.mesh_path.display().to_string(),
            mesh_vertices: engine.vertex_count(),
            control_points: engine.points().len(),
            hull_points: of_kind(PointKind::Hull),
            interior_points: of_kind(PointKind::Interior),
            convexes_per_partition: [1, engine.convex_count() - 1],
            vertices_outside_hull: engine.outside_count(),
            worst_cell_quality: engine.worst_cell_quality(),
            coordinates_bytes: engine.coordinates_memory_bytes(),
            handles: loaded.scene.handles.name(),
            coordinates: engine.coordinate_mode().name(),
            locality: engine
                .coordinate_mode()
                .locality()
                .map(|locality| locality.get()),
        }
    }

    fn text(&self) -> String {
        let list = |v: &[usize]| {
            v.iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        };
        let quality = self.worst_cell_quality.map_or_else(
            || "- (partition 1 is the hull)".to_owned(),
            |q| format!("{q:.3}"),
        );
        let mut text = format!(
            "mesh: {} ({} vertices)\ncontrol points: {}\nhull points ({}): {}\ninterior points ({}): {}\nconvexes: partition 0: {}, partition 1: {} (total {})\nworst cell quality: {}\nvertices outside the hull: {}\ncoordinates: {}{} ({:.1} MiB)\nhandles: {}",
            self.mesh,
            self.mesh_vertices,
            self.control_points,
            self.hull_points.len(),
            list(&self.hull_points),
            self.interior_points.len(),
            list(&self.interior_points),
            self.convexes_per_partition[0],
            self.convexes_per_partition[1],
            self.convexes_per_partition.iter().sum::<usize>(),
            quality,
            self.vertices_outside_hull,
            self.coordinates,
            self.locality
                .map_or_else(String::new, |locality| format!(", locality {locality}")),
            self.coordinates_bytes as f64 / (1024.0 * 1024.0),
            self.handles,
        );
        // The smooth coordinates do not read the cells.
        if self.locality.is_none()
            && self
                .worst_cell_quality
                .is_some_and(|q| q < POOR_CELL_QUALITY)
        {
            text.push_str(&format!("\nwarning: a cell of partition 1 is poorly shaped (quality below {POOR_CELL_QUALITY}): coordinates ramp steeply across it; move interior points away from the hull's faces and from each other"));
        }
        if self.vertices_outside_hull > 0 {
            text.push_str(match self.coordinates {
                "paper" => "\nwarning: vertices outside the hull follow the hull's mean value coordinates alone; add control points around them",
                _ => "\nwarning: vertices outside the hull follow an extension of the coordinates (their weights can be negative); add control points around them",
            });
        }
        text
    }
}

pub fn run(args: &InfoArgs) -> anyhow::Result<String> {
    let info = SceneInfo::of(&LoadedScene::open(&args.scene)?);
    Ok(if args.json {
        serde_json::to_string_pretty(&info)?
    } else {
        info.text()
    })
}
