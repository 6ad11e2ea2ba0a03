//! The reference suite as compiled into the binary (by build.rs, from reference/): the agreement bounds, the
//! deviation records and their findings, every reference scene and the paper's tables. With them `xcheck` needs
//! nothing of this repository: the agreement bounds are the tool's own definition of agreeing with exact
//! mechanics, and `xcheck reference` runs the suite anywhere. In a checkout the files under reference/ stay the
//! source (tests/it/embedded.rs keeps these copies equal to them). Imports nothing of the crate.

mod files {
    include!(concat!(env!("OUT_DIR"), "/reference_files.rs"));
}

/// The text of `path` (under reference/, e.g. `scenes/bouncing-disk.toml`), if it is embedded.
pub fn file(path: &str) -> Option<&'static str> {
    files::FILES.iter().find(|(p, _)| *p == path).map(|(_, t)| *t)
}

/// Every embedded file under `folder` (e.g. `scenes`), as `(path under reference/, text)`, in name order.
pub fn folder(folder: &str) -> impl Iterator<Item = (&'static str, &'static str)> + '_ {
    files::FILES.iter().filter(move |(p, _)| p.strip_prefix(folder).is_some_and(|rest| rest.starts_with('/'))).copied()
}

/// Every embedded file, as `(path under reference/, text)`.
pub fn all() -> &'static [(&'static str, &'static str)] {
    files::FILES
}

/// The agreement bounds (`reference/agreement.toml`).
pub fn agreement() -> &'static str {
    file("agreement.toml").expect("build.rs embeds agreement.toml")
}

/// The reference suite's deviation records and findings (`reference/deviations.toml`).
pub fn deviations() -> &'static str {
    file("deviations.toml").expect("build.rs embeds deviations.toml")
}

/// The reference scenes, as `(path under reference/, text)`, in name order.
pub fn scenes() -> impl Iterator<Item = (&'static str, &'static str)> {
    folder("scenes")
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_suite_is_embedded() {
        let scenes: Vec<&str> = super::scenes().map(|(p, _)| p).collect();
        println!("{} scenes, {} files: {scenes:?}", scenes.len(), super::all().len());
        assert!(scenes.len() >= 20 && scenes.contains(&"scenes/bouncing-disk.toml"));
        assert!(super::agreement().contains("[default]") && super::deviations().contains("[findings."));
        assert!(super::folder("paper").count() >= 6);
        assert_eq!(super::folder("scene").count(), 0, "a folder is matched whole");
    }
}
