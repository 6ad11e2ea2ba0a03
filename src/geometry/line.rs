//! Straight lines: the blade platforms of the paper's example, fixed or moving with a prescribed translation.

use nalgebra::{Point2, Vector2};

/// A prescribed rigid translation of a line, `d(t) = v t + a sin(2 pi f t + phase)`: the platform coordinate
/// `z` of the paper's eq. (8)-(10), with infinite mass (the motion is imposed, contact forces do not change it).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LineMotion {
    /// Constant drift velocity `v` (m/s).
    pub velocity: Vector2<f64>,
    /// Amplitude vector `a`: unit axis times amplitude (m).
    pub amplitude: Vector2<f64>,
    /// Frequency `f` of the oscillation (Hz).
    pub frequency: f64,
    /// Phase at `t = 0` (rad).
    pub phase: f64,
}

impl LineMotion {
    /// True when the line never moves.
    #[inline]
    pub fn is_fixed(&self) -> bool {
        // Component by component: this is on every right-hand side of persistent contact.
        let zero = |v: &Vector2<f64>| v.x == 0.0 && v.y == 0.0;
        zero(&self.velocity) && (zero(&self.amplitude) || self.frequency == 0.0)
    }

    fn omega(&self) -> f64 {
        std::f64::consts::TAU * self.frequency
    }

    /// The oscillation's angle `2 pi f t + phase` at `t`, the one argument of every sine and cosine here, so that
    /// position, velocity and acceleration are of one motion. The phase is validated to one turn either way
    /// (`scene::limits::MAX_PHASE`): a phase of 1e300 swallowed `2 pi f t` whole, freezing the position while
    /// the velocity kept its amplitude.
    #[inline]
    fn angle(&self, t: f64) -> f64 {
        self.omega() * t + self.phase
    }

    /// Displacement `d(t)` (m).
    pub fn displacement(&self, t: f64) -> Vector2<f64> {
        self.velocity * t + self.amplitude * self.angle(t).sin()
    }

    /// `d'(t)` (m/s): the paper's `z'`.
    pub fn velocity_at(&self, t: f64) -> Vector2<f64> {
        self.velocity + self.amplitude * (self.omega() * self.angle(t).cos())
    }

    /// `d''(t)` (m/s^2).
    pub fn acceleration_at(&self, t: f64) -> Vector2<f64> {
        -self.amplitude * (self.omega().powi(2) * self.angle(t).sin())
    }

    /// `(d(t), d'(t), d''(t))` with the phase's sine and cosine computed once (the same values as
    /// [`LineMotion::displacement`], [`LineMotion::velocity_at`] and [`LineMotion::acceleration_at`]).
    #[inline]
    pub fn kinematics_at(&self, t: f64) -> (Vector2<f64>, Vector2<f64>, Vector2<f64>) {
        let w = self.omega();
        let (sin, cos) = self.angle(t).sin_cos();
        (
            self.velocity * t + self.amplitude * sin,
            self.velocity + self.amplitude * (w * cos),
            -self.amplitude * (w.powi(2) * sin),
        )
    }

    /// `max_t |u . d''(t)|`: a bound on the line's acceleration along `u`.
    pub fn max_acceleration_along(&self, u: &Vector2<f64>) -> f64 {
        u.dot(&self.amplitude).abs() * self.omega().powi(2)
    }
}

/// An infinite straight line. `normal` points to the side the body starts on (the free side), so the signed
/// distance [`Line::signed_distance`] is positive while the body is clear of the line, as `g_N` in eq. (4).
/// A moving line translates rigidly ([`LineMotion`]): its normal and tangent are constant, so `omega_N` and
/// `omega_H` of eq. (10) stay zero and only the translation enters the relative velocities.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// The line's name in the scene file (impacts and contacts name their obstacle by it).
    pub name: String,
    /// A point on the line at displacement zero.
    pub point: Point2<f64>,
    /// Unit tangent: the scene's `direction`, normalised. The paper's tangential direction `H` (eq. (10)).
    pub tangent: Vector2<f64>,
    /// Unit normal towards the free side.
    pub normal: Vector2<f64>,
    /// Prescribed motion (fixed by default).
    pub motion: LineMotion,
}

impl Line {
    /// Builds the fixed line through `point` along `direction`, its normal chosen towards `free_side`.
    /// Returns `None` if the direction is zero or `free_side` lies on the line.
    pub fn new(name: &str, point: Point2<f64>, direction: Vector2<f64>, free_side: Point2<f64>) -> Option<Line> {
        // Scaled first, so that a direction like [1e300, 0] is not squared into infinity.
        let largest = direction.amax();
        if !largest.is_finite() || largest <= 0.0 {
            return None;
        }
        let tangent = (direction / largest).normalize();
        let mut normal = Vector2::new(tangent.y, -tangent.x);
        let side = normal.dot(&(free_side - point));
        if side == 0.0 {
            return None;
        }
        if side < 0.0 {
            normal = -normal;
        }
        Some(Line { name: name.to_string(), point, tangent, normal, motion: LineMotion::default() })
    }

    /// The same line moving with `motion`.
    pub fn with_motion(mut self, motion: LineMotion) -> Line {
        self.motion = motion;
        self
    }

    /// True when the line moves.
    #[inline]
    pub fn is_moving(&self) -> bool {
        !self.motion.is_fixed()
    }

