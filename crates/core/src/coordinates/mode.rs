//! Which generalized barycentric coordinates a posing engine computes.

use crate::smooth::Locality;

/// Chosen when a [`crate::posing::PosedMesh`] is built; everything above the engine (drags,
/// heatmaps, the bench, the command line) reads the coordinates the same way whatever the mode.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CoordinateMode {
    /// The paper's eq. 6: half the hull's mean value coordinates, half the barycentric
    /// coordinates in the vertex's cell of partition 1.
    #[default]
    Paper,
    /// Beyond the paper (issue 20): the partition-1 half replaced by local maximum-entropy
    /// coordinates over all control points (`smooth/`), C∞ inside the hull.
    Smooth { locality: Locality },
}

impl CoordinateMode {
    /// The smooth mode at the default locality.
    pub const SMOOTH: Self = Self::Smooth {
        locality: Locality::DEFAULT,
    };

    pub const ALL: [Self; 2] = [Self::Paper, Self::SMOOTH];

    /// As scene files spell it (`"coordinates"`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::Smooth { .. } => "smooth",
        }
    }

    /// The smooth mode's γ, none in the paper's mode.
    pub fn locality(self) -> Option<Locality> {
        match self {
            Self::Paper => None,
            Self::Smooth { locality } => Some(locality),
        }
    }
}
