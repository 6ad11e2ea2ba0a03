//! Each figure's data thinned to what the figure can draw, without losing an extreme.
//!
//! A curve of a million samples drawn into a chart [`COLUMNS`] pixels wide needs a few thousand points: within
//! one pixel column only the lowest and highest value show (and where the line enters and leaves the column).
//! So a long path keeps, per column, its first, lowest, highest and last point, in their order ("min/max per
//! pixel column"): every peak and dip of the raw data is still drawn, and the data written beside the figure (its
//! JSON, which is what the SVG and the PNG draw) has the same extremes as the raw samples. Paths in the plane (the
//! motion figure) keep, per slice of the path, the points farthest left, right, down and up, so the region the
//! body visits is drawn whole. Markers keep the lowest and highest per column. A series that was thinned says
//! so: `raw_points` is how many points it had.

use super::figure::{Figure, Mark};
use super::plot::WIDTH;

/// Pixel columns a figure's x axis is divided into: the figure's width, so a column is at most one pixel.
pub const COLUMNS: usize = WIDTH as usize;

/// Paths of at most this many points are kept as computed (four per column is what a curve keeps at most).
pub const MAX_POINTS: usize = 4 * COLUMNS;

/// Thins every series of `f` whose points exceed [`MAX_POINTS`], recording the raw count; returns whether any
/// was thinned. Bars and heat maps have one element per category or cell and are left as they are.
pub fn figure(f: &mut Figure) -> bool {
    let Some((x0, x1, _, _)) = f.bounds() else { return false };
    let plane = f.equal_aspect;
    let mut thinned = false;
    for s in &mut f.series {
        let raw: usize = s.paths.iter().map(Vec::len).sum();
        if raw <= MAX_POINTS {
            continue;
        }
        s.paths = match s.mark {
            Mark::Points | Mark::Crosses | Mark::Triangles => s.paths.iter().map(|p| markers(p, x0, x1)).collect(),
            // The motion figure: the paths over time are thinned, the outlines (each a few hundred points) kept.
            _ if plane => {
                s.paths.iter().map(|p| if p.len() > MAX_POINTS { plane_path(p) } else { p.clone() }).collect()
            }
            _ => joined(std::mem::take(&mut s.paths), x0, x1).iter().map(|p| curve(p, x0, x1)).collect(),
        };
        s.raw_points = Some(raw);
        thinned = true;
    }
    thinned
}

/// A curve's paths (in time order, one per interval, as the contact figures draw them) with every break that
/// falls inside one pixel column closed: no such gap can show, and at most one path then starts per column.
fn joined(paths: Vec<Vec<[f64; 2]>>, x0: f64, x1: f64) -> Vec<Vec<[f64; 2]>> {
    let mut out: Vec<Vec<[f64; 2]>> = Vec::new();
    for p in paths.into_iter().filter(|p| !p.is_empty()) {
        match out.last_mut() {
            Some(last) if column(last[last.len() - 1][0], x0, x1) == column(p[0][0], x0, x1) => last.extend(p),
            _ => out.push(p),
        }
    }
    out
}

/// The pixel column of `x` on an axis from `x0` to `x1` (NaN in column 0).
fn column(x: f64, x0: f64, x1: f64) -> usize {
    let span = x1 - x0;
    if span.is_nan() || span <= 0.0 {
        return 0;
    }
    let c = ((x - x0) / span * COLUMNS as f64).floor();
    if c >= 0.0 {
        (c as usize).min(COLUMNS - 1)
    } else {
        0
    }
}

/// Indices of the lowest and highest finite `value` among `range` (`None` where none is finite).
fn extremes(range: std::ops::Range<usize>, value: impl Fn(usize) -> f64) -> Option<(usize, usize)> {
    let mut best: Option<(usize, usize)> = None;
    for i in range.filter(|&i| value(i).is_finite()) {
        best = Some(match best {
            None => (i, i),
            Some((lo, hi)) => (if value(i) < value(lo) { i } else { lo }, if value(i) > value(hi) { i } else { hi }),
        });
    }
    best
}

