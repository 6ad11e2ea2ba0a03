//! Which obstacles the body comes near over a run, on any side: what the outputs that carry one value per
//! obstacle (the log's gaps and contact forces, the gap figure) are bounded to.
//!
//! An obstacle is near when some side touches it (an impact or a persistent-contact phase on it) or when the
//! body's bounding circle comes within one body size (the bounding radius) of it at an instant screened: each
//! engine's every step, and the exact runs (the scene's own, and the reference where its law differs) at the
//! same steps, `k * engine.dt`. The screen is the centre's distance to the line minus the bounding radius, a
//! lower bound of the exact shape's gap: a line the shape comes within the margin of at an instant screened is
//! never screened out. A hundred lines far from a body that bounces on one of them cost the log and the figures
//! one line's values, not a hundred.

use nalgebra::Point2;

use super::RunResult;
use crate::analytic::AnalyticRun;
use crate::geometry::Line;

/// The screen of one run: per obstacle, how close the body came and whether a side touched it.
#[derive(Clone, Debug, PartialEq)]
pub struct Reach {
    /// Per obstacle in scene order: the smallest clearance screened (m), the centre's distance to the line minus
    /// the bounding radius, over every side and instant (negative: the bounding circle crossed the line).
    pub clearance: Vec<f64>,
    /// Per obstacle: whether a side had an impact or a persistent-contact phase on it.
    pub touched: Vec<bool>,
    /// The margin (m): the body's bounding radius. A line closer than this at an instant screened is near.
    pub margin: f64,
}

/// Where each line is at one instant: its origin, moved for a moving line.
fn origins(lines: &[Line], t: f64, out: &mut Vec<Point2<f64>>) {
    out.clear();
    out.extend(lines.iter().map(|l| l.at_time(t).origin));
}

/// Lowers `clearance[i]` to the clearance of a body centred at `p` from each line at `origin[i]`.
fn screen(lines: &[Line], origin: &[Point2<f64>], p: &Point2<f64>, reach: f64, clearance: &mut [f64]) {
    for ((c, l), o) in clearance.iter_mut().zip(lines).zip(origin) {
        *c = c.min(l.normal.dot(&(p - o)) - reach);
    }
}

impl Reach {
    /// Screens every side of `r`.
    pub fn of(r: &RunResult) -> Reach {
        let scene = &r.scene;
        let lines = &scene.obstacles;
        let reach = scene.body.shape.bounding_radius();
        let mut clearance = vec![f64::INFINITY; lines.len()];
        let mut exact: Vec<&AnalyticRun> = vec![&r.analytic];
        if r.reference.law != r.analytic.law {
            exact.push(&r.reference);
        }
        let end = exact.iter().map(|a| a.trajectory.end).chain(r.engines.iter().map(|e| e.run.final_state.t));
        let steps = (end.fold(0.0, f64::max) / scene.engine.dt).floor() as usize;
        let (mut at, mut other) = (Vec::with_capacity(lines.len()), Vec::with_capacity(lines.len()));
        for k in 0..=steps {
            let t = k as f64 * scene.engine.dt;
            origins(lines, t, &mut at);
            for a in &exact {
                let p = a.trajectory.state_at(t).position;
                screen(lines, &at, &p, reach, &mut clearance);
            }
            // The engine's sample k - 1 is the state after step k, at the same t (taken steps times dt).
            for e in &r.engines {
                if let Some(s) = k.checked_sub(1).and_then(|j| e.run.samples.get(j)) {
                    let origin = if s.t == t {
                        &at
                    } else {
                        origins(lines, s.t, &mut other);
                        &other
                    };
                    screen(lines, origin, &s.state.position, reach, &mut clearance);
                }
            }
        }
        let mut touched = vec![false; lines.len()];
        let histories = exact
            .iter()
            .map(|a| (&a.impacts, &a.contact))
            .chain(r.engines.iter().map(|e| (&e.run.impacts, &e.run.contact)));
        for (impacts, contact) in histories {
            for i in impacts.iter().map(|m| m.obstacle_index).chain(contact.phases.iter().map(|p| p.obstacle_index)) {
                touched[i] = true;
            }
        }
        Reach { clearance, touched, margin: reach }
    }

    /// Whether obstacle `i` is near: touched, or within the margin at an instant screened.
    pub fn is_near(&self, i: usize) -> bool {
        self.touched[i] || self.clearance[i] <= self.margin
    }

    /// The near obstacles' indices, in scene order.
    pub fn near(&self) -> Vec<usize> {
        (0..self.touched.len()).filter(|&i| self.is_near(i)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{run_scene, RunOptions, Scene};

    #[test]
    fn far_lines_are_screened_out_and_touched_ones_kept() {
        // A disk bouncing on a floor, a wall it passes within a body size of, and one 50 m away.
        let scene = Scene::parse(
            r#"
            name = "reach"
            duration = 1.0
            [body]
            mass = 1.0
            inertia = 0.125
            position = [0.0, 1.0]
            shape = { kind = "circle", radius = 0.5 }
            [[obstacles]]
            name = "floor"
            kind = "line"
            point = [0.0, 0.0]
            direction = [1.0, 0.0]
            [[obstacles]]
            name = "near-wall"
            kind = "line"
            point = [0.9, 0.0]
            direction = [0.0, 1.0]
            [[obstacles]]
            name = "far-wall"
            kind = "line"
            point = [50.0, 0.0]
            direction = [0.0, 1.0]
            [contact]
            law = "newton"
            friction = "none"
            restitution = 0.5
            "#,
            "reach.toml".as_ref(),
        )
        .unwrap();
        let r = run_scene(&scene, &RunOptions::default());
        let reach = Reach::of(&r);
        println!("clearance {:?}, touched {:?}, margin {}", reach.clearance, reach.touched, reach.margin);
        assert_eq!(reach.near(), [0, 1]);
        assert!(reach.touched[0] && !reach.touched[1] && !reach.touched[2]);
        assert!((reach.clearance[1] - 0.4).abs() < 1e-9, "the disk's centre stays 0.9 m from the wall");
        assert!((reach.clearance[2] - 49.5).abs() < 1e-9);
        assert!(reach.clearance[0] < 0.0, "the bounding circle meets the floor at the impacts");
    }
}
