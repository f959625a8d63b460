//! What [`crate::hull::ConvexHull::validate`] and [`crate::partition::Partition::validate`]
//! find wrong. These are bugs of cagefree, not of the user's input: no input should ever
//! produce one, so the messages name the broken invariant for whoever fixes the code.

use thiserror::Error;

#[derive(Clone, Debug, Error, PartialEq)]
pub enum ValidationError {
    #[error("the hull flags {flags} points but {points} points were given")]
    PointCount { flags: usize, points: usize },

    #[error("a triangle or cell refers to point #{point}, which does not exist")]
    NoSuchCorner { point: u32 },

    #[error("hull triangle {triangle} has collinear corners")]
    FlatHullTriangle { triangle: usize },

    #[error(
        "the hull is not closed: its edge from point #{from} to #{to} is used twice in that direction, or never in the other"
    )]
    HullNotClosed { from: u32, to: u32 },

    #[error("the hull's surface has Euler characteristic {euler_characteristic}, not 2")]
    HullNotASphere { euler_characteristic: i64 },

    #[error(
        "point #{point} is flagged as a hull vertex: {flagged}, which disagrees with the triangles"
    )]
    HullVertexFlag { point: u32, flagged: bool },

    #[error("point #{point} lies beyond hull triangle {triangle}")]
    PointOutsideHull { point: u32, triangle: usize },

    #[error("point #{point} lies on hull triangle {triangle} without being one of its corners")]
    BoundaryPointNotCorner { point: u32, triangle: usize },

    #[error("cell {cell} is not positively oriented (exact predicate)")]
    CellNotPositive { cell: u32 },

    #[error(
        "cell {cell}'s neighbour across the face opposite corner {corner} does not link back through that face"
    )]
    NeighborNotSymmetric { cell: u32, corner: usize },

    #[error(
        "cell {cell}'s face opposite corner {corner} is shared with no cell and is not a hull triangle"
    )]
    FaceNotShared { cell: u32, corner: usize },

    #[error(
        "partition 1's boundary has {cell_faces} faces but the hull has {hull_triangles} triangles"
    )]
    BoundaryIsNotTheHull {
        cell_faces: usize,
        hull_triangles: usize,
    },

    #[error("interior point #{point} is a corner of no cell of partition 1")]
    InteriorPointMissing { point: u32 },

    #[error("the cells of partition 1 have volume {cells}, the hull {hull}")]
    VolumeMismatch { cells: f64, hull: f64 },
}
