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
    entries
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
            let raw: toml::Table = toml::from_str(&text).map_err(|e| format!("{}: {e}", p.display()))?;
            if !raw.contains_key("impacts") {
                return Ok(None);
            }
            toml::from_str::<PaperTable>(&text).map(Some).map_err(|e| format!("{}: {e}", p.display()))
        })
        .filter_map(Result::transpose)
        .collect()
}

/// The table reproduced by scene `name`, looked for in `<scene folder>/../paper/` (the reference layout).
pub fn table_for(scene_file: &Path, name: &str) -> Option<PaperTable> {
    let dir = scene_file.parent()?.join("../paper");
    load_all(&dir).ok()?.into_iter().find(|t| t.scene == name || t.fitted_scene == name)
}
