//! What both sides produce, in one vocabulary: impact records, how a run ended, and the final state.
//!
//! Sign conventions follow the paper: `g_na < 0` while approaching, `g_ne >= 0` after, normal impulses
//! positive, tangential quantities along the line's `direction`.

pub(crate) mod contact;
mod note;
mod sample;

use serde::{Deserialize, Serialize};

pub use contact::{
    ContactHistory, ContactMode, ContactPhase, ContactSample, ContactSummary, ContactTransition, ObstacleContact,
    Settling, TransitionKind,
};
pub use note::{
    ContactNote, EngineLimit, EngineNote, EngineStop, ImpactNote, ImpactPhase, JointContact, JointState, Stand,
};
pub use sample::{GapGeometry, StateSample};

use nalgebra::{Point2, Vector2};

use crate::body::RigidBody;
use crate::geometry::Line;
use crate::model::{BodyState, Feature, Regime};

/// One impact, as the summary reports it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImpactRecord {
    /// Time of the impact (s).
    pub t: f64,
    /// Name of the obstacle hit.
    pub obstacle: String,
    /// Index of the obstacle in the scene's list.
    pub obstacle_index: usize,
    /// Contact point, world frame (m).
    pub point: [f64; 2],
    /// Unit line normal towards the body (the free side) at the impact.
    pub normal: [f64; 2],
    /// The line's unit tangent at the impact (its `direction`): tangential quantities are signed along it.
    pub tangent: [f64; 2],
    /// Normal contact velocity `gN'_A` before the impact (m/s, < 0 approaching).
    pub g_na: f64,
    /// Tangential contact velocity `gH'_A` before the impact, along `tangent` (m/s).
    pub g_ha: f64,
    /// Normal impulse of the compression phase `Lambda_NC` (N s); `null` where a side cannot split the impulse
    /// into compression and expansion.
    pub lambda_nc: Option<f64>,
    /// Tangential impulse of the compression phase `Lambda_HC`, along `tangent` (N s); `null` where not split.
    pub lambda_hc: Option<f64>,
    /// Normal impulse of the expansion phase `Lambda_NE` (N s); `null` where not split.
    pub lambda_ne: Option<f64>,
    /// Tangential impulse of the expansion phase `Lambda_HE`, along `tangent` (N s); `null` where not split.
    pub lambda_he: Option<f64>,
    /// Total normal impulse `Lambda_N` (N s): `Lambda_NC + Lambda_NE` where split.
    pub lambda_n: f64,
    /// Total tangential impulse `Lambda_H`, along `tangent` (N s): `Lambda_HC + Lambda_HE` where split.
    pub lambda_h: f64,
    /// Normal contact velocity `gN'_E` after the impact (m/s).
    pub g_ne: f64,
    /// Tangential contact velocity `gH'_E` after the impact, along `tangent` (m/s).
    pub g_he: f64,
    /// Kinetic energy change from the impulse identity `1/2 Lambda . (g'_A + g'_E)` (J).
    pub delta_energy: f64,
    /// The same from the body velocities before and after, `T_E - T_A` less the work of a moving platform's
    /// impulse (J): a cross-check.
    pub delta_energy_velocities: f64,
    /// What the impact did tangentially.
    pub regime: Regime,
    /// Where the impact law's assumption is not physical, how a special case was resolved, what the engine's
    /// detection did.
    pub notes: Vec<ImpactNote>,
    /// The shape features that touched (one, or several in a simultaneous impact); empty where a side does not
    /// know them. Written `"vertex 0 + vertex 1"`, `null` when empty.
    #[serde(default, with = "crate::model::feature::touching")]
    pub feature: Vec<Feature>,
    /// `[A, B, C]` of the effective inverse mass at the impact (eq. (19)), where known.
    pub abc: Option<[f64; 3]>,
}

