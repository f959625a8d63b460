//! Which generalized barycentric coordinates a posing engine computes.

/// Chosen when a [`crate::posing::PosedMesh`] is built; everything above the engine (drags,
/// heatmaps, the bench, the command line) reads the coordinates the same way whatever the mode.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CoordinateMode {
    /// The paper's eq. 6: half the hull's mean value coordinates, half the barycentric
    /// coordinates in the vertex's cell of partition 1.
    #[default]
    Paper,
}

impl CoordinateMode {
    pub const ALL: [Self; 1] = [Self::Paper];

    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
        }
    }
}
