//! What an engine's floating-point numbers can step: a scene beyond it is refused for that engine before the
//! engine is built ([`EngineStop::Refused`](crate::trace::EngineStop::Refused), the run `engine failed` with the
//! reason), while the other engines and scenes go on.
//!
//! Both limits are about gravity, the one motion every body has, and both are checked at the body's start,
//! where they are certain (a body that gets somewhere worse later shows it as a deviation):
//!
//! - **positions**: an engine adds each step's displacement to the position once (Box2D in
//!   `b2FinalizeBodiesTask`, solver.c; rapier at least once per step), so a displacement below half the spacing
//!   of its numbers there is lost. A body at rest under gravity moves by `k |g| dt^2` in its `k`-th step: it
//!   stays put for `spacing / (2 |g| dt)` seconds and lags its fall by `|g| t^2 / 2` meanwhile. The engine
//!   cannot step the scene when that lag, over the run, reaches the body's size (`f32` at `y = 1e6` m: 0.0625 m
//!   apart, stuck for 3.2 s at `dt` = 1 ms: the disk never moves in a one-second run);
//! - **velocities**: gravity is added to the velocity once per sub-step (`h = dt / substeps`); where the
//!   velocities along gravity are farther apart than `|g| h`, the sum rounds to the old speed or to the next
//!   number (gravity lost or doubled: `f32` at 99 km/s, 0.0078 m/s apart against 0.0025 m/s).
//!
//! - **motion without gravity**: along an axis without gravity, a moving body's displacement is rounded the
//!   same way every step as long as it keeps its speed; the engine cannot step the scene when that error, over
//!   the run, reaches the body's size (`f32` at `x = 1e6` m and 3 m/s, `dt` = 1 ms: 3 mm a step, lost).
//!
//! `f64` never reaches either inside the scene's limits (`scene::limits`: 1e6 m, 1e5 m/s); `f32` does.

use crate::model::Precision;
use crate::scene::Scene;
use crate::trace::EngineLimit;

/// The spacing of the numbers of `precision` at `x`: the distance from `|x|` (as that precision holds it) to
/// the next larger number.
pub fn spacing(x: f64, precision: Precision) -> f64 {
    match precision {
        Precision::F32 => {
            let a = (x.abs() as f32).min(f32::MAX);
            (a.next_up() - a) as f64
        }
        Precision::F64 => {
            let a = x.abs().min(f64::MAX);
            a.next_up() - a
        }
    }
}

/// The displacement an engine of `precision` makes when it adds `step` to the coordinate `x` (the sum rounded to
/// its numbers there).
fn rounded_step(x: f64, step: f64, precision: Precision) -> f64 {
    match precision {
        Precision::F32 => {
            let a = x as f32;
            ((a + step as f32) - a) as f64
        }
        Precision::F64 => (x + step) - x,
    }
}

const AXES: [&str; 2] = ["x", "y"];

