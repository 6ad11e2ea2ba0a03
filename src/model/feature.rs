//! The smooth pieces of a shape's boundary.

use std::fmt;
use std::str::FromStr;

/// One smooth piece of a shape's boundary, tracked separately by the event finder.
///
/// Written as `vertex 0`, `arc`, `rim` in files and reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Feature {
    /// A vertex: polygon and box corners, and the two end points of the parabolic arc.
    Vertex(usize),
    /// The smooth interior of the parabolic arc (valid while the arc faces the line).
    Arc,
    /// The disk's rim.
    Rim,
}

impl fmt::Display for Feature {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Feature::Vertex(i) => write!(f, "vertex {i}"),
            Feature::Arc => f.write_str("arc"),
            Feature::Rim => f.write_str("rim"),
        }
    }
}

impl FromStr for Feature {
    type Err = super::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "arc" => Ok(Feature::Arc),
            "rim" => Ok(Feature::Rim),
            _ => s
                .strip_prefix("vertex ")
                .and_then(|i| i.parse().ok())
                .map(Feature::Vertex)
                .ok_or_else(|| super::UnknownName { found: s.into(), expected: &["vertex N", "arc", "rim"] }),
        }
    }
}

impl serde::Serialize for Feature {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> serde::Deserialize<'de> for Feature {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        String::deserialize(d)?.parse().map_err(serde::de::Error::custom)
    }
}

/// The names of `features` joined by ` + ` (`"vertex 0 + vertex 1"`), `None` for none.
pub fn joined(features: &[Feature]) -> Option<String> {
    (!features.is_empty()).then(|| features.iter().map(Feature::to_string).collect::<Vec<_>>().join(" + "))
}

/// Serde for the features that touched in one impact: `null` for none, else their names joined by ` + `
/// (`"vertex 0 + vertex 1"` for a box landing flat).
pub mod touching {
    use serde::{Deserialize, Deserializer, Serializer};

    use super::Feature;

    /// Writes `null` or `"a + b"`.
    pub fn serialize<S: Serializer>(features: &[Feature], s: S) -> Result<S::Ok, S::Error> {
        match super::joined(features) {
            None => s.serialize_none(),
            Some(text) => s.serialize_some(&text),
        }
    }

    /// Reads what [`serialize`] writes.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Feature>, D::Error> {
        let text: Option<String> = Option::deserialize(d)?;
        text.map_or(Ok(Vec::new()), |t| t.split(" + ").map(|f| f.parse().map_err(serde::de::Error::custom)).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn feature_names_read_back() {
        for f in [Feature::Vertex(0), Feature::Vertex(12), Feature::Arc, Feature::Rim] {
            assert_eq!(f.to_string().parse::<Feature>(), Ok(f));
        }
        assert!("vertex x".parse::<Feature>().is_err() && "edge".parse::<Feature>().is_err());
    }
}
