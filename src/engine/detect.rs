//! Impact detection from the engine's contact impulses, one state machine per obstacle.
//!
//! # Definition of an engine impact
//!
//! The engine has no impact event: it applies contact impulses step by step. On one obstacle:
//!
//! - an impact **starts** at the first step whose summed normal impulse on the body's contact pair with that
//!   obstacle is positive after a step with none (rapier creates predictive contacts a few steps before they
//!   touch; they carry no impulse until the solver needs them);
//! - its **window** is the run of consecutive steps with positive normal impulse, at most
//!   `engine.max_impact_steps` steps: a window that reaches the cap is closed there with a warning, and no new
//!   impact starts on that obstacle until a step without impulse (persistent contact is not an impact: its
//!   phases are [`super::contact`]'s, from the same window's first step);
//! - `t` is the start time of the window's first step; the contact point is the impulse-weighted mean of the
//!   solver contact points (body side) of that step, at the pose at its start; `g_na`, `g_ha` are the line-frame
//!   velocities of that material point at the start of the window and `g_ne`, `g_he` of the same material
//!   lever at its end, relative to the line: for a moving line, minus the velocity rapier gave it over the
//!   step before the window (`d'(0)` at `t = 0`) and over the window's last step respectively (the chord
//!   velocity of its prescribed motion over the step that led to that state, see [`super::contact`]);
//!   `gap_start` is measured against the line where it is at `t`; the impulses are summed over the window
//!   (they include gravity's `m g dt` per step while in contact); `delta_energy` is the change of mechanical
//!   energy `T + V` over the window (so gravity's work is excluded: what is left is the contact's work, which
//!   on a moving line includes the platform's) and `delta_energy_velocities` the change of `T`.

use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

use crate::body::RigidBody;
use crate::geometry::{proximity, Line};
use crate::model::{BodyState, Regime};
use crate::trace::{ImpactNote, ImpactParts, ImpactRecord, Impulses};

/// Penetrations of the exact shape deeper than this (m) are flagged: rapier's default allowed linear error
/// (`normalized_allowed_linear_error` 0.005 times `length_unit` 1).
pub const PENETRATION_WARNING: f64 = 0.005;

/// `|lambda_h| >= SLIP_FRACTION mu lambda_n` counts as slip.
pub const SLIP_FRACTION: f64 = 0.99;

/// A "stick" impact whose contact point still slides faster than this fraction of the approach speed at the
/// end of the window is flagged.
pub const STICK_RESIDUAL: f64 = 0.01;

/// One step's contact between the body and one obstacle, summed over the pair's solver contacts.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepContact {
    /// Sum of rapier's normal impulses (>= 0) over the step: the trigger.
    pub impulse: f64,
    /// Impulse on the body along the line's normal (N s).
    pub lambda_n: f64,
    /// Tangential impulse on the body along the line's tangent (N s).
    pub lambda_h: f64,
    /// Sum over the solver contacts of `normal impulse * body-side contact point` (world, pose at the start of
    /// the step).
    pub weighted_point: Vector2<f64>,
    /// The line's velocity over the step as rapier moved it, paired with the state at the step's end (zero
    /// for a fixed line; only set when the pair exists).
    pub line_velocity: Vector2<f64>,
    /// The line's velocity over the previous step (the exact `d'(0)` before the first), paired with the state
    /// at the step's start.
    pub line_velocity_pre: Vector2<f64>,
    /// Sum over the solver contacts of `normal impulse * slip velocity at the end of the step`, the slip being
    /// the contact point's tangential velocity relative to the line (m/s N s).
    pub weighted_slip: f64,
    /// Friction work of the step relative to the line (J): per solver contact, its tangential impulse times the
    /// mean of its slip velocity at the start (against `line_velocity_pre`) and at the end of the step (against
    /// `line_velocity`).
    pub friction_work: f64,
}

impl StepContact {
    /// Whether the step applied a positive normal impulse.
    pub fn active(&self) -> bool {
        self.impulse > 0.0
    }
}

/// One engine step, as every obstacle's detector sees it: it started at `t` (s) in state `pre` and ended in
/// `post`.
#[derive(Clone, Copy, Debug)]
pub struct Step<'a> {
    /// Time at the start of the step (s).
    pub t: f64,
    /// The body's state at the start of the step.
    pub pre: &'a BodyState,
    /// The body's state at the end of the step.
    pub post: &'a BodyState,
}

/// Engine-side facts about one impact that [`ImpactRecord`] has no field for.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImpactDetail {
    /// Signed gap of the exact shape to the line at the start of the window (m; positive: the contact
    /// fired before touching, negative: it was already penetrating).
    pub gap_start: f64,
    /// Deepest penetration of the exact shape into the line after any step of the window (m, >= 0).
    pub penetration: f64,
    /// Steps in the window.
    pub steps: usize,
    /// The window reached `max_impact_steps`.
    pub capped: bool,
}

/// What the detector needs to know about the scene.
pub struct DetectContext<'a> {
    /// The body (for energies and the exact gap).
    pub body: &'a RigidBody,
    /// Gravity (for the mechanical energy).
    pub gravity: Vector2<f64>,
    /// The obstacles in scene order (normal, tangent and name; constant for a moving line too).
    pub lines: &'a [Line],
    /// Friction coefficient the engine was given.
    pub mu: f64,
    /// `engine.max_impact_steps`: the longest window.
    pub max_steps: usize,
}

