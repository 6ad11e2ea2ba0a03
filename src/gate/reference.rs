//! Whose gate entries apply to which scene. The reference suite's agreement file overrides bounds for some of
//! its scenes, and its deviation records excuse what its scenes show in the pinned engines: both are written for
//! those scenes, so they apply to a scene only when it is one of them: the same name and the same content (its
//! TOML as data: comments, layout, key order and line ends aside). A user's scene named like a reference scene is
//! judged on the default bounds and without records, and the reports say so. Gate files a user gives apply by
//! name, as written.

use std::collections::BTreeMap;

use crate::scene::Scene;

/// The reference scenes, by name, as data.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReferenceScenes {
    scenes: BTreeMap<String, toml::Table>,
}

/// How a scene stands to the reference suite.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Membership {
    /// One of the reference scenes: the reference suite's entries apply.
    Member,
    /// Named like a reference scene, with other content: none of the reference suite's entries apply.
    Impostor,
    /// Not named like any reference scene.
    Stranger,
}

impl ReferenceScenes {
    /// The scenes of `texts` (each a reference scene's TOML), keyed by their `name`; a text that does not parse
    /// or has no name is left out (the suite's own checks report it).
    pub fn from_texts<'a>(texts: impl IntoIterator<Item = &'a str>) -> ReferenceScenes {
        let scenes = texts
            .into_iter()
            .filter_map(|t| t.parse::<toml::Table>().ok())
            .filter_map(|t| Some((t.get("name")?.as_str()?.to_string(), t)))
            .collect();
        ReferenceScenes { scenes }
    }

    /// How `scene` stands to the suite.
    pub fn membership(&self, scene: &Scene) -> Membership {
        match self.scenes.get(&scene.name) {
            None => Membership::Stranger,
            Some(mine) if scene.source_text.parse::<toml::Table>().is_ok_and(|t| &t == mine) => Membership::Member,
            Some(_) => Membership::Impostor,
        }
    }

    /// The names of the reference scenes.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.scenes.keys().map(String::as_str)
    }
}

/// Which of the gate's files are the reference suite's, and its scenes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReferenceScope {
    /// The reference scenes.
    pub scenes: ReferenceScenes,
    /// The agreement file is the reference suite's: its per-scene overrides apply to its scenes only.
    pub agreement: bool,
    /// The deviations file is the reference suite's: its records apply to its scenes only.
    pub deviations: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scene_is_a_reference_scene_by_name_and_content_not_by_name_alone() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(root.join("reference/scenes/bouncing-disk.toml")).unwrap();
        let suite = ReferenceScenes::from_texts([text.as_str()]);
        let load = |t: &str| Scene::parse(t, std::path::Path::new("x.toml")).unwrap();
        // Comments, layout and line ends are not content.
        let same = format!("# a comment of mine\n{}", text.replace('\n', "\r\n"));
        let longer = text.replace("duration = 12.0", "duration = 13.0");
        let renamed = longer.replace("name = \"bouncing-disk\"", "name = \"my-disk\"");
        let cases = [
            (&text, Membership::Member),
            (&same, Membership::Member),
            (&longer, Membership::Impostor),
            (&renamed, Membership::Stranger),
        ];
        for (t, expected) in cases {
            let got = suite.membership(&load(t));
            println!("{:?}: {got:?}", t.lines().find(|l| l.starts_with("duration")));
            assert_eq!(got, expected);
        }
    }
}
