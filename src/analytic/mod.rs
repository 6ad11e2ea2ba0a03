//! The exact event-driven model: flight, event, impact map, flight, ...
//!
//! Between impacts the body is in free flight ([`flight`]); the next impact is the earliest closing contact of
//! any feature with any line ([`events`]); at the impact the contact frame gives `W_N`, `W_H` and
//! `G = [[A, B], [B, C]]`, the impact map ([`laws`]) gives the impulses, and the generalized velocity jumps by
//! `q'_E = q'_A + M^-1 (W_N Lambda_N + W_H Lambda_H)` (eq. (12) and (15) added).
//! Work grows with the number of events, not with simulated time: nothing is sampled on a grid unless the
//! scene asks for the paper's RK4 method.

pub mod events;
pub mod flight;
pub mod laws;

use nalgebra::{Vector2, Vector3};

use crate::body::BodyState;
use crate::geometry::proximity::{contact_frame, frame_at};
use crate::geometry::{Feature, Line};
use crate::scene::Scene;
use crate::trace::{FinalState, ImpactRecord, Termination};
use flight::{ballistic, rk4_step, FlightMethod};
use laws::{resolve, ContactLaw};

/// Two contacts closer in time than this are reported as simultaneous (s).
pub const SIMULTANEOUS_TOL: f64 = 1e-9;

/// The body's motion as closed-form flight pieces: `state_at(t)` is exact anywhere.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// `(t_start, state at t_start just after any impact)`, increasing in time.
    pub pieces: Vec<(f64, BodyState)>,
    pub end: f64,
    pub gravity: Vector2<f64>,
}

impl Trajectory {
    /// State at time `t` (clamped to the run's span).
    pub fn state_at(&self, t: f64) -> BodyState {
        let t = t.clamp(0.0, self.end);
        let i = self.pieces.partition_point(|(t0, _)| *t0 <= t).saturating_sub(1);
        let (t0, s0) = self.pieces[i];
        ballistic(&s0, &self.gravity, t - t0)
    }
}

/// Counters of the work done.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunStats {
    /// Event searches started (one per flight segment).
    pub searches: usize,
    /// RK4 steps taken (RK4 flight only).
    pub rk4_steps: usize,
}

/// The result of one analytic run.
#[derive(Clone, Debug)]
pub struct AnalyticRun {
    pub law: ContactLaw,
    pub impacts: Vec<ImpactRecord>,
    pub termination: Termination,
    pub final_state: FinalState,
    pub trajectory: Trajectory,
    pub stats: RunStats,
}

/// Runs the scene with its own contact law.
pub fn simulate(scene: &Scene) -> AnalyticRun {
    simulate_with(scene, &scene.contact)
}

/// Runs the scene with contact law `law` (to compare laws on one scene).
pub fn simulate_with(scene: &Scene, law: &ContactLaw) -> AnalyticRun {
    let mut run = EventLoop::new(scene, law);
    let termination = match scene.analytic.flight {
        FlightMethod::ClosedForm => run.closed_form(),
        FlightMethod::Rk4 => run.rk4(),
    };
    // The run's own end: the duration, or the last impact (an accumulation's extrapolated time lies beyond
    // what was integrated, and the trajectory is not extended into the persistent contact).
    let end = run.t;
    let final_state = FinalState::new(end, &run.state, &scene.body, &scene.gravity);
    AnalyticRun {
        law: *law,
        impacts: run.impacts,
        termination,
        final_state,
        trajectory: Trajectory { pieces: run.pieces, end, gravity: scene.gravity },
        stats: run.stats,
    }
}

struct EventLoop<'a> {
    scene: &'a Scene,
    law: &'a ContactLaw,
    t: f64,
    state: BodyState,
    impacts: Vec<ImpactRecord>,
    pieces: Vec<(f64, BodyState)>,
    stats: RunStats,
    /// `(line, feature)` of each contact of the last impact.
    anchors: Vec<(usize, Feature)>,
}

impl<'a> EventLoop<'a> {
    fn new(scene: &'a Scene, law: &'a ContactLaw) -> Self {
        let s = scene.initial_state();
        EventLoop {
            scene,
            law,
            t: 0.0,
            state: s,
            impacts: Vec::new(),
            pieces: vec![(0.0, s)],
            stats: RunStats::default(),
            anchors: Vec::new(),
        }
    }

