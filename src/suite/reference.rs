//! The reference suite wherever `xcheck` runs: in this project's checkout its files under reference/ (the
//! source: `check --accept` rewrites its records there), anywhere else the copy compiled into the binary
//! ([`crate::embedded`]), which tests/it/embedded.rs keeps equal to the checkout's.

use std::path::{Path, PathBuf};

use crate::gate::{Agreement, Deviations, ReferenceScenes};
use crate::scene::Scene;
use crate::Error;

/// The checkout's reference folder, relative to the working folder.
const CHECKOUT: &str = "reference";

/// Where the reference suite is read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceSuite {
    /// The working folder is this project's checkout: its reference/ folder.
    Checkout,
    /// The copy compiled into the binary.
    Builtin,
}

impl ReferenceSuite {
    /// The checkout's when the working folder is one (it has reference/agreement.toml, reference/deviations.toml
    /// and reference/scenes/), else the one compiled in.
    pub fn here() -> ReferenceSuite {
        let r = Path::new(CHECKOUT);
        let checkout =
            r.join("agreement.toml").is_file() && r.join("deviations.toml").is_file() && r.join("scenes").is_dir();
        if checkout {
            ReferenceSuite::Checkout
        } else {
            ReferenceSuite::Builtin
        }
    }

    /// The path of a reference file as reports name it: `reference/<path>`, with "(built into xcheck)" for the
    /// compiled-in copy.
    pub fn path(self, path: &str) -> PathBuf {
        match self {
            ReferenceSuite::Checkout => Path::new(CHECKOUT).join(path),
            ReferenceSuite::Builtin => PathBuf::from(format!("{CHECKOUT}/{path} (built into xcheck)")),
        }
    }

    /// The text of a reference file (`agreement.toml`, `scenes/<name>.toml`).
    fn text(self, path: &str) -> Result<String, Error> {
        match self {
            ReferenceSuite::Checkout => {
                let p = self.path(path);
                crate::files::read_text(&p, crate::files::MAX_TABLE_BYTES)
                    .map_err(|e| Error::InputFile { path: p, message: format!("cannot read: {e}") })
            }
            ReferenceSuite::Builtin => Ok(crate::embedded::file(path).expect("an embedded reference file").to_string()),
        }
    }

    /// The reference scenes, in name order.
    pub fn scenes(self) -> Result<Vec<Scene>, Error> {
        match self {
            ReferenceSuite::Checkout => super::load_scenes(&[self.path("scenes")], self),
            ReferenceSuite::Builtin => {
                crate::embedded::scenes().map(|(path, text)| Ok(Scene::parse(text, &self.path(path))?)).collect()
            }
        }
    }

    /// The reference scenes as data, to tell a reference scene from one named like it.
    pub fn scene_contents(self) -> Result<ReferenceScenes, Error> {
        let texts: Vec<String> = match self {
            ReferenceSuite::Checkout => {
                super::scene_files(&[self.path("scenes")])?.iter().map(|p| self.text_at(p)).collect::<Result<_, _>>()?
            }
            ReferenceSuite::Builtin => crate::embedded::scenes().map(|(_, t)| t.to_string()).collect(),
        };
        Ok(ReferenceScenes::from_texts(texts.iter().map(String::as_str)))
    }

    fn text_at(self, p: &Path) -> Result<String, Error> {
        crate::files::read_text(p, crate::files::MAX_SCENE_BYTES)
            .map_err(|e| Error::InputFile { path: p.to_path_buf(), message: format!("cannot read: {e}") })
    }

    /// The agreement bounds.
    pub fn agreement(self) -> Result<Agreement, Error> {
        Ok(Agreement::parse(&self.text("agreement.toml")?, &self.path("agreement.toml"))?)
    }

    /// The deviation records and their findings.
    pub fn deviations(self) -> Result<Deviations, Error> {
        Ok(Deviations::parse(&self.text("deviations.toml")?, &self.path("deviations.toml"))?)
    }

    /// The records' file that `--accept` may rewrite: the checkout's (`None` for the compiled-in copy).
    pub fn deviations_file(self) -> Option<PathBuf> {
        (self == ReferenceSuite::Checkout).then(|| self.path("deviations.toml"))
    }
}
