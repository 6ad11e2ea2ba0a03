//! Impacts at several contacts at once (a box landing flat, the damper touching both platforms, a new corner
//! hitting while another rests): one impulse problem over all of them ([`complementarity`] at the impulse
//! level, Pfeiffer and Glocker 1996, ch. 7), with Coulomb friction on the post-phase tangential velocities:
//!
//! - Newton: `y_N = gN'_E + e gN'_A = G_N Lambda + (1 + e) gN'_A`, `y_H = gH'_E` (one problem);
//! - Poisson: compression with `y = g'_C`, then expansion with the normal impulses fixed at `e Lambda_NC` and
//!   friction on `gH'_E` (two problems). Stronge's law is applied as Poisson's here (they coincide for a
//!   frictionless contact; for coupled contacts with friction the energetic law has no impulse-level form).
//!
//! For one contact with stick or slip throughout, this agrees with the Darboux-Keller map of
//! [`super::laws::darboux_keller`] (both end at the unique `Lambda` with `g'_C = 0`, or slide along the cone's
//! edge); it does not integrate the impulse path, so a slip reversal inside the impact is not resolved.

use nalgebra::{Point2, Vector2, Vector3};

use super::contact_loop::ContactPoint;
use super::laws::complementarity::{self, Answer, ContactRow, Normal, Scale, Solution, State, Tangential};
use super::EventLoop;
use crate::geometry::proximity::frame_at_time;
use crate::geometry::ContactFrame;
use crate::model::{ContactLaw, Feature, FrictionModel, ImpactLaw, Regime};
use crate::trace::{
    ImpactNote, ImpactParts, ImpactPhase, ImpactRecord, Impulses, JointContact, JointState, Termination,
};

/// Solves one impulse problem; falls back to the most admissible combination with a note.
fn solve_noted(
    m_inv: &nalgebra::Matrix3<f64>,
    rows: &[ContactRow],
    scale: Scale,
    phase: ImpactPhase,
    notes: &mut Vec<ImpactNote>,
) -> Option<Solution> {
    match complementarity::solve(m_inv, rows, scale) {
        Answer::Unique(s) => Some(s),
        Answer::Indeterminate(mut sols) => {
            notes.push(ImpactNote::JointIndeterminate { phase, solutions: sols.len() });
            Some(sols.remove(0))
        }
        Answer::Inconsistent => {
            notes.push(ImpactNote::JointInconsistent { phase });
            None
        }
    }
}

/// The impulses of a simultaneous impact at every contact: per contact `(Lambda_N, Lambda_H)` of each phase.
struct JointImpulses {
    compression: Solution,
    expansion: Solution,
    /// Whether the law has phases (Poisson; Stronge applied as Poisson): Newton's has none.
    split: bool,
}

impl JointImpulses {
    /// Contact `i`'s whole impulse.
    fn total(&self, i: usize) -> Vector2<f64> {
        Vector2::new(
            self.compression.lambda_n[i] + self.expansion.lambda_n[i],
            self.compression.lambda_h[i] + self.expansion.lambda_h[i],
        )
    }

    /// Change of `q'` over the impact.
    fn delta(&self) -> Vector3<f64> {
        self.compression.delta + self.expansion.delta
    }
}

/// No impulse at `n` contacts.
fn zero(n: usize) -> Solution {
    Solution {
        states: vec![State::Open; n],
        lambda_n: vec![0.0; n],
        lambda_h: vec![0.0; n],
        y_n: vec![0.0; n],
        y_h: vec![0.0; n],
        delta: Vector3::zeros(),
        margin: 0.0,
        redundant: false,
    }
}

