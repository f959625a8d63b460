//! Why a set of control points cannot carry a deformation, and how to fix it.

use crate::smooth::SmoothError;
use thiserror::Error;

/// An edit or a point set the partitions cannot be built from. Every variant but
/// [`DeformationError::Contract`] names the points involved and says what the user can do; the state
/// before the failed edit is always kept.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum DeformationError {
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

    #[error(transparent)]
    Smooth(#[from] SmoothError),

    /// A broken call contract: a bug in the program that called this library, not something
    /// the user can fix. Shown as such, so that it is reported rather than worked around.
    #[error("internal error, a bug (please report it): {0}")]
    Contract(#[from] ContractError),
}

/// A call that broke its contract (an index past the end, buffers of the wrong length). These
/// are bugs of the caller, kept apart from [`DeformationError`]'s user errors so that an interface never
/// asks a user to fix them; the message is for the developer who reads the bug report.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
pub enum ContractError {
    #[error("control point #{index} was asked for, but there are {count}")]
    NoSuchPoint { index: usize, count: usize },

    #[error("{what}: expected {expected}, got {actual}")]
    WrongLength {
        /// What was counted, for example "deformed control points".
        what: &'static str,
        expected: usize,
        actual: usize,
    },
}

impl ContractError {
    /// `Ok` when `actual == expected`, otherwise [`ContractError::WrongLength`] for `what`.
    pub fn check_length(what: &'static str, expected: usize, actual: usize) -> Result<(), Self> {
        if actual == expected {
            Ok(())
        } else {
            Err(Self::WrongLength {
                what,
                expected,
                actual,
            })
        }
    }

    /// The lengths eq. 2 takes: one deformed position per control point in, one per mesh
    /// vertex out.
    pub fn check_eq2_lengths(
        point_count: usize,
        vertex_count: usize,
        deformed_points: usize,
        out: usize,
    ) -> Result<(), Self> {
        Self::check_length(
            "deformed control points (one per control point)",
            point_count,
            deformed_points,
        )?;
        Self::check_length(
            "deformed positions (one per mesh vertex)",
            vertex_count,
            out,
        )
    }

    /// `Ok` when `index < count`, otherwise [`ContractError::NoSuchPoint`].
    pub fn check_point(index: usize, count: usize) -> Result<(), Self> {
        if index < count {
            Ok(())
        } else {
            Err(Self::NoSuchPoint { index, count })
        }
    }
}
