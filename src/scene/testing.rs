//! Scenes for unit tests across the crate.

use super::Scene;

/// A disk of `mass`, `inertia` and `radius` dropped from height `y` onto the floor `y = 0` (Newton's law, e = 0.5,
/// frictionless) for `duration` seconds.
pub(crate) fn disk_on_floor(duration: f64, mass: f64, inertia: f64, y: f64, radius: f64) -> Scene {
    Scene::parse(&disk_text(duration, mass, inertia, y, radius), std::path::Path::new("t.toml"))
        .expect("a valid test scene")
}

/// The text of [`disk_on_floor`]'s scene: a 1 kg disk of radius 0.5 m dropped from 1.5 m for 1 s, to which a test
/// may append tables.
pub(crate) fn disk_on_floor_text() -> String {
    disk_text(1.0, 1.0, 0.125, 1.5, 0.5)
}

fn disk_text(duration: f64, mass: f64, inertia: f64, y: f64, radius: f64) -> String {
    format!(
        "name = \"t\"\nduration = {duration:?}\n[body]\nmass = {mass:?}\ninertia = {inertia:?}\nposition = [0.0, {y:?}]\n\
         shape = {{ kind = \"circle\", radius = {radius:?} }}\n[[obstacles]]\nname = \"floor\"\nkind = \"line\"\n\
         point = [0.0, 0.0]\ndirection = [1.0, 0.0]\n[contact]\nlaw = \"newton\"\nfriction = \"none\"\n\
         restitution = 0.5\n"
    )
}