/// The impulses of an impact: split into its compression and expansion phases, or only their sum where a side
/// cannot split them (an engine's step impulses; Newton's law resolving several contacts at once).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Impulses {
    /// `(Lambda_NC, Lambda_HC)` and `(Lambda_NE, Lambda_HE)` (N s).
    Split {
        /// The compression phase's.
        compression: Vector2<f64>,
        /// The expansion phase's.
        expansion: Vector2<f64>,
    },
    /// `(Lambda_N, Lambda_H)` only (N s).
    Total(Vector2<f64>),
}

impl Impulses {
    /// `(Lambda_N, Lambda_H)`.
    pub fn total(&self) -> Vector2<f64> {
        match *self {
            Impulses::Split { compression, expansion } => compression + expansion,
            Impulses::Total(t) => t,
        }
    }
}

/// Everything an impact record is made from, in the line frame of the obstacle hit.
#[derive(Clone, Debug)]
pub struct ImpactParts<'a> {
    /// Time (s).
    pub t: f64,
    /// The obstacle hit.
    pub line: &'a Line,
    /// Its index in the scene's list.
    pub obstacle_index: usize,
    /// Contact point, world frame (m).
    pub point: Point2<f64>,
    /// `(gN'_A, gH'_A)` (m/s).
    pub approach: Vector2<f64>,
    /// `(gN'_E, gH'_E)` (m/s).
    pub after: Vector2<f64>,
    /// The impulses.
    pub impulses: Impulses,
    /// `1/2 Lambda . (g'_A + g'_E)` (J).
    pub delta_energy: f64,
    /// `T_E - T_A` less a moving platform's work (J).
    pub delta_energy_velocities: f64,
    /// What the impact did tangentially.
    pub regime: Regime,
    /// Notes on the impact.
    pub notes: Vec<ImpactNote>,
    /// The shape features that touched.
    pub feature: Vec<Feature>,
    /// `[A, B, C]`, where known.
    pub abc: Option<[f64; 3]>,
}

impl ImpactRecord {
    /// The record of an impact: the one place its fields are filled (the line's frame, the phases' impulses or
    /// their absence).
    pub fn new(p: ImpactParts) -> ImpactRecord {
        let (c, e) = match p.impulses {
            Impulses::Split { compression, expansion } => (Some(compression), Some(expansion)),
            Impulses::Total(_) => (None, None),
        };
        let total = p.impulses.total();
        ImpactRecord {
            t: p.t,
            obstacle: p.line.name.clone(),
            obstacle_index: p.obstacle_index,
            point: [p.point.x, p.point.y],
            normal: [p.line.normal.x, p.line.normal.y],
            tangent: [p.line.tangent.x, p.line.tangent.y],
            g_na: p.approach.x,
            g_ha: p.approach.y,
            lambda_nc: c.map(|v| v.x),
            lambda_hc: c.map(|v| v.y),
            lambda_ne: e.map(|v| v.x),
            lambda_he: e.map(|v| v.y),
            lambda_n: total.x,
            lambda_h: total.y,
            g_ne: p.after.x,
            g_he: p.after.y,
            delta_energy: p.delta_energy,
            delta_energy_velocities: p.delta_energy_velocities,
            regime: p.regime,
            notes: p.notes,
            feature: p.feature,
            abc: p.abc,
        }
    }

    /// The features that touched, as written in files (`"vertex 0 + vertex 1"`), `None` where unknown.
    pub fn features(&self) -> Option<String> {
        crate::model::feature::joined(&self.feature)
    }
}

named_enum! {
    /// A part of the exact side's work budget per run (`scene::limits`).
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Budget {
        /// Right-hand sides of the persistent-contact integrator (`MAX_CONTACT_EVALUATIONS`).
        ContactEvaluations = "contact-evaluations",
        /// Flight searches plus contact phases (`MAX_EVENTS`).
        Events = "events",
    }
}

