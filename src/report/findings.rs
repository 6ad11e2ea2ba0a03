//! The suite index's figure: one row per finding, a marker per engine at the finding's largest effect, so that a
//! reader sees in one look how far each engine is from exact mechanics, where, and which deviations both share.
//!
//! A finding's effect on an engine is the largest value, over the deviation records that name it (the run's
//! verdicts of those records), of the metrics whose unit is a ratio: relative to the reference's own value
//! (impulses, normal force, work per cycle), to the body's size (position, penetration), to the impact's approach
//! speed (velocities after impact) or to the scene's energy scale (energies). Metrics in steps, radians or
//! counts have no percentage and are left out of the figure (the findings table below it lists them).

use super::figure::{engine_marker, Dot, DotRow, DotSeries, Dots, Figure, Mark, Style};
use super::page::IndexRow;
use crate::gate::{Gate, Status, Verdict};
use crate::model::EngineId;

/// File stem of the index figure (`findings.svg`, `.png`, `.json` beside the index).
pub const NAME: &str = "findings";

/// Row key of the deviations that no record names (new deviations: the gate fails on them).
pub const NOT_RECORDED: &str = "not recorded (new deviation)";

/// Row key of the deviations recorded without a finding yet.
pub const NOT_WRITTEN: &str = "recorded, no finding written yet";

/// The finding `v` is counted under, if any: its record's finding, [`NOT_WRITTEN`] for a record whose finding is
/// not written yet, or [`NOT_RECORDED`] for a deviation with no record.
fn finding_of(v: &Verdict) -> Option<&str> {
    match v.finding.as_deref() {
        Some(f) => Some(f),
        None if v.is_recorded() => Some(NOT_WRITTEN),
        None if v.status == Status::NewDeviation => Some(NOT_RECORDED),
        None => None,
    }
}

/// The effect `v` shows as a ratio (drawn in percent), if its unit is one.
pub fn effect(v: &Verdict) -> Option<f64> {
    (v.unit.is_ratio() && v.measured.value.is_finite() && v.measured.value > 0.0).then_some(v.measured.value)
}

/// The index figure over every scene's verdicts; `None` when no verdict names a finding or deviates.
pub fn figure(rows: &[IndexRow], gate: &Gate, engines: &[EngineId]) -> Option<Figure> {
    // Per finding, in the order of the deviations file (then the unrecorded ones): its verdicts.
    let mut keys: Vec<&str> = gate.deviations.findings.keys().map(String::as_str).collect();
    let verdicts: Vec<&Verdict> = rows.iter().flat_map(|r| &r.verdicts).collect();
    for v in &verdicts {
        if let Some(k) = finding_of(v).filter(|k| !keys.contains(k)) {
            keys.push(k);
        }
    }
    struct Row<'a> {
        key: &'a str,
        scenes: usize,
        largest: Vec<Option<&'a Verdict>>,
    }
    let mut table: Vec<Row> = Vec::new();
    for key in keys {
        let mine: Vec<&Verdict> = verdicts.iter().copied().filter(|v| finding_of(v) == Some(key)).collect();
        if mine.is_empty() {
            continue;
        }
        let mut scenes: Vec<&str> = mine.iter().map(|v| v.scene.as_str()).collect();
        scenes.sort();
        scenes.dedup();
        let largest = engines
            .iter()
            .map(|&e| {
                mine.iter()
                    .copied()
                    .filter(|v| v.engine == e && effect(v).is_some())
                    // Ties (two scenes sharing a first touch) go to the first scene by name, then the first
                    // metric: the figure does not depend on the order the scenes were given in.
                    .max_by(|a, b| {
                        a.measured
                            .value
                            .total_cmp(&b.measured.value)
                            .then_with(|| b.scene.cmp(&a.scene))
                            .then_with(|| b.metric.name().cmp(a.metric.name()))
                    })
            })
            .collect();
        table.push(Row { key, scenes: scenes.len(), largest });
    }
    if table.is_empty() {
        return None;
    }
    // Largest effect first, so that the eye meets the biggest difference at the top.
    let top = |r: &Row| r.largest.iter().flatten().map(|v| v.measured.value).fold(0.0, f64::max);
    table.sort_by(|a, b| top(b).total_cmp(&top(a)));
    let series = engines
        .iter()
        .enumerate()
        .map(|(k, &e)| DotSeries {
            label: e.name().to_string(),
            style: Style::engine(e),
            mark: engine_marker(e),
            dots: table
                .iter()
                .map(|r| {
                    r.largest[k].map(|v| Dot { value: v.measured.value, at: format!("{} in {}", v.metric, v.scene) })
                })
                .collect(),
        })
        .collect();
    let rows = table
        .iter()
        .map(|r| DotRow {
            key: r.key.to_string(),
            label: format!("{} ({} scene{})", r.key, r.scenes, if r.scenes == 1 { "" } else { "s" }),
        })
        .collect();
    let mut f = Figure::new(
        NAME,
        "Largest deviation from exact mechanics, per finding",
        "largest deviation of the finding's records (%, logarithmic axis)",
        "",
    );
    f.dots = Some(Dots { rows, series });
    f.caption = format!(
        "One row per finding (its key and the number of scenes it explains), a marker per engine at the largest \
         deviation of the metrics its records cover, in percent on a logarithmic axis: a ratio to the reference's \
         own value (impulses, normal force, work per cycle), to the body's size (position, penetration), to the \
         impact's approach speed (velocities after impact) or to the scene's energy scale (energies); metrics in \
         steps, radians or counts are left out. {}; a thin line joins the two markers of a finding both engines \
         show.",
        engines.iter().map(|&e| format!("{e}: {}", mark_word(engine_marker(e)))).collect::<Vec<_>>().join(", ")
    );
    Some(f)
}

