//! Why smooth coordinates cannot be built or posed, and how to fix it.

use thiserror::Error;

/// A locality or a layout the smooth mode cannot work with. Every variant says what the user
/// can change.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SmoothError {
    #[error(
        "the locality γ = {locality} is not usable: give a number greater than 0 and at most {max} (larger is more local; 2 is the default)"
    )]
    InvalidLocality { locality: f64, max: f64 },

    #[error(
        "interpolating handles cannot be solved in smooth mode: at the interior points' rest positions their coordinates form a singular system (condition number {condition:.1e}); raise the locality γ or move the interior points apart"
    )]
    SingularHandles { condition: f64 },
}
