//! How dragged control points drive eq. 2.

use serde::{Deserialize, Serialize};

/// Stored per scene.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HandleMode {
    /// Eq. 2 as the paper writes it. Since `α_k(q_k) = ½` for an interior point `k`, the mesh
    /// near an interior point moves about half as far as the point.
    #[default]
    Paper,
    /// Beyond the paper: interior points are solved for, `q'_k = 2 t_k − Σ_h mvc_h(q_k) t_h`, so
    /// the mesh point at each interior point's rest position lands on its dragged target `t_k`.
    Interpolating,
}

impl HandleMode {
    pub const ALL: [Self; 2] = [Self::Paper, Self::Interpolating];

    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::Interpolating => "interpolating",
        }
    }
}