/// The first limit of `precision` the scene goes beyond at the body's start, if any; `substeps` is the number of
/// sub-steps the engine divides `dt` into (gravity is added to the velocity once in each).
pub fn stepping(scene: &Scene, precision: Precision, substeps: usize) -> Option<EngineLimit> {
    let dt = scene.engine.dt;
    let h = dt / substeps.max(1) as f64;
    let s = &scene.initial;
    let size = scene.body.shape.bounding_radius();
    for (k, axis) in AXES.into_iter().enumerate() {
        let g = scene.gravity[k].abs();
        let (x, v) = (s.position[k], s.velocity[k].abs());
        let spacing_x = spacing(x, precision);
        if g == 0.0 {
            // No gravity along this axis: its spacing matters only where the body moves along it. A body at rest
            // along it (the disk at x = 1e6 m on its floor) adds zero each step, exactly, and is stepped right;
            // one that moves adds a displacement the spacing rounds the same way every step as long as it keeps
            // its speed (the disk rolling at 3 m/s there: 3 mm a step against 0.0625 m, lost; at 100 m/s, 0.1 m
            // rounded to 0.125 m). Motion an impact gives it later is not certain here and shows as a deviation.
            let step = v * dt;
            let stepped = rounded_step(x, step, precision);
            let lag = (stepped - step).abs() * (scene.duration / dt).round();
            if v > 0.0 && lag >= size {
                return Some(EngineLimit::MotionLost {
                    precision,
                    axis: axis.into(),
                    coordinate: x,
                    spacing: spacing_x,
                    speed: v,
                    step,
                    stepped,
                    lag,
                    size,
                });
            }
            continue;
        }
        // A body that moves along the axis from its first step is not at rest there.
        if v * dt < 0.5 * spacing_x {
            let stuck = spacing_x / (2.0 * g * dt);
            let lag = 0.5 * g * stuck.min(scene.duration).powi(2);
            if lag >= size {
                return Some(EngineLimit::PositionSpacing {
                    precision,
                    axis: axis.into(),
                    coordinate: x,
                    spacing: spacing_x,
                    first_step: g * dt * dt,
                    stuck,
                    lag: 0.5 * g * stuck * stuck,
                    size,
                });
            }
        }
        let spacing_v = spacing(v, precision);
        if g * h < spacing_v {
            return Some(EngineLimit::VelocitySpacing {
                precision,
                axis: axis.into(),
                speed: v,
                spacing: spacing_v,
                change: g * h,
            });
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(position: [f64; 2], velocity: [f64; 2], dt: f64, duration: f64) -> Scene {
        let text = format!(
            "name = \"t\"\nduration = {duration:?}\ngravity = [0.0, -9.81]\n[body]\nmass = 1.0\ninertia = 0.125\n\
             position = [{:?}, {:?}]\nvelocity = [{:?}, {:?}]\nshape = {{ kind = \"circle\", radius = 0.5 }}\n\
             [[obstacles]]\nname = \"floor\"\nkind = \"line\"\npoint = [0.0, 0.0]\ndirection = [1.0, 0.0]\n\
             [contact]\nlaw = \"newton\"\nfriction = \"none\"\nrestitution = 0.5\n[engine]\ndt = {dt:?}\n",
            position[0], position[1], velocity[0], velocity[1]
        );
        Scene::parse(&text, std::path::Path::new("t.toml")).unwrap()
    }

    #[test]
    fn spacing_is_one_unit_in_the_last_place() {
        for (x, p, want) in [
            (1.0, Precision::F32, f32::EPSILON as f64),
            (1e6, Precision::F32, 0.0625),
            (99_000.0, Precision::F32, 0.0078125),
            (1.0, Precision::F64, f64::EPSILON),
            (-1e6, Precision::F64, 1.0 / (1u64 << 33) as f64),
        ] {
            println!("{p:?} spacing at {x}: {:e}", spacing(x, p));
            assert_eq!(spacing(x, p), want, "{x} {p:?}");
        }
    }

    /// The disk at 1e6 m above its floor never moves in f32; f64 steps it; a disk near the origin, a disk far away
    /// along the floor (gravity does not act along x) and a tiny step near the origin are all steppable.
    #[test]
    fn far_positions_are_refused_in_f32_only() {
        let far = scene([0.0, 1e6], [0.0, 0.0], 1e-3, 1.0);
        let refused = stepping(&far, Precision::F32, 4);
        println!("{refused:?}");
        let Some(EngineLimit::PositionSpacing { stuck, lag, spacing, .. }) = refused else { panic!("{refused:?}") };
        assert_eq!(spacing, 0.0625);
        assert!((stuck - 0.0625 / (2.0 * 9.81 * 1e-3)).abs() < 1e-12 && lag > 0.5);
        assert_eq!(stepping(&far, Precision::F64, 4), None);
        for ok in [
            scene([0.0, 1.0], [0.0, 0.0], 1e-3, 1.0),
            scene([1e6, 1.0], [0.0, 0.0], 1e-3, 1.0),
            scene([0.0, 1.0], [0.0, 0.0], 1e-5, 1.0),
            scene([0.0, 5000.0], [0.0, 0.0], 1e-3, 1.0),
        ] {
            let p = ok.initial.position;
            println!("({}, {}) dt {}: {:?}", p.x, p.y, ok.engine.dt, stepping(&ok, Precision::F32, 4));
            assert_eq!(stepping(&ok, Precision::F32, 4), None);
        }
    }

    /// Far along the floor (x = 1e6 m, no gravity along x) a disk at rest is stepped; one rolling at 3 m/s moves
    /// 3 mm a step against f32's 0.0625 m there (lost) and one at 100 m/s 0.1 m (rounded to 0.125 m): both are
    /// refused in f32, not in f64; at 125 m/s (two spacings a step, exact) or at x = 10 m f32 steps them.
    #[test]
    fn motion_lost_along_an_axis_without_gravity_is_refused_in_f32_only() {
        let rolling = scene([1e6, 0.5], [3.0, 0.0], 1e-3, 1.0);
        let refused = stepping(&rolling, Precision::F32, 4);
        println!("{refused:?}");
        let Some(EngineLimit::MotionLost { axis, step, stepped, lag, spacing, .. }) = refused else {
            panic!("{refused:?}")
        };
        assert_eq!((axis.as_str(), spacing, stepped), ("x", 0.0625, 0.0));
        assert!((step - 3e-3).abs() < 1e-15 && (lag - 3.0).abs() < 1e-9);
        assert_eq!(stepping(&rolling, Precision::F64, 4), None);
        let fast = stepping(&scene([1e6, 0.5], [100.0, 0.0], 1e-3, 1.0), Precision::F32, 4);
        println!("{fast:?}");
        let Some(EngineLimit::MotionLost { stepped, lag, .. }) = fast else { panic!("{fast:?}") };
        assert!(stepped == 0.125 && (lag - 25.0).abs() < 1e-6, "{stepped} {lag}");
        for ok in [
            scene([1e6, 0.5], [0.0, 0.0], 1e-3, 1.0),
            scene([1e6, 0.5], [125.0, 0.0], 1e-3, 1.0),
            scene([10.0, 0.5], [3.0, 0.0], 1e-3, 1.0),
        ] {
            println!("v {:?}: {:?}", ok.initial.velocity, stepping(&ok, Precision::F32, 4));
            assert_eq!(stepping(&ok, Precision::F32, 4), None);
        }
    }

    /// At 99 km/s along gravity f32 loses gravity (0.0078 m/s apart against 9.81 * 0.25 ms); sideways it does not.
    #[test]
    fn fast_bodies_along_gravity_are_refused_in_f32_only() {
        let up = scene([0.0, 1.0], [0.0, 99_000.0], 1e-3, 1.0);
        let refused = stepping(&up, Precision::F32, 4);
        println!("{refused:?}");
        let Some(EngineLimit::VelocitySpacing { spacing, change, .. }) = refused else { panic!("{refused:?}") };
        assert!(change < spacing && (change - 9.81 * 2.5e-4).abs() < 1e-15);
        assert_eq!(stepping(&up, Precision::F64, 4), None);
        let sideways = scene([0.0, 1.0], [99_000.0, 0.0], 1e-3, 1.0);
        assert_eq!(stepping(&sideways, Precision::F32, 4), None);
        let slower = scene([0.0, 1.0], [0.0, 1000.0], 1e-3, 1.0);
        assert_eq!(stepping(&slower, Precision::F32, 4), None);
    }
}
