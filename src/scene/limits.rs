//! What a scene may ask for: names that are safe as one path component, and physical scales and amounts of
//! work that f64 resolves and that finish in bounded time and memory.
//!
//! Every limit is checked at validation, with the usual file / field / expected / found error, so a run never
//! starts on a scene it cannot finish. The bounds are wide compared with the reference suite (README, "Limits").

use super::file::{SceneFile, ShapeFile};
pub use crate::engine_settings::limits::{CONTACT_FREQUENCY, DAMPING_RATIO, MAX_SOLVER_ITERATIONS};
use crate::engine_settings::{Field, OwnSettings, Role, Value};

/// Names the run writes in the output folder, and the other commands' default folders beside the scenes.
pub const RESERVED_NAMES: [&str; 8] =
    ["index.html", "summary.json", "run.mcap", "findings.svg", "findings.png", "findings.json", "sweep", "stress"];

/// Longest scene name (bytes): far below any file system's 255 per component, with room for suffixes.
pub const MAX_NAME_LEN: usize = 100;

/// Simulated time (s): a few hours of a turbine's damper at 1 ms is far more than any comparison needs.
pub const MAX_DURATION: f64 = 1e4;
/// Mass (kg): nine decades either side of the suite's 1-10 kg bodies; beyond them the laws' matrices and the
/// engine's f32 build lose the digits an impact needs (a mass of 1e18 kg made the Darboux-Keller path diverge).
pub const MASS: (f64, f64) = (1e-9, 1e9);
/// `I / (m L^2)` with `L` the bounding radius: from a near point mass to a flywheel beyond its shape. Outside it
/// the impact maps' matrices (`W^T M^-1 W`) lose every digit to the other term.
pub const INERTIA_RATIO: (f64, f64) = (1e-6, 1e6);
/// Lengths of the shape and of positions (m): the contact geometry is computed to 1e-12 m in f64.
pub const SIZE: (f64, f64) = (1e-4, 1e4);
/// Moment of inertia (kg m^2): [`INERTIA_RATIO`] at the extremes of [`MASS`] and [`SIZE`] (`I = ratio m L^2`),
/// the static part of the ratio's check.
pub const INERTIA: (f64, f64) = (1e-23, 1e23);
/// A dome's curvature `p1` (1/m): its height `p1 half_width^2` at least [`MIN_THICKNESS`] of its half width and at
/// most the largest size, over half widths in [`SIZE`] (`MIN_THICKNESS / SIZE.1` to `SIZE.1 / SIZE.0^2`).
pub const DOME_CURVATURE: (f64, f64) = (1e-10, 1e12);
/// Thinnest shape, as its smallest width over its largest extent: a polygon's narrowest width (over its edges,
/// the farthest vertex from each edge's line), a dome's height over its half width. Below 1e-6 an engine's f32
/// build (7 digits) holds the shape as a line, and a 1e-15-thin sliver has no contact normal at all; the stress
/// run's flat dome (1e-4) is well above it.
pub const MIN_THICKNESS: f64 = 1e-6;
/// Largest coordinate of a position or line point (m).
pub const MAX_COORDINATE: f64 = 1e6;
/// Largest speed (m/s).
pub const MAX_SPEED: f64 = 1e5;
/// Largest angular speed (rad/s).
pub const MAX_ANGULAR_SPEED: f64 = 1e6;
/// Largest initial angle magnitude (rad), about 159 turns: an initial angle needs no more, and a larger one
/// (1e300 made rapier quarantine the body) says nothing a smaller one does not.
pub const MAX_ANGLE: f64 = 1e3;
/// Largest gravity magnitude (m/s^2).
pub const MAX_GRAVITY: f64 = 1e6;
/// Largest Coulomb coefficient: real materials stay below ~2; beyond 100 the friction cone is a wall.
pub const MAX_MU: f64 = 100.0;
/// Obstacles of a scene: every line is tested at every step and event of both sides.
pub const MAX_OBSTACLES: usize = 100;
/// Vertices of a polygon body.
pub const MAX_POLYGON_POINTS: usize = 1024;
/// Engine: largest number of steps of a run (`duration / dt`). Both engines test every line at every step: a disk
/// among 100 lines near it took 166 s of CPU over 10^6 steps (the limit before) here, 35 s over 3 x 10^5. 3.5 x
/// 10^5 still runs the stress run's 302 s accumulating disk at 1 ms and its 2.8 s disk at `dt = 1e-5`
/// (docs/scene-format.md, "Bounds per scene, measured").
pub const MAX_ENGINE_STEPS: f64 = 3.5e5;
/// Engine: largest contact work of a run, `duration / dt * obstacles * vertices^(3/4)` (vertices of the body as the
/// engines hold it: 1 for a disk, 4 for a box, a polygon's points, a dome's `polygon_vertices`). Both engines test
/// every line against the body at every step, at a cost that grows with the body's vertices: a disk among 99 far
/// lines took 23 s over 3.5 x 10^5 steps here (6.6 x 10^-7 s a unit of this measure), a 64-gon rocking on the floor
/// among 99 far lines about 58 s over 3.9 x 10^4 steps (6.6 x 10^-7 s a unit again with the power 3/4; a 1024-gon
/// falling among them 14.2 s over 10^4 steps, less). 6 x 10^7 keeps the engines near 40 s at worst
/// (docs/scene-format.md, "Bounds per scene, measured"); the step limit binds first for a disk.
pub const MAX_CONTACT_WORK: f64 = 6e7;
/// Exact side: largest `duration * obstacles * vertices` (s; vertices as for [`MAX_CONTACT_WORK`], but 3 for a
/// dome: its arc and end points). The exact side searches every vertex against every line at each event and
/// contact step, for the scene and each variant of the laws table, over the whole duration whatever `dt` is: the
/// rocking 64-gon among 100 lines took it 22 s over 39 s (2.5 x 10^5) and 107 s over 74.9 s (4191 impacts), so
/// 1.5 x 10^5 keeps it within 20 s; a disk among 100 lines may run 1500 s, the reference suite's largest scene
/// needs 256.
pub const MAX_EXACT_WORK: f64 = 1.5e5;
/// Fewest engine steps a run may have: with fewer, the engine's end (a whole number of steps) can miss the
/// scene's by more than 5 % of it, and one step is most of the run.
pub const MIN_ENGINE_STEPS: f64 = 10.0;
/// Solver iterations of a whole run (`duration / dt * solver_iterations`): with the step limit, what bounds the
/// engine side's time (about 1.8 us per iteration of a 1024-gon's contact step and engine here, so 10^8, the limit
/// before, would take 360 s; the built-in sweep grid's finest point on a 12 s scene needs 4 x 10^5).
pub const MAX_SOLVER_WORK: f64 = 1e7;
/// Largest number of points on the parabolic arc (`engine.polygon_vertices`).
pub const MAX_ARC_POINTS: usize = 4096;
/// Longest impact window (`engine.max_impact_steps`, steps).
pub const MAX_IMPACT_STEPS: usize = 100_000;
/// Analytic side: largest number of impacts of a run (`analytic.max_impacts`), also how many of each engine's
/// impacts summary.json and the log list. Every output grows with it: summary.json by about 3 kB an impact (the
/// exact record, each engine's and their pairs), so at 10^5 (the limit before) a summary took 400 MB; at 2 x 10^4
/// it stays near 80 MB. The stress run's long bounce needs 2 x 10^4.
pub const MAX_IMPACTS: usize = 20_000;
/// Largest number of RK4 steps of a run (`duration / rk4_step`).
pub const MAX_RK4_STEPS: f64 = 1e7;
/// Largest number of contact-force samples of a run (`duration / sample_interval`): each costs about 1 kB
/// across the run's records, summary, figures and log (10^7 took 11 GB), so 10^6 stays near 1 GB.
pub const MAX_SAMPLES: f64 = 1e6;
/// The exact side's work budget per run (the scene's own, the reference, each variant of the laws table):
/// right-hand sides the persistent-contact integrator may evaluate (each one a solve of the contact mode,
/// 2-40 us here depending on the contacts closed). The reference suite's largest run needs under 10^5; a valid
/// scene that needs more (forces far beyond its scale, coincident contacts) ends as `budget-exhausted`.
pub const MAX_CONTACT_EVALUATIONS: usize = 2_000_000;
/// Events of one exact run: flight searches plus contact phases (each costs a search over every obstacle).
pub const MAX_EVENTS: usize = 1_000_000;
/// Tolerances of the persistent-contact integrator: below 1e-14 relative f64 cannot deliver; above 1e-2 the
/// contact forces and phases it integrates are wrong in the second digit.
pub const CONTACT_RTOL: (f64, f64) = (1e-14, 1e-2);
/// Below this size (m) the default `contact_atol` is 1e-12 (what a metre-sized body resolves); above it
/// [`CONTACT_RTOL`]`.0` of the body's size, the least f64 can deliver there: a fixed 1e-12 refused every body
/// larger than 100 m although sizes up to 10^4 m are allowed.
pub const CONTACT_ATOL_FIXED_UP_TO: f64 = 100.0;
/// Largest `zeno_speed` (m/s): at 1e-2 m/s a bounce under 1 g lasts 2 ms (`2 v / g`), two steps of the default
/// engine; a larger threshold calls an accumulation where the body still visibly flies (`zeno_speed = 1e3`
/// declared one at the first bounce of a drop).
pub const MAX_ZENO_SPEED: f64 = 1e-2;
/// Largest `engine.stick_speed` (m/s): gravity changes a velocity by 1e-2 m/s in one default step (`g dt`), so a
/// slower slip is within one step's noise; a faster one is sliding, and calling it stick hides the slip the
/// comparison is about.
pub const MAX_STICK_SPEED: f64 = 1e-2;
/// Largest phase of a platform's oscillation (rad), either way: one turn says every phase. A larger one says
/// nothing more, and at 1e300 `2 pi f t + phase` rounds to the phase itself, so the line's position froze while
/// its velocity did not (10,000 impacts where the equivalent phase gives 23). A phase in degrees (90) is refused
/// rather than read as radians.
pub const MAX_PHASE: f64 = std::f64::consts::TAU;
/// Platform motion: frequency (Hz) and amplitude (m).
pub const MAX_FREQUENCY: f64 = 1e5;
/// Logged samples of a run (`rate_hz * duration`); also the largest `rate_hz`, 10^7 samples in a simulated
/// second (a run's whole budget in one second).
pub const MAX_LOG_SAMPLES: f64 = 1e7;
/// Most points a sweep grid may have (each is a run of the scene).
pub const MAX_GRID_POINTS: usize = 100_000;
/// Engine steps of a whole sweep grid (every point's `duration / dt` times its `repeats + 1` runs, summed): about
/// 300 runs of the largest scene ([`MAX_ENGINE_STEPS`]); the built-in grid takes 1.5 x 10^6 per simulated second.
pub const MAX_SWEEP_STEPS: f64 = 1e8;
/// Solver iterations of a whole sweep grid (steps times sub-steps, summed as [`MAX_SWEEP_STEPS`]): 100 runs of the
/// costliest scene ([`MAX_SOLVER_WORK`]), ten sub-steps a step over [`MAX_SWEEP_STEPS`].
pub const MAX_SWEEP_SOLVER_WORK: f64 = 1e9;
/// RK4 steps of a whole sweep grid's analytic points (summed as [`MAX_SWEEP_STEPS`]): 100 runs of the largest.
pub const MAX_SWEEP_RK4_STEPS: f64 = 1e9;
/// Most worker threads `sweep --threads` starts: far more than any machine's cores, far fewer than a thread bomb.
pub const MAX_THREADS: usize = 1024;
/// Most random scenes of one `stress` run.
pub const MAX_STRESS_CASES: usize = 1_000_000;
/// Longest `stress --time-budget` (s): a week.
pub const MAX_TIME_BUDGET: f64 = 7.0 * 86400.0;

