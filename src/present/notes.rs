//! Notes in words: the one place [`ImpactNote`], [`EngineNote`] and [`ContactNote`] become text (terminal
//! tables, pages, log lines).

use std::fmt;

use super::num;
use crate::trace::{ContactNote, EngineLimit, EngineNote, EngineStop, ImpactNote};

impl fmt::Display for ImpactNote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ImpactNote::SlidingMapDegenerate { k } => write!(
                f,
                "sliding map degenerate: A - s mu B = {k:.6e} <= 0, gN' cannot reach 0 along the assumed slip"
            ),
            ImpactNote::StrongeExpansionUndefined { k } => {
                write!(f, "Stronge expansion undefined: gN' does not grow along the path (k = {k:.6e})")
            }
            ImpactNote::NegativeNormalImpulse { phase, lambda_n } => {
                write!(f, "Lambda_N < 0 in {phase}: Lambda_N = {lambda_n:.6e} (the contact would pull)")
            }
            ImpactNote::AdherenceExceedsFriction { phase, lambda_h, limit } => {
                write!(f, "adherence needs |Lambda_H| = {lambda_h:.6e} > mu Lambda_N = {limit:.6e} in {phase}")
            }
            ImpactNote::SlidingReverses { phase, from, to } => {
                write!(f, "sliding would reverse in {phase}: gH' goes from {from:+.6e} to {to:+.6e}")
            }
            ImpactNote::PathDoesNotEnd => {
                f.write_str("the Darboux-Keller impulse path does not end (G not positive definite in f64)")
            }
            ImpactNote::EnergyGained { delta, law, friction, simultaneous } => write!(
                f,
                "energy gained: dT = {delta:+.6e} J with the {law} law and {friction} friction{}",
                if *simultaneous { " (simultaneous contacts)" } else { "" }
            ),
            ImpactNote::SimultaneousAsSingle { others } => {
                write!(f, "simultaneous contact with {}: resolved as a single-contact impact", others.join(", "))
            }
            ImpactNote::JointFrictionAsCoulomb { friction } => write!(
                f,
                "simultaneous contacts: the {friction} friction model is an assumption about one contact; Coulomb's \
                 law is applied at impulse level instead"
            ),
            ImpactNote::JointStrongeAsPoisson => {
                f.write_str("Stronge's law with simultaneous contacts is applied as Poisson's")
            }
            ImpactNote::JointIndeterminate { phase, solutions } => write!(
                f,
                "{phase}: {solutions} admissible impulse solutions with different outcomes (Painleve-type \
                 indeterminacy); the one farthest inside its friction cones is used"
            ),
            ImpactNote::JointInconsistent { phase } => {
                write!(f, "{phase}: no admissible impulse solution (Painleve-type inconsistency)")
            }
            ImpactNote::SolvedJointly { obstacle, contacts, on_obstacle } => {
                let features: Vec<String> = on_obstacle.iter().map(|c| c.feature.to_string()).collect();
                let impulses: Vec<String> =
                    on_obstacle.iter().map(|c| format!("({:.6}, {:.6})", c.impulse[0], c.impulse[1])).collect();
                let states: Vec<&str> = on_obstacle.iter().map(|c| c.state.name()).collect();
                write!(
                    f,
                    "simultaneous contact of {} on '{}', solved jointly (complementarity problem over {contacts} \
                     contacts); impulses (N, H) {}; states {}",
                    features.join(", "),
                    super::printable(obstacle),
                    impulses.join(", "),
                    states.join(", ")
                )
            }
            ImpactNote::WindowCapped { steps } => {
                write!(f, "impact window capped at {steps} steps: persistent contact")
            }
            ImpactNote::RunEndedInWindow => f.write_str("the run ended inside the impact window"),
            ImpactNote::Penetrated { depth, threshold } => {
                write!(f, "exact shape penetrated {depth:.3e} m (> {threshold} m)")
            }
            ImpactNote::SlidesAfterStick { g_he, slip_fraction } => write!(
                f,
                "the contact still slides after the window (g_he = {g_he:.4e} m/s) although |lambda_h| < \
                 {slip_fraction} mu lambda_n: the engine's friction bound is below mu lambda_n"
            ),
        }
    }
}

