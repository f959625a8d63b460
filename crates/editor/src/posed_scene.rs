//! A mesh posed by its control points, as owned render input: what the command line and the tests
//! take from the posing engine and lend to the renderer as a [`SceneGeometry`] (the renderer
//! itself sees geometry only).

use cagefree_core::posing::{Frame, PackedNormal, PointKind, PosedMesh, Summation};
use cagefree_core::{DeformationError, HandleMode};
use glam::{DVec3, Vec3};

use crate::render::colormap::zero_to_max;
use crate::render::{GeometryError, Heatmap, Marker, MarkerKind, RenderError, SceneGeometry};

/// Per-vertex values shown through the colormap, owned.
#[derive(Clone, Debug, PartialEq)]
pub struct HeatmapValues {
    pub values: Vec<f32>,
    pub value_range: [f32; 2],
    pub label: String,
}

impl HeatmapValues {
    /// The coordinate of control point `point` at every vertex (its influence, eq. 6), in the
    /// engine's vertex order, scaled from 0 to its largest value; `None` past the last point.
    pub fn of_coordinate(engine: &PosedMesh, point: usize) -> Option<Self> {
        if point >= engine.points().len() {
            return None;
        }
        let mut values = Vec::new();
        engine.column_f32_into(point, &mut values);
        Some(Self {
            value_range: zero_to_max(values.iter().copied()),
            values,
            label: format!("coordinate of point {point}"),
        })
    }

    /// Lent to the renderer.
    pub fn as_heatmap(&self) -> Heatmap<'_> {
        Heatmap {
            values: &self.values,
            value_range: self.value_range,
            label: &self.label,
        }
    }
}

/// A marker at each of `targets` (one per control point), labelled with its number, of the
/// kind the engine gives the point (hull or interior; hull while there is no engine yet).
pub fn point_markers(engine: Option<&PosedMesh>, targets: &[DVec3]) -> Vec<Marker> {
    targets
        .iter()
        .enumerate()
        .map(|(index, target)| Marker {
            position: target.as_vec3(),
            kind: match engine.map(|engine| engine.point_kind(index)) {
                Some(PointKind::Interior) => MarkerKind::Interior,
                Some(PointKind::Hull) | None => MarkerKind::Hull,
            },
            label: index as u32,
        })
        .collect()
}

#[derive(Clone, Debug, PartialEq)]
pub struct PosedScene {
    pub positions: Vec<Vec3>,
    pub normals: Vec<PackedNormal>,
    pub triangles: Vec<[u32; 3]>,
    pub markers: Vec<Marker>,
    pub hull_triangles: Vec<[u32; 3]>,
    pub partition_edges: Vec<[u32; 2]>,
    pub heatmap: Option<HeatmapValues>,
}

impl PosedScene {
    /// The engine's mesh deformed by eq. 2 (its full sum) with the control points moved to
    /// `targets` (one per point); the markers stand at the targets. Vertices are in the
    /// engine's order.
    pub fn deformed(
        engine: &mut PosedMesh,
        targets: &[DVec3],
        mode: HandleMode,
    ) -> Result<Self, DeformationError> {
        let mut frame = Frame::default();
        engine.pose(targets, mode, Summation::Full, &mut frame)?;
        let (positions, normals) = frame.into_parts();
        let markers = point_markers(Some(engine), targets);
        Ok(Self {
            positions,
            normals,
            triangles: engine.triangles().to_vec(),
            markers,
            hull_triangles: engine.hull_triangles().to_vec(),
            partition_edges: engine.partition_edges(),
            heatmap: None,
        })
    }

    /// Colours the mesh by the coordinate of control point `point` (its influence, eq. 6), scaled
    /// from 0 to the largest value, and marks that point as selected.
    pub fn with_coordinate_heatmap(
        mut self,
        engine: &PosedMesh,
        point: usize,
    ) -> Result<Self, RenderError> {
        let count = self.markers.len();
        let (Some(marker), Some(heatmap)) = (
            self.markers.get_mut(point),
            HeatmapValues::of_coordinate(engine, point),
        ) else {
            return Err(GeometryError::NoSuchPoint { point, count }.into());
        };
        marker.kind = MarkerKind::Selected;
        self.heatmap = Some(heatmap);
        Ok(self)
    }

    pub fn geometry(&self) -> SceneGeometry<'_> {
        SceneGeometry {
            positions: &self.positions,
            normals: &self.normals,
            triangles: &self.triangles,
            control_points: &self.markers,
            hull_triangles: &self.hull_triangles,
            partition_edges: &self.partition_edges,
            heatmap: self.heatmap.as_ref().map(HeatmapValues::as_heatmap),
        }
    }
}
