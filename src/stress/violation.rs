//! What the stress run reports as broken: a violation names its case, its kind, which side, what was seen, and
//! carries the scene text that reproduces it (`xcheck run` on that text).

use serde::Serialize;

/// Kinds of invariant violation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ViolationKind {
    /// A side panicked (caught per case).
    Panic,
    /// A unit did not finish within the case timeout (abandoned: an infinite loop or a runaway).
    Hang,
    /// NaN or infinity in an output.
    NonFinite,
    /// The analytic kinetic energy rose at an impact without an "energy gained" warning, or in flight.
    EnergyRise,
    /// The impact record's energy change disagrees with the body velocities' (`delta_energy` vs
    /// `delta_energy_velocities`).
    EnergyIdentity,
    /// The exact shape is below a line at an analytic impact time.
    Penetration,
    /// The exact shape goes below a line between analytic impacts: an impact was not reported.
    MissedImpact,
    /// After an accumulation of impacts, the trajectory's tail (free flight from the last impact to the
    /// extrapolated accumulation time, which `Trajectory::state_at` serves) goes below a line.
    AccumulationTail,
    /// An impact reported where the body does not touch the line, or while it separates.
    PhantomImpact,
    /// The analytic event search gave up (`Termination::SearchFailed`).
    SearchFailed,
    /// Times out of order, or outside the run.
    Inconsistent,
    /// The engine stopped early (non-finite state, solver failure).
    EngineStopped,
    /// A generated scene did not validate (a generator bug).
    GeneratorRejected,
    /// A targeted case's requirement does not hold.
    Targeted,
}

/// One broken invariant (or failed requirement), before it is attached to its case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Violation {
    /// What kind of violation.
    pub kind: ViolationKind,
    /// Where: a side's name (`analytic`, `reference`, an engine's: [`crate::model::Side::name`]),
    /// `comparison`, `generator`, or a targeted case's name.
    pub side: String,
    /// What was found, with its numbers.
    pub detail: String,
}

impl Violation {
    /// A violation of `kind` on `side`.
    pub fn new(kind: ViolationKind, side: &str, detail: impl Into<String>) -> Violation {
        Violation { kind, side: side.to_string(), detail: detail.into() }
    }
}

/// A violation with the scene that reproduces it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseViolation {
    /// The case's scene name.
    pub case: String,
    /// What kind of violation.
    pub kind: ViolationKind,
    /// Where: a side's name (`analytic`, `reference`, an engine's: [`crate::model::Side::name`]),
    /// `comparison`, `generator`, or a targeted case's name.
    pub side: String,
    /// What was found, with its numbers.
    pub detail: String,
    /// The scene file's text: save it and run `xcheck run` on it.
    pub scene_toml: String,
}

impl CaseViolation {
    /// The violation `f` of case `case`, with the scene file text that reproduces it.
    pub fn from_violation(case: &str, f: Violation, scene_toml: &str) -> CaseViolation {
        CaseViolation {
            case: case.to_string(),
            kind: f.kind,
            side: f.side,
            detail: f.detail,
            scene_toml: scene_toml.into(),
        }
    }
}

/// The panic payload as text.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic with a non-text payload".into()
    }
}