/// The points at `keep` (indices into `path`, any order, repeats allowed), in path order.
fn pick(path: &[[f64; 2]], mut keep: Vec<usize>) -> Vec<[f64; 2]> {
    keep.sort_unstable();
    keep.dedup();
    keep.into_iter().map(|i| path[i]).collect()
}

/// The runs of consecutive points of `path` in one pixel column: `(start, end)` index ranges.
fn column_runs(path: &[[f64; 2]], x0: f64, x1: f64) -> Vec<(usize, usize)> {
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut start = 0;
    for i in 1..=path.len() {
        if i == path.len() || column(path[i][0], x0, x1) != column(path[start][0], x0, x1) {
            runs.push((start, i));
            start = i;
        }
    }
    runs
}

/// A curve over x (time): per run of points in one column, its first, lowest, highest and last point.
pub fn curve(path: &[[f64; 2]], x0: f64, x1: f64) -> Vec<[f64; 2]> {
    let mut keep = Vec::new();
    for (a, b) in column_runs(path, x0, x1) {
        keep.extend([a, b - 1]);
        if let Some((lo, hi)) = extremes(a..b, |i| path[i][1]) {
            keep.extend([lo, hi]);
        }
    }
    pick(path, keep)
}

/// Markers: per column the lowest and highest (markers in between are drawn over by them at this size).
pub fn markers(path: &[[f64; 2]], x0: f64, x1: f64) -> Vec<[f64; 2]> {
    let mut keep = Vec::new();
    for (a, b) in column_runs(path, x0, x1) {
        match extremes(a..b, |i| path[i][1]) {
            Some((lo, hi)) => keep.extend([lo, hi]),
            None => keep.push(a),
        }
    }
    pick(path, keep)
}

