//! A mesh posed by its control points, as owned render input: what the command line and the tests
//! take from the posing engine and lend to the renderer as a [`SceneGeometry`] (the renderer
//! itself sees geometry only).

use cagefree_core::packed_normal::PackedNormal;
use cagefree_core::posing::{Frame, PosedMesh, Summation};
use cagefree_core::{CageError, HandleMode, PointKind};
use glam::{DVec3, Vec3};

use crate::render::{Heatmap, Marker, MarkerKind, RenderError, SceneGeometry};

/// Per-vertex values shown through the colormap, owned.
#[derive(Clone, Debug, PartialEq)]
pub struct HeatmapValues {
    pub values: Vec<f32>,
    pub value_range: [f32; 2],
    pub label: String,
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
    ) -> Result<Self, CageError> {
        let mut frame = Frame::default();
        engine.pose(targets, mode, Summation::Full, &mut frame)?;
        let (positions, normals) = frame.into_parts();
        let deformer = engine.deformer();
        let markers = targets
            .iter()
            .enumerate()
            .map(|(index, target)| Marker {
                position: target.as_vec3(),
                kind: match deformer.point_kind(index) {
                    PointKind::Hull => MarkerKind::Hull,
                    PointKind::Interior => MarkerKind::Interior,
                },
                label: index as u32,
            })
            .collect();
        Ok(Self {
            positions,
            normals,
            triangles: engine.triangles().to_vec(),
            markers,
            hull_triangles: deformer.hull_triangles().to_vec(),
            partition_edges: deformer.partition_edges(),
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
        let Some(marker) = self.markers.get_mut(point) else {
            return Err(RenderError::InvalidGeometry(format!(
                "there is no control point {point}: the scene has {count}, numbered from 0"
            )));
        };
        marker.kind = MarkerKind::Selected;
        // In the engine's vertex order, which is the positions'.
        let mut values = Vec::new();
        engine
            .deformer()
            .coordinates()
            .column_f32_into(point, &mut values);
        let max = values.iter().copied().fold(0.0_f32, f32::max);
        self.heatmap = Some(HeatmapValues {
            values,
            value_range: [0.0, if max > 0.0 { max } else { 1.0 }],
            label: format!("coordinate of point {point}"),
        });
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
            heatmap: self.heatmap.as_ref().map(|h| Heatmap {
                values: &h.values,
                value_range: h.value_range,
                label: &h.label,
            }),
        }
    }
}
