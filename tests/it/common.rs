//! Helpers shared by the integration tests that drive the `xcheck` binary.

#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// The crate's root (where reference/ is).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `xcheck` from the crate root and prints the command, its exit code and its output.
pub fn xcheck(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_xcheck")).current_dir(root()).args(args).output().unwrap();
    println!(
        "$ xcheck {}\nexit {:?}\n{}{}",
        args.join(" "),
        out.status.code(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A reference scene by name (reference/scenes/<name>.toml).
pub fn reference_scene(name: &str) -> impact_xcheck::Scene {
    impact_xcheck::Scene::load(&root().join(format!("reference/scenes/{name}.toml"))).unwrap()
}

/// Distinct colours in a PNG file (a blank image has one or two).
pub fn distinct_colours(png_path: &std::path::Path) -> usize {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(png_path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let mut colours: Vec<&[u8]> = buf[..info.buffer_size()].chunks(info.color_type.samples()).collect();
    colours.sort();
    colours.dedup();
    colours.len()
}

/// `n` `[[obstacles]]` tables `far-0` ... : line k tangent, at angle `a0 + k da`, to a circle of radius `r0 + k dr`
/// about `centre`, its free side towards the centre (lines a body near the centre never comes near).
pub fn far_lines(n: usize, centre: [f64; 2], (r0, dr): (f64, f64), (a0, da): (f64, f64)) -> String {
    let mut text = String::new();
    for k in 0..n {
        let (a, r) = (a0 + k as f64 * da, r0 + k as f64 * dr);
        let (c, s) = (a.cos(), a.sin());
        let (x, y) = (centre[0] + r * c, centre[1] + r * s);
        text.push_str(&format!(
            "[[obstacles]]\nname = \"far-{k}\"\nkind = \"line\"\npoint = [{x}, {y}]\ndirection = [{}, {c}]\n",
            -s
        ));
    }
    text
}
