//! The body's state after each engine step ([`StepSample`]), kept with `record_samples` for comparison, logs
//! and reports, and its gaps to the lines ([`Gaps`]).
//!
//! A sample's gap to a line is a function of its pose and of where the line is at its time, so the step loop
//! stores none: [`Gaps`] holds what it needs to compute them (the run's shape and lines, shared by every
//! sample, and the pose) and computes them the first time they are read. The comparison reads none; a figure
//! reads a few thousand samples, the log its rate's worth. A sample then costs the same with 100 lines as with
//! one (measured in docs/performance.md), where it held a vector of every line's gap per step before.

use std::ops::Deref;
use std::sync::{Arc, OnceLock};

use nalgebra::{Point2, Vector2};

use crate::geometry::{proximity, Line, Shape};
use crate::model::BodyState;

/// The body's state after one engine step.
#[derive(Clone, Debug, PartialEq)]
pub struct StepSample {
    /// Time at the end of the step (s).
    pub t: f64,
    /// Centre-of-mass position, world frame (m).
    pub position: [f64; 2],
    /// Unwrapped angle (rad).
    pub angle: f64,
    /// Centre-of-mass velocity, world frame (m/s).
    pub velocity: [f64; 2],
    /// Angular velocity (rad/s).
    pub angular_velocity: f64,
    /// Kinetic energy `1/2 m |v|^2 + 1/2 I omega^2` with the scene's mass and inertia (J).
    pub kinetic_energy: f64,
    /// Potential energy `-m g . x`, zero at the world origin (J).
    pub potential_energy: f64,
    /// Signed distance of the exact shape (at the engine's pose) to each obstacle where it is at `t`, in scene
    /// order: a slice, computed when first read ([`Gaps`]).
    pub gaps: Gaps,
}

/// What every sample of a run shares for its gaps: the exact shape and the lines.
#[derive(Debug)]
pub struct GapGeometry {
    shape: Shape,
    lines: Vec<Line>,
}

impl GapGeometry {
    /// The geometry of a run of the body `shape` among `lines`.
    pub fn new(shape: &Shape, lines: &[Line]) -> Arc<GapGeometry> {
        Arc::new(GapGeometry { shape: shape.clone(), lines: lines.to_vec() })
    }
}

/// The gaps of one sample: a slice of one gap per line, in scene order, computed from the sample's pose the first
/// time it is read and kept from then on.
///
/// A consumer that reads the gaps of every sample once (a log at the engine's rate) can take them one by one
/// with [`Gaps::get`], which keeps nothing.
pub struct Gaps {
    geometry: Arc<GapGeometry>,
    t: f64,
    position: [f64; 2],
    angle: f64,
    values: OnceLock<Box<[f64]>>,
}

impl Gaps {
    /// The gaps at time `t` of the body at `position` and `angle` among `geometry`'s lines.
    pub fn new(geometry: &Arc<GapGeometry>, t: f64, position: [f64; 2], angle: f64) -> Gaps {
        Gaps { geometry: Arc::clone(geometry), t, position, angle, values: OnceLock::new() }
    }

    /// The gap to line `i`, computed now (the same number as `self[i]`), nothing kept.
    pub fn get(&self, i: usize) -> f64 {
        if let Some(v) = self.values.get() {
            return v[i];
        }
        let g = &self.geometry;
        proximity::gap(&g.shape, &self.pose(), &g.lines[i].snapshot(self.t))
    }

    fn pose(&self) -> BodyState {
        BodyState {
            position: Point2::new(self.position[0], self.position[1]),
            angle: self.angle,
            velocity: Vector2::zeros(),
            omega: 0.0,
        }
    }
}

impl Deref for Gaps {
    type Target = [f64];

    fn deref(&self) -> &[f64] {
        self.values.get_or_init(|| (0..self.geometry.lines.len()).map(|i| self.get(i)).collect())
    }
}

impl Clone for Gaps {
    fn clone(&self) -> Gaps {
        Gaps {
            geometry: Arc::clone(&self.geometry),
            t: self.t,
            position: self.position,
            angle: self.angle,
            values: self.values.clone(),
        }
    }
}

impl std::fmt::Debug for Gaps {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl PartialEq for Gaps {
    fn eq(&self, other: &Gaps) -> bool {
        **self == **other
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sample costs the same whatever the number of lines: with 100 lines it holds no gap until its gaps are
    /// read as a slice, and reading one gap keeps nothing.
    #[test]
    fn a_sample_holds_no_gap_until_read() {
        let lines: Vec<Line> = (0..100)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / 100.0;
                let n = Vector2::new(a.cos(), a.sin());
                Line::new(&format!("l{i}"), Point2::from(-5.0 * n), Vector2::new(-n.y, n.x), Point2::origin()).unwrap()
            })
            .collect();
        let g = GapGeometry::new(&Shape::Circle { radius: 0.5 }, &lines);
        let s = Gaps::new(&g, 0.0, [0.0, 0.0], 0.0);
        println!(
            "StepSample {} bytes, Gaps {} bytes, gap to l0 {}",
            std::mem::size_of::<StepSample>(),
            std::mem::size_of::<Gaps>(),
            s.get(0)
        );
        assert!((s.get(0) - 4.5).abs() < 1e-12);
        assert!(s.values.get().is_none());
        assert!(std::mem::size_of::<StepSample>() <= 160);
        assert_eq!(s.len(), 100);
        assert!(s.values.get().is_some_and(|v| v.iter().all(|g| (g - 4.5).abs() < 1e-12)));
    }

    /// The gaps read from a sample are the exact shape's gaps at its pose, to each line where it is at the
    /// sample's time (a moving line included), whether read one by one or as a slice.
    #[test]
    fn gaps_are_computed_from_the_pose_when_read() {
        let floor = Line::new("floor", Point2::origin(), Vector2::x(), Point2::new(0.0, 1.0)).unwrap();
        let mut wall = Line::new("wall", Point2::new(3.0, 0.0), Vector2::y(), Point2::origin()).unwrap();
        wall.motion.velocity = Vector2::new(-1.0, 0.0);
        let shape = Shape::Box { half_extents: Vector2::new(0.5, 0.25) };
        let g = GapGeometry::new(&shape, &[floor.clone(), wall.clone()]);
        let s = Gaps::new(&g, 2.0, [0.2, 1.0], 0.3);
        let one_by_one = [s.get(0), s.get(1)];
        let pose = s.pose();
        let want = [proximity::gap(&shape, &pose, &floor), proximity::gap(&shape, &pose, &wall.at(2.0))];
        println!("gaps {one_by_one:?}, expected {want:?}, as a slice {:?}", &*s);
        assert_eq!(one_by_one, want);
        assert_eq!(&*s, &want[..]);
        // The wall has moved 2 m towards the body: 3 - 2 - 0.2 minus the box's reach along x at 0.3 rad.
        let reach = 0.5 * 0.3f64.cos() + 0.25 * 0.3f64.sin();
        assert!((want[1] - (0.8 - reach)).abs() < 1e-12);
    }
}
