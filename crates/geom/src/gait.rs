//! Gait-state codes, as stored in `gait_states.csv` (0 = unlabelled).

/// One of the four gait phases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum GaitState {
    /// Left double support (code 1).
    Lds = 1,
    /// Left stance, right swing (code 2).
    LsRw = 2,
    /// Right double support (code 3).
    Rds = 3,
    /// Right stance, left swing (code 4).
    RsLw = 4,
}

impl GaitState {
    /// All states in code order.
    pub const ALL: [GaitState; 4] = [
        GaitState::Lds,
        GaitState::LsRw,
        GaitState::Rds,
        GaitState::RsLw,
    ];

    /// The state with file code 1-4; `None` for 0 (unlabelled) and anything else.
    pub fn from_code(code: u8) -> Option<GaitState> {
        GaitState::ALL
            .get(usize::from(code).wrapping_sub(1))
            .copied()
    }

    /// The file code, 1-4.
    pub fn code(self) -> u8 {
        self as u8
    }

    /// The class index 0-3 used by the gait model.
    pub fn index(self) -> usize {
        self as usize - 1
    }

    /// Short name: `LDS`, `LS/RW`, `RDS`, `RS/LW`.
    pub fn name(self) -> &'static str {
        match self {
            GaitState::Lds => "LDS",
            GaitState::LsRw => "LS/RW",
            GaitState::Rds => "RDS",
            GaitState::RsLw => "RS/LW",
        }
    }

    /// The state seen in a mirror (x → −x swaps the legs): LDS↔RDS, LS/RW↔RS/LW.
    pub fn mirrored(self) -> GaitState {
        match self {
            GaitState::Lds => GaitState::Rds,
            GaitState::Rds => GaitState::Lds,
            GaitState::LsRw => GaitState::RsLw,
            GaitState::RsLw => GaitState::LsRw,
        }
    }

    /// [`GaitState::mirrored`] on file codes; 0 (and any invalid code) is returned unchanged.
    pub fn mirror_code(code: u8) -> u8 {
        GaitState::from_code(code).map_or(code, |s| s.mirrored().code())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_names_and_mirror() {
        for s in GaitState::ALL {
            assert_eq!(GaitState::from_code(s.code()), Some(s));
            assert_eq!(s.mirrored().mirrored(), s);
            assert_ne!(s.mirrored(), s);
        }
        assert_eq!(GaitState::from_code(0), None);
        assert_eq!(GaitState::from_code(5), None);
        assert_eq!(GaitState::mirror_code(1), 3);
        assert_eq!(GaitState::mirror_code(2), 4);
        assert_eq!(GaitState::mirror_code(0), 0);
        assert_eq!(GaitState::Rds.index(), 2);
    }
}
