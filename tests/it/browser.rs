//! The reports as a reader sees them: headless Chromium renders the suite index and every scene page of the
//! reference suite at 1280 px, and a script measures the rendered document:
//!
//! - every series of every figure draws more than a handful of points (a line series at least 6 vertices in
//!   polylines of two or more points, so a series cut into one-point paths fails; a marker or bar series at least
//!   one mark; the platform lines at least 2 vertices);
//! - no element of a data series intersects the legend's box (SVG geometry: polyline segments, lines, circles and
//!   rectangles against the bounding box of the legend group);
//! - nothing is wider than the 1280 px viewport;
//! - the suite index's figure (findings) lies wholly in the first screen (1280 x 800 px), and a screenshot of that
//!   screen is kept (`index-first-screen.png`).
//!
//! The pages are script-free, so the script runs in a copy of each page written beside it (`*.check.html`) in
//! which every `<img src="*.svg">` is replaced by the SVG itself, sized as the image was, so its geometry can be
//! read. Screenshots of the real pages, and the pages, are kept in `target/report-screenshots/` (a CI artifact).

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::{distinct_colours, root};
use serde_json::Value;

/// Viewport width the pages must fit.
const VIEWPORT: u32 = 1280;
/// Height of the first screen (px): a laptop's browser window at the viewport's width.
const FIRST_SCREEN: u32 = 800;
/// "More than a handful": vertices a line series must draw.
const MIN_LINE_VERTICES: u64 = 6;

/// Measures the rendered document; writes a JSON report into `<pre id="xcheck-result">`.
const SCRIPT: &str = r#"
(function () {
  const out = { innerWidth: window.innerWidth, scrollWidth: document.documentElement.scrollWidth,
                height: document.documentElement.scrollHeight, wide: [], figures: [] };
  const past = (el) => { const r = el.getBoundingClientRect(); return r.width > 0 && r.right > window.innerWidth + 0.5; };
  for (const el of document.body.querySelectorAll('*')) {
    // The outermost element that does not fit (its parent does).
    const r = el.getBoundingClientRect();
    if (past(el) && !past(el.parentElement)) {
      out.wide.push(el.tagName.toLowerCase() + (el.className && el.className.baseVal === undefined ? '.' + el.className : '')
        + ' right edge ' + Math.round(r.right) + ' px');
    }
  }
  // Liang-Barsky: does the segment (x0,y0)-(x1,y1) meet the box?
  function segmentHits(b, x0, y0, x1, y1) {
    let t0 = 0, t1 = 1;
    const dx = x1 - x0, dy = y1 - y0;
    const p = [-dx, dx, -dy, dy], q = [x0 - b.x, b.x + b.w - x0, y0 - b.y, b.y + b.h - y0];
    for (let i = 0; i < 4; i++) {
      if (p[i] === 0) { if (q[i] < 0) return false; continue; }
      const t = q[i] / p[i];
      if (p[i] < 0) { if (t > t1) return false; if (t > t0) t0 = t; }
      else { if (t < t0) return false; if (t < t1) t1 = t; }
    }
    return true;
  }
  function boxHits(b, x, y, w, h) { return x < b.x + b.w && x + w > b.x && y < b.y + b.h && y + h > b.y; }
  for (const span of document.querySelectorAll('span.inlined')) {
    const svg = span.querySelector('svg');
    const box = svg.getBoundingClientRect();
    const fig = { name: span.dataset.figure, legend: null, series: [],
                  top: box.top + window.scrollY, bottom: box.bottom + window.scrollY, width: box.width };
    const legend = svg.querySelector('g.legend');
    let lb = null;
    if (legend) { const b = legend.getBBox(); lb = { x: b.x, y: b.y, w: b.width, h: b.height }; fig.legend = lb; }
    for (const g of svg.querySelectorAll('g.series')) {
      const s = { label: g.dataset.label, mark: g.dataset.mark, vertices: 0, marks: 0, overlaps: 0 };
      for (const pl of g.querySelectorAll('polyline')) {
        const pts = pl.points, n = pts.numberOfItems;
        if (n >= 2) s.vertices += n; else if (n === 1) s.marks += 1;
        for (let i = 0; lb && i + 1 < n; i++) {
          const a = pts.getItem(i), c = pts.getItem(i + 1);
          if (segmentHits(lb, a.x, a.y, c.x, c.y)) s.overlaps += 1;
        }
      }
      for (const l of g.querySelectorAll('line')) {
        s.marks += 1;
        const v = (k) => l[k].baseVal.value;
        if (lb && segmentHits(lb, v('x1'), v('y1'), v('x2'), v('y2'))) s.overlaps += 1;
      }
      for (const c of g.querySelectorAll('circle')) {
        s.marks += 1;
        const r = c.r.baseVal.value;
        if (lb && boxHits(lb, c.cx.baseVal.value - r, c.cy.baseVal.value - r, 2 * r, 2 * r)) s.overlaps += 1;
      }
      for (const p of g.querySelectorAll('polygon')) {
        s.marks += 1;
        const b = p.getBBox();
        if (lb && boxHits(lb, b.x, b.y, b.width, b.height)) s.overlaps += 1;
      }
      for (const r of g.querySelectorAll('rect')) {
        s.marks += 1;
        const v = (k) => r[k].baseVal.value;
        if (lb && boxHits(lb, v('x'), v('y'), v('width'), v('height'))) s.overlaps += 1;
      }
      fig.series.push(s);
    }
    out.figures.push(fig);
  }
  const pre = document.createElement('pre');
  pre.id = 'xcheck-result';
  pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
})();
"#;

