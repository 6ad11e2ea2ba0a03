//! The paper's printed tables (reference/paper/table*.toml), found for the scene that reproduces them.

use std::path::Path;

use serde::Deserialize;

/// One printed table.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct PaperTable {
    /// The table's number in the paper.
    pub table: u32,
    /// The caption as printed.
    pub caption: String,
    /// The caption corrected, where the printed one contradicts the table's section.
    #[serde(default)]
    pub caption_corrected: Option<String>,
    /// The paper's section the table belongs to (`4.1`, `4.2.2`, ...).
    pub section: String,
    /// The impact law of the table's section.
    pub law: crate::model::ImpactLaw,
    /// The friction model of the table's section.
    pub friction: crate::model::FrictionModel,
    /// The friction coefficient, where printed.
    #[serde(default)]
    pub mu: Option<f64>,
    /// The scene that reproduces the table with the paper's data as printed.
    pub scene: String,
    /// The same with the fitted dome (see reference/README.md).
    pub fitted_scene: String,
    /// The printed impacts, in order.
    pub impacts: Vec<PaperRow>,
}

/// One printed impact.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct PaperRow {
    /// The obstacle hit (not printed: read from the velocities).
    pub obstacle: String,
    /// Time of the impact (s).
    pub t: f64,
    /// Normal contact velocity before the impact `gN'_A` (m/s, < 0 approaching).
    pub g_na: f64,
    /// Tangential contact velocity before the impact `gH'_A` (m/s).
    pub g_ha: f64,
    /// Normal compression impulse `Lambda_NC` (N s).
    pub lambda_nc: f64,
    /// Tangential compression impulse `Lambda_HC` (N s), where printed.
    #[serde(default)]
    pub lambda_hc: Option<f64>,
}

/// Every impact table in folder `dir` (`table*.toml` with `[[impacts]]`; Table 1, the general data, has none), in
/// file order.
pub fn load_all(dir: &Path) -> Result<Vec<PaperTable>, String> {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("table")))
        .collect();
    entries.sort();
    let texts: Vec<(String, String)> = entries
        .iter()
        .map(|p| {
            Ok((p.display().to_string(), std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?))
        })
        .collect::<Result<_, String>>()?;
    parse_all(texts.iter().map(|(p, t)| (p.as_str(), t.as_str())))
}

/// The impact tables among `files` (`(path, text)`), in their order.
fn parse_all<'a>(files: impl Iterator<Item = (&'a str, &'a str)>) -> Result<Vec<PaperTable>, String> {
    files
        .map(|(path, text)| {
            let raw: toml::Table = toml::from_str(text).map_err(|e| format!("{path}: {e}"))?;
            if !raw.contains_key("impacts") {
                return Ok(None);
            }
            toml::from_str::<PaperTable>(text).map(Some).map_err(|e| format!("{path}: {e}"))
        })
        .filter_map(Result::transpose)
        .collect()
}

/// The table reproduced by `scene`, from the paper's tables compiled into the binary ([`crate::embedded`]: in a
/// checkout, reference/paper/ as built), when `scene` is a reference scene: the same name and content as one
/// compiled in. A scene of one's own named like `paper-table2`, or a reference scene edited, is not compared with
/// the paper's printed numbers, which belong to the paper's data.
pub fn table_for(scene: &crate::scene::Scene) -> Option<PaperTable> {
    let reference = crate::gate::ReferenceScenes::from_texts(crate::embedded::scenes().map(|(_, t)| t));
    if reference.membership(scene) != crate::gate::Membership::Member {
        return None;
    }
    let tables = crate::embedded::folder("paper").filter(|(p, _)| p.starts_with("paper/table"));
    parse_all(tables).ok()?.into_iter().find(|t| t.scene == scene.name || t.fitted_scene == scene.name)
}
