//! Notes: what a side says about one impact or one run beyond its numbers (an impact law's assumption that does
//! not hold, how a special case was resolved, what the engine's impact detection did), as data. They are put
//! into words only where text is presented ([`crate::present::notes`]); code decides on the variant, never on
//! the wording.

use serde::{Deserialize, Serialize};

use crate::model::{EngineId, Feature, FrictionModel, ImpactLaw, Precision};

named_enum! {
    /// The phase of an impact a note is about.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum ImpactPhase {
        /// From first contact to `gN' = 0`.
        Compression = "compression",
        /// From `gN' = 0` to separation.
        Expansion = "expansion",
        /// Newton's law in a simultaneous impact: the whole impact at once.
        Whole = "whole impact",
    }
}

named_enum! {
    /// The state of one contact in a simultaneous impact.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum JointState {
        /// The contact did not take impulse.
        Open = "open",
        /// The contact point stuck.
        Stick = "stick",
        /// The contact point slipped.
        Slip = "slip",
        /// Closed without friction.
        Frictionless = "frictionless",
    }
}

/// One contact of a simultaneous impact solved jointly.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointContact {
    /// The shape feature that touched.
    pub feature: Feature,
    /// Its impulse `(Lambda_N, Lambda_H)` (N s).
    pub impulse: [f64; 2],
    /// Its state in compression.
    pub state: JointState,
}

/// A note on one impact record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "note", rename_all = "kebab-case")]
pub enum ImpactNote {
    /// The assumed-sliding map cannot bring `gN'` to zero: `A - s mu B = k <= 0` (eq. (20)).
    SlidingMapDegenerate {
        /// `A - s mu B`.
        k: f64,
    },
    /// Stronge's expansion is undefined: `gN'` does not grow along the expansion path (`k = A + B r_E <= 0`).
    StrongeExpansionUndefined {
        /// `A + B r_E`.
        k: f64,
    },
    /// The law gives a negative normal impulse in a phase: the contact would pull.
    NegativeNormalImpulse {
        /// The phase.
        phase: ImpactPhase,
        /// Its `Lambda_N` (N s).
        lambda_n: f64,
    },
    /// Adherence needs more friction than Coulomb allows in a phase.
    AdherenceExceedsFriction {
        /// The phase.
        phase: ImpactPhase,
        /// `|Lambda_H|` the adherence map needs (N s).
        lambda_h: f64,
        /// `mu Lambda_N` (N s).
        limit: f64,
    },
    /// Assumed sliding would reverse in a phase.
    SlidingReverses {
        /// The phase.
        phase: ImpactPhase,
        /// `gH'_A` (m/s).
        from: f64,
        /// `gH'` at the phase's end (m/s).
        to: f64,
    },
    /// The Darboux-Keller impulse path does not end (`G` not positive definite in f64): the run stops there.
    PathDoesNotEnd,
    /// The impact gained kinetic energy (an admissible outcome of Newton's kinematic law with friction).
    EnergyGained {
        /// `dT` from the impulse identity (J, > 0).
        delta: f64,
        /// The impact law.
        law: ImpactLaw,
        /// The friction model.
        friction: FrictionModel,
        /// Whether it was a simultaneous impact solved jointly.
        simultaneous: bool,
    },
    /// Another contact touched at the same instant, resolved as a single-contact impact.
    SimultaneousAsSingle {
        /// The other obstacles touching.
        others: Vec<String>,
    },
    /// In a simultaneous impact the friction model (an assumption about one contact) is replaced by Coulomb's
    /// law at impulse level.
    JointFrictionAsCoulomb {
        /// The scene's friction model.
        friction: FrictionModel,
    },
    /// In a simultaneous impact Stronge's law is applied as Poisson's.
    JointStrongeAsPoisson,
    /// A phase of a simultaneous impact has several admissible outcomes (Painleve-type indeterminacy); the one
    /// farthest inside its friction cones is used.
    JointIndeterminate {
        /// The phase.
        phase: ImpactPhase,
        /// Admissible solutions.
        solutions: usize,
    },
    /// A phase of a simultaneous impact has no admissible outcome (Painleve-type inconsistency).
    JointInconsistent {
        /// The phase.
        phase: ImpactPhase,
    },
    /// A simultaneous impact solved jointly (a complementarity problem over every contact).
    SolvedJointly {
        /// The obstacle this record is about.
        obstacle: String,
        /// Contacts of the whole problem.
        contacts: usize,
        /// This obstacle's contacts.
        on_obstacle: Vec<JointContact>,
    },
    /// Engine: the impact window reached `max_impact_steps`; persistent contact follows.
    WindowCapped {
        /// Steps in the window.
        steps: usize,
    },
    /// Engine: the run ended inside the impact window.
    RunEndedInWindow,
    /// Engine: the exact shape went deeper into the line than the engine's allowed error.
    Penetrated {
        /// Deepest penetration in the window (m).
        depth: f64,
        /// The threshold (m).
        threshold: f64,
    },
    /// Engine: a "stick" impact whose contact point still slides after the window: the engine's friction
    /// bound is below `mu lambda_n`.
    SlidesAfterStick {
        /// `gH'_E` (m/s).
        g_he: f64,
        /// The fraction of `mu lambda_n` below which an impact counts as stick.
        slip_fraction: f64,
    },
}

