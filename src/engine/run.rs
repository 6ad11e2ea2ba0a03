//! The step loop, written once over [`Backend`] (implemented by both precisions in [`super::world`]).
//!
//! Per step: one engine step, one read of the body's state, one contact lookup per obstacle, and the
//! exact-shape gap only where [`screen`] finds that it may not be positive; without `record_samples` it
//! allocates nothing (but at impacts and contact-mode changes, which push records). With it, one
//! [`StateSample`] per step, whose gaps are computed only when read.
//!
//! Gaps are measured against each line where it is at the time of the state: the loop keeps a snapshot of
//! every line at the start and at the end of the step ([`Line::at`], updated in place for moving lines only,
//! so a fixed scene does no more work than before).
//!
//! An engine whose state costs something to read back (Box2D: each read goes through `boxdd`'s checks) may
//! skip it in free flight: after each step read, [`screen::free_steps`] bounds how many steps the body surely
//! stays farther than the engine's contact range from every line, and those steps are taken without reading
//! anything (no contact can act in them, so nothing the loop computes changes); the state they end in is read
//! back before the step after them ([`Backend::read_back`]), which is read, as is the last step. With
//! `record_samples` every step is read.

use super::contact::ContactTracker;
use super::detect::{DetectContext, Detector, Step, StepContact, PENETRATION_WARNING};
use super::screen;
use super::shape::{shape_report, CollisionShape};
use super::{EngineOptions, EngineRun};
use crate::geometry::{proximity, Line};
use crate::model::BodyState;
use crate::scene::Scene;
use crate::trace::{EngineNote, EngineStop, FinalState, GapGeometry, StateSample};

/// One precision's rapier world, as the step loop sees it (all values `f64`).
pub trait Backend {
    /// Advances one time step.
    fn step(&mut self);
    /// Advances one time step without reading the engine's state back: the loop does not need it (the body is
    /// surely farther than [`Backend::unread_margin`] from every line after it). By default [`Backend::step`].
    fn step_unread(&mut self) {
        self.step()
    }
    /// The distance from every line (m) beyond which the body gets no contact in a step, if reading the state
    /// back costs enough to skip it in free flight (`None`: every step is read).
    fn unread_margin(&self) -> Option<f64> {
        None
    }
    /// Reads the state back after steps taken with [`Backend::step_unread`], so that [`Backend::state`] is the
    /// engine's state now. By default nothing (the state is always read).
    fn read_back(&mut self) {}
    /// The body's state now.
    fn state(&self) -> BodyState;
    /// The contact impulses of the last step on obstacle `i`; `pre` and `post` are the states at the step's
    /// start and end.
    fn contact(&self, i: usize, pre: &BodyState, post: &BodyState) -> StepContact;
    /// Why the engine cannot go on, if it cannot.
    fn failure(&self) -> Option<EngineStop>;
    /// The collision shape as the engine holds it.
    fn collision_shape(&self) -> &CollisionShape;
    /// Problems met so far: taken when the run starts (building the world) and when it ends (what the engine
    /// reported while stepping).
    fn take_notes(&mut self) -> Vec<EngineNote>;
}

/// A world that could not be built, or was refused: the step loop stops at once with the reason.
pub struct Unbuilt {
    /// Why.
    pub why: EngineStop,
    /// The scene's initial state.
    pub state: BodyState,
    /// The collision shape that was asked for.
    pub shape: CollisionShape,
}

impl Backend for Unbuilt {
    fn step(&mut self) {}

    fn state(&self) -> BodyState {
        self.state
    }

    fn contact(&self, _: usize, _: &BodyState, _: &BodyState) -> StepContact {
        StepContact::default()
    }

    fn failure(&self) -> Option<EngineStop> {
        Some(self.why.clone())
    }

    fn collision_shape(&self) -> &CollisionShape {
        &self.shape
    }

    fn take_notes(&mut self) -> Vec<EngineNote> {
        Vec::new()
    }
}

/// The run of an engine that was not built for the scene: no step, and the reason.
pub fn unbuilt(why: EngineStop, scene: &Scene, options: &EngineOptions) -> EngineRun {
    let unbuilt = Unbuilt {
        why,
        state: scene.initial,
        shape: CollisionShape::for_shape(&scene.body.shape, scene.engine.polygon_vertices),
    };
    run(unbuilt, scene, options)
}

/// The run of an engine this build does not have: no step, and the reason.
pub fn not_built(id: crate::model::EngineId, scene: &Scene) -> EngineRun {
    unbuilt(EngineStop::NotBuiltIn { engine: id }, scene, &EngineOptions::default())
}

fn finite(s: &BodyState) -> bool {
    s.position.coords.iter().all(|x| x.is_finite())
        && s.velocity.iter().all(|x| x.is_finite())
        && s.angle.is_finite()
        && s.omega.is_finite()
}