struct Window {
    t: f64,
    pre: BodyState,
    /// The line's velocity paired with the window's start state and with its end state.
    u_first: Vector2<f64>,
    u_last: Vector2<f64>,
    point: Point2<f64>,
    steps: usize,
    lambda_n: f64,
    lambda_h: f64,
    post: BodyState,
    gap_start: f64,
    penetration: f64,
}

enum Track {
    Idle,
    Open(Box<Window>),
    /// A capped window whose contact persists.
    Held,
}

/// The per-obstacle impact state machines.
pub struct Detector<'a> {
    ctx: DetectContext<'a>,
    tracks: Vec<Track>,
    /// Impacts closed so far, in the order they closed, with their engine-side facts.
    pub impacts: Vec<(ImpactRecord, ImpactDetail)>,
}

impl<'a> Detector<'a> {
    /// A detector with every obstacle idle (no impact open).
    pub fn new(ctx: DetectContext<'a>) -> Self {
        let tracks = ctx.lines.iter().map(|_| Track::Idle).collect();
        Detector { ctx, tracks, impacts: Vec::new() }
    }

    /// Feeds `step` on obstacle `i`, with contact `c`; `gap_post` is the exact shape's gap after the step (only
    /// read while `c` is active) and `line_pre` the line where it was at the step's start.
    pub fn feed(&mut self, i: usize, step: &Step, c: &StepContact, gap_post: f64, line_pre: &Line) {
        let Step { t, pre, post } = *step;
        let track = std::mem::replace(&mut self.tracks[i], Track::Idle);
        self.tracks[i] = match (track, c.active()) {
            (Track::Idle, false) | (Track::Held, false) => Track::Idle,
            (Track::Held, true) => Track::Held,
            (Track::Idle, true) => {
                let point = Point2::from(c.weighted_point / c.impulse);
                let w = Window {
                    t,
                    pre: *pre,
                    u_first: c.line_velocity_pre,
                    u_last: c.line_velocity,
                    point,
                    steps: 0,
                    lambda_n: 0.0,
                    lambda_h: 0.0,
                    post: *post,
                    gap_start: proximity::gap(&self.ctx.body.shape, pre, line_pre),
                    penetration: 0.0,
                };
                self.extend(i, Box::new(w), post, c, gap_post)
            }
            (Track::Open(w), true) => self.extend(i, w, post, c, gap_post),
            (Track::Open(w), false) => {
                self.close(i, *w, false, false);
                Track::Idle
            }
        };
    }

    fn extend(&mut self, i: usize, mut w: Box<Window>, post: &BodyState, c: &StepContact, gap_post: f64) -> Track {
        w.steps += 1;
        w.lambda_n += c.lambda_n;
        w.lambda_h += c.lambda_h;
        w.post = *post;
        w.u_last = c.line_velocity;
        w.penetration = w.penetration.max(-gap_post);
        if w.steps >= self.ctx.max_steps {
            self.close(i, *w, true, false);
            Track::Held
        } else {
            Track::Open(w)
        }
    }

    /// Closes the windows still open when the run ends.
    pub fn finish(&mut self) {
        for i in 0..self.tracks.len() {
            if let Track::Open(w) = std::mem::replace(&mut self.tracks[i], Track::Idle) {
                self.close(i, *w, false, true);
            }
        }
    }

    fn close(&mut self, i: usize, w: Window, capped: bool, cut: bool) {
        let line = &self.ctx.lines[i];
        let body = self.ctx.body;
        let lever = w.point - w.pre.position;
        // Relative to the (possibly moving) line.
        let va = w.pre.point_velocity(&lever) - w.u_first;
        let ve = w.post.point_velocity(&lever) - w.u_last;
        let energy = |s: &BodyState| body.kinetic_energy(s) + body.potential_energy(s, &self.ctx.gravity);
        let mu = self.ctx.mu;
        let regime = if mu == 0.0 {
            Regime::Frictionless
        } else if w.lambda_h.abs() >= SLIP_FRACTION * mu * w.lambda_n {
            Regime::Slip
        } else {
            Regime::Stick
        };
        let mut notes = Vec::new();
        if capped {
            notes.push(ImpactNote::WindowCapped { steps: w.steps });
        }
        if cut {
            notes.push(ImpactNote::RunEndedInWindow);
        }
        if w.penetration > PENETRATION_WARNING {
            notes.push(ImpactNote::Penetrated { depth: w.penetration, threshold: PENETRATION_WARNING });
        }
        let approach = Vector2::new(line.normal.dot(&va), line.tangent.dot(&va));
        let after = Vector2::new(line.normal.dot(&ve), line.tangent.dot(&ve));
        if regime == Regime::Stick && after.y.abs() > STICK_RESIDUAL * approach.y.abs().max(approach.x.abs()) {
            notes.push(ImpactNote::SlidesAfterStick { g_he: after.y, slip_fraction: SLIP_FRACTION });
        }
        let record = ImpactRecord::new(ImpactParts {
            t: w.t,
            line,
            obstacle_index: i,
            point: w.point,
            approach,
            after,
            impulses: Impulses::Total(Vector2::new(w.lambda_n, w.lambda_h)),
            delta_energy: energy(&w.post) - energy(&w.pre),
            delta_energy_velocities: body.kinetic_energy(&w.post) - body.kinetic_energy(&w.pre),
            regime,
            notes,
            feature: Vec::new(),
            abc: None,
        });
        let detail = ImpactDetail { gap_start: w.gap_start, penetration: w.penetration, steps: w.steps, capped };
        self.impacts.push((record, detail));
    }
}