    fn closed_form(&mut self) -> Termination {
        let sc = self.scene;
        loop {
            if self.impacts.len() >= sc.analytic.max_impacts {
                return Termination::ImpactLimit { t: self.t, limit: sc.analytic.max_impacts };
            }
            self.stats.searches += 1;
            let horizon = sc.duration - self.t;
            let contacts =
                match events::first_contacts(&sc.body, &sc.obstacles, &self.state, &sc.gravity, horizon, &self.anchors)
                {
                    Ok(c) => c,
                    Err(e) => return Termination::SearchFailed { t: self.t, detail: format!("{e:?}") },
                };
            let Some(first) = contacts.first().copied() else {
                self.state = ballistic(&self.state, &sc.gravity, horizon);
                self.t = sc.duration;
                return Termination::Duration { t: sc.duration };
            };
            self.state = ballistic(&self.state, &sc.gravity, first.tau);
            self.t += first.tau;
            // Contacts closing together, at distinct body points, are one simultaneous impact.
            let u = |st: &BodyState, c: &events::Contact| st.rotation().inverse() * (-sc.obstacles[c.line].normal);
            let mut together: Vec<(usize, Feature, nalgebra::Point2<f64>)> = Vec::new();
            for c in contacts.iter().filter(|c| c.tau - first.tau < SIMULTANEOUS_TOL) {
                let Some(p) = sc.body.shape.feature_point(c.feature, u(&self.state, c)) else { continue };
                if !together.iter().any(|(l, _, q)| *l == c.line && (q - p).norm() < 1e-9) {
                    together.push((c.line, c.feature, p));
                }
            }
            let end = if together.len() > 1 {
                self.simultaneous_impact(&together)
            } else {
                self.impact(first.line, Some(first.feature), Vec::new())
            };
            if let Some(end) = end {
                return end;
            }
        }
    }

