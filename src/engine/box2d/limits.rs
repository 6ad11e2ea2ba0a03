//! What Box2D accepts, checked before its world is built, and the segments that stand for lines sized to where
//! the body can get: a scene beyond these limits is Box2D's refusal ([`EngineStop::Refused`], the run `engine
//! failed` with the reason) instead of an assertion that ends the whole process (SIGILL).
//!
//! # The segments
//!
//! Box2D has no half-space: a line is a segment centred on the line's point nearest to the body's start. A
//! polygon's collision with a segment is computed relative to the segment's first vertex (`b2CollidePolygons`,
//! manifold.c), so the coordinates in it reach twice the half-length, and their round-off is the spacing of
//! `f32` numbers there. That function takes a closest-points branch when the polygons are apart by more than a
//! tenth of `B2_LINEAR_SLOP` (0.5 mm) and asserts there that the distance it finds is not zero: with coordinates
//! coarser than that the two disagree and the assertion ends the process (the reference `incline-slide` run for
//! 50 s had a 49 km segment, `f32` coordinates 4 mm apart at its far end). Below 8192 m `f32` numbers are at
//! most 0.49 mm apart: a segment is at most [`MAX_HALF_LENGTH`] = 4096 m either side of its centre.
//!
//! Each segment's half-length is [`MARGIN`] times the farthest the body can get from the segment's centre
//! along the line over the run in free flight, between [`MIN_HALF_LENGTH`] and [`MAX_HALF_LENGTH`]: its start
//! offset, its size, `t (|v0| + |omega0| r) + |g| t^2 / 2` (a passive contact adds no speed, and a body whose
//! speed is at most `sqrt(v0^2 + 2 |g| s)` after moving `s` gets no farther in `t`), and the line's own travel,
//! `t (|u| + 2 |a| omega) + |a|` for a line moving at `u` with amplitude `a` (its drift and amplitude, the
//! segment moving with it, and twice its peak speed for what a strike adds to the body's). The margin allows the
//! engine sixteen times the energy of the bound (Box2D's push-out adds some); a body that still gets to a
//! segment's end stops the run ([`EngineStop::LeftSegment`]).
//!
//! Under the limit a longer segment only costs round-off within what the collision tolerates. Beyond it the
//! segment is the longest resolved one, and the run is refused ([`EngineLimit::SegmentTooLong`]) when the body
//! can get to its end by the tighter of two bounds ([`reach`]): the free flight above, and, with fixed lines
//! only, energy: the body's kinetic energy is at most its start's plus the potential energy it can lose inside
//! the region the lines leave its centre (the half-planes' intersection, clipped to the free-flight reach), which
//! bounds its centre's speed, and its travel by that speed times `t`. A body bouncing on a floor gets nowhere
//! near its free fall's reach (`bouncing-disk`: 706 m of free fall in 12 s, 135 m by its energy; run for 100 s,
//! 49 km against 1.1 km: it runs), a box sliding down an incline for 50 s does (no bound below it: refused).
//!
//! # The rest
//!
//! Box2D is `f32`: the limits of [`crate::engine::limits`] (positions, velocities along gravity) apply with its
//! sub-steps. Its other asserts are on inputs the harness never gives (ids, joint limits, definitions), on
//! values the wrapper checks first (`boxdd` returns errors for non-finite or out-of-range definitions), or on
//! state the step computes: those that fail anyway are caught by [`super::hooks`].

use nalgebra::{Point2, Vector2};

use crate::engine::limits::{spacing, stepping};
use crate::geometry::Line;
use crate::model::Precision;
use crate::scene::Scene;
use crate::trace::{EngineLimit, EngineStop};

/// `B2_LINEAR_SLOP` at one length unit per meter (constants.h): Box2D's collision tolerance (m).
pub const LINEAR_SLOP: f64 = 0.005;

/// The coarsest round-off of contact coordinates Box2D's polygon collision tolerates (m): a tenth of its linear
/// slop, the separation beyond which `b2CollidePolygons` switches to its closest-points branch.
pub const RESOLUTION: f64 = 0.1 * LINEAR_SLOP;

/// The longest segment half-length (m): coordinates relative to the segment's first vertex reach twice it, and
/// below 8192 m `f32` numbers are at most 2^-11 m (0.49 mm) apart, within [`RESOLUTION`].
pub const MAX_HALF_LENGTH: f64 = 4096.0;

/// The shortest segment half-length (m).
pub const MIN_HALF_LENGTH: f64 = 10.0;

/// A segment's half-length over the body's free-flight reach: four times, so that an engine that gains energy
/// (Box2D's push-out) still stays on it.
pub const MARGIN: f64 = 4.0;