    /// Signed distance of a world point from the line at displacement zero, positive on the free side (for a
    /// moving line use [`Line::at`] first).
    #[inline]
    pub fn signed_distance(&self, p: &Point2<f64>) -> f64 {
        self.normal.dot(&(p - self.point))
    }

    /// The line where it is at time `t`, as a fixed snapshot (same name, normal and tangent).
    pub fn at(&self, t: f64) -> Line {
        if self.motion.is_fixed() {
            return self.clone();
        }
        Line { point: self.point + self.motion.displacement(t), motion: LineMotion::default(), ..self.clone() }
    }

    /// The line at time `t`, borrowed when it does not move (no copy on the fixed-line hot paths).
    pub fn snapshot(&self, t: f64) -> std::borrow::Cow<'_, Line> {
        if self.is_moving() {
            std::borrow::Cow::Owned(self.at(t))
        } else {
            std::borrow::Cow::Borrowed(self)
        }
    }

    /// Velocity of the line's points at time `t`.
    pub fn velocity_at(&self, t: f64) -> Vector2<f64> {
        self.motion.velocity_at(t)
    }

    /// Acceleration of the line's points at time `t`.
    pub fn acceleration_at(&self, t: f64) -> Vector2<f64> {
        self.motion.acceleration_at(t)
    }

    /// Where the line is and how it moves at time `t`, without copying it.
    #[inline]
    pub fn at_time(&self, t: f64) -> LineAt<'_> {
        if self.is_moving() {
            let (d, velocity, acceleration) = self.motion.kinematics_at(t);
            LineAt { line: self, origin: self.point + d, velocity, acceleration }
        } else {
            LineAt { line: self, origin: self.point, velocity: Vector2::zeros(), acceleration: Vector2::zeros() }
        }
    }
}

/// A line at one instant: its point moved by the displacement `d(t)`, and the velocity and acceleration of its
/// points (zero for a fixed line). The normal and tangent are the line's own (a translation keeps them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineAt<'a> {
    /// The line itself (its normal, tangent and name).
    pub line: &'a Line,
    /// `point + d(t)`.
    pub origin: Point2<f64>,
    /// Velocity of the line's points `d'(t)` (m/s).
    pub velocity: Vector2<f64>,
    /// Acceleration of the line's points `d''(t)` (m/s^2).
    pub acceleration: Vector2<f64>,
}

impl LineAt<'_> {
    /// Signed distance of a world point from the line where it is now, positive on the free side.
    #[inline]
    pub fn signed_distance(&self, p: &Point2<f64>) -> f64 {
        self.line.normal.dot(&(p - self.origin))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn motion_derivatives_match_finite_differences() {
        let m = LineMotion {
            velocity: Vector2::new(0.1, -0.2),
            amplitude: Vector2::new(0.003, 0.004),
            frequency: 7.0,
            phase: 0.4,
        };
        let h = 1e-5;
        for &t in &[0.0, 0.013, 0.31] {
            let v = (m.displacement(t + h) - m.displacement(t - h)) / (2.0 * h);
            let a = (m.velocity_at(t + h) - m.velocity_at(t - h)) / (2.0 * h);
            println!("t = {t}: v {v:?} vs {:?}; a {a:?} vs {:?}", m.velocity_at(t), m.acceleration_at(t));
            assert!((v - m.velocity_at(t)).norm() < 1e-8);
            assert!((a - m.acceleration_at(t)).norm() < 1e-5);
            assert!(m.acceleration_at(t).dot(&Vector2::x()).abs() <= m.max_acceleration_along(&Vector2::x()));
            assert_eq!(m.kinematics_at(t), (m.displacement(t), m.velocity_at(t), m.acceleration_at(t)));
        }
        assert!(!m.is_fixed());
        assert!(LineMotion::default().is_fixed());
    }

    /// Regression (issue 29): a phase of 1e300 froze the line's position (`2 pi f t` rounds away against it) but
    /// not its velocity. At every phase validation lets through (one turn either way) they are one motion.
    #[test]
    fn position_and_velocity_are_one_motion_at_every_valid_phase() {
        use std::f64::consts::TAU;
        let motion =
            |phase| LineMotion { amplitude: Vector2::new(0.0, 5e-4), frequency: 30.0, phase, ..Default::default() };
        let h = 1e-6;
        let rate = |m: &LineMotion, t: f64| (m.displacement(t + h) - m.displacement(t - h)) / (2.0 * h);
        for phase in [-TAU, -1.0, 0.0, 3.0, TAU] {
            let m = motion(phase);
            for t in [0.0, 0.0123, 0.5] {
                let (fd, v) = (rate(&m, t), m.velocity_at(t));
                println!("phase {phase:+.4}, t = {t}: d' by differences {:.9}, velocity {:.9}", fd.y, v.y);
                assert!((fd - v).norm() < 1e-7 * m.amplitude.norm() * m.omega());
            }
        }
        // What the bound refuses: the position stands still while the velocity says the line moves.
        let frozen = motion(1e300);
        let (fd, v) = (rate(&frozen, 0.0123), frozen.velocity_at(0.0123));
        println!("phase 1e300: d' by differences {:.3e}, velocity {:.3e}", fd.y, v.y);
        assert_eq!(fd.y, 0.0);
        assert!(v.y.abs() > 1e-3, "the velocity of a 1e300 phase is not frozen: {}", v.y);
    }
}