    fn rk4(&mut self) -> Termination {
        let sc = self.scene;
        let h = sc.analytic.rk4_step;
        let gap = |s: &BodyState, line: &Line| contact_frame(&sc.body.shape, s, line).1.gap;
        self.stats.searches += 1;
        while self.t < sc.duration {
            if self.impacts.len() >= sc.analytic.max_impacts {
                return Termination::ImpactLimit { t: self.t, limit: sc.analytic.max_impacts };
            }
            let step = h.min(sc.duration - self.t);
            let next = rk4_step(&self.state, &sc.gravity, step);
            self.stats.rk4_steps += 1;
            // Sampled detection: a line is hit where the gap is negative at the end of a step.
            let mut hit: Option<(f64, usize)> = None;
            for (li, line) in sc.obstacles.iter().enumerate() {
                if gap(&next, line) >= 0.0 {
                    continue;
                }
                let (mut lo, mut hi) = (0.0, step);
                while hi - lo > events::TIME_TOL {
                    let mid = 0.5 * (lo + hi);
                    if gap(&rk4_step(&self.state, &sc.gravity, mid), line) < 0.0 {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                if hit.map_or(true, |(t, _)| lo < t) {
                    hit = Some((lo, li));
                }
            }
            match hit {
                Some((tau, li)) => {
                    self.state = rk4_step(&self.state, &sc.gravity, tau);
                    self.t += tau;
                    self.stats.rk4_steps += 1;
                    if let Some(end) = self.impact(li, None, Vec::new()) {
                        return end;
                    }
                }
                None => {
                    self.state = next;
                    self.t += step;
                }
            }
        }
        Termination::Duration { t: sc.duration }
    }

    /// Resolves an impact on line `li` at the current state; returns a termination if impacts accumulate.
    /// `simultaneous` names contacts that closed at the same time but are resolved separately.
    fn impact(&mut self, li: usize, feature: Option<Feature>, simultaneous: Vec<String>) -> Option<Termination> {
        let sc = self.scene;
        let line = &sc.obstacles[li];
        let (support_feature, support_frame) = contact_frame(&sc.body.shape, &self.state, line);
        // The feature the search tracked; its point where it still answers, else the support point.
        let u = self.state.rotation().inverse() * (-line.normal);
        let (feature, frame) = match feature.and_then(|f| sc.body.shape.feature_point(f, u).map(|p| (f, p))) {
            Some((f, p)) => (f, frame_at(&self.state, line, &p)),
            None => (support_feature, support_frame),
        };
        let m_inv = sc.body.inverse_mass_matrix();
        let g = frame.delassus(&m_inv);
        let qdot_a = self.state.qdot();
        let approach = frame.relative_velocity(&qdot_a);
        let out = resolve(self.law, &g, &approach);
        let total = out.total();
        let qdot_e: Vector3<f64> = qdot_a + m_inv * (frame.w_n() * total.x + frame.w_h() * total.y);
        let t_a = sc.body.kinetic_energy(&self.state);
        self.state = self.state.with_qdot(&qdot_e);
        let t_e = sc.body.kinetic_energy(&self.state);
        let velocity_e = frame.relative_velocity(&qdot_e);

        let mut warnings = out.warnings.clone();
        if !simultaneous.is_empty() {
            warnings.push(format!(
                "simultaneous contact with {}: resolved as a single-contact impact",
                simultaneous.join(", ")
            ));
        }
        self.impacts.push(ImpactRecord {
            t: self.t,
            obstacle: line.name.clone(),
            obstacle_index: li,
            point: [frame.point.x, frame.point.y],
            normal: [line.normal.x, line.normal.y],
            tangent: [line.tangent.x, line.tangent.y],
            g_na: approach.x,
            g_ha: approach.y,
            lambda_nc: Some(out.compression.x),
            lambda_hc: Some(out.compression.y),
            lambda_ne: Some(out.expansion.x),
            lambda_he: Some(out.expansion.y),
            lambda_n: total.x,
            lambda_h: total.y,
            g_ne: velocity_e.x,
            g_he: velocity_e.y,
            delta_energy: out.delta_energy(&approach),
            delta_energy_velocities: t_e - t_a,
            regime: out.regime.name().to_string(),
            warnings,
            feature: Some(feature_name(feature)),
            abc: Some([g[(0, 0)], g[(0, 1)], g[(1, 1)]]),
        });
        self.pieces.push((self.t, self.state));
        self.anchors = vec![(li, feature)];
        self.accumulation(li, velocity_e.x)
    }

    /// Resolves contacts that close at the same instant together (frictionless complementarity problem,
    /// [`laws::simultaneous`]), reporting one record per obstacle with the impulse-weighted contact point.
    fn simultaneous_impact(&mut self, contacts: &[(usize, Feature, nalgebra::Point2<f64>)]) -> Option<Termination> {
        let sc = self.scene;
        let frames: Vec<_> = contacts.iter().map(|(l, _, p)| frame_at(&self.state, &sc.obstacles[*l], p)).collect();
        let m_inv = sc.body.inverse_mass_matrix();
        let qdot_a = self.state.qdot();
        let slipping = frames.iter().any(|f| f.relative_velocity(&qdot_a).y.abs() > 1e-9);
        if self.law.friction != laws::FrictionModel::None && self.law.mu > 0.0 && slipping {
            // Coupled impacts with friction are not modelled: resolve the first alone and say so.
            let names: Vec<String> = contacts[1..]
                .iter()
                .map(|(l, f, _)| format!("{} on '{}'", feature_name(*f), sc.obstacles[*l].name))
                .collect();
            return self.impact(contacts[0].0, Some(contacts[0].1), names);
        }
        let n = frames.len();
        let w_n: Vec<Vector3<f64>> = frames.iter().map(|f| f.w_n()).collect();
        let g = nalgebra::DMatrix::from_fn(n, n, |i, j| w_n[i].dot(&(m_inv * w_n[j])));
        let u = nalgebra::DVector::from_fn(n, |i, _| w_n[i].dot(&qdot_a));
        let out = laws::simultaneous::resolve_frictionless(self.law.law, self.law.restitution, &g, &u);
        let total = &out.compression + &out.expansion;
        let qdot_e = qdot_a + m_inv * (0..n).fold(Vector3::zeros(), |acc, i| acc + w_n[i] * total[i]);
        let u_e = nalgebra::DVector::from_fn(n, |i, _| w_n[i].dot(&qdot_e));
        let t_a = sc.body.kinetic_energy(&self.state);
        self.state = self.state.with_qdot(&qdot_e);
        let d_t = sc.body.kinetic_energy(&self.state) - t_a;
        let share = |i: usize| 0.5 * total[i] * (u[i] + u_e[i]);
        let share_total: f64 = (0..n).map(share).sum();

        let mut lines: Vec<usize> = contacts.iter().map(|c| c.0).collect();
        lines.dedup();
        let mut hit_line = lines[0];
        let mut best = -1.0;
        for &li in &lines {
            let idx: Vec<usize> = (0..n).filter(|&i| contacts[i].0 == li).collect();
            let sum = |v: &nalgebra::DVector<f64>| idx.iter().map(|&i| v[i]).sum::<f64>();
            let (ln, lc) = (sum(&total), sum(&out.compression));
            // Impulse-weighted contact point (the first contact's if nothing pushes).
            let point = if ln > 0.0 {
                nalgebra::Point2::from(
                    idx.iter().fold(Vector2::zeros(), |a, &i| a + frames[i].point.coords * total[i]) / ln,
                )
            } else {
                frames[idx[0]].point
            };
            let line = &sc.obstacles[li];
            let frame = crate::geometry::ContactFrame {
                point,
                normal: line.normal,
                tangent: line.tangent,
                lever: point - self.state.position,
                gap: line.signed_distance(&point),
            };
            let (before, after) = (frame.relative_velocity(&qdot_a), frame.relative_velocity(&qdot_e));
            let de: f64 = idx.iter().map(|&i| share(i)).sum();
            let names: Vec<String> = idx.iter().map(|&i| feature_name(contacts[i].1)).collect();
            let mut warnings = out.warnings.clone();
            warnings.push(format!(
                "simultaneous contact of {} on '{}', solved jointly (frictionless complementarity problem); \
                 impulses {}",
                names.join(", "),
                line.name,
                idx.iter().map(|&i| format!("{:.6}", total[i])).collect::<Vec<_>>().join(", ")
            ));
            self.impacts.push(ImpactRecord {
                t: self.t,
                obstacle: line.name.clone(),
                obstacle_index: li,
                point: [point.x, point.y],
                normal: [line.normal.x, line.normal.y],
                tangent: [line.tangent.x, line.tangent.y],
                g_na: before.x,
                g_ha: before.y,
                lambda_nc: Some(lc),
                lambda_hc: Some(0.0),
                lambda_ne: Some(ln - lc),
                lambda_he: Some(0.0),
                lambda_n: ln,
                lambda_h: 0.0,
                g_ne: after.x,
                g_he: after.y,
                delta_energy: de,
                // One obstacle: the whole kinetic energy change; several: apportioned like the identity's terms.
                delta_energy_velocities: if share_total != 0.0 { d_t * de / share_total } else { 0.0 },
                regime: laws::Regime::Frictionless.name().to_string(),
                warnings,
                feature: Some(names.join(" + ")),
                abc: None,
            });
            if ln > best {
                best = ln;
                hit_line = li;
            }
        }
        self.pieces.push((self.t, self.state));
        self.anchors = contacts.iter().map(|c| (c.0, c.1)).collect();
        let g_ne = (0..n).filter(|&i| contacts[i].0 == hit_line).map(|i| u_e[i]).fold(f64::INFINITY, f64::min);
        self.accumulation(hit_line, g_ne)
    }

    /// Detects an accumulation of impacts on line `li` after an impact that left normal velocity `g_ne`, and
    /// stops runs the impact law has made inadmissible.
    fn accumulation(&self, li: usize, g_ne: f64) -> Option<Termination> {
        let sc = self.scene;
        let s = &self.state;
        // Energy scale of the scene: initial kinetic energy plus the potential energy of falling one body size.
        let b = &sc.body;
        let scale = b.kinetic_energy(&sc.initial) + b.mass * sc.gravity.norm() * (b.shape.bounding_radius() + 1.0);
        let kinetic = b.kinetic_energy(s);
        if !(kinetic.is_finite() && s.position.coords.iter().all(|x| x.is_finite()) && kinetic < 1e6 * scale) {
            return Some(Termination::Inadmissible {
                t: self.t,
                detail: format!(
                    "runaway: kinetic energy {kinetic:.3e} J, more than 1e6 times the scene's energy scale {scale:.3e} J, \
                     fed by a flagged energy-gaining impact law"
                ),
            });
        }
        if g_ne <= -sc.analytic.zeno_speed {
            return Some(Termination::Inadmissible {
                t: self.t,
                detail: format!(
                    "the impact left the contact on '{}' closing (gN'_E = {g_ne:.6e} m/s): the assumed regime is not \
                     admissible here",
                    sc.obstacles[li].name
                ),
            });
        }
        if g_ne >= sc.analytic.zeno_speed {
            return None;
        }
        // Estimate the accumulation point from the last two intervals on this line: for bounces that shrink
        // by a constant ratio r, the remaining flights sum to dt_k r / (1 - r).
        let times: Vec<f64> = self.impacts.iter().rev().take_while(|i| i.obstacle_index == li).map(|i| i.t).collect();
        let (ratio, t_acc) = if times.len() >= 3 {
            let (d1, d0) = (times[0] - times[1], times[1] - times[2]);
            let r = d1 / d0;
            if r > 0.0 && r < 1.0 {
                (r, times[0] + d1 * r / (1.0 - r))
            } else {
                (0.0, times[0])
            }
        } else {
            (0.0, self.t)
        };
        Some(Termination::Accumulation {
            t: t_acc,
            obstacle: sc.obstacles[li].name.clone(),
            last_impact: self.t,
            ratio,
            detail: format!(
                "post-impact normal velocity {g_ne:.3e} m/s < zeno_speed {:.1e} m/s after {} impacts on it; \
                 persistent contact follows",
                sc.analytic.zeno_speed,
                times.len()
            ),
        })
    }
}

/// Human name of a feature.
pub fn feature_name(f: Feature) -> String {
    match f {
        Feature::Vertex(i) => format!("vertex {i}"),
        Feature::Arc => "arc".into(),
        Feature::Rim => "rim".into(),
    }
}
