//! The `controller` block: which controller flies the vehicle.

use serde::{Deserialize, Serialize};

/// Which controller flies the vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// Fixed-gain baseline only, no adaptation.
    Baseline,
    /// Robust MRAC (6.7) without the kernel term.
    Mrac,
    /// MRAC + RKHS term with the cube lattice (7.4).
    #[default]
    RkhsCube,
    /// MRAC + RKHS term with the torus around the velocity curve (7.6).
    RkhsTorus,
    /// MRAC + RKHS term with free-form centres (§7.3b).
    RkhsCustom,
}

impl ControllerKind {
    /// All kinds, from the simplest controller to the richest.
    pub const ALL: [Self; 5] = [
        Self::Baseline,
        Self::Mrac,
        Self::RkhsCube,
        Self::RkhsTorus,
        Self::RkhsCustom,
    ];

    /// The JSON spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Baseline => "baseline",
            Self::Mrac => "mrac",
            Self::RkhsCube => "rkhs_cube",
            Self::RkhsTorus => "rkhs_torus",
            Self::RkhsCustom => "rkhs_custom",
        }
    }

    /// Whether the controller has the kernel term `Θ̂_N^T k(v)`.
    pub fn is_rkhs(self) -> bool {
        matches!(self, Self::RkhsCube | Self::RkhsTorus | Self::RkhsCustom)
    }

    /// Whether the controller has adaptive laws at all (every kind but `baseline`); whether they
    /// run at a given moment depends on the dead zones (`Signals::outer_adapting`).
    pub fn is_adaptive(self) -> bool {
        self != Self::Baseline
    }
}

/// Controller selection.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct ControllerConfig {
    /// `rkhs_cube` unless given.
    pub kind: ControllerKind,
}