impl ImpactNote {
    /// Whether the note says the impact law's assumption does not hold (or energy was gained): the impact
    /// is flagged (as opposed to a note of how it was resolved).
    pub fn flags(&self) -> bool {
        !matches!(
            self,
            ImpactNote::SimultaneousAsSingle { .. }
                | ImpactNote::SolvedJointly { .. }
                | ImpactNote::JointFrictionAsCoulomb { .. }
                | ImpactNote::JointStrongeAsPoisson
        )
    }

    /// Whether the impact touched another contact at the same instant.
    pub fn is_simultaneous(&self) -> bool {
        matches!(self, ImpactNote::SimultaneousAsSingle { .. } | ImpactNote::SolvedJointly { .. })
    }
}

/// Why an engine stopped before the scene's end.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "reason", rename_all = "kebab-case")]
pub enum EngineStop {
    /// The engine removed or quarantined bodies or colliders (non-finite state inside it).
    Quarantined {
        /// Bodies removed.
        bodies: usize,
        /// Colliders removed.
        colliders: usize,
    },
    /// The body's state read back is not finite.
    NonFinite,
    /// The body reached the end of the segment that stands for a line in an engine without half-spaces.
    LeftSegment {
        /// The line.
        line: String,
        /// The segment's length (m).
        length: f64,
    },
    /// The engine reported an error, or refused to build the world (its own words).
    Engine {
        /// What the engine said.
        message: String,
    },
    /// The engine is not in this build (its cargo feature is off).
    NotBuiltIn {
        /// The engine.
        engine: EngineId,
    },
    /// The scene is beyond what the engine accepts: the run was refused before the engine was built.
    Refused {
        /// Which limit, with the numbers.
        limit: EngineLimit,
    },
    /// One of the engine's own assertions failed: its state from there on is not the scene's, and the run stopped
    /// at the end of that step (Box2D: its assertion hook, `engine::box2d::hooks`).
    Assertion {
        /// The condition that failed, as the engine's source writes it.
        condition: String,
        /// The source file (its name only).
        file: String,
        /// The line in it.
        line: u32,
    },
    /// The engine logged a warning that means it did not simulate the scene (Box2D: "unstable: \<body\>", or a
    /// message not known to be harmless; `engine::box2d::hooks`): the run stopped at the end of that step.
    Warned {
        /// The engine's words.
        message: String,
    },
}

