//! What ran at a sweep point: an engine in one precision, or an analytic flight method.

use std::fmt;
use std::str::FromStr;

use crate::engine_settings::{OwnSettings, Role};
use crate::model::{EngineId, FlightMethod, Precision};

/// What ran at a sweep point; in CSV, `rapier2d-f64` (an engine with a precision setting, and that precision),
/// `box2d` (an engine of one precision), `closed-form` or `rk4`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// An engine, in the precision it computed in.
    Engine {
        /// The engine.
        engine: EngineId,
        /// Its precision at that point.
        precision: Precision,
    },
    /// The exact model with this flight method.
    Flight(FlightMethod),
}

/// Whether the engine's precision is one of its settings (then its methods are named with it).
fn has_precision_setting(engine: EngineId) -> bool {
    let defaults = OwnSettings::default();
    defaults.of(engine).fields().iter().any(|f| f.role == Some(Role::Precision))
}

impl Method {
    /// The engine, for an engine method.
    pub fn engine(self) -> Option<EngineId> {
        match self {
            Method::Engine { engine, .. } => Some(engine),
            Method::Flight(_) => None,
        }
    }

    /// Legend text: `rapier2d f64`, `box2d (f32)`, `analytic rk4`.
    pub fn label(self) -> String {
        match self {
            Method::Engine { engine, precision } if has_precision_setting(engine) => format!("{engine} {precision}"),
            Method::Engine { engine, precision } => format!("{engine} ({precision})"),
            Method::Flight(f) => format!("analytic {f}"),
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Method::Engine { engine, precision } if has_precision_setting(engine) => write!(f, "{engine}-{precision}"),
            Method::Engine { engine, .. } => write!(f, "{engine}"),
            Method::Flight(m) => write!(f, "{m}"),
        }
    }
}

impl FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        if let Ok(m) = s.parse::<FlightMethod>() {
            return Ok(Method::Flight(m));
        }
        if let Ok(engine) = s.parse::<EngineId>() {
            return Ok(Method::Engine { engine, precision: crate::engine::descriptor(engine).precision });
        }
        let parsed = s.rsplit_once('-').and_then(|(e, p)| Some((e.parse::<EngineId>().ok()?, p.parse().ok()?)));
        match parsed {
            Some((engine, precision)) => Ok(Method::Engine { engine, precision }),
            None => {
                let engines: Vec<&str> = EngineId::NAMES.to_vec();
                Err(format!(
                    "unknown method `{s}`: expected an engine ({}, with `-f32` or `-f64` where it has builds) or \
                     closed-form, rk4",
                    engines.join(", ")
                ))
            }
        }
    }
}

impl serde::Serialize for Method {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> serde::Deserialize<'de> for Method {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn methods_read_back_from_their_csv_names() {
        for name in ["rapier2d-f64", "rapier2d-f32", "box2d", "closed-form", "rk4"] {
            let m: Method = name.parse().unwrap();
            println!("{name} -> {m:?} ({})", m.label());
            assert_eq!(m.to_string(), name);
        }
        assert!("box3d".parse::<Method>().is_err());
        assert_eq!("box2d".parse::<Method>().unwrap().label(), "box2d (f32)");
    }

    #[test]
    fn the_grid_text_is_the_documented_canonical_form() {
        let text =
            "engines = [\"rapier2d\", \"box2d\"]\nrepeats = 1\n[engine]\ndt = [0.001]\npolygon_vertices = [16]\n\
                    [engine.rapier2d]\nsolver_iterations = [2]\nprecision = [\"f32\"]\n[engine.box2d]\n\
                    substeps = [4]\ncontact_hertz = [30]\n[analytic]\nrk4_step = [1e-3]\n";
        let grid: crate::sweep::Grid = toml::from_str(text).unwrap();
        let canonical = crate::sweep::grid_text(&grid);
        println!("{canonical}");
        assert_eq!(
            canonical,
            "xcheck-grid 1\nanalytic closed-form\nanalytic rk4 h=0.001\n\
             rapier2d dt=0.001 polygon_vertices=16 precision=\"f32\" ccd=false solver_iterations=2\n\
             box2d dt=0.001 polygon_vertices=16 contact_hertz=30.0 substeps=4\n"
        );
    }
}