/// Solves the impulse problem(s) of the law (see the module documentation) at contacts `frames`, the body's
/// velocities `qdot_a` before the impact (approach velocities `u`).
fn solve_joint(
    law: &ContactLaw,
    frames: &[ContactFrame],
    qdot_a: &Vector3<f64>,
    u: &[Vector2<f64>],
    m_inv: &nalgebra::Matrix3<f64>,
    scale: Scale,
    notes: &mut Vec<ImpactNote>,
) -> JointImpulses {
    let mu = if law.friction == FrictionModel::None { 0.0 } else { law.mu };
    let e = law.restitution;
    let n = frames.len();
    let row = |f: &ContactFrame, b_n: f64, b_h: f64, normal: Normal| ContactRow {
        w_n: f.w_n(),
        w_h: f.w_h(),
        b_n,
        b_h,
        mu,
        tangential: Tangential::Free,
        normal,
    };
    match law.law {
        ImpactLaw::Newton => {
            let rows: Vec<ContactRow> =
                frames.iter().zip(u).map(|(f, v)| row(f, (1.0 + e) * v.x, v.y, Normal::Unilateral)).collect();
            let total = solve_noted(m_inv, &rows, scale, ImpactPhase::Whole, notes).unwrap_or_else(|| zero(n));
            JointImpulses { compression: total, expansion: zero(n), split: false }
        }
        ImpactLaw::Poisson | ImpactLaw::Stronge => {
            if law.law == ImpactLaw::Stronge {
                notes.push(ImpactNote::JointStrongeAsPoisson);
            }
            let rows: Vec<ContactRow> =
                frames.iter().zip(u).map(|(f, v)| row(f, v.x, v.y, Normal::Unilateral)).collect();
            let comp = solve_noted(m_inv, &rows, scale, ImpactPhase::Compression, notes).unwrap_or_else(|| zero(n));
            let qdot_c = qdot_a + comp.delta;
            let active: Vec<usize> = (0..n).filter(|&i| comp.lambda_n[i] > 0.0).collect();
            let mut exp = zero(n);
            if e > 0.0 && !active.is_empty() {
                let rows: Vec<ContactRow> = active
                    .iter()
                    .map(|&i| {
                        let v = frames[i].relative_velocity(&qdot_c);
                        row(&frames[i], v.x, v.y, Normal::Fixed(e * comp.lambda_n[i]))
                    })
                    .collect();
                if let Some(s) = solve_noted(m_inv, &rows, scale, ImpactPhase::Expansion, notes) {
                    for (k, &i) in active.iter().enumerate() {
                        exp.lambda_n[i] = s.lambda_n[k];
                        exp.lambda_h[i] = s.lambda_h[k];
                        exp.states[i] = s.states[k];
                    }
                    exp.delta = s.delta;
                }
            }
            JointImpulses { compression: comp, expansion: exp, split: true }
        }
    }
}

impl EventLoop<'_> {
    /// Resolves an impact of the contacts `contacts` (line, feature, body point) together; one impact record
    /// per obstacle, with the impulse-weighted contact point.
    pub(super) fn joint_impact(&mut self, contacts: &[ContactPoint]) -> Option<Termination> {
        let sc = self.scene;
        let law = self.law;
        let frames: Vec<ContactFrame> =
            contacts.iter().map(|c| frame_at_time(&self.state, &sc.obstacles[c.line], &c.body_point, self.t)).collect();
        let m_inv = sc.body.inverse_mass_matrix();
        let qdot_a = self.state.qdot();
        let u: Vec<Vector2<f64>> = frames.iter().map(|f| f.relative_velocity(&qdot_a)).collect();
        let mu = if law.friction == FrictionModel::None { 0.0 } else { law.mu };
        let speed = u.iter().map(|v| v.norm()).fold(0.0, f64::max).max(1e-12);
        let scale = Scale { force: sc.body.mass * speed, mass: sc.body.mass };
        let mut notes = Vec::new();
        if mu > 0.0 && !matches!(law.friction, FrictionModel::Coulomb) {
            notes.push(ImpactNote::JointFrictionAsCoulomb { friction: law.friction });
        }
        let impulses = solve_joint(law, &frames, &qdot_a, &u, &m_inv, scale, &mut notes);
        let qdot_e = qdot_a + impulses.delta();
        let t_a = sc.body.kinetic_energy(&self.state);
        self.state = self.state.with_qdot(&qdot_e);
        // Less the work of moving platforms (see `EventLoop::impact`).
        let platform_work: f64 = frames
            .iter()
            .enumerate()
            .map(|(i, f)| {
                let pv = f.platform_velocity;
                impulses.total(i).dot(&Vector2::new(f.normal.dot(&pv), f.tangent.dot(&pv)))
            })
            .sum();
        let d_t = sc.body.kinetic_energy(&self.state) - t_a - platform_work;
        let u_e: Vec<Vector2<f64>> = frames.iter().map(|f| f.relative_velocity(&qdot_e)).collect();
        // Energy identity per contact (exact for the linear velocity-impulse map): 1/2 Lambda . (g'_A + g'_E).
        let shares: Vec<f64> = (0..frames.len()).map(|i| 0.5 * impulses.total(i).dot(&(u[i] + u_e[i]))).collect();
        let share_total: f64 = shares.iter().sum();
        // Newton's kinematic law with friction can gain energy when contacts couple (as for one contact with
        // B != 0); say so, as the single-contact maps do.
        let energy_scale: f64 = u.iter().map(|v| v.norm_squared()).sum::<f64>() * sc.body.mass;
        if share_total > 1e-12 * energy_scale {
            notes.push(ImpactNote::EnergyGained {
                delta: share_total,
                law: law.law,
                friction: law.friction,
                simultaneous: true,
            });
        }
        let joint = Joint { contacts, frames: &frames, impulses: &impulses, shares: &shares, mu, qdot_a, qdot_e };
        let mut lines: Vec<usize> = contacts.iter().map(|c| c.line).collect();
        lines.sort_unstable();
        lines.dedup();
        let (mut hit_line, mut best) = (lines[0], f64::NEG_INFINITY);
        for &li in &lines {
            // One obstacle: the whole kinetic energy change; several: apportioned like the identity's terms.
            let record =
                joint.record(self, li, &notes, |de| if share_total != 0.0 { d_t * de / share_total } else { 0.0 });
            if record.lambda_n > best {
                best = record.lambda_n;
                hit_line = li;
            }
            self.impacts.push(record);
        }
        self.pieces.push((self.t, self.state));
        self.anchors = contacts.iter().map(|c| (c.line, c.feature)).collect();
        let g_ne = (0..contacts.len())
            .filter(|&i| contacts[i].line == hit_line)
            .map(|i| u_e[i].x)
            .fold(f64::INFINITY, f64::min);
        self.accumulation(hit_line, g_ne)
    }
}