/// A path in the plane: [`COLUMNS`] equal slices of it (in path order, that is in time), each keeping its first
/// and last point and its points farthest left, right, down and up.
pub fn plane_path(path: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let n = path.len();
    let mut keep = Vec::new();
    for k in 0..COLUMNS {
        let (a, b) = (k * n / COLUMNS, (k + 1) * n / COLUMNS);
        if a == b {
            continue;
        }
        keep.extend([a, b - 1]);
        for axis in [0, 1] {
            if let Some((lo, hi)) = extremes(a..b, |i| path[i][axis]) {
                keep.extend([lo, hi]);
            }
        }
    }
    pick(path, keep)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figure::{Series, Style};

    /// The series' points, all paths together.
    fn points(s: &Series) -> impl Iterator<Item = &[f64; 2]> {
        s.paths.iter().flatten()
    }

    /// A long, noisy curve with one narrow spike and one narrow dip.
    fn spiky(n: usize) -> Vec<[f64; 2]> {
        (0..n)
            .map(|i| {
                let t = i as f64 * 1e-3;
                let y = (t * 7.0).sin() + 0.01 * ((i * 7919) % 101) as f64;
                let y = if i == n / 3 {
                    50.0
                } else if i == 2 * n / 3 + 1 {
                    -40.0
                } else {
                    y
                };
                [t, y]
            })
            .collect()
    }

    fn range(p: &[[f64; 2]], axis: usize) -> (f64, f64) {
        p.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| (a.min(q[axis]), b.max(q[axis])))
    }

    #[test]
    fn a_curve_keeps_every_extreme_and_its_ends() {
        let raw = spiky(1_000_000);
        let thin = curve(&raw, raw[0][0], raw[raw.len() - 1][0]);
        println!("{} points -> {}; y range {:?} -> {:?}", raw.len(), thin.len(), range(&raw, 1), range(&thin, 1));
        assert!(thin.len() <= MAX_POINTS, "{}", thin.len());
        assert_eq!(range(&thin, 1), range(&raw, 1), "the spike and the dip are kept");
        assert_eq!((thin[0], thin[thin.len() - 1]), (raw[0], raw[raw.len() - 1]));
        // In every column the thinned curve spans what the raw one does.
        let (x0, x1) = (raw[0][0], raw[raw.len() - 1][0]);
        for c in [0, 17, 450, COLUMNS - 1] {
            let of = |p: &[[f64; 2]]| {
                let inside: Vec<[f64; 2]> = p.iter().copied().filter(|q| column(q[0], x0, x1) == c).collect();
                range(&inside, 1)
            };
            assert_eq!(of(&thin), of(&raw), "column {c}");
        }
        assert!(thin.windows(2).all(|w| w[0][0] <= w[1][0]), "in order");
    }

    #[test]
    fn a_plane_path_keeps_its_bounding_box() {
        // A body bouncing between two walls many times, drifting up.
        let raw: Vec<[f64; 2]> = (0..200_000)
            .map(|i| {
                let s = i as f64 * 0.01;
                [((s % 2.0) - 1.0).abs() * 2.0 - 1.0, 1e-4 * i as f64 + 0.01 * (s * 3.0).sin()]
            })
            .collect();
        let thin = plane_path(&raw);
        println!("{} -> {} points; x {:?} y {:?}", raw.len(), thin.len(), range(&thin, 0), range(&thin, 1));
        assert!(thin.len() <= 6 * COLUMNS);
        assert_eq!((range(&thin, 0), range(&thin, 1)), (range(&raw, 0), range(&raw, 1)));
    }

    #[test]
    fn short_series_are_kept_and_long_ones_say_how_long_they_were() {
        let mut f = Figure::new("t", "t", "t [s]", "y")
            .line("short", Style::Paper, Mark::Line, spiky(MAX_POINTS))
            .line("long", Style::Paper, Mark::Dashed, spiky(10 * MAX_POINTS))
            .line("markers", Style::Paper, Mark::Points, spiky(10 * MAX_POINTS));
        let before = f.series[0].clone();
        assert!(figure(&mut f));
        assert_eq!(f.series[0], before);
        assert_eq!(f.series[1].raw_points, Some(10 * MAX_POINTS));
        let kept = |s: &Series| points(s).count();
        println!("long: {} points, markers: {}", kept(&f.series[1]), kept(&f.series[2]));
        assert!(kept(&f.series[1]) <= MAX_POINTS && kept(&f.series[2]) <= 2 * COLUMNS);
        assert_eq!(range(&f.series[2].paths[0], 1), range(&spiky(10 * MAX_POINTS), 1));
    }

    #[test]
    fn nan_values_are_never_the_extremes() {
        let mut raw = spiky(100_000);
        raw.iter_mut().step_by(3).for_each(|p| p[1] = f64::NAN);
        let thin = curve(&raw, raw[0][0], raw[raw.len() - 1][0]);
        let finite = |p: &[[f64; 2]]| -> Vec<[f64; 2]> { p.iter().copied().filter(|q| q[1].is_finite()).collect() };
        assert_eq!(range(&finite(&thin), 1), range(&finite(&raw), 1));
    }

    #[test]
    fn many_short_paths_are_joined_within_a_column() {
        // 10^5 contact intervals of 5 samples each over 1000 s: at most one path per column remains.
        let paths: Vec<Vec<[f64; 2]>> = (0..100_000)
            .map(|k| (0..5).map(|j| [k as f64 * 0.01 + j as f64 * 1e-3, (k % 7) as f64]).collect())
            .collect();
        let mut f = Figure::new("t", "t", "t [s]", "y");
        f.series.push(Series::new("many", Style::Paper, Mark::Line, paths));
        assert!(figure(&mut f));
        let s = &f.series[0];
        println!("{} paths, {} points", s.paths.len(), points(s).count());
        assert!(s.paths.len() <= COLUMNS && points(s).count() <= 2 * MAX_POINTS);
        assert_eq!(range(&s.paths.concat(), 1), (0.0, 6.0));
    }
}
