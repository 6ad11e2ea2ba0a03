//! The scene layout before per-engine tables (until 2026-12): rapier2d's settings and `ccd` were written
//! directly under `[engine]`. A scene written that way still loads: each former key moves to the field that
//! took it (the engines' [`Field::was`](crate::engine_settings::Field::was)), and the scene says so in a
//! [`SceneNote::Renamed`], as cargo does for a renamed manifest key. Writing a key both ways is an error.

use super::file::SceneFile;
use super::limits::Violation;
use crate::engine_settings::OwnSettings;

/// Something a valid scene file should change, though it loads as it is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SceneNote {
    /// A key of the former layout was read as the fields that replace it.
    Renamed {
        /// The key as the file writes it (`engine.precision`).
        from: String,
        /// The fields it now sets (`engine.rapier2d.precision`; `ccd` sets each engine's).
        to: Vec<&'static str>,
    },
}

/// Moves every former `[engine]` key of `raw` to the fields that replace it, with a note for each. `written`
/// tells whether the file itself writes a field (a dotted path): a key written both ways is refused.
pub(super) fn migrate(raw: &mut SceneFile, written: impl Fn(&str) -> bool) -> Result<Vec<SceneNote>, Violation> {
    let mut notes = Vec::new();
    for (key, value) in raw.engine.former_keys() {
        let from = format!("engine.{key}");
        let mut to = Vec::new();
        for (id, field) in OwnSettings::all_fields().filter(|(_, f)| f.was == Some(key)) {
            if written(field.path) {
                return Err((
                    from,
                    format!("{} only (this key is its former name; write one of the two)", field.path),
                    "both".into(),
                ));
            }
            let set = raw.engine.own.of_mut(id).set(field.key, value);
            debug_assert!(set, "a former key holds its new field's type");
            to.push(field.path);
        }
        notes.push(SceneNote::Renamed { from, to });
    }
    Ok(notes)
}

#[cfg(test)]
mod tests {
    use crate::engine_settings::Value;
    use crate::model::Precision;
    use crate::scene::testing::disk_on_floor_text;
    use crate::scene::{Scene, SceneNote};

    fn load(extra: &str) -> Result<Scene, crate::scene::SceneError> {
        Scene::parse(&(disk_on_floor_text() + extra), "former.toml".as_ref())
    }

    #[test]
    fn a_former_engine_key_is_read_as_its_new_field_with_a_note() {
        let s = load("[engine]\nsolver_iterations = 3\nprecision = \"f32\"\nccd = true\n").unwrap();
        println!("{:?}", s.notes);
        let own = &s.engine.own;
        assert_eq!((own.rapier2d.solver_iterations, own.rapier2d.precision), (3, Precision::F32));
        assert!(own.rapier2d.ccd && own.box2d.ccd, "ccd was every engine's");
        assert_eq!(s.notes.len(), 3);
        assert_eq!(
            s.notes[2],
            SceneNote::Renamed { from: "engine.ccd".into(), to: vec!["engine.rapier2d.ccd", "engine.box2d.ccd"] }
        );
        // The new layout: no note, the same settings.
        let new = load(
            "[engine.rapier2d]\nsolver_iterations = 3\nprecision = \"f32\"\nccd = true\n\n[engine.box2d]\nccd = true\n",
        )
        .unwrap();
        assert!(new.notes.is_empty());
        assert_eq!(new.engine.own, s.engine.own);
        assert_eq!(s.engine.own.of(crate::model::EngineId::Box2d).get("ccd"), Some(Value::Flag(true)));
    }

    #[test]
    fn a_key_written_both_ways_is_refused_and_a_former_one_is_range_checked() {
        let e = load("[engine]\nprecision = \"f32\"\n[engine.rapier2d]\nprecision = \"f64\"\n").unwrap_err();
        println!("{e}");
        assert_eq!(e.field, "engine.precision");
        assert!(e.expected.contains("engine.rapier2d.precision only"), "{e}");
        let e = load("[engine]\nsolver_iterations = 0\n").unwrap_err();
        println!("{e}");
        assert_eq!(e.field, "engine.solver_iterations");
        assert!(e.expected.contains("[1, 1000]"), "{e}");
    }
}
