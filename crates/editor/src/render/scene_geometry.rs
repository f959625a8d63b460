//! What the renderer draws, as plain borrowed data: the caller keeps ownership, the renderer only
//! copies it to the GPU.

use cagefree_core::posing::PackedNormal;
use glam::Vec3;

use super::camera::BoundingSphere;
use super::error::{GeometryError, RenderError};

/// How a control point is drawn; `Selected` and `Hovered` win over the point's partition role.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MarkerKind {
    /// A vertex of the convex hull (partition 0).
    Hull,
    /// A point inside the hull, refining partition 1.
    Interior,
    Selected,
    Hovered,
    /// With the mirror on: nothing lies at its mirror image.
    Unpaired,
}

/// One control point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Marker {
    pub position: Vec3,
    pub kind: MarkerKind,
    /// Shown next to the marker when labels are on; the control point's number.
    pub label: u32,
}

/// A per-vertex scalar shown through the colormap, with its legend.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heatmap<'a> {
    /// One value per mesh vertex.
    pub values: &'a [f32],
    /// Values mapped to the two ends of the colormap; others are clamped.
    pub value_range: [f32; 2],
    /// The legend's title, e.g. "coordinate of point 3".
    pub label: &'a str,
}

/// Everything in one frame of the 3D view.
#[derive(Clone, Copy, Debug)]
pub struct SceneGeometry<'a> {
    pub positions: &'a [Vec3],
    /// One unit normal per position, packed (octahedral).
    pub normals: &'a [PackedNormal],
    pub triangles: &'a [[u32; 3]],
    pub control_points: &'a [Marker],
    /// Faces of the control points' convex hull, as indices into `control_points`.
    pub hull_triangles: &'a [[u32; 3]],
    /// Edges of the partition-1 cells, as indices into `control_points`.
    pub partition_edges: &'a [[u32; 2]],
    pub heatmap: Option<Heatmap<'a>>,
}

impl SceneGeometry<'_> {
    /// The sphere around the mesh and the control points, for framing the camera.
    pub fn bounding_sphere(&self) -> Option<BoundingSphere> {
        let points: Vec<Vec3> = self.control_points.iter().map(|m| m.position).collect();
        BoundingSphere::around_mesh_and_points(self.positions, &points)
    }

    /// Checks every index and length, so that bad input gives an error instead of garbage on
    /// screen.
    pub fn validate(&self) -> Result<(), RenderError> {
        validate_mesh(self.positions, self.normals, self.triangles)?;
        validate_control_points(
            self.control_points.len(),
            self.hull_triangles,
            self.partition_edges,
        )?;
        if let Some(heatmap) = &self.heatmap {
            validate_heatmap(heatmap, self.positions.len())?;
        }
        Ok(())
    }
}

/// Checks that there is one normal per position and that triangles index existing vertices.
pub(super) fn validate_mesh(
    positions: &[Vec3],
    normals: &[PackedNormal],
    triangles: &[[u32; 3]],
) -> Result<(), RenderError> {
    if normals.len() != positions.len() {
        return Err(GeometryError::NormalCount {
            normals: normals.len(),
            positions: positions.len(),
        }
        .into());
    }
    // The wireframe draws six indices per triangle, counted in u32.
    if triangles.len() > (u32::MAX / 6) as usize {
        return Err(GeometryError::TooManyTriangles {
            triangles: triangles.len(),
            max: (u32::MAX / 6) as usize,
        }
        .into());
    }
    check_indices("triangle", triangles.iter().flatten(), positions.len())
}

/// Checks that hull faces and partition edges index existing control points.
pub(super) fn validate_control_points(
    control_point_count: usize,
    hull_triangles: &[[u32; 3]],
    partition_edges: &[[u32; 2]],
) -> Result<(), RenderError> {
    check_indices(
        "hull triangle",
        hull_triangles.iter().flatten(),
        control_point_count,
    )?;
    check_indices(
        "partition edge",
        partition_edges.iter().flatten(),
        control_point_count,
    )
}

