//! What the stress run reports as broken: a violation names its case, its kind, which side, what was seen, and
//! carries the scene text that reproduces it (`xcheck run` on that text).

use std::fmt;

use serde::Serialize;

use crate::model::Side;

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

/// Where a violation was found: one of the scene's runs, the scene generator, or a whole unit of work.
///
/// Written as its name (`analytic`, `reference`, an engine's, `generator`, or the unit's name) in the report and
/// in stress.json's `side`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Culprit {
    /// One of the scene's runs ([`Side::name`]).
    Side(Side),
    /// The random scene generator: a scene it wrote did not validate.
    Generator,
    /// A unit of work as a whole, by its name: a targeted case (its requirement failed), or a unit that panicked
    /// or hung outside any one side's guard.
    Unit(String),
}

impl fmt::Display for Culprit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Culprit::Side(s) => f.write_str(s.name()),
            Culprit::Generator => f.write_str("generator"),
            Culprit::Unit(name) => f.write_str(name),
        }
    }
}

impl Serialize for Culprit {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl From<Side> for Culprit {
    fn from(s: Side) -> Culprit {
        Culprit::Side(s)
    }
}

/// One broken invariant (or failed requirement), before it is attached to its case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Violation {
    /// What kind of violation.
    pub kind: ViolationKind,
    /// Where it was found.
    pub side: Culprit,
    /// What was found, with its numbers.
    pub detail: String,
}

impl Violation {
    /// A violation of `kind` found on `side`.
    pub fn new(kind: ViolationKind, side: impl Into<Culprit>, detail: impl Into<String>) -> Violation {
        Violation { kind, side: side.into(), detail: detail.into() }
    }
}

/// A violation with the scene that reproduces it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseViolation {
    /// The case's scene name.
    pub case: String,
    /// What kind of violation.
    pub kind: ViolationKind,
    /// Where it was found.
    pub side: Culprit,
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::EngineId;

    /// The report and stress.json name a culprit as the text they did when it was a string.
    #[test]
    fn a_culprit_is_written_as_its_name() {
        let names = [
            (Culprit::Side(Side::Analytic), "analytic"),
            (Culprit::Side(Side::Reference), "reference"),
            (Culprit::Side(Side::Engine(EngineId::Rapier2d)), "rapier2d"),
            (Culprit::Generator, "generator"),
            (Culprit::Unit("targeted case 'x', row 3".into()), "targeted case 'x', row 3"),
        ];
        for (c, name) in names {
            let json = serde_json::to_string(&Violation::new(ViolationKind::Panic, c.clone(), "d")).unwrap();
            println!("{c:?}: {json}");
            assert_eq!(c.to_string(), name);
            assert!(json.contains(&format!("\"side\":\"{name}\"")), "{json}");
        }
    }
}
