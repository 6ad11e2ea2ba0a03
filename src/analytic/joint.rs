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
use crate::model::Feature;
use crate::model::{FrictionModel, ImpactLaw, Regime};
use crate::trace::{ImpactRecord, Termination};

/// Solves one impulse problem; falls back to the most admissible combination with a warning.
fn solve_reported(
    m_inv: &nalgebra::Matrix3<f64>,
    rows: &[ContactRow],
    scale: Scale,
    phase: &str,
    warnings: &mut Vec<String>,
) -> Option<Solution> {
    match complementarity::solve(m_inv, rows, scale) {
        Answer::Unique(s) => Some(s),
        Answer::Indeterminate(mut sols) => {
            warnings.push(format!(
                "{phase}: {} admissible impulse solutions with different outcomes (Painleve-type indeterminacy); \
                 the one farthest inside its friction cones is used",
                sols.len()
            ));
            Some(sols.remove(0))
        }
        Answer::Inconsistent => {
            warnings.push(format!("{phase}: no admissible impulse solution (Painleve-type inconsistency)"));
            None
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
        let e = law.restitution;
        let speed = u.iter().map(|v| v.norm()).fold(0.0, f64::max).max(1e-12);
        let scale = Scale { force: sc.body.mass * speed, mass: sc.body.mass };
        let mut warnings = Vec::new();
        if mu > 0.0 && !matches!(law.friction, FrictionModel::Coulomb) {
            warnings.push(format!(
                "simultaneous contacts: the {} friction model is an assumption about one contact; Coulomb's law is \
                 applied at impulse level instead",
                law.friction.name()
            ));
        }
        let row = |f: &ContactFrame, b_n: f64, b_h: f64, normal: Normal| ContactRow {
            w_n: f.w_n(),
            w_h: f.w_h(),
            b_n,
            b_h,
            mu,
            tangential: Tangential::Free,
            normal,
        };
        let n = frames.len();
        let zero = || Solution {
            states: vec![State::Open; n],
            lambda_n: vec![0.0; n],
            lambda_h: vec![0.0; n],
            y_n: vec![0.0; n],
            y_h: vec![0.0; n],
            delta: Vector3::zeros(),
            margin: 0.0,
            redundant: false,
        };
        let (compression, expansion) = match law.law {
            ImpactLaw::Newton => {
                let rows: Vec<ContactRow> =
                    frames.iter().zip(&u).map(|(f, v)| row(f, (1.0 + e) * v.x, v.y, Normal::Unilateral)).collect();
                let total = solve_reported(&m_inv, &rows, scale, "Newton impact", &mut warnings).unwrap_or_else(zero);
                // Newton's law has no phases: report the whole impulse under compression.
                (total, zero())
            }
            ImpactLaw::Poisson | ImpactLaw::Stronge => {
                if law.law == ImpactLaw::Stronge {
                    warnings.push("Stronge's law with simultaneous contacts is applied as Poisson's".into());
                }
                let rows: Vec<ContactRow> =
                    frames.iter().zip(&u).map(|(f, v)| row(f, v.x, v.y, Normal::Unilateral)).collect();
                let comp = solve_reported(&m_inv, &rows, scale, "compression", &mut warnings).unwrap_or_else(zero);
                let qdot_c = qdot_a + comp.delta;
                let active: Vec<usize> = (0..n).filter(|&i| comp.lambda_n[i] > 0.0).collect();
                let mut exp = zero();
                if e > 0.0 && !active.is_empty() {
                    let rows: Vec<ContactRow> = active
                        .iter()
                        .map(|&i| {
                            let v = frames[i].relative_velocity(&qdot_c);
                            row(&frames[i], v.x, v.y, Normal::Fixed(e * comp.lambda_n[i]))
                        })
                        .collect();
                    if let Some(s) = solve_reported(&m_inv, &rows, scale, "expansion", &mut warnings) {
                        for (k, &i) in active.iter().enumerate() {
                            exp.lambda_n[i] = s.lambda_n[k];
                            exp.lambda_h[i] = s.lambda_h[k];
                            exp.states[i] = s.states[k];
                        }
                        exp.delta = s.delta;
                    }
                }
                (comp, exp)
            }
        };
        let qdot_e = qdot_a + compression.delta + expansion.delta;
        let t_a = sc.body.kinetic_energy(&self.state);
        self.state = self.state.with_qdot(&qdot_e);
        // Less the work of moving platforms (see `EventLoop::impact`).
        let platform_work: f64 = (0..frames.len())
            .map(|i| {
                let pv = frames[i].platform_velocity;
                let l = Vector2::new(
                    compression.lambda_n[i] + expansion.lambda_n[i],
                    compression.lambda_h[i] + expansion.lambda_h[i],
                );
                l.dot(&Vector2::new(frames[i].normal.dot(&pv), frames[i].tangent.dot(&pv)))
            })
            .sum();
        let d_t = sc.body.kinetic_energy(&self.state) - t_a - platform_work;
        let u_e: Vec<Vector2<f64>> = frames.iter().map(|f| f.relative_velocity(&qdot_e)).collect();
        let total = |i: usize| {
            Vector2::new(
                compression.lambda_n[i] + expansion.lambda_n[i],
                compression.lambda_h[i] + expansion.lambda_h[i],
            )
        };
        // Energy identity per contact (exact for the linear velocity-impulse map): 1/2 Lambda . (g'_A + g'_E).
        let share = |i: usize| 0.5 * total(i).dot(&(u[i] + u_e[i]));
        let share_total: f64 = (0..n).map(share).sum();
        // Newton's kinematic law with friction can gain energy when contacts couple (as for one contact with
        // B != 0); say so, as the single-contact maps do.
        let energy_scale: f64 = (0..n).map(|i| u[i].norm_squared()).sum::<f64>() * sc.body.mass;
        if share_total > 1e-12 * energy_scale {
            warnings.push(format!(
                "energy gained: dT = {share_total:+.6e} J with the {} law and {} friction (simultaneous contacts)",
                law.law.name(),
                law.friction.name()
            ));
        }

        let mut lines: Vec<usize> = contacts.iter().map(|c| c.line).collect();
        lines.sort_unstable();
        lines.dedup();
        let (mut hit_line, mut best) = (lines[0], f64::NEG_INFINITY);
        for &li in &lines {
            let idx: Vec<usize> = (0..n).filter(|&i| contacts[i].line == li).collect();
            let ln: f64 = idx.iter().map(|&i| total(i).x).sum();
            let lh: f64 = idx.iter().map(|&i| total(i).y).sum();
            let sum = |v: &[f64]| idx.iter().map(|&i| v[i]).sum::<f64>();
            let point = if ln > 0.0 {
                Point2::from(idx.iter().fold(Vector2::zeros(), |a, &i| a + frames[i].point.coords * total(i).x) / ln)
            } else {
                frames[idx[0]].point
            };
            let line = &sc.obstacles[li];
            let frame = ContactFrame { point, lever: point - self.state.position, ..frames[idx[0]] };
            let (before, after) = (frame.relative_velocity(&qdot_a), frame.relative_velocity(&qdot_e));
            let de: f64 = idx.iter().map(|&i| share(i)).sum();
            let features: Vec<Feature> = idx.iter().map(|&i| contacts[i].feature).collect();
            let names: Vec<String> = features.iter().map(Feature::to_string).collect();
            let state_name = |s: State| match s {
                State::Open => "open",
                State::Stick => "stick",
                State::Slip(_) if mu == 0.0 => "frictionless",
                State::Slip(_) => "slip",
            };
            let mut notes = warnings.clone();
            notes.push(format!(
                "simultaneous contact of {} on '{}', solved jointly (complementarity problem over {n} contacts); \
                 impulses (N, H) {}; states {}",
                names.join(", "),
                line.name,
                idx.iter().map(|&i| format!("({:.6}, {:.6})", total(i).x, total(i).y)).collect::<Vec<_>>().join(", "),
                idx.iter().map(|&i| state_name(compression.states[i])).collect::<Vec<_>>().join(", ")
            ));
            let regime = if mu == 0.0 {
                Regime::Frictionless
            } else if idx.iter().all(|&i| compression.states[i] == State::Stick) {
                Regime::Stick
            } else {
                Regime::Slip
            };
            self.impacts.push(ImpactRecord {
                t: self.t,
                obstacle: line.name.clone(),
                obstacle_index: li,
                point: [point.x, point.y],
                normal: [line.normal.x, line.normal.y],
                tangent: [line.tangent.x, line.tangent.y],
                g_na: before.x,
                g_ha: before.y,
                lambda_nc: Some(sum(&compression.lambda_n)),
                lambda_hc: Some(sum(&compression.lambda_h)),
                lambda_ne: Some(sum(&expansion.lambda_n)),
                lambda_he: Some(sum(&expansion.lambda_h)),
                lambda_n: ln,
                lambda_h: lh,
                g_ne: after.x,
                g_he: after.y,
                delta_energy: de,
                // One obstacle: the whole kinetic energy change; several: apportioned like the identity's terms.
                delta_energy_velocities: if share_total != 0.0 { d_t * de / share_total } else { 0.0 },
                regime,
                warnings: notes,
                feature: features,
                abc: None,
            });
            if ln > best {
                best = ln;
                hit_line = li;
            }
        }
        self.pieces.push((self.t, self.state));
        self.anchors = contacts.iter().map(|c| (c.line, c.feature)).collect();
        let g_ne = (0..n).filter(|&i| contacts[i].line == hit_line).map(|i| u_e[i].x).fold(f64::INFINITY, f64::min);
        self.accumulation(hit_line, g_ne)
    }
}