fn chromium(args: &[String]) -> (bool, String, String) {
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
            "--hide-scrollbars",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(args)
        .output()
        .expect("chromium is installed by tests/setup.sh (apt-get install chromium)");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The page with every SVG image inlined and the measuring script appended.
fn instrumented(page: &Path) -> String {
    let html = std::fs::read_to_string(page).unwrap();
    let dir = page.parent().unwrap();
    let mut out = String::new();
    let mut rest = html.as_str();
    while let Some(i) = rest.find("<img src=\"") {
        let (before, tag) = rest.split_at(i);
        let end = tag.find("/>").expect("img closed") + 2;
        let src = &tag[10..tag[10..].find('"').unwrap() + 10];
        out.push_str(before);
        if let Some(name) = src.strip_suffix(".svg") {
            let svg = std::fs::read_to_string(dir.join(src)).unwrap_or_else(|e| panic!("{src}: {e}"));
            out.push_str(&format!("<span class=\"inlined\" data-figure=\"{name}\">{svg}</span>"));
        } else {
            out.push_str(&tag[..end]);
        }
        rest = &tag[end..];
    }
    out.push_str(rest);
    // The images' own style: at most the page's width, aspect kept.
    let css = "<style>span.inlined svg{display:block;max-width:100%;height:auto;border:1px solid #eee}</style>";
    out.replacen("</head>", &format!("{css}</head>"), 1).replacen(
        "</body>",
        &format!("<script>{SCRIPT}</script></body>"),
        1,
    )
}

/// Checks one page; returns what is wrong with it. `first`: the figure that must lie wholly in the first screen.
fn check_page(page: &Path, shots: &Path, name: &str, first: Option<&str>) -> Vec<String> {
    let mut problems = Vec::new();
    let check = page.with_extension("check.html");
    std::fs::write(&check, instrumented(page)).unwrap();
    let (ok, dom, log) = chromium(&[
        format!("--window-size={VIEWPORT},1000"),
        "--dump-dom".into(),
        format!("file://{}", check.display()),
    ]);
    assert!(ok, "{name}: chromium failed: {log}");
    let json = dom
        .split("<pre id=\"xcheck-result\">")
        .nth(1)
        .and_then(|s| s.split("</pre>").next())
        .unwrap_or_else(|| panic!("{name}: the measuring script gave no result; chromium said: {log}"));
    let json = json.replace("&quot;", "\"").replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&");
    let m: Value = serde_json::from_str(&json).unwrap_or_else(|e| panic!("{name}: {e}: {json}"));
    let (inner, scroll) = (m["innerWidth"].as_u64().unwrap(), m["scrollWidth"].as_u64().unwrap());
    let figures = m["figures"].as_array().unwrap();
    let series: usize = figures.iter().map(|f| f["series"].as_array().unwrap().len()).sum();
    let legends = figures.iter().filter(|f| !f["legend"].is_null()).count();
    println!(
        "{name}: viewport {inner} px, document {scroll} px wide, {} px high; {} figures ({legends} with a legend), {series} series",
        m["height"],
        figures.len()
    );
    if scroll > inner {
        problems.push(format!("{name}: the document is {scroll} px wide in a {inner} px viewport"));
    }
    for w in m["wide"].as_array().unwrap().iter().take(5) {
        problems.push(format!("{name}: wider than the viewport: {}", w.as_str().unwrap()));
    }
    for f in m["figures"].as_array().unwrap() {
        let fig = f["name"].as_str().unwrap();
        for s in f["series"].as_array().unwrap() {
            let (label, mark) = (s["label"].as_str().unwrap(), s["mark"].as_str().unwrap());
            let (vertices, marks, overlaps) =
                (s["vertices"].as_u64().unwrap(), s["marks"].as_u64().unwrap(), s["overlaps"].as_u64().unwrap());
            let enough = match mark {
                "line" | "dashed" | "dotted" => vertices >= MIN_LINE_VERTICES,
                "geometry" => vertices >= 2,
                _ => marks >= 1,
            };
            if !enough {
                problems.push(format!(
                    "{name}/{fig}: series '{label}' ({mark}) draws {vertices} line vertices and {marks} marks"
                ));
            }
            if overlaps > 0 {
                problems.push(format!("{name}/{fig}: series '{label}' has {overlaps} elements under the legend"));
            }
        }
    }
    if let Some(want) = first {
        match figures.iter().find(|f| f["name"] == want) {
            Some(f) => {
                let (top, bottom) = (f["top"].as_f64().unwrap(), f["bottom"].as_f64().unwrap());
                println!("{name}: figure {want} at {top:.0}-{bottom:.0} px, {:.0} px wide", f["width"]);
                if bottom > f64::from(FIRST_SCREEN) {
                    problems.push(format!(
                        "{name}: figure {want} ends at {bottom:.0} px, below the first screen ({FIRST_SCREEN} px)"
                    ));
                }
            }
            None => problems.push(format!("{name}: no figure {want}")),
        }
        let shot = shots.join(format!("{name}-first-screen.png"));
        let (ok, _, log) = chromium(&[
            format!("--window-size={VIEWPORT},{FIRST_SCREEN}"),
            format!("--screenshot={}", shot.display()),
            format!("file://{}", page.display()),
        ]);
        assert!(ok, "{name}: first-screen screenshot failed: {log}");
    }
    let height = m["height"].as_u64().unwrap().clamp(800, 16000);
    let shot = shots.join(format!("{name}.png"));
    let (ok, _, log) = chromium(&[
        format!("--window-size={VIEWPORT},{height}"),
        format!("--screenshot={}", shot.display()),
        format!("file://{}", page.display()),
    ]);
    let console: Vec<&str> =
        log.lines().filter(|l| l.contains("CONSOLE") || l.contains("ERR_FILE_NOT_FOUND")).collect();
    if !ok || !console.is_empty() {
        problems.push(format!("{name}: screenshot failed or console errors: {console:?}"));
    } else if distinct_colours(&shot) <= 16 {
        problems.push(format!("{name}: the screenshot is blank"));
    }
    std::fs::remove_file(&check).unwrap();
    problems
}

#[test]
fn every_page_shows_its_data_and_fits_the_viewport() {
    // Kept after the test for CI to upload: the suite's pages and their screenshots.
    let shots = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).parent().unwrap().join("report-screenshots");
    let _ = std::fs::remove_dir_all(&shots);
    let reports = shots.join("reports");
    let reports_arg = reports.to_string_lossy().into_owned();
    let out = crate::common::xcheck(&["run", "reference/scenes", "--out", &reports_arg, "--quiet", "--no-log"]);
    assert!(out.status.success());
    let mut pages = vec![("index".to_string(), reports.join("index.html"))];
    let scenes = std::fs::read_dir(root().join("reference/scenes"))
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "toml"))
        .count();
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&reports)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("index.html").exists())
        .collect();
    dirs.sort();
    assert_eq!(dirs.len(), scenes, "a page per scene file in reference/scenes");
    for d in &dirs {
        pages.push((d.file_name().unwrap().to_string_lossy().into_owned(), d.join("index.html")));
    }
    let problems: Vec<String> = pages
        .iter()
        .flat_map(|(name, page)| check_page(page, &shots, name, (name == "index").then_some("findings")))
        .collect();
    println!("{} pages checked, screenshots in {}", pages.len(), shots.display());
    for p in &problems {
        println!("PROBLEM {p}");
    }
    assert!(problems.is_empty(), "{} problems (listed above)", problems.len());
}