impl fmt::Display for EngineStop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EngineStop::Quarantined { bodies, colliders } => {
                write!(f, "the engine removed {bodies} bodies and {colliders} colliders (non-finite state)")
            }
            EngineStop::NonFinite => f.write_str("non-finite body state"),
            EngineStop::LeftSegment { line, length } => write!(
                f,
                "the body reached the end of the {length:.1} m segment standing for line '{}'",
                super::printable(line)
            ),
            EngineStop::Engine { message } => f.write_str(&super::printable(message)),
            EngineStop::NotBuiltIn { engine } => write!(f, "{engine} is not built in (cargo feature `{engine}`)"),
            EngineStop::Refused { limit } => write!(f, "refused before the run: {limit}"),
            EngineStop::Assertion { condition, file, line } => write!(
                f,
                "the engine's assertion `{}` failed ({}:{line}): its state from there on is not the scene's, so the \
                 run stops at the end of that step",
                super::printable(condition),
                super::printable(file)
            ),
            EngineStop::Warned { message } => write!(
                f,
                "the engine warned \"{}\": a run that warns so did not simulate the scene, so it stops at the end of \
                 that step",
                super::printable(message)
            ),
        }
    }
}

/// `f32` or `f64`, as the scene file writes it.
fn precision_name(p: crate::model::Precision) -> &'static str {
    p.name()
}

impl fmt::Display for EngineLimit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EngineLimit::PositionSpacing { precision, axis, coordinate, spacing, first_step, stuck, lag, size } => {
                write!(
                    f,
                    "where the body starts ({axis} = {} m) {} positions are {} m apart, and gravity moves a \
                     body at rest by {} m over a step: it would stay put for {} s and lag its fall by at least {} m \
                     (the body is {} m in size), so the engine cannot step it there",
                    num(*coordinate),
                    precision_name(*precision),
                    num(*spacing),
                    num(*first_step),
                    num(*stuck),
                    num(*lag),
                    num(*size)
                )
            }
            EngineLimit::MotionLost { precision, axis, coordinate, spacing, speed, step, stepped, lag, size } => {
                write!(
                    f,
                    "where the body starts ({axis} = {} m) {} positions are {} m apart, and its {} m/s along \
                     {axis} moves it by {} m over a step, which the engine rounds to {} m every step: it would be \
                     {} m off over the run (the body is {} m in size), so the engine cannot step it there",
                    num(*coordinate),
                    precision_name(*precision),
                    num(*spacing),
                    num(*speed),
                    num(*step),
                    num(*stepped),
                    num(*lag),
                    num(*size)
                )
            }
            EngineLimit::VelocitySpacing { precision, axis, speed, spacing, change } => write!(
                f,
                "at the body's starting speed along {axis} ({} m/s) {} velocities are {} m/s apart, more than \
                 gravity's change over a sub-step ({} m/s): the engine would not feel gravity",
                num(*speed),
                precision_name(*precision),
                num(*spacing),
                num(*change)
            ),
            EngineLimit::SegmentTooLong { line, reach, limit, spacing, resolution } => write!(
                f,
                "the body can get {} m along line '{}' over the run (from its start, speed and gravity, and the \
                 lines' motion), and the engine holds a line as a segment: beyond {} m either side of its centre, f32 \
                 coordinates relative to its end are {} m apart or more, coarser than the {} m its collision \
                 tolerates",
                num(*reach),
                super::printable(line),
                num(*limit),
                num(*spacing),
                num(*resolution)
            ),
        }
    }
}