/// Steps `world` for the scene's duration and detects impacts.
pub fn run<B: Backend>(mut world: B, scene: &Scene, options: &EngineOptions) -> EngineRun {
    let mut notes = world.take_notes();
    let dt = scene.engine.dt;
    let steps = (scene.duration / dt).round().max(0.0) as usize;
    let lines = &scene.obstacles;
    let body = &scene.body;
    let reach = body.shape.bounding_radius();
    let mu = options.override_mu.unwrap_or(scene.contact.mu);
    let mut detector = Detector::new(DetectContext {
        body,
        gravity: scene.gravity,
        lines,
        mu,
        max_steps: scene.engine.max_impact_steps,
    });
    let mut tracker = ContactTracker::new(
        lines,
        dt,
        (scene.engine.stick_speed, mu == 0.0),
        scene.engine.max_impact_steps,
        options.record_samples,
    );
    // Each line where it is at the start and at the end of the current step.
    let moving: Vec<usize> = (0..lines.len()).filter(|&i| lines[i].is_moving()).collect();
    let mut line_pre: Vec<Line> = lines.iter().map(|l| l.at(0.0)).collect();
    let mut line_post = line_pre.clone();
    let mut samples = Vec::with_capacity(if options.record_samples { steps.min(1 << 20) } else { 0 });
    let geometry = options.record_samples.then(|| GapGeometry::of(scene));
    let mut gaps = vec![0.0; lines.len()];
    let mut max_penetration: f64 = 0.0;
    let mut pre = world.state();
    let mut taken = 0;
    let unread_margin = if options.record_samples { None } else { world.unread_margin() };
    let peak = lines.iter().map(screen::peak_speed).fold(0.0, f64::max);
    // The first step whose end state is read (the ones before it end surely far from every line).
    let mut read_at = 0;
    let mut unread = false;
    for k in 0..steps {
        if k < read_at && k + 1 < steps {
            world.step_unread();
            if let Some(why) = world.failure() {
                notes.push(EngineNote::Stopped { steps: k, why });
                break;
            }
            unread = true;
            continue;
        }
        if unread {
            // This step starts where the unread ones ended: its contacts and impacts are measured from there.
            unread = false;
            world.read_back();
            if let Some(why) = world.failure() {
                notes.push(EngineNote::Stopped { steps: k, why });
                break;
            }
            pre = world.state();
            taken = k;
        }
        world.step();
        let post = world.state();
        if let Some(why) = world.failure() {
            notes.push(EngineNote::Stopped { steps: k, why });
            break;
        }
        if !finite(&post) {
            notes.push(EngineNote::Stopped { steps: k, why: EngineStop::NonFinite });
            break;
        }
        taken = k + 1;
        let t = k as f64 * dt;
        let t1 = taken as f64 * dt;
        for &i in &moving {
            line_pre[i].point = lines[i].point + lines[i].motion.displacement(t);
            line_post[i].point = lines[i].point + lines[i].motion.displacement(t1);
        }
        let step = Step { t, pre: &pre, post: &post };
        for (i, line) in line_post.iter().enumerate() {
            let c = world.contact(i, &pre, &post);
            gaps[i] = if c.active() || !screen::clear_of(&body.shape, reach, &post, line) {
                proximity::gap(&body.shape, &post, line)
            } else {
                f64::INFINITY
            };
            max_penetration = max_penetration.max(-gaps[i]);
            detector.feed(i, &step, &c, gaps[i], &line_pre[i]);
            tracker.feed(i, t, t1, &c);
        }
        if let Some(margin) = unread_margin {
            read_at = k + 1 + screen::free_steps(&post, &line_post, reach, scene.gravity.norm(), peak, dt, margin);
        }
        if geometry.is_some() {
            samples.push(StateSample::new(scene, geometry.as_ref(), t1, post));
        }
        pre = post;
    }
    detector.finish();
    notes.append(&mut world.take_notes());
    if max_penetration > PENETRATION_WARNING {
        notes.push(EngineNote::Penetration { depth: max_penetration, threshold: PENETRATION_WARNING });
    }
    let mut found = std::mem::take(&mut detector.impacts);
    found.sort_by(|a, b| a.0.t.total_cmp(&b.0.t));
    let (impacts, impact_details) = found.into_iter().unzip();
    EngineRun {
        impacts,
        impact_details,
        samples,
        final_state: FinalState::new(taken as f64 * dt, &pre, body, &scene.gravity),
        shape: shape_report(&body.shape, world.collision_shape()),
        collision: world.collision_shape().clone(),
        max_penetration,
        steps: taken,
        wall_seconds: 0.0,
        notes,
        contact: tracker.finish(taken as f64 * dt),
    }
}
