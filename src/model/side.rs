//! Which run of a scene a quantity belongs to.

use std::fmt;
use std::str::FromStr;

use super::{EngineId, UnknownName};

/// One of the runs of a scene: the exact model under the scene's own law, the exact model under an engine's
/// like-for-like law (the reference that engine is compared with), or an engine.
///
/// Its name is the prefix of log topics and the label of figures: `analytic`, `reference`, or the engine's name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Side {
    /// The exact model under the scene's own contact law.
    Analytic,
    /// The exact model under the engines' like-for-like law (Newton with Coulomb friction).
    Reference,
    /// A rigid-body engine.
    Engine(EngineId),
}

impl Side {
    /// The exact sides and every engine, in report order.
    pub const ALL: [Side; 2 + EngineId::ALL.len()] = {
        let mut all = [Side::Analytic; 2 + EngineId::ALL.len()];
        all[1] = Side::Reference;
        let mut i = 0;
        while i < EngineId::ALL.len() {
            all[2 + i] = Side::Engine(EngineId::ALL[i]);
            i += 1;
        }
        all
    };

    /// `analytic`, `reference`, or the engine's name.
    pub const fn name(self) -> &'static str {
        match self {
            Side::Analytic => "analytic",
            Side::Reference => "reference",
            Side::Engine(e) => e.name(),
        }
    }

    /// The engine, for an engine side.
    pub fn engine(self) -> Option<EngineId> {
        match self {
            Side::Engine(e) => Some(e),
            _ => None,
        }
    }

    /// Whether this is a run of the exact model.
    pub fn is_exact(self) -> bool {
        self.engine().is_none()
    }
}

impl fmt::Display for Side {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Side {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        const NAMES: [&str; Side::ALL.len()] = {
            let mut names = [""; Side::ALL.len()];
            let mut i = 0;
            while i < names.len() {
                names[i] = Side::ALL[i].name();
                i += 1;
            }
            names
        };
        Side::ALL.into_iter().find(|v| v.name() == s).ok_or_else(|| UnknownName { found: s.into(), expected: &NAMES })
    }
}

impl serde::Serialize for Side {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> serde::Deserialize<'de> for Side {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}
