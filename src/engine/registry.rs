//! What every stage outside an engine's folder needs of it, as one descriptor per engine (its name, version,
//! precision, look in figures, the one line of its solver that reports quote, and how to run a scene in it),
//! and the lookups over the list of them ([`super::ENGINES`], beside the engines' modules). A new engine is one
//! folder under `engine/` with its descriptor, one entry in that list, one variant of [`EngineId`] and one
//! settings table (`engine_settings`).

use std::sync::OnceLock;

use super::{EngineOptions, EngineRun, ENGINES};
use crate::engine_settings::{OwnSettings, Role, Value};
use crate::model::{EngineId, Precision};
use crate::scene::Scene;

/// Runs a scene in an engine.
pub type RunFn = fn(&Scene, &EngineOptions) -> EngineRun;

/// How an engine's curves are drawn beside the exact side's solid ones.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stroke {
    /// Dashes.
    Dashed,
    /// Dots.
    Dotted,
}

/// How an engine's markers are drawn beside the exact side's circles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    /// Crosses.
    Crosses,
    /// Triangles.
    Triangles,
}

/// How an engine looks in figures, pages and the log's 3D panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Look {
    /// Its own colour (8-bit RGB), then shades of it for its curves on further obstacles.
    pub colours: [(u8, u8, u8); 3],
    /// Its curves.
    pub stroke: Stroke,
    /// Its markers.
    pub marker: Marker,
}

/// One engine, as the stages outside its folder see it.
#[derive(Clone, Copy, Debug)]
pub struct Descriptor {
    /// Its name everywhere.
    pub id: EngineId,
    /// The version this build runs (kept in step with Cargo.toml by a test in its folder).
    pub version: &'static str,
    /// The precision it computes in, unless one of its settings (role [`Role::Precision`]) chooses.
    pub precision: Precision,
    /// How it looks.
    pub look: Look,
    /// Where its solver applies restitution, in a phrase that completes "The velocity a contact leaves with
    /// differs: ..." (a report's explanation of a restitution deviation).
    pub restitution_pass: &'static str,
    /// Runs a scene in it with the scene's `[engine]` and `[engine.<name>]` settings (`None`: this build
    /// leaves it out, as a cargo feature may).
    pub run: Option<RunFn>,
}

impl Descriptor {
    /// Whether this build has it.
    pub const fn built(&self) -> bool {
        self.run.is_some()
    }

    /// The precision it computes in under `settings`.
    pub fn precision_under(&self, settings: &OwnSettings) -> Precision {
        match settings.of(self.id).by_role(Role::Precision) {
            Some(Value::Precision(p)) => p,
            _ => self.precision,
        }
    }
}

/// Engine `id`'s descriptor.
pub fn descriptor(id: EngineId) -> &'static Descriptor {
    ENGINES.iter().find(|d| d.id == id).expect("every engine id has a descriptor (a test checks it)")
}

/// The engines this build can run, in report order.
pub fn built() -> &'static [EngineId] {
    static BUILT: OnceLock<Vec<EngineId>> = OnceLock::new();
    BUILT.get_or_init(|| ENGINES.iter().filter(|d| d.built()).map(|d| d.id).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_engine_id_has_one_descriptor_and_its_own_look() {
        for id in EngineId::ALL {
            assert_eq!(ENGINES.iter().filter(|d| d.id == id).count(), 1, "{id}");
        }
        assert_eq!(ENGINES.len(), EngineId::ALL.len());
        for (i, a) in ENGINES.iter().enumerate() {
            println!("{}: {} {:?} built {}", a.id, a.version, a.look, a.built());
            for b in &ENGINES[i + 1..] {
                assert_ne!(a.look.colours[0], b.look.colours[0], "{} and {} share a colour", a.id, b.id);
            }
        }
        assert!(built().contains(&EngineId::Rapier2d));
    }
}