/// A range a field's value must lie in whatever the rest of the scene says. Written into the scene's JSON
/// Schema (`minimum` / `maximum`, and the expectation in the field's description) and checked at validation, with
/// the same words in both: this table is where those ranges are defined.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldRange {
    /// The field, as errors name it, without array indices (`obstacles.motion.frequency`).
    pub field: &'static str,
    /// Lowest value (`-inf`: none).
    pub min: f64,
    /// Whether `min` itself is outside (`> min` rather than `>= min`).
    pub min_open: bool,
    /// Highest value (`inf`: none).
    pub max: f64,
    /// The unit, as written after the range (empty for a number without one).
    pub unit: &'static str,
    /// What a reader who got it wrong most likely meant (appended to the expectation), or empty.
    pub note: &'static str,
}

impl FieldRange {
    /// What the field must be, in words: `a value in [1e-9, 1e9] kg`, `a value > 0 s`.
    pub fn expected(&self) -> String {
        let unit = if self.unit.is_empty() { String::new() } else { format!(" {}", self.unit) };
        let open = if self.min_open { "(" } else { "[" };
        let range = match (self.min.is_finite(), self.max.is_finite()) {
            (true, true) => format!("a value in {open}{}, {}]{unit}", show(self.min), show(self.max)),
            (true, false) => format!("a value {} {}{unit}", if self.min_open { ">" } else { ">=" }, show(self.min)),
            (false, true) => format!("a value <= {}{unit}", show(self.max)),
            (false, false) => format!("a finite number{unit}"),
        };
        if self.note.is_empty() {
            range
        } else {
            format!("{range} ({})", self.note)
        }
    }

