//! Figures of persistent contact: normal and friction force, slip velocity and friction work over time, per
//! obstacle, the exact reference beside the engine.

use super::figure::{Figure, Mark, Side};
use crate::pipeline::RunResult;
use crate::trace::{ContactHistory, ContactSample};

/// Splits one obstacle's samples into paths where the contact was open for more than a few sample intervals.
fn paths(samples: &[&ContactSample], value: impl Fn(&ContactSample) -> f64) -> Vec<Vec<[f64; 2]>> {
    let step = samples.windows(2).map(|w| w[1].t - w[0].t).filter(|d| *d > 0.0).fold(f64::INFINITY, f64::min);
    let mut out: Vec<Vec<[f64; 2]>> = Vec::new();
    let mut last = f64::NEG_INFINITY;
    // Thin long series to about 2000 points per path.
    let stride = (samples.len() / 2000).max(1);
    for s in samples.iter().step_by(stride) {
        if out.is_empty() || s.t - last > 3.0 * step * stride as f64 {
            out.push(Vec::new());
        }
        out.last_mut().expect("pushed").push([s.t, value(s)]);
        last = s.t;
    }
    out
}

fn add(
    f: &mut Figure,
    h: &ContactHistory,
    i: usize,
    name: &str,
    side: Side,
    mark: Mark,
    value: &dyn Fn(&ContactSample) -> f64,
) {
    let mine: Vec<&ContactSample> = h.samples.iter().filter(|s| s.obstacle_index == i).collect();
    if mine.is_empty() {
        return;
    }
    let label = match side {
        Side::Engine => format!("engine, {name}"),
        _ => format!("exact, {name}"),
    };
    f.series.push(super::figure::Series { label, side, mark, paths: paths(&mine, value) });
}

/// The contact figures of a scene, if either side was ever in persistent contact.
pub fn contact_figures(r: &RunResult) -> Vec<Figure> {
    let reference = &r.reference.contact;
    let engine = r.engine.as_ref().map(|e| &e.contact);
    if reference.samples.is_empty() && engine.is_none_or(|e| e.samples.is_empty()) {
        return Vec::new();
    }
    let specs: [(&str, &str, &str, &dyn Fn(&ContactSample) -> f64, &str); 4] = [
        (
            "contact-normal-force",
            "Normal contact force in persistent contact",
            "lambda_N [N]",
            &|s| s.normal_force,
            "Sum over the obstacle's touching points; the engine's is its normal impulse per step divided by dt.",
        ),
        (
            "contact-friction-force",
            "Friction force along each line",
            "lambda_H [N]",
            &|s| s.tangential_force,
            "Positive along the line's direction; |lambda_H| = mu lambda_N while sliding, less while sticking.",
        ),
        (
            "contact-slip",
            "Slip velocity relative to each line",
            "gH' [m/s]",
            &|s| s.slip_velocity,
            "Zero while the contact sticks; the engine's sticks below its stick_speed.",
        ),
        (
            "contact-friction-work",
            "Cumulative work of the friction forces",
            "W_friction [J]",
            &|s| s.friction_work,
            "Energy taken out by friction in persistent contact (impacts excluded).",
        ),
    ];
    let mut out = Vec::new();
    for (name, title, y, value, caption) in specs {
        let mut f = Figure::new(name, title, "t [s]", y);
        for (i, line) in r.scene.obstacles.iter().enumerate() {
            add(&mut f, reference, i, &line.name, Side::Law(i), Mark::Line, value);
            if let Some(e) = engine {
                add(&mut f, e, i, &line.name, Side::Law(i + 6), Mark::Dashed, value);
            }
        }
        f.caption = format!("Solid: the exact reference (Newton + Coulomb); dashed: rapier2d. {caption}");
        out.push(f);
    }
    out
}
