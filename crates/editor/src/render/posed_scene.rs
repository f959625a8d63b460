//! A mesh posed by its control points, as owned render input: what the command line and the tests
//! build from `cagefree-core` and lend to the renderer as a [`SceneGeometry`].

use cagefree_core::packed_normal::PackedNormal;
use cagefree_core::{CageError, Deformer, HandleMode, Mesh, PointKind};
use glam::{DVec3, Vec3};

use super::RenderError;
use super::scene_geometry::{Heatmap, Marker, MarkerKind, SceneGeometry};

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
    /// `mesh` deformed by eq. 2 with the control points moved to `targets` (one per point of
    /// `deformer`); the markers stand at the targets.
    pub fn deformed(
        mesh: &Mesh,
        deformer: &Deformer,
        targets: &[DVec3],
        mode: HandleMode,
    ) -> Result<Self, CageError> {
        let mut positions = vec![Vec3::ZERO; mesh.positions.len()];
        deformer.deform_into(targets, mode, &mut positions)?;
        let normals = cagefree_core::normals::vertex_normals(&positions, &mesh.triangles);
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
            triangles: mesh.triangles.clone(),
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
        deformer: &Deformer,
        point: usize,
    ) -> Result<Self, RenderError> {
        let count = self.markers.len();
        let Some(marker) = self.markers.get_mut(point) else {
            return Err(RenderError::InvalidGeometry(format!(
                "there is no control point {point}: the scene has {count}, numbered from 0"
            )));
        };
        marker.kind = MarkerKind::Selected;
        let values: Vec<f32> = deformer
            .coordinates()
            .column(point)
            .into_iter()
            .map(|alpha| alpha as f32)
            .collect();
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