    /// Whether `v` lies in the range (NaN never does).
    pub fn contains(&self, v: f64) -> bool {
        let above = if self.min_open { v > self.min } else { v >= self.min };
        above && v <= self.max && v.is_finite()
    }
}

const fn field(field: &'static str, min: f64, max: f64, unit: &'static str) -> FieldRange {
    FieldRange { field, min, min_open: false, max, unit, note: "" }
}

const fn positive(field: &'static str, max: f64, unit: &'static str) -> FieldRange {
    FieldRange { field, min: 0.0, min_open: true, max, unit, note: "" }
}

const INF: f64 = f64::INFINITY;

/// Every field but the engines' own whose range does not depend on the rest of the scene (ranges that do, such
/// as `duration / dt`, are checked in [`check`]; the engines' own are in their field tables, see
/// [`field_ranges`]).
pub const FIELD_RANGES: &[FieldRange] = &[
    positive("duration", MAX_DURATION, "s"),
    field("gravity", -MAX_GRAVITY, MAX_GRAVITY, "m/s^2"),
    field("body.mass", MASS.0, MASS.1, "kg"),
    FieldRange {
        note: "and within [1e-6, 1e6] m L^2 for the body's mass m and bounding radius L",
        ..field("body.inertia", INERTIA.0, INERTIA.1, "kg m^2")
    },
    field("body.position", -MAX_COORDINATE, MAX_COORDINATE, "m"),
    field("body.angle", -MAX_ANGLE, MAX_ANGLE, "rad"),
    field("body.velocity", -MAX_SPEED, MAX_SPEED, "m/s"),
    field("body.angular_velocity", -MAX_ANGULAR_SPEED, MAX_ANGULAR_SPEED, "rad/s"),
    FieldRange {
        note: "a dome y = p2 - p1 x^2; the paper's printed p1 = -2 means p1 = 2 here",
        ..field("body.shape.p1", DOME_CURVATURE.0, DOME_CURVATURE.1, "1/m")
    },
    FieldRange {
        note: "the apex above the centre of mass, the body frame's origin",
        ..positive("body.shape.p2", SIZE.1, "m")
    },
    field("body.shape.half_width", SIZE.0, SIZE.1, "m"),
    field("body.shape.radius", SIZE.0, SIZE.1, "m"),
    field("body.shape.half_extents", SIZE.0, SIZE.1, "m"),
    field("body.shape.points", -SIZE.1, SIZE.1, "m"),
    field("obstacles.point", -MAX_COORDINATE, MAX_COORDINATE, "m"),
    // Directions are normalised (scaled first, so that [1e300, 0] is not squared into infinity): any finite
    // numbers say one.
    FieldRange { note: "only its direction counts", ..field("obstacles.direction", -INF, INF, "") },
    field("obstacles.motion.velocity", -MAX_SPEED, MAX_SPEED, "m/s"),
    FieldRange { note: "only its direction counts", ..field("obstacles.motion.axis", -INF, INF, "") },
    field("obstacles.motion.amplitude", -MAX_COORDINATE, MAX_COORDINATE, "m"),
    field("obstacles.motion.frequency", 0.0, MAX_FREQUENCY, "Hz"),
    FieldRange {
        note: "one turn either way; a phase in degrees, 90, is 1.5707963267948966 rad",
        ..field("obstacles.motion.phase", -MAX_PHASE, MAX_PHASE, "rad")
    },
    field("contact.restitution", 0.0, 1.0, ""),
    field("contact.mu", 0.0, MAX_MU, ""),
    positive("analytic.rk4_step", MAX_DURATION, "s"),
    field("analytic.max_impacts", 1.0, MAX_IMPACTS as f64, "impacts"),
    positive("analytic.zeno_speed", MAX_ZENO_SPEED, "m/s"),
    field("analytic.contact_rtol", CONTACT_RTOL.0, CONTACT_RTOL.1, ""),
    FieldRange {
        note: "and within [1e-14, 1e-2] times the body's size",
        ..positive("analytic.contact_atol", CONTACT_RTOL.1 * SIZE.1, "")
    },
    positive("analytic.sample_interval", MAX_DURATION, "s"),
    positive("engine.dt", MAX_DURATION / MIN_ENGINE_STEPS, "s"),
    field("engine.polygon_vertices", 3.0, MAX_ARC_POINTS as f64, "points"),
    field("engine.max_impact_steps", 1.0, MAX_IMPACT_STEPS as f64, "steps"),
    positive("engine.stick_speed", MAX_STICK_SPEED, "m/s"),
    positive("log.rate_hz", MAX_LOG_SAMPLES, "Hz"),
];