/// A limit of an engine's arithmetic that a scene goes beyond, found before the engine is built.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum EngineLimit {
    /// Where the body starts, the engine's positions are too far apart for gravity's motion: a body at rest there
    /// stays where it is for `stuck` seconds and lags its fall by at least `lag` (the engine adds each step's
    /// displacement to the position once, and one smaller than half the spacing is lost).
    PositionSpacing {
        /// The engine's precision.
        precision: Precision,
        /// The axis along which gravity acts (`x` or `y`).
        axis: String,
        /// The body's starting coordinate on it (m).
        coordinate: f64,
        /// The spacing of the engine's numbers there (m).
        spacing: f64,
        /// Gravity's displacement of a body at rest over its first step, `|g| dt^2` (m).
        first_step: f64,
        /// How long a body at rest stays put, `spacing / (2 |g| dt)` (s).
        stuck: f64,
        /// Its lag behind the fall by then, `|g| stuck^2 / 2` (m).
        lag: f64,
        /// The body's size (m).
        size: f64,
    },
    /// Along an axis without gravity the engine's positions are too far apart for the body's motion: each step's
    /// displacement is rounded the same way as long as it keeps its speed (lost when below half the spacing), and
    /// the error over the run reaches the body's size.
    MotionLost {
        /// The engine's precision.
        precision: Precision,
        /// The axis (`x` or `y`).
        axis: String,
        /// The body's starting coordinate on it (m).
        coordinate: f64,
        /// The spacing of the engine's numbers there (m).
        spacing: f64,
        /// The body's starting speed along it (m/s).
        speed: f64,
        /// Its displacement over one step, `|v| dt` (m).
        step: f64,
        /// The displacement the engine makes: `step` added to the coordinate at the engine's precision (m).
        stepped: f64,
        /// The error over the run at that speed, `|stepped - step|` times the steps (m).
        lag: f64,
        /// The body's size (m).
        size: f64,
    },
    /// At the body's starting speed along gravity the engine's velocities are farther apart than gravity's
    /// change over a sub-step: the engine does not feel gravity there (the sum rounds back to the speed).
    VelocitySpacing {
        /// The engine's precision.
        precision: Precision,
        /// The axis along which gravity acts.
        axis: String,
        /// The body's starting speed along it (m/s).
        speed: f64,
        /// The spacing of the engine's numbers there (m/s).
        spacing: f64,
        /// Gravity's change of velocity over one sub-step (m/s).
        change: f64,
    },
    /// An engine without half-spaces holds a line as a segment, and this one would have to be longer than the
    /// engine's precision resolves: the body can get `reach` along it over the run.
    SegmentTooLong {
        /// The line.
        line: String,
        /// How far the body can get from the segment's centre along the line over the run (m).
        reach: f64,
        /// The longest half-length the engine resolves (m).
        limit: f64,
        /// The spacing of coordinates relative to the segment's end at that length (m).
        spacing: f64,
        /// The coarsest spacing the engine's collision tolerates (m).
        resolution: f64,
    },
}

named_enum! {
    /// What stands for a shape the engine refused ([`EngineNote::ShapeRefused`]), as summary.json names it.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Stand {
        /// A ball of the refused shape's area.
        BallOfSameArea = "a ball of the same area",
        /// Nothing: the body has no collision shape.
        NoShape = "no shape",
    }
}

/// A note on one engine run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "note", rename_all = "kebab-case")]
pub enum EngineNote {
    /// The collision polygon is degenerate at the engine's precision: its convex hull is used.
    DegeneratePolygon {
        /// Vertices given.
        vertices: usize,
    },
    /// The collision polygon collapsed at the engine's precision: a ball of the same area is used.
    PolygonCollapsed {
        /// The ball's radius (m).
        radius: f64,
    },
    /// The engine's hull builder kept fewer of a polygon's vertices than it was given.
    HullDroppedVertices {
        /// Vertices kept.
        kept: usize,
        /// Vertices given.
        of: usize,
    },
    /// A polygon with more vertices than the engine's polygons hold became a fan of pieces, without the
    /// vertices the engine's hull builder cannot hold.
    FanDroppedVertices {
        /// Vertices left out.
        dropped: usize,
        /// Vertices given.
        of: usize,
        /// Pieces of the fan.
        pieces: usize,
    },
    /// The engine refused a shape.
    ShapeRefused {
        /// The shape (`box [0.5, 0.25]`, `circle of radius 1e-12`).
        shape: String,
        /// What the engine said.
        error: String,
        /// What stands for it.
        instead: Stand,
    },
    /// The engine caps the contact stiffness below what was asked.
    ContactSoftnessCapped {
        /// The stiffness asked (Hz).
        asked: f64,
        /// The engine's cap (Hz).
        cap: f64,
    },
    /// The mass or inertia is not a normal number at the engine's precision.
    MassNotNormal {
        /// The scene's mass (kg).
        mass: f64,
        /// The scene's inertia (kg m^2).
        inertia: f64,
    },
    /// The run stopped before the scene's end.
    Stopped {
        /// Steps taken.
        steps: usize,
        /// Why.
        why: EngineStop,
    },
    /// The exact shape penetrated a line deeper than the threshold over the run.
    Penetration {
        /// Deepest penetration (m).
        depth: f64,
        /// The threshold (m).
        threshold: f64,
    },
    /// A warning the engine logged while it ran (Box2D's log hook, `engine::box2d::hooks`).
    EngineLog {
        /// The engine's words.
        message: String,
        /// How many times it logged them.
        count: usize,
    },
    /// More messages than the run keeps ([`EngineNote::EngineLog`]): how many were not kept.
    EngineLogOthers {
        /// Messages not kept.
        count: usize,
    },
}

/// A note on a run's persistent contact.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "note", rename_all = "kebab-case")]
pub enum ContactNote {
    /// No admissible contact state, or several different motions (Painleve's paradox): the run stops there.
    Painleve {
        /// Time (s).
        t: f64,
        /// What the contact problem found.
        detail: String,
    },
}