/// A simultaneous impact, solved: what each obstacle's record is made from.
struct Joint<'a> {
    contacts: &'a [ContactPoint],
    frames: &'a [ContactFrame],
    impulses: &'a JointImpulses,
    /// Each contact's share of the energy identity (J).
    shares: &'a [f64],
    mu: f64,
    qdot_a: Vector3<f64>,
    qdot_e: Vector3<f64>,
}

impl Joint<'_> {
    /// The record of obstacle `li`: its contacts' impulses summed, at their impulse-weighted point;
    /// `velocities_share` turns its share of the identity into its share of `T_E - T_A`.
    fn record(
        &self,
        at: &EventLoop<'_>,
        li: usize,
        notes: &[ImpactNote],
        velocities_share: impl Fn(f64) -> f64,
    ) -> ImpactRecord {
        let (c, e) = (&self.impulses.compression, &self.impulses.expansion);
        let idx: Vec<usize> = (0..self.contacts.len()).filter(|&i| self.contacts[i].line == li).collect();
        let sum = |v: &[f64]| idx.iter().map(|&i| v[i]).sum::<f64>();
        let ln: f64 = idx.iter().map(|&i| self.impulses.total(i).x).sum();
        let point = if ln > 0.0 {
            Point2::from(
                idx.iter().fold(Vector2::zeros(), |a, &i| a + self.frames[i].point.coords * self.impulses.total(i).x)
                    / ln,
            )
        } else {
            self.frames[idx[0]].point
        };
        let line = &at.scene.obstacles[li];
        let frame = ContactFrame { point, lever: point - at.state.position, ..self.frames[idx[0]] };
        let state = |s: State| match s {
            State::Open => JointState::Open,
            State::Stick => JointState::Stick,
            State::Slip(_) if self.mu == 0.0 => JointState::Frictionless,
            State::Slip(_) => JointState::Slip,
        };
        let features: Vec<Feature> = idx.iter().map(|&i| self.contacts[i].feature).collect();
        let mut notes = notes.to_vec();
        notes.push(ImpactNote::SolvedJointly {
            obstacle: line.name.clone(),
            contacts: self.contacts.len(),
            on_obstacle: idx
                .iter()
                .map(|&i| {
                    let l = self.impulses.total(i);
                    JointContact { feature: self.contacts[i].feature, impulse: [l.x, l.y], state: state(c.states[i]) }
                })
                .collect(),
        });
        let regime = if self.mu == 0.0 {
            Regime::Frictionless
        } else if idx.iter().all(|&i| c.states[i] == State::Stick) {
            Regime::Stick
        } else {
            Regime::Slip
        };
        // Newton's law has no phases: only the whole impulse is reported.
        let impulses = if self.impulses.split {
            Impulses::Split {
                compression: Vector2::new(sum(&c.lambda_n), sum(&c.lambda_h)),
                expansion: Vector2::new(sum(&e.lambda_n), sum(&e.lambda_h)),
            }
        } else {
            Impulses::Total(Vector2::new(sum(&c.lambda_n), sum(&c.lambda_h)))
        };
        let de: f64 = idx.iter().map(|&i| self.shares[i]).sum();
        ImpactRecord::new(ImpactParts {
            t: at.t,
            line,
            obstacle_index: li,
            point,
            approach: frame.relative_velocity(&self.qdot_a),
            after: frame.relative_velocity(&self.qdot_e),
            impulses,
            delta_energy: de,
            delta_energy_velocities: velocities_share(de),
            regime,
            notes,
            feature: features,
            abc: None,
        })
    }
}