impl fmt::Display for EngineNote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EngineNote::DegeneratePolygon { vertices } => write!(
                f,
                "collision polygon of {vertices} vertices is degenerate at this precision: its convex hull is used"
            ),
            EngineNote::PolygonCollapsed { radius } => {
                write!(f, "collision polygon collapsed at this precision: replaced by a ball of radius {radius:e}")
            }
            EngineNote::HullDroppedVertices { kept, of } => write!(
                f,
                "the engine's hull builder kept {kept} of the polygon's {of} vertices (it welds points closer \
                 than its linear slop and drops points within it of their neighbours' chord)"
            ),
            EngineNote::FanDroppedVertices { dropped, of, pieces } => write!(
                f,
                "the engine's hull builder cannot hold {dropped} of the polygon's {of} vertices: the collision \
                 shape is the {pieces} fan pieces without them"
            ),
            EngineNote::ShapeRefused { shape, error, instead } => {
                write!(f, "the engine refused the {shape}: {}; {instead} stands for it", super::printable(error))
            }
            EngineNote::ContactSoftnessCapped { asked, cap } => write!(
                f,
                "the engine caps the contact stiffness at {cap} Hz (an eighth of the sub-step rate): the contacts \
                 are softer than the {asked} Hz asked"
            ),
            EngineNote::MassNotNormal { mass, inertia } => {
                write!(f, "mass {mass} kg or inertia {inertia} kg m^2 is not a normal number at this precision")
            }
            EngineNote::Stopped { steps: 0, why: EngineStop::Refused { limit } } => write!(f, "not run: {limit}"),
            EngineNote::Stopped { steps, why } => write!(f, "stopped after {steps} steps: {why}"),
            EngineNote::Penetration { depth, threshold } => write!(
                f,
                "the exact shape penetrated a line by {depth:.3e} m (> {threshold} m); e.g. a body moving about its \
                 size per step or spinning too fast for the step"
            ),
            EngineNote::EngineLog { message, count: 1 } => {
                write!(f, "the engine logged: {}", super::printable(message))
            }
            EngineNote::EngineLog { message, count } => {
                write!(f, "the engine logged {count} times: {}", super::printable(message))
            }
            EngineNote::EngineLogOthers { count } => write!(f, "the engine logged {count} more messages (not kept)"),
        }
    }
}

impl fmt::Display for ContactNote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ContactNote::Painleve { detail, .. } => f.write_str(detail),
        }
    }
}

/// Notes joined by `; ` for a table cell or a log line.
pub fn joined<T: fmt::Display>(notes: &[T]) -> String {
    notes.iter().map(T::to_string).collect::<Vec<_>>().join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::EngineId;

    /// An engine left out of the build says which cargo feature brings it (the words it had as a message).
    #[test]
    fn an_engine_not_built_in_names_its_feature() {
        let why = EngineStop::NotBuiltIn { engine: EngineId::Box2d };
        let note = EngineNote::Stopped { steps: 0, why: why.clone() };
        println!("{note}");
        assert_eq!(why.to_string(), "box2d is not built in (cargo feature `box2d`)");
        assert_eq!(note.to_string(), "stopped after 0 steps: box2d is not built in (cargo feature `box2d`)");
    }

    /// What stands for a refused shape is a type; its words, on the page and in summary.json, are as they were.
    #[test]
    fn a_refused_shape_says_what_stands_for_it() {
        use crate::trace::Stand;
        let note = |instead| EngineNote::ShapeRefused { shape: "box [0.5, 0.0]".into(), error: "e".into(), instead };
        for (stand, words) in [(Stand::BallOfSameArea, "a ball of the same area"), (Stand::NoShape, "no shape")] {
            let json = serde_json::to_string(&note(stand)).unwrap();
            println!("{}; {json}", note(stand));
            assert_eq!(
                note(stand).to_string(),
                format!("the engine refused the box [0.5, 0.0]: e; {words} stands for it")
            );
            assert!(json.contains(&format!("\"instead\":\"{words}\"")), "{json}");
        }
    }
}