/// The range of an engine's own setting, as its field table gives it, under its path or its former one.
fn engine_range(field: &'static Field, path: &'static str) -> Option<FieldRange> {
    let (min, max) = field.range?;
    Some(FieldRange { field: path, min, min_open: false, max, unit: field.unit, note: "" })
}

/// Every field whose range does not depend on the rest of the scene: [`FIELD_RANGES`], then each engine's own
/// settings (`engine.box2d.substeps`) and the former `[engine]` keys they replace (`engine.solver_iterations`).
pub fn field_ranges() -> impl Iterator<Item = FieldRange> {
    let own = OwnSettings::all_fields().filter_map(|(_, f)| engine_range(f, f.path));
    let former = OwnSettings::all_fields().filter_map(|(_, f)| {
        let was = f.was?;
        // The former key's path: one per key, though `ccd` went to several engines.
        FORMER_PATHS.iter().find(|p| p.strip_prefix("engine.") == Some(was)).and_then(|p| engine_range(f, p))
    });
    FIELD_RANGES.iter().copied().chain(own).chain(former)
}

/// The former `[engine]` keys that had a range, as paths (see `scene::former`).
const FORMER_PATHS: &[&str] =
    &["engine.solver_iterations", "engine.static_contact_natural_frequency", "engine.static_contact_damping_ratio"];

