//! The HTML reports: well formed, every referenced figure present and non-trivial, figure data equal to the
//! summary it came from, and a real browser (headless Chromium) renders the pages without console errors.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs two reference scenes (one of them a paper scene) into a fresh folder.
fn run_reports() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_xcheck"))
        .current_dir(root())
        .args([
            "run",
            "reference/scenes/paper-fitted-newton-frictionless.toml",
            "reference/scenes/box-flat-landing.toml",
            "--quiet",
            "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    println!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success());
    dir
}

fn json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Every `src` and `href` of a page, after checking it parses as XML.
fn references(page: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(page).unwrap();
    let doc = roxmltree::Document::parse_with_options(
        &text,
        roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() },
    )
    .unwrap_or_else(|e| panic!("{} is not well formed: {e}", page.display()));
    assert!(!text.contains("http://") && !text.contains("https://") && !text.contains("<script"), "offline page");
    doc.descendants().filter_map(|n| n.attribute("src").or(n.attribute("href"))).map(str::to_string).collect()
}

fn distinct_colours(png_path: &Path) -> usize {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(png_path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let px = info.color_type.samples();
    let mut colours: Vec<&[u8]> = buf[..info.buffer_size()].chunks(px).collect();
    colours.sort();
    colours.dedup();
    colours.len()
}

#[test]
fn pages_are_well_formed_and_every_figure_exists() {
    let dir = run_reports();
    let index = dir.path().join("index.html");
    let links = references(&index);
    println!("suite index links: {links:?}");
    // Each scene is linked from the scenes table (and from the findings table where it deviates).
    let mut pages: Vec<&String> = links.iter().filter(|l| l.ends_with("/index.html")).collect();
    pages.sort();
    pages.dedup();
    assert_eq!(pages.len(), 2);
    for scene in ["paper-fitted-newton-frictionless", "box-flat-landing"] {
        let page = dir.path().join(scene).join("index.html");
        let refs = references(&page);
        let figures: Vec<&String> = refs.iter().filter(|r| r.ends_with(".svg")).collect();
        println!("{scene}: {} figures", figures.len());
        assert!(figures.len() >= 7, "motion, gap, energy, impulses, errors");
        for r in refs.iter().filter(|r| !r.starts_with("..")) {
            let f = dir.path().join(scene).join(r);
            let size =
                std::fs::metadata(&f).unwrap_or_else(|_| panic!("{} is referenced but missing", f.display())).len();
            match f.extension().and_then(|e| e.to_str()) {
                Some("svg") => {
                    let svg = std::fs::read_to_string(&f).unwrap();
                    assert!(size > 4000 && (svg.contains("<polyline") || svg.contains("<rect")), "{r} is trivial");
                }
                Some("png") => assert!(distinct_colours(&f) > 8, "{r} is blank"),
                Some("json") => assert!(size > 100),
                _ => {}
            }
        }
    }
}

#[test]
fn figure_data_match_the_summary() {
    let dir = run_reports();
    let scene = dir.path().join("paper-fitted-newton-frictionless");
    let summary = json(&scene.join("summary.json"));
    // Normal impulses: every law's bar is that law's k-th impact; the engine's is its paired impact.
    let bars = json(&scene.join("impulse_normal.json"));
    let series = bars["bars"]["series"].as_array().unwrap();
    let laws = summary["laws"].as_array().unwrap();
    assert_eq!(series.len(), laws.len() + 1);
    for (s, law) in series.iter().zip(laws) {
        for (k, v) in s["values"].as_array().unwrap().iter().enumerate() {
            match law["impacts"].get(k) {
                Some(i) => {
                    assert_eq!(v.as_f64().unwrap(), i["lambda_n"].as_f64().unwrap(), "{} impact {k}", s["label"])
                }
                None => assert!(v.is_null(), "NaN is written as null"),
            }
        }
    }
    let engine_bars = series.last().unwrap()["values"].as_array().unwrap();
    for p in summary["comparison"]["pairs"].as_array().unwrap() {
        let (a, e) = (p["analytic"].as_u64().unwrap() as usize, p["engine"].as_u64().unwrap() as usize);
        if a < engine_bars.len() {
            assert_eq!(engine_bars[a].as_f64().unwrap(), summary["engine"]["impacts"][e]["lambda_n"].as_f64().unwrap());
        }
    }
    // The paper comparison: the exact column is the summary's compression impulse.
    let paper = json(&scene.join("paper_impulses.json"));
    let exact = paper["bars"]["series"].as_array().unwrap().iter().find(|s| s["label"] == "Lambda_NC exact").unwrap();
    for (k, v) in exact["values"].as_array().unwrap().iter().enumerate() {
        assert_eq!(v.as_f64().unwrap(), summary["analytic"]["impacts"][k]["lambda_nc"].as_f64().unwrap());
    }
    // The gap curve touches zero at each impact of the scene's law.
    let gap = json(&scene.join("gap.json"));
    for imp in summary["analytic"]["impacts"].as_array().unwrap() {
        let (t, line) = (imp["t"].as_f64().unwrap(), imp["obstacle_index"].as_u64().unwrap() as usize);
        let curve = gap["series"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|s| s["label"].as_str().unwrap().starts_with("exact"))
            .nth(line)
            .unwrap();
        let at = curve["paths"][0]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p[0].as_f64().unwrap() == t)
            .expect("impact time sampled");
        println!("gap at the impact t = {t}: {}", at[1]);
        assert!(at[1].as_f64().unwrap().abs() < 1e-9);
    }
}

/// Headless Chromium, started as the machine notes prescribe for this closed network.
fn chromium_screenshot(page: &Path, png_out: &Path) -> (bool, String) {
    let profile = tempfile::tempdir().unwrap();
    let out = Command::new("chromium")
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=1100,1400",
            "--hide-scrollbars",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg(format!("--screenshot={}", png_out.display()))
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium is installed by tests/setup.sh (apt-get install chromium)");
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn a_real_browser_renders_the_pages() {
    let dir = run_reports();
    for page in [dir.path().join("index.html"), dir.path().join("paper-fitted-newton-frictionless/index.html")] {
        let shot = dir.path().join("shot.png");
        let (ok, log) = chromium_screenshot(&page, &shot);
        let console: Vec<&str> =
            log.lines().filter(|l| l.contains("CONSOLE") || l.contains("ERR_FILE_NOT_FOUND")).collect();
        let colours = distinct_colours(&shot);
        println!("{}: exit ok {ok}, {} distinct colours, console lines {console:?}", page.display(), colours);
        assert!(ok, "{log}");
        assert!(console.is_empty(), "console errors: {console:?}");
        assert!(colours > 16, "the screenshot is blank");
    }
}