/// The caption's word for an engine's marker.
fn mark_word(m: Mark) -> &'static str {
    match m {
        Mark::Crosses => "crosses",
        Mark::Triangles => "triangles",
        _ => "circles",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gate::{Agreement, Deviations, Measurement, Metric};

    fn verdict(
        engine: EngineId,
        scene: &str,
        metric: Metric,
        value: f64,
        finding: Option<&str>,
        status: Status,
    ) -> Verdict {
        Verdict {
            engine,
            scene: scene.into(),
            metric,
            unit: metric.unit(),
            measured: Measurement { value, raw: value, signed: None },
            agreement: 0.01,
            agreement_reason: String::new(),
            band: None,
            finding: finding.map(str::to_string),
            status,
            uncovered: None,
        }
    }

    fn row(scene: &str, verdicts: Vec<Verdict>) -> IndexRow {
        IndexRow { scene: scene.into(), law: String::new(), exact_impacts: 0, engines: Vec::new(), verdicts }
    }

    /// Each engine's marker is its largest ratio-valued verdict of the finding (a metric in steps, however large,
    /// is left out); rows run from the largest effect down, each with its scene count; a deviation no record
    /// names gets a row of its own.
    #[test]
    fn markers_are_each_findings_largest_ratio() {
        use EngineId::{Box2d, Rapier2d};
        use Status::{Agrees, KnownDeviation, NewDeviation};
        let f = Some("friction");
        let rows = vec![
            row(
                "a",
                vec![
                    verdict(Rapier2d, "a", Metric::LambdaHRel, 0.33, f, KnownDeviation),
                    verdict(Rapier2d, "a", Metric::ImpactTime, 40.0, f, KnownDeviation),
                    verdict(Box2d, "a", Metric::LambdaHRel, 0.5, f, KnownDeviation),
                    verdict(Box2d, "a", Metric::PositionMax, 0.002, None, Agrees),
                ],
            ),
            row(
                "b",
                vec![
                    verdict(Rapier2d, "b", Metric::PositionMax, 0.8, f, KnownDeviation),
                    verdict(Box2d, "b", Metric::GNe, 0.04, None, NewDeviation),
                    // Recorded, its finding not written yet.
                    Verdict {
                        band: Some([0.01, 0.03]),
                        ..verdict(Box2d, "b", Metric::LambdaNRel, 0.02, None, KnownDeviation)
                    },
                ],
            ),
        ];
        let gate = Gate { agreement: Agreement::default(), deviations: Deviations::default(), reference: None };
        let fig = figure(&rows, &gate, &[Rapier2d, Box2d]).expect("a figure");
        let dots = fig.dots.unwrap();
        let labels: Vec<&str> = dots.rows.iter().map(|r| r.label.as_str()).collect();
        println!("{labels:?}; {:?}", dots.series);
        assert_eq!(
            labels,
            [
                "friction (2 scenes)",
                "not recorded (new deviation) (1 scene)",
                "recorded, no finding written yet (1 scene)"
            ]
        );
        let value = |s: usize, r: usize| dots.series[s].dots[r].as_ref().map(|d| (d.value, d.at.as_str()));
        assert_eq!(value(0, 0), Some((0.8, "position_max in b")));
        assert_eq!(value(1, 0), Some((0.5, "lambda_h_rel in a")));
        assert_eq!(value(0, 1), None);
        assert_eq!(value(1, 1), Some((0.04, "g_ne in b")));
        // Nothing deviates: no figure.
        let agree = vec![row("a", vec![verdict(Rapier2d, "a", Metric::PositionMax, 0.002, None, Agrees)])];
        assert!(figure(&agree, &gate, &[Rapier2d]).is_none());
    }

    /// Regression: two records of one finding with the same value (the two wedged-damper scenes share their
    /// first touch) named whichever scene ran last, so the figure's data changed with the order of the scenes
    /// on the command line. The first scene by name is named, in either order.
    #[test]
    fn a_tie_names_the_first_scene_in_any_order() {
        use EngineId::Rapier2d;
        let f = Some("shared");
        let one = |scene: &str| {
            row(scene, vec![verdict(Rapier2d, scene, Metric::LambdaNRel, 0.5, f, Status::KnownDeviation)])
        };
        let gate = Gate { agreement: Agreement::default(), deviations: Deviations::default(), reference: None };
        for rows in [vec![one("wedge"), one("wedge-2s")], vec![one("wedge-2s"), one("wedge")]] {
            let fig = figure(&rows, &gate, &[Rapier2d]).expect("a figure");
            let dots = fig.dots.unwrap();
            let at = dots.series[0].dots[0].as_ref().map(|d| d.at.clone());
            println!("{:?} -> {at:?}", rows.iter().map(|r| r.scene.as_str()).collect::<Vec<_>>());
            assert_eq!(at.as_deref(), Some("lambda_n_rel in wedge"));
        }
    }
}