/// Checks that there is one value per vertex and a usable range.
pub(super) fn validate_heatmap(
    heatmap: &Heatmap<'_>,
    vertex_count: usize,
) -> Result<(), RenderError> {
    if heatmap.values.len() != vertex_count {
        return Err(GeometryError::HeatmapValueCount {
            values: heatmap.values.len(),
            vertices: vertex_count,
        }
        .into());
    }
    let [low, high] = heatmap.value_range;
    if !(low.is_finite() && high.is_finite() && low < high) {
        return Err(GeometryError::HeatmapRange { low, high }.into());
    }
    Ok(())
}

fn check_indices<'a>(
    what: &'static str,
    indices: impl Iterator<Item = &'a u32>,
    count: usize,
) -> Result<(), RenderError> {
    match indices.copied().find(|&i| i as usize >= count) {
        Some(index) => Err(GeometryError::DanglingIndex { what, index, count }.into()),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cagefree_core::posing::PACKED_Z;

    const POSITIONS: [Vec3; 3] = [Vec3::ZERO, Vec3::X, Vec3::Y];
    const NORMALS: [PackedNormal; 3] = [PACKED_Z; 3];

    fn markers(count: usize) -> Vec<Marker> {
        (0..count)
            .map(|i| Marker {
                position: Vec3::splat(i as f32),
                kind: MarkerKind::Hull,
                label: i as u32,
            })
            .collect()
    }

    fn scene<'a>(markers: &'a [Marker], triangles: &'a [[u32; 3]]) -> SceneGeometry<'a> {
        SceneGeometry {
            positions: &POSITIONS,
            normals: &NORMALS,
            triangles,
            control_points: markers,
            hull_triangles: &[],
            partition_edges: &[],
            heatmap: None,
        }
    }

    fn message(result: Result<(), RenderError>) -> String {
        result.unwrap_err().to_string()
    }

    #[test]
    fn a_consistent_scene_is_valid() {
        let markers = markers(4);
        let geometry = SceneGeometry {
            hull_triangles: &[[0, 1, 2], [0, 2, 3]],
            partition_edges: &[[0, 3]],
            ..scene(&markers, &[[0, 1, 2]])
        };
        geometry.validate().unwrap();
    }

    #[test]
    fn dangling_indices_are_errors_that_name_the_index() {
        let markers = markers(2);
        assert!(message(scene(&markers, &[[0, 1, 3]]).validate()).contains("vertex 3"));
        let hull = SceneGeometry {
            hull_triangles: &[[0, 1, 2]],
            ..scene(&markers, &[])
        };
        assert!(message(hull.validate()).contains("hull triangle"));
        let edges = SceneGeometry {
            partition_edges: &[[0, 5]],
            ..scene(&markers, &[])
        };
        assert!(message(edges.validate()).contains("partition edge"));
    }

    #[test]
    fn normals_and_heatmap_must_match_the_vertex_count() {
        let normals = SceneGeometry {
            normals: &NORMALS[..2],
            ..scene(&[], &[])
        };
        assert!(message(normals.validate()).contains("2 normals for 3 positions"));
        let values = [0.0, 1.0];
        let short = SceneGeometry {
            heatmap: Some(Heatmap {
                values: &values,
                value_range: [0.0, 1.0],
                label: "",
            }),
            ..scene(&[], &[])
        };
        assert!(message(short.validate()).contains("2 values"));
        let values = [0.0; 3];
        let empty_range = SceneGeometry {
            heatmap: Some(Heatmap {
                values: &values,
                value_range: [1.0, 1.0],
                label: "",
            }),
            ..scene(&[], &[])
        };
        assert!(message(empty_range.validate()).contains("low < high"));
    }

    #[test]
    fn bounding_sphere_covers_mesh_and_control_points() {
        let markers = markers(4);
        let sphere = scene(&markers, &[]).bounding_sphere().unwrap();
        for p in POSITIONS.iter().chain(markers.iter().map(|m| &m.position)) {
            assert!(p.distance(sphere.center) <= sphere.radius + 1e-5);
        }
    }
}
