//! The starting scene `xcheck new` writes: every section with its fields, the optional ones commented out at
//! their defaults, so that a new user sees what a scene can say and has one that validates and runs.

/// The directive that names the scene's JSON Schema for editors (taplo), relative to the scene's folder.
pub fn schema_directive(schema: &str) -> String {
    format!("#:schema {schema}")
}

/// A starting scene named `name` whose first line names the schema at `schema` (relative to the scene): a disk
/// dropped onto a floor, Newton's law with Coulomb friction.
pub fn starting_scene(name: &str, schema: &str) -> String {
    format!(
        r#"{directive}
# A scene for impact-xcheck: `xcheck validate {name}.toml` checks it, `xcheck run {name}.toml` runs it.
# Every field is described in docs/scene-format.md; the optional ones are shown commented out at their defaults.
# The name: letters, digits, - _ . ; also the name of the output folder.
name = "{name}"
description = "A disk dropped onto a floor with friction."
duration = 1.0                  # simulated seconds
# gravity = [0.0, -9.81]        # m/s^2

[body]
mass = 1.0                      # kg
inertia = 0.125                 # kg m^2 about the centre of mass (a solid disk: m r^2 / 2)
position = [0.0, 1.0]           # centre of mass, world frame (m)
# angle = 0.0                   # rad
velocity = [1.0, 0.0]           # m/s
# angular_velocity = 0.0        # rad/s
shape = {{ kind = "circle", radius = 0.5 }}
#   parabola: {{ kind = "parabola", p1 = 2.0, p2 = 2.0, half_width = 1.0 }}   the dome y = p2 - p1 x^2
#   box:      {{ kind = "box", half_extents = [0.5, 0.25] }}
#   polygon:  {{ kind = "polygon", points = [[x, y], ...] }}                  strictly convex
#   All in the body frame, whose origin is the centre of mass.

[[obstacles]]                   # at least one; each an infinite straight line
name = "floor"
kind = "line"
point = [0.0, 0.0]              # a point on the line (m)
direction = [1.0, 0.0]          # along the line; also the positive tangential direction
# motion = {{ axis = [0.0, 1.0], amplitude = 5e-4, frequency = 30.0, phase = 0.0, velocity = [0.0, 0.0] }}

[contact]
law = "newton"                  # newton | poisson | stronge
friction = "coulomb"            # none | adherence | sliding | coulomb
restitution = 0.5               # e in [0, 1]
mu = 0.3                        # Coulomb coefficient; required unless friction = "none"

# [analytic]
# flight = "closed-form"        # closed-form | rk4
# max_impacts = 10000
# sample_interval = 1e-3        # s, contact-force samples in persistent contact

# [engine]
# dt = 0.001                    # s, every engine's step
{engines}
# [log]
# rate_hz = 1000.0              # samples per simulated second in run.mcap
"#,
        directive = schema_directive(schema),
        engines = engine_tables(),
    )
}

/// Each engine's own table, commented out at its defaults, each field with its unit (from the engines' field
/// tables; the reasons for the defaults are in the schema and docs/scene-format.md).
fn engine_tables() -> String {
    use crate::engine_settings::{Kind, OwnSettings};
    let defaults = OwnSettings::default();
    let mut out = String::new();
    for id in crate::model::EngineId::ALL {
        let own = defaults.of(id);
        out += &format!("\n# [engine.{id}]\n");
        for f in own.fields() {
            let Some(v) = own.get(f.key) else { continue };
            let line = format!("# {} = {}", f.key, v.toml());
            let hint = match f.kind {
                Kind::Precision => "f32 | f64",
                Kind::Flag => "true | false",
                Kind::Count | Kind::Real => f.unit,
            };
            out += &if hint.is_empty() { line + "\n" } else { format!("{line:<31} # {hint}\n") };
        }
    }
    out
}