/// The range of `field` (array indices ignored: `obstacles[2].motion.frequency`), if it has a static one.
pub fn field_range(field: &str) -> Option<FieldRange> {
    let mut plain = String::with_capacity(field.len());
    let mut depth = 0;
    for c in field.chars() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            c if depth == 0 => plain.push(c),
            _ => {}
        }
    }
    field_ranges().find(|r| r.field == plain)
}

/// The values of a scene file's fields that have a [`FieldRange`], with their field names as errors give them.
fn ranged_values(raw: &SceneFile) -> Vec<(String, f64)> {
    let mut v: Vec<(String, f64)> = Vec::new();
    let mut put = |f: &str, x: f64| v.push((f.to_string(), x));
    let b = &raw.body;
    put("duration", raw.duration);
    raw.gravity.iter().for_each(|g| put("gravity", *g));
    put("body.mass", b.mass);
    put("body.inertia", b.inertia);
    b.position.iter().for_each(|x| put("body.position", *x));
    put("body.angle", b.angle);
    b.velocity.iter().for_each(|x| put("body.velocity", *x));
    put("body.angular_velocity", b.angular_velocity);
    match &b.shape {
        ShapeFile::Parabola { p1, p2, half_width } => {
            put("body.shape.p1", *p1);
            put("body.shape.p2", *p2);
            put("body.shape.half_width", *half_width);
        }
        ShapeFile::Circle { radius } => put("body.shape.radius", *radius),
        ShapeFile::Box { half_extents } => half_extents.iter().for_each(|h| put("body.shape.half_extents", *h)),
        ShapeFile::Polygon { points } => points.iter().flatten().for_each(|x| put("body.shape.points", *x)),
    }
    for (i, o) in raw.obstacles.iter().enumerate() {
        o.point.iter().for_each(|x| put(&format!("obstacles[{i}].point"), *x));
        o.direction.iter().for_each(|x| put(&format!("obstacles[{i}].direction"), *x));
        if let Some(m) = &o.motion {
            m.velocity.iter().for_each(|x| put(&format!("obstacles[{i}].motion.velocity"), *x));
            m.axis.iter().flat_map(|a| a.iter()).for_each(|x| put(&format!("obstacles[{i}].motion.axis"), *x));
            put(&format!("obstacles[{i}].motion.amplitude"), m.amplitude);
            put(&format!("obstacles[{i}].motion.frequency"), m.frequency);
            put(&format!("obstacles[{i}].motion.phase"), m.phase);
        }
    }
    put("contact.restitution", raw.contact.restitution);
    if let Some(mu) = raw.contact.mu {
        put("contact.mu", mu);
    }
    let a = &raw.analytic;
    if let Some(h) = a.rk4_step {
        put("analytic.rk4_step", h);
    }
    put("analytic.max_impacts", a.max_impacts as f64);
    put("analytic.zeno_speed", a.zeno_speed);
    put("analytic.contact_rtol", a.contact_rtol);
    if let Some(atol) = a.contact_atol {
        put("analytic.contact_atol", atol);
    }
    put("analytic.sample_interval", a.sample_interval);
    let e = &raw.engine;
    put("engine.dt", e.dt);
    put("engine.polygon_vertices", e.polygon_vertices as f64);
    put("engine.max_impact_steps", e.max_impact_steps as f64);
    put("engine.stick_speed", e.stick_speed);
    for (id, f) in OwnSettings::all_fields().filter(|(_, f)| f.range.is_some()) {
        if let Some(x) = e.own.of(id).get(f.key).and_then(Value::number) {
            put(f.path, x);
        }
    }
    for (key, value) in e.former_keys() {
        if let (Some(x), true) = (value.number(), FORMER_PATHS.contains(&format!("engine.{key}").as_str())) {
            put(&format!("engine.{key}"), x);
        }
    }
    if let Some(r) = raw.log.rate_hz {
        put("log.rate_hz", r);
    }
    v
}

