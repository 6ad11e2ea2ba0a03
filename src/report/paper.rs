//! The paper's printed tables (reference/paper/table*.toml), found for the scene that reproduces them.

use std::path::Path;

use serde::Deserialize;

/// One printed table.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct PaperTable {
    pub table: u32,
    pub caption: String,
    #[serde(default)]
    pub caption_corrected: Option<String>,
    pub section: String,
    pub scene: String,
    pub fitted_scene: String,
    pub impacts: Vec<PaperRow>,
}

/// One printed impact.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct PaperRow {
    pub obstacle: String,
    pub t: f64,
    pub g_na: f64,
    pub g_ha: f64,
    pub lambda_nc: f64,
    #[serde(default)]
    pub lambda_hc: Option<f64>,
}

/// The table reproduced by scene `name`, looked for in `<scene folder>/../paper/` (the reference layout).
pub fn table_for(scene_file: &Path, name: &str) -> Option<PaperTable> {
    let dir = scene_file.parent()?.join("../paper");
    let mut entries: Vec<_> = std::fs::read_dir(dir).ok()?.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    entries
        .iter()
        .filter(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("table")))
        .filter_map(|p| toml::from_str::<PaperTable>(&std::fs::read_to_string(p).ok()?).ok())
        .find(|t| t.scene == name || t.fitted_scene == name)
}