/// Where Box2D is given each line: the segment's centre at `t = 0` and its half-length, in scene order.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// The line's point nearest to the body's start.
    pub centre: Point2<f64>,
    /// Half the segment's length (m).
    pub half_length: f64,
}

/// The segment for each line, or the first of Box2D's limits the scene goes beyond.
pub fn check(scene: &Scene) -> Result<Vec<Segment>, EngineStop> {
    let refused = |limit| EngineStop::Refused { limit };
    if let Some(limit) = stepping(scene, Precision::F32, scene.engine.own.box2d.substeps) {
        return Err(refused(limit));
    }
    let size = scene.body.shape.bounding_radius();
    let travel = travels(scene);
    let mut segments = Vec::with_capacity(scene.obstacles.len());
    for line in &scene.obstacles {
        let centre = line.point + line.tangent * line.tangent.dot(&(scene.initial.position - line.point));
        let free = reach_from(scene, line, &centre, travel.free);
        let half_length = (MARGIN * free).clamp(MIN_HALF_LENGTH, MAX_HALF_LENGTH);
        let reach = reach_from(scene, line, &centre, travel.tightest());
        if reach + size > half_length {
            return Err(refused(EngineLimit::SegmentTooLong {
                line: line.name.clone(),
                reach,
                limit: MAX_HALF_LENGTH,
                spacing: spacing(2.0 * MAX_HALF_LENGTH, Precision::F32),
                resolution: RESOLUTION,
            }));
        }
        segments.push(Segment { centre, half_length });
    }
    Ok(segments)
}

/// The farthest the body can get from `centre` along `line` over the run (m): the tighter of the free-flight
/// and energy bounds (see the module documentation).
pub fn reach(scene: &Scene, line: &Line, centre: &Point2<f64>) -> f64 {
    reach_from(scene, line, centre, travels(scene).tightest())
}

fn reach_from(scene: &Scene, line: &Line, centre: &Point2<f64>, travel: f64) -> f64 {
    let m = &line.motion;
    let t = scene.duration;
    let own = if m.is_fixed() {
        0.0
    } else {
        t * (m.velocity.norm() + 2.0 * m.amplitude.norm() * std::f64::consts::TAU * m.frequency) + m.amplitude.norm()
    };
    (scene.initial.position - centre).norm() + scene.body.shape.bounding_radius() + own + travel
}

/// How far the body's centre can get from its start over the run (m), by each bound.
struct Travels {
    /// In free flight.
    free: f64,
    /// By its energy, with fixed lines only.
    energy: Option<f64>,
}

impl Travels {
    fn tightest(&self) -> f64 {
        self.energy.map_or(self.free, |e| e.min(self.free))
    }
}

fn travels(scene: &Scene) -> Travels {
    let (s, t, g) = (&scene.initial, scene.duration, scene.gravity.norm());
    let b = &scene.body;
    let free = t * (s.velocity.norm() + s.omega.abs() * b.shape.bounding_radius()) + 0.5 * g * t * t;
    let energy = (!scene.obstacles.iter().any(Line::is_moving)).then(|| {
        let kinetic = b.kinetic_energy(s) + b.mass * greatest_drop(scene, free);
        // The centre's speed: the body's extent is in the reach already.
        (2.0 * kinetic / b.mass).sqrt() * t
    });
    Travels { free, energy }
}

/// The most potential energy per unit mass (J/kg) the body can lose inside the region the fixed lines leave its
/// centre (each line's free side, less twice the body's size for its extent and a soft contact's sinking),
/// within `within` of its start: `max g . (x - x0)` over that polygon.
fn greatest_drop(scene: &Scene, within: f64) -> f64 {
    let x0 = scene.initial.position;
    if scene.gravity == Vector2::zeros() {
        return 0.0;
    }
    let w = within.max(1.0);
    let mut polygon: Vec<Point2<f64>> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .map(|&(a, b)| x0 + Vector2::new(a * w, b * w))
        .collect();
    let slack = 2.0 * scene.body.shape.bounding_radius();
    for line in &scene.obstacles {
        let offset = line.normal.dot(&line.point.coords) - slack;
        polygon = clip(&polygon, &line.normal, offset);
    }
    polygon.iter().map(|p| scene.gravity.dot(&(p - x0))).fold(0.0, f64::max)
}