/// Every field of `raw` outside its [`FieldRange`] (all of them, not only the first).
pub fn check_fields(raw: &SceneFile) -> Vec<Violation> {
    ranged_values(raw)
        .into_iter()
        .filter_map(|(f, x)| {
            let r = field_range(&f).expect("every ranged value has a range");
            (!r.contains(x)).then(|| (f, r.expected(), show(x)))
        })
        .collect()
}

/// A limit that a scene is outside: `(field, expected, found)`.
pub type Violation = (String, String, String);

/// Whether `name` is safe as the one path component of the scene's output folder.
pub fn check_name(name: &str) -> Result<(), Violation> {
    let bad = |why: &str| {
        Err((
            "name".to_string(),
            format!(
                "a name of letters, digits, '-', '_', '.', starting with a letter or digit, at most {MAX_NAME_LEN} \
                 bytes, not one of {RESERVED_NAMES:?}{why}"
            ),
            format!("{name:?}"),
        ))
    };
    let first_ok = name.chars().next().is_some_and(|c| c.is_ascii_alphanumeric());
    if !first_ok || !name.chars().all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c)) {
        return bad("");
    }
    if name.len() > MAX_NAME_LEN {
        return bad(&format!(" (it has {} bytes)", name.len()));
    }
    if RESERVED_NAMES.iter().any(|r| r.eq_ignore_ascii_case(name)) {
        return bad(" (the run writes a file or folder of that name in the output folder)");
    }
    Ok(())
}

