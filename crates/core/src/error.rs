//! Why a set of control points cannot carry a deformation, and how to fix it.

use crate::smooth::SmoothError;
use thiserror::Error;

/// An edit or a point set the partitions cannot be built from. Every variant names the points
/// involved and says what the user can do; the state before the failed edit is always kept.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum CageError {
    #[error(
        "{count} control point(s) cannot enclose a volume: place at least 4 points that are not all in one plane"
    )]
    TooFewPoints { count: usize },

    #[error(
        "all {count} control points lie in one plane (or on one line), so their convex hull has no volume: move at least one point off that plane"
    )]
    Coplanar { count: usize },

    #[error(
        "control points #{first} and #{second} coincide (they are {distance:.3e} apart, closer than the tolerance {tolerance:.3e}): move or delete one of them"
    )]
    DuplicatePoints {
        first: usize,
        second: usize,
        distance: f64,
        tolerance: f64,
    },

    #[error("control point #{index} has a NaN or infinite coordinate: give it finite coordinates")]
    NonFinitePoint { index: usize },

    #[error(
        "mesh vertex {index} has a NaN or infinite coordinate: repair the mesh before deforming it"
    )]
    NonFiniteVertex { index: usize },

    #[error(
        "mesh vertex {index} is {distance:.3e} from the centre of the control points' bounding box, more than {limit:.3e} (1000 of its diagonals), where its coordinates no longer reproduce it: place control points around it or delete it from the mesh"
    )]
    VertexTooFar {
        index: usize,
        distance: f64,
        limit: f64,
    },

    #[error(
        "the deformed position of mesh vertex {vertex} overflows the range of f64: drag the control points less far"
    )]
    PoseOverflow { vertex: usize },

    #[error("there is no control point #{index} (there are {count}): pick an index below {count}")]
    NoSuchPoint { index: usize, count: usize },

    #[error(
        "expected {expected} deformed control points (one per control point), got {actual}: pass one position per point, in insertion order"
    )]
    WrongPointCount { expected: usize, actual: usize },

    #[error(
        "expected {expected} drawn positions (one per mesh vertex), got {actual}: pass the positions eq. 2 gave for these coordinates"
    )]
    WrongVertexCount { expected: usize, actual: usize },

    #[error(transparent)]
    Smooth(#[from] SmoothError),
}