/// Why a run stopped.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "reason", rename_all = "kebab-case")]
pub enum Termination {
    /// The scene's duration was reached.
    Duration {
        /// Time at which the run ended (s).
        t: f64,
    },
    /// Impacts accumulated on one contact (Zeno): the bounces shrink geometrically towards `t`, after which the
    /// body would stay in persistent contact (which this run does not integrate).
    Accumulation {
        /// The accumulation point, extrapolated from the last bounce intervals (the last impact's time where it
        /// cannot be) (s).
        t: f64,
        /// Name of the obstacle the impacts accumulate on.
        obstacle: String,
        /// Time of the last impact resolved (s).
        last_impact: f64,
        /// Ratio of the last two bounce intervals (0 when fewer than three impacts on the obstacle, or when
        /// the intervals do not shrink).
        ratio: f64,
        /// What happened, in words.
        detail: String,
    },
    /// The scene's impact limit was reached.
    ImpactLimit {
        /// Time at which the run ended (s).
        t: f64,
        /// The limit (`analytic.max_impacts`).
        limit: usize,
    },
    /// The event search could not decide (should not happen; reported, never hidden).
    SearchFailed {
        /// Time at which the run ended (s).
        t: f64,
        /// What happened, in words.
        detail: String,
    },
    /// The impact law produced a state that cannot go on: the contact left closing (an assumed regime with
    /// `Lambda_N < 0`), or a non-finite or runaway state (a flagged energy-gaining law feeding on itself).
    Inadmissible {
        /// Time at which the run ended (s).
        t: f64,
        /// What happened, in words.
        detail: String,
    },
    /// Persistent contact with friction has no admissible contact state, or several different motions
    /// (Painleve's paradox); reported, not resolved.
    Painleve {
        /// Time at which the run ended (s).
        t: f64,
        /// What happened, in words.
        detail: String,
    },
    /// The run spent its work budget before the scene's end: it stops there with what it resolved, so that no
    /// valid scene runs without bound (a contact whose forces are far beyond the scene's scale, coincident
    /// contacts).
    BudgetExhausted {
        /// Time at which the run ended (s).
        t: f64,
        /// What ran out.
        budget: Budget,
        /// The budget (evaluations or events).
        limit: usize,
    },
}

impl Termination {
    /// Time at which the run ended.
    pub fn time(&self) -> f64 {
        match self {
            Termination::Duration { t }
            | Termination::Accumulation { t, .. }
            | Termination::ImpactLimit { t, .. }
            | Termination::SearchFailed { t, .. }
            | Termination::Inadmissible { t, .. }
            | Termination::Painleve { t, .. }
            | Termination::BudgetExhausted { t, .. } => *t,
        }
    }

    /// Whether the run ended where its physics or the scene ended it (the duration, an accumulation of impacts,
    /// Painleve's paradox), rather than at a limit or a failure of the method (the impact limit, the budget, a
    /// failed search, an inadmissible state).
    pub fn is_physical_end(&self) -> bool {
        matches!(self, Termination::Duration { .. } | Termination::Accumulation { .. } | Termination::Painleve { .. })
    }
}

/// The body's state where a run ended, with its energies.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FinalState {
    /// Time at which the run ended (s).
    pub t: f64,
    /// Centre-of-mass position, world frame (m).
    pub position: [f64; 2],
    /// Body angle `phi` (rad).
    pub angle: f64,
    /// Centre-of-mass velocity, world frame (m/s).
    pub velocity: [f64; 2],
    /// Angular velocity `phi'` (rad/s).
    pub angular_velocity: f64,
    /// Kinetic energy `1/2 q'^T M q'` (J).
    pub kinetic_energy: f64,
    /// Potential energy `-m g . x`, zero at the world origin (J).
    pub potential_energy: f64,
    /// `kinetic_energy + potential_energy` (J).
    pub total_energy: f64,
}

impl FinalState {
    /// The final state of `s` at time `t`, with the body's energies under `gravity` (m/s^2).
    pub fn new(t: f64, s: &BodyState, body: &RigidBody, gravity: &nalgebra::Vector2<f64>) -> Self {
        let k = body.kinetic_energy(s);
        let p = body.potential_energy(s, gravity);
        FinalState {
            t,
            position: [s.position.x, s.position.y],
            angle: s.angle,
            velocity: [s.velocity.x, s.velocity.y],
            angular_velocity: s.omega,
            kinetic_energy: k,
            potential_energy: p,
            total_energy: k + p,
        }
    }
}