/// A number as found in a file, readable at any magnitude: as written in the file (Rust's shortest round-trip
/// digits, not `present::number`, which is above this layer and rounds), scientific where long, so that the user
/// finds their own number.
fn show(v: f64) -> String {
    if v == 0.0 || (1e-3..1e6).contains(&v.abs()) {
        v.to_string()
    } else {
        format!("{v:e}")
    }
}

fn range(field: &str, v: f64, (lo, hi): (f64, f64), unit: &str) -> Result<(), Violation> {
    if v >= lo && v <= hi {
        Ok(())
    } else {
        // The limits are powers of ten (1e-4, 1e4): `{:e}` writes them as such.
        Err((field.to_string(), format!("a value in [{lo:e}, {hi:e}] {unit}"), show(v)))
    }
}

fn at_most(field: &str, v: f64, hi: f64, what: &str) -> Result<(), Violation> {
    if v <= hi {
        Ok(())
    } else {
        // To ten significant digits: a product of the scene's numbers (`duration * obstacles * vertices`) reads
        // 479360, not 479360.00000000006; a number as written keeps its digits.
        let shown = format!("{v:.9e}").parse::<f64>().unwrap_or(v);
        Err((field.to_string(), format!("{what} at most {hi:e}"), show(shown)))
    }
}

