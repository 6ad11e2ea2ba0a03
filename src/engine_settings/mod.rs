//! Each engine's own settings, below the scene that holds them: the types `[engine.<engine>]` is read into,
//! each described field by field ([`Field`]: unit, range, the reason for its default, its role, its sweep
//! values), declared once with the `engine_settings!` macro.
//!
//! The scene file, its JSON Schema, validation, the starting scene, the docs' field table, the engines' summary
//! lines and the sweep's axes all read these tables; each engine's adapter (`engine::<engine>`) reads its own
//! typed struct. A new engine adds one file here and one field to [`OwnSettings`].

#[macro_use]
mod field;
mod box2d;
pub mod limits;
mod rapier2d;

pub use box2d::Box2dSettings;
pub use field::{Brief, Field, Kind, Role, SettingType, Settings, Value};
pub use rapier2d::Rapier2dSettings;

use crate::model::EngineId;

/// Every engine's own settings, one table each (`[engine.<engine>]`); an engine the scene does not run keeps
/// its table all the same (it costs nothing and says what the engine would have been given).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
pub struct OwnSettings {
    /// rapier2d's (`[engine.rapier2d]`).
    #[serde(default)]
    pub rapier2d: Rapier2dSettings,
    /// Box2D's (`[engine.box2d]`).
    #[serde(default)]
    pub box2d: Box2dSettings,
}

impl OwnSettings {
    /// Engine `id`'s settings.
    pub fn of(&self, id: EngineId) -> &dyn Settings {
        match id {
            EngineId::Rapier2d => &self.rapier2d,
            EngineId::Box2d => &self.box2d,
        }
    }

    /// Engine `id`'s settings, to change.
    pub fn of_mut(&mut self, id: EngineId) -> &mut dyn Settings {
        match id {
            EngineId::Rapier2d => &mut self.rapier2d,
            EngineId::Box2d => &mut self.box2d,
        }
    }

    /// Sets engine `id`'s setting of role `role` to `value`, if it has one (`false`: it has none).
    pub fn set_role(&mut self, id: EngineId, role: Role, value: Value) -> bool {
        let settings = self.of_mut(id);
        match settings.fields().iter().find(|f| f.role == Some(role)) {
            Some(f) => settings.set(f.key, value),
            None => false,
        }
    }

    /// Every engine's field table with its engine, in [`EngineId::ALL`] order.
    pub fn all_fields() -> impl Iterator<Item = (EngineId, &'static Field)> {
        let defaults = OwnSettings::default();
        EngineId::ALL.into_iter().flat_map(move |id| defaults.of(id).fields().iter().map(move |f| (id, f)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_reads_and_writes_by_key_and_is_named_by_its_engine() {
        let mut own = OwnSettings::default();
        for id in EngineId::ALL {
            let fields = own.of(id).fields();
            assert!(!fields.is_empty());
            for f in fields {
                println!("{}: {:?} {} ({})", f.path, own.of(id).get(f.key), f.unit, f.why);
                assert_eq!(f.path, format!("engine.{id}.{}", f.key));
                let v = own.of(id).get(f.key).expect("a declared key reads");
                assert!(own.of_mut(id).set(f.key, v), "{}", f.path);
                assert!(!f.why.is_empty(), "{}: every default says why", f.path);
                if let (Some((lo, hi)), Some(x)) = (f.range, v.number()) {
                    assert!(lo <= x && x <= hi, "{}: the default {x} lies in its range", f.path);
                }
                for s in f.sweep {
                    assert_eq!(std::mem::discriminant(s), std::mem::discriminant(&v), "{}: sweep values", f.path);
                }
            }
            assert_eq!(own.of(id).get("no-such-key"), None);
            assert!(!own.of_mut(id).set(fields[0].key, Value::Flag(true)) || fields[0].kind == Kind::Flag);
        }
    }

    #[test]
    fn a_value_set_by_key_is_the_typed_field() {
        let mut own = OwnSettings::default();
        assert!(own.of_mut(EngineId::Box2d).set("substeps", Value::Count(7)));
        assert_eq!(own.box2d.substeps, 7);
        assert!(!own.of_mut(EngineId::Box2d).set("substeps", Value::Real(7.5)), "a real is not a count");
        assert!(own.of_mut(EngineId::Rapier2d).set("static_contact_natural_frequency", Value::Count(90)));
        assert_eq!(own.rapier2d.static_contact_natural_frequency, 90.0);
        assert_eq!(own.of(EngineId::Box2d).by_role(Role::Substeps), Some(Value::Count(7)));
    }
}
