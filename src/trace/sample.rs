//! The body's state at one instant, the one sample type of every side ([`StateSample`]): the state, its energies
//! and its gaps to the lines, computed when read ([`GapGeometry`]).
//!
//! An engine keeps one after each step (`record_samples`), the exact side is sampled at any time (the figures'
//! curve, the log's grid, the reference on an engine's grid). A sample's gap to a line is a function of its pose
//! and of where the line is at its time, so no side stores gaps: a sample holds what it needs to compute them
//! (the run's shape and lines, shared by every sample) and computes them the first time they are read as a slice.
//! The comparison reads none; a figure reads a few thousand samples, the log its rate's worth, one by one
//! ([`StateSample::gap`], which keeps nothing). A sample then costs the same with 100 lines as with one (measured
//! in docs/performance.md), where an engine's held a vector of every line's gap per step before.

use std::sync::{Arc, OnceLock};

use crate::geometry::{gap, Line, Shape};
use crate::model::BodyState;
use crate::scene::Scene;

/// What every sample of a run shares for its gaps: the exact shape and the lines, in scene order.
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

    /// The geometry of a run of `scene`: its body's shape among its obstacles.
    pub fn of(scene: &Scene) -> Arc<GapGeometry> {
        GapGeometry::new(&scene.body.shape, &scene.obstacles)
    }
}

/// The body's state at time `t`, with its energies, and its gaps to the lines computed when read.
#[derive(Clone, Default)]
pub struct StateSample {
    /// Time (s): for an engine the end of the step.
    pub t: f64,
    /// The state at `t` (for an engine, its unwrapped angle).
    pub state: BodyState,
    /// Kinetic energy `1/2 q'^T M q'` with the scene's mass and inertia (J).
    pub kinetic_energy: f64,
    /// Potential energy `-m g . x`, zero at the world origin (J).
    pub potential_energy: f64,
    /// The shape and lines the gaps are to; none: a sample without gaps.
    geometry: Option<Arc<GapGeometry>>,
    /// The gaps as a slice, once read so.
    gaps: OnceLock<Box<[f64]>>,
}

impl StateSample {
    /// `state` at `t` in a run of `scene`, with its energies; its gaps are to `geometry`'s lines (none without).
    pub fn new(scene: &Scene, geometry: Option<&Arc<GapGeometry>>, t: f64, state: BodyState) -> StateSample {
        StateSample {
            t,
            state,
            kinetic_energy: scene.body.kinetic_energy(&state),
            potential_energy: scene.body.potential_energy(&state, &scene.gravity),
            geometry: geometry.cloned(),
            gaps: OnceLock::new(),
        }
    }

    /// The signed gap (m) of the exact shape at this pose to line `i` where it is at `t`, computed now (the same
    /// number as `self.gaps()[i]`), nothing kept.
    ///
    /// # Panics
    /// If the sample has no line `i`.
    pub fn gap(&self, i: usize) -> f64 {
        if let Some(v) = self.gaps.get() {
            return v[i];
        }
        let g = self.geometry.as_ref().expect("a sample with gaps");
        gap(&g.shape, &self.state, &g.lines[i].snapshot(self.t))
    }

    /// Every gap (m), one per line in scene order (none for a sample without gaps), computed the first time and
    /// kept from then on.
    pub fn gaps(&self) -> &[f64] {
        let count = self.geometry.as_ref().map_or(0, |g| g.lines.len());
        self.gaps.get_or_init(|| (0..count).map(|i| self.gap(i)).collect())
    }
}

impl std::fmt::Debug for StateSample {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StateSample")
            .field("t", &self.t)
            .field("state", &self.state)
            .field("kinetic_energy", &self.kinetic_energy)
            .field("potential_energy", &self.potential_energy)
            .field("gaps", &self.gaps())
            .finish()
    }
}

impl PartialEq for StateSample {
    fn eq(&self, other: &StateSample) -> bool {
        (self.t, self.state, self.kinetic_energy, self.potential_energy)
            == (other.t, other.state, other.kinetic_energy, other.potential_energy)
            && self.gaps() == other.gaps()
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point2, Vector2};

    use super::*;

    fn pose(x: f64, y: f64, angle: f64) -> BodyState {
        BodyState { position: Point2::new(x, y), angle, velocity: Vector2::zeros(), omega: 0.0 }
    }

    /// A sample costs the same whatever the number of lines: with 100 lines it holds no gap until its gaps are
    /// read as a slice, and reading one gap keeps nothing.
    #[test]
    fn a_sample_holds_no_gap_until_read() {
        let mut scene = crate::scene::testing::disk_on_floor(1.0, 1.0, 0.125, 1.0, 0.5);
        scene.obstacles = (0..100)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / 100.0;
                let n = Vector2::new(a.cos(), a.sin());
                Line::new(&format!("l{i}"), Point2::from(-5.0 * n), Vector2::new(-n.y, n.x), Point2::origin()).unwrap()
            })
            .collect();
        let g = GapGeometry::of(&scene);
        let s = StateSample::new(&scene, Some(&g), 0.0, pose(0.0, 0.0, 0.0));
        println!("StateSample {} bytes, gap to l0 {}", std::mem::size_of::<StateSample>(), s.gap(0));
        assert!((s.gap(0) - 4.5).abs() < 1e-12);
        assert!(s.gaps.get().is_none());
        assert!(std::mem::size_of::<StateSample>() <= 160);
        assert_eq!(s.gaps().len(), 100);
        assert!(s.gaps.get().is_some_and(|v| v.iter().all(|g| (g - 4.5).abs() < 1e-12)));
        assert!(StateSample::new(&scene, None, 0.0, pose(0.0, 0.0, 0.0)).gaps().is_empty());
    }

    /// The gaps read from a sample are the exact shape's gaps at its pose, to each line where it is at the
    /// sample's time (a moving line included), whether read one by one or as a slice.
    #[test]
    fn gaps_are_computed_from_the_pose_when_read() {
        let mut scene = crate::scene::testing::disk_on_floor(1.0, 1.0, 0.125, 1.0, 0.5);
        let floor = Line::new("floor", Point2::origin(), Vector2::x(), Point2::new(0.0, 1.0)).unwrap();
        let mut wall = Line::new("wall", Point2::new(3.0, 0.0), Vector2::y(), Point2::origin()).unwrap();
        wall.motion.velocity = Vector2::new(-1.0, 0.0);
        let shape = Shape::Box { half_extents: Vector2::new(0.5, 0.25) };
        scene.body.shape = shape.clone();
        scene.obstacles = vec![floor.clone(), wall.clone()];
        let s = StateSample::new(&scene, Some(&GapGeometry::of(&scene)), 2.0, pose(0.2, 1.0, 0.3));
        let one_by_one = [s.gap(0), s.gap(1)];
        let want = [gap(&shape, &s.state, &floor), gap(&shape, &s.state, &wall.at(2.0))];
        println!("gaps {one_by_one:?}, expected {want:?}, as a slice {:?}", s.gaps());
        assert_eq!(one_by_one, want);
        assert_eq!(s.gaps(), &want[..]);
        // The wall has moved 2 m towards the body: 3 - 2 - 0.2 minus the box's reach along x at 0.3 rad.
        let reach = 0.5 * 0.3f64.cos() + 0.25 * 0.3f64.sin();
        assert!((want[1] - (0.8 - reach)).abs() < 1e-12);
    }
}