/// The checks can fail: a page with a legend over a data path, a series of one-point paths, a table wider than
/// the viewport and no figure of the name the first screen must show is reported on all four counts, and a figure
/// below the first screen is reported too.
#[test]
fn the_checks_catch_a_broken_page() {
    let dir = tempfile::tempdir().unwrap();
    let svg = "<svg width=\"400\" height=\"300\" viewBox=\"0 0 400 300\" xmlns=\"http://www.w3.org/2000/svg\">\n\
               <g class=\"series\" data-label=\"under the legend\" data-mark=\"line\">\
               <polyline fill=\"none\" stroke=\"#000\" points=\"10,10 100,100 200,150 300,200 350,250 390,290\"/></g>\n\
               <g class=\"series\" data-label=\"one-point paths\" data-mark=\"line\">\
               <polyline fill=\"none\" stroke=\"#000\" points=\"10,10\"/><polyline fill=\"none\" stroke=\"#000\" points=\"20,20\"/></g>\n\
               <g class=\"legend\"><rect x=\"150\" y=\"120\" width=\"100\" height=\"60\" fill=\"none\" stroke=\"#000\"/></g>\n</svg>\n";
    std::fs::write(dir.path().join("fig.svg"), svg).unwrap();
    let page = dir.path().join("index.html");
    std::fs::write(
        &page,
        "<!DOCTYPE html>\n<html><head><title>t</title></head><body><img src=\"fig.svg\" width=\"400\" height=\"300\"/>\
         <table style=\"width:1500px\"><tr><td>wide</td></tr></table></body></html>\n",
    )
    .unwrap();
    let problems = check_page(&page, dir.path(), "broken", Some("findings"));
    println!("{problems:#?}");
    assert!(problems.iter().any(|p| p.contains("no figure findings")));
    assert!(problems.iter().any(|p| p.contains("'under the legend'") && p.contains("under the legend")));
    assert!(problems.iter().any(|p| p.contains("'one-point paths'") && p.contains("draws 0 line vertices")));
    assert!(problems.iter().any(|p| p.contains("px wide in a 1280 px viewport")));
    // The same figure under a tall block: below the first screen.
    let low = dir.path().join("low.html");
    std::fs::write(
        &low,
        "<!DOCTYPE html>\n<html><head><title>t</title></head><body><div style=\"height:700px\">text</div>\
         <img src=\"fig.svg\" width=\"400\" height=\"300\"/></body></html>\n",
    )
    .unwrap();
    let problems = check_page(&low, dir.path(), "low", Some("fig"));
    println!("{problems:#?}");
    assert!(problems.iter().any(|p| p.contains("figure fig ends at") && p.contains("below the first screen")));
}