/// Checks the limits of an otherwise valid scene file that no one field's range holds: scales derived from the
/// shape (its bounding radius `reach`), ratios and magnitudes of several fields, and amounts of work. Each field's
/// own range is checked once, by [`check_fields`], before this.
pub fn check(raw: &SceneFile, reach: f64) -> Result<(), Violation> {
    let d = raw.duration;
    let b = &raw.body;
    range("body.shape", reach, SIZE, "m (the shape's bounding radius)")?;
    let ratio = b.inertia / (b.mass * reach * reach);
    range("body.inertia", ratio, INERTIA_RATIO, "times m L^2 (L: the shape's bounding radius)")
        .map_err(|(f, e, _)| (f, e, format!("{} (ratio {})", show(b.inertia), show(ratio))))?;
    at_most("body.velocity", b.velocity[0].hypot(b.velocity[1]), MAX_SPEED, "a speed (m/s)")?;
    at_most("gravity", raw.gravity[0].hypot(raw.gravity[1]), MAX_GRAVITY, "an acceleration (m/s^2)")?;
    at_most("obstacles", raw.obstacles.len() as f64, MAX_OBSTACLES as f64, "a number of obstacles")?;
    for (i, o) in raw.obstacles.iter().enumerate() {
        if let Some(m) = &o.motion {
            at_most(
                &format!("obstacles[{i}].motion.velocity"),
                m.velocity[0].hypot(m.velocity[1]),
                MAX_SPEED,
                "a speed (m/s)",
            )?;
            // The vibration's peak speed, 2 pi f A, on top of the drift.
            let peak = m.velocity[0].hypot(m.velocity[1]) + std::f64::consts::TAU * m.frequency * m.amplitude.abs();
            at_most(
                &format!("obstacles[{i}].motion"),
                peak,
                MAX_SPEED,
                "a peak line speed |velocity| + 2 pi f A (m/s)",
            )?;
        }
    }
    let a = &raw.analytic;
    if let Some(h) = a.rk4_step {
        at_most("analytic.rk4_step", d / h, MAX_RK4_STEPS, "duration / rk4_step (RK4 steps of the run)")?;
    }
    at_most("analytic.sample_interval", d / a.sample_interval, MAX_SAMPLES, "duration / sample_interval (samples)")?;
    let atol = a.contact_atol_for(reach);
    range("analytic.contact_atol", atol / reach, CONTACT_RTOL, "times the body size")
        .map_err(|(f, e, _)| (f, e, format!("{} (body size {})", show(atol), show(reach))))?;
    let e = &raw.engine;
    at_most("engine.dt", d / e.dt, MAX_ENGINE_STEPS, "duration / dt (engine steps of the run)")?;
    if d / e.dt < MIN_ENGINE_STEPS {
        return Err((
            "engine.dt".into(),
            format!("at most duration / {MIN_ENGINE_STEPS} (at least {MIN_ENGINE_STEPS} engine steps over the run)"),
            format!("{} (duration {})", show(e.dt), show(d)),
        ));
    }
    let vertices = match &raw.body.shape {
        ShapeFile::Circle { .. } => 1.0,
        ShapeFile::Box { .. } => 4.0,
        ShapeFile::Polygon { points } => points.len() as f64,
        ShapeFile::Parabola { .. } => e.polygon_vertices as f64,
    };
    at_most(
        "engine.dt",
        d / e.dt * raw.obstacles.len() as f64 * vertices.powf(0.75),
        MAX_CONTACT_WORK,
        "duration / dt * obstacles * body vertices^(3/4) (the engines' line tests of the run)",
    )?;
    // The exact dome is its arc and two end points, whatever the engines' polygon.
    let exact_vertices = if matches!(raw.body.shape, ShapeFile::Parabola { .. }) { 3.0 } else { vertices };
    at_most(
        "duration",
        d * raw.obstacles.len() as f64 * exact_vertices,
        MAX_EXACT_WORK,
        "duration * obstacles * body vertices (s; the exact side's vertex-line searches over the run)",
    )?;
    // Each engine's solver passes: its own setting of role `Substeps` (rapier2d's iterations, Box2D's sub-steps).
    for (id, f) in OwnSettings::all_fields().filter(|(_, f)| f.role == Some(Role::Substeps)) {
        let n = e.own.of(id).get(f.key).and_then(Value::number).unwrap_or(1.0);
        at_most(f.path, d / e.dt * n, MAX_SOLVER_WORK, &format!("duration / dt * {} ({} of the run)", f.key, f.unit))?;
    }
    at_most("engine.polygon_vertices", e.polygon_vertices as f64, MAX_ARC_POINTS as f64, "points on the arc")?;
    at_most("engine.max_impact_steps", e.max_impact_steps as f64, MAX_IMPACT_STEPS as f64, "steps")?;
    if let Some(r) = raw.log.rate_hz {
        at_most("log.rate_hz", r * d, MAX_LOG_SAMPLES, "rate_hz * duration (logged samples)")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_ranges_are_those_of_the_limits_they_come_from() {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
        let inertia = (INERTIA_RATIO.0 * MASS.0 * SIZE.0 * SIZE.0, INERTIA_RATIO.1 * MASS.1 * SIZE.1 * SIZE.1);
        let curvature = (MIN_THICKNESS / SIZE.1, SIZE.1 / (SIZE.0 * SIZE.0));
        println!("inertia {inertia:?} vs {INERTIA:?}; curvature {curvature:?} vs {DOME_CURVATURE:?}");
        assert!(close(inertia.0, INERTIA.0) && close(inertia.1, INERTIA.1));
        assert!(close(curvature.0, DOME_CURVATURE.0) && close(curvature.1, DOME_CURVATURE.1));
        // The largest body's own atol range holds the default's.
        assert!(close(CONTACT_RTOL.0 * CONTACT_ATOL_FIXED_UP_TO, 1e-12));
    }

    #[test]
    fn names_that_would_leave_or_clobber_the_output_folder_are_refused() {
        for bad in [
            "",
            ".",
            "..",
            ".hidden",
            "a/b",
            "a\\b",
            "index.html",
            "SUMMARY.JSON",
            "run.mcap",
            "findings.json",
            "sweep",
            "-x",
            "é",
        ] {
            println!("{bad:?}: {:?}", check_name(bad).err().map(|e| e.1));
            assert!(check_name(bad).is_err(), "{bad:?}");
        }
        assert!(check_name(&"a".repeat(MAX_NAME_LEN + 1)).is_err());
        for good in ["paper-newton-frictionless", "a", "disk.v2", "A_1"] {
            assert!(check_name(good).is_ok(), "{good}");
        }
    }
}