/// The part of the convex polygon `p` where `n . x >= c` (Sutherland-Hodgman against one half-plane).
fn clip(p: &[Point2<f64>], n: &Vector2<f64>, c: f64) -> Vec<Point2<f64>> {
    let mut out = Vec::with_capacity(p.len() + 1);
    for k in 0..p.len() {
        let (a, b) = (p[k], p[(k + 1) % p.len()]);
        let (da, db) = (n.dot(&a.coords) - c, n.dot(&b.coords) - c);
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            out.push(a + (b - a) * (da / (da - db)));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reach_of(sc: &Scene, line: &Line, centre: &Point2<f64>) -> f64 {
        reach(sc, line, centre)
    }

    fn reference(name: &str) -> Scene {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("reference/scenes/{name}.toml"));
        Scene::load(&path).expect("reference scene")
    }

    fn with_duration(name: &str, duration: f64) -> Scene {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("reference/scenes/{name}.toml"));
        let text = std::fs::read_to_string(&path).unwrap();
        let text: String = text
            .lines()
            .map(|l| if l.starts_with("duration =") { format!("duration = {duration:?}") } else { l.into() })
            .collect::<Vec<_>>()
            .join("\n");
        Scene::parse(&text, &path).unwrap()
    }

    #[test]
    fn the_longest_segment_is_resolved_to_a_tenth_of_the_slop() {
        let inside = spacing(2.0 * MAX_HALF_LENGTH - 1.0, Precision::F32);
        let beyond = spacing(2.0 * MAX_HALF_LENGTH, Precision::F32);
        println!(
            "f32 spacing below 2 x {MAX_HALF_LENGTH} m: {inside:e} m, at it: {beyond:e} m (resolution {RESOLUTION})"
        );
        assert!(inside <= RESOLUTION && beyond > RESOLUTION);
    }

    /// Every reference scene is within Box2D's limits; each segment covers MARGIN times the reach.
    #[test]
    fn reference_segments_are_within_the_limits() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/scenes");
        let mut files: Vec<_> = std::fs::read_dir(dir).unwrap().flatten().map(|e| e.path()).collect();
        files.sort();
        for f in files.iter().filter(|f| f.extension().is_some_and(|x| x == "toml")) {
            let sc = Scene::load(f).unwrap();
            let segments = check(&sc).unwrap_or_else(|e| panic!("{}: {e:?}", sc.name));
            let lengths: Vec<String> = segments.iter().map(|s| format!("{:.1}", s.half_length)).collect();
            println!("{:<36} half-lengths {} m", sc.name, lengths.join(", "));
            for (s, line) in segments.iter().zip(&sc.obstacles) {
                let r = reach_of(&sc, line, &s.centre);
                assert!(s.half_length >= (MARGIN * r).min(MAX_HALF_LENGTH) && s.half_length <= MAX_HALF_LENGTH);
            }
        }
    }

    /// The energy bound: a disk bouncing on a floor reaches far less than its free fall; on an incline (no
    /// bound below) the region clipped to the free-flight reach still gives a bound, never above free flight.
    #[test]
    fn the_reach_follows_the_energy_the_lines_leave() {
        let disk = reference("bouncing-disk");
        let (s, t) = (&disk.initial, disk.duration);
        let free = t * s.velocity.norm() + 0.5 * disk.gravity.norm() * t * t;
        let travel = travels(&disk);
        println!("bouncing-disk: travel {:.1} m by energy against {free:.1} m of free flight", travel.tightest());
        assert!(travel.free == free && travel.tightest() < 0.2 * free);
        let incline = with_duration("incline-slide", 50.0);
        let (t, g) = (incline.duration, incline.gravity.norm());
        let travel = travels(&incline).tightest();
        println!("incline-slide, 50 s: travel {travel:.0} m against {:.0} m of free fall", 0.5 * g * t * t);
        assert!(travel <= 0.5 * g * t * t + 1e-9 && travel > 2000.0);
        // Bouncing for 100 s: 49 km of free fall, about a kilometre by its energy: it runs on the longest segment.
        let long = with_duration("bouncing-disk", 100.0);
        let segments = check(&long).unwrap();
        let r = reach_of(&long, &long.obstacles[0], &segments[0].centre);
        println!("bouncing-disk, 100 s: reach {r:.0} m, half-length {} m", segments[0].half_length);
        assert!(r < 2000.0 && segments[0].half_length == MAX_HALF_LENGTH);
    }

    /// incline-slide for 50 s (the box slides 2.9 km; the bound is free fall's 12 km) is refused, naming the
    /// line; for 1 s its segment is four times its reach.
    #[test]
    fn a_line_the_body_can_run_off_is_refused() {
        let long = with_duration("incline-slide", 50.0);
        let refused = check(&long);
        println!("{refused:?}");
        let Err(EngineStop::Refused { limit: EngineLimit::SegmentTooLong { line, reach, .. } }) = refused else {
            panic!("{refused:?}")
        };
        assert_eq!(line, "incline");
        assert!(reach > MAX_HALF_LENGTH);
        let short = reference("incline-slide");
        let s = &check(&short).unwrap()[0];
        println!("incline-slide, 1 s: half-length {} m", s.half_length);
        let free = reach_from(&short, &short.obstacles[0], &s.centre, travels(&short).free);
        assert_eq!(s.half_length, MARGIN * free);
    }
}
