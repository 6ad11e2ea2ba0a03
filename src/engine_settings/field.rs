//! One engine setting described as data: its key, unit, static range, the reason for its default, its role in
//! the shared step loop and the sweep, and how it reads in a summary line. [`engine_settings!`] declares an
//! engine's settings type and this table from one list, so that each setting is written once.

use crate::model::Precision;

/// A setting's value, whatever its type (the sweep's axes and the starting scene read values through it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A whole number (iterations, sub-steps).
    Count(usize),
    /// A real number in the field's unit.
    Real(f64),
    /// On or off.
    Flag(bool),
    /// A floating-point precision.
    Precision(Precision),
}

impl Value {
    /// The value as a number, if it is one (a count as `f64`).
    pub fn number(self) -> Option<f64> {
        match self {
            Value::Count(n) => Some(n as f64),
            Value::Real(x) => Some(x),
            Value::Flag(_) | Value::Precision(_) => None,
        }
    }

    /// The value as TOML writes it (`4`, `30.0`, `true`, `"f64"`): the starting scene and the sweep's file.
    pub fn toml(self) -> String {
        match self {
            Value::Count(n) => n.to_string(),
            Value::Real(x) => toml::Value::Float(x).to_string(),
            Value::Flag(b) => b.to_string(),
            Value::Precision(p) => format!("\"{p}\""),
        }
    }

    /// The value read from TOML as a field of kind `kind` would hold it (an integer is a real's value too).
    pub fn from_toml(kind: Kind, v: &toml::Value) -> Option<Value> {
        match (kind, v) {
            (Kind::Count, toml::Value::Integer(n)) => usize::try_from(*n).ok().map(Value::Count),
            (Kind::Real, toml::Value::Float(x)) => Some(Value::Real(*x)),
            (Kind::Real, toml::Value::Integer(n)) => Some(Value::Real(*n as f64)),
            (Kind::Flag, toml::Value::Boolean(b)) => Some(Value::Flag(*b)),
            (Kind::Precision, toml::Value::String(s)) => s.parse().ok().map(Value::Precision),
            _ => None,
        }
    }
}

/// What type a setting holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `usize`.
    Count,
    /// `f64`.
    Real,
    /// `bool`.
    Flag,
    /// [`Precision`].
    Precision,
}

impl Kind {
    /// What a value of this kind is, in words (errors name it).
    pub fn expected(self) -> &'static str {
        match self {
            Kind::Count => "a whole number",
            Kind::Real => "a number",
            Kind::Flag => "true or false",
            Kind::Precision => "\"f32\" or \"f64\"",
        }
    }
}

/// What a setting means to the code outside the engine: the concepts every engine has under its own name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// Solver passes per step (rapier2d's solver iterations, Box2D's sub-steps): bounds the run's solver work
    /// and is the sweep's sub-step column.
    Substeps,
    /// Stiffness of the soft contact (Hz): the sweep's contact-stiffness column.
    ContactStiffness,
    /// Continuous collision on the body: the sweep's ccd column.
    Ccd,
    /// Which floating-point build runs the scene.
    Precision,
}

/// How a setting reads in an engine's settings line ("8 iterations, contacts 60 Hz, ccd").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Brief {
    /// Left out of the line.
    Omitted,
    /// The value before a word: "8 iterations".
    Before(&'static str),
    /// The value after a word, then the unit: "contacts 60 Hz".
    After(&'static str),
    /// A word shown when the flag is on: "ccd".
    WhenOn(&'static str),
    /// The value first in the line (a precision: "f64, ...").
    Lead,
}

/// One setting of an engine, described.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Field {
    /// Its key in the engine's table (`substeps`).
    pub key: &'static str,
    /// Its dotted path in a scene file, as errors name it (`engine.box2d.substeps`).
    pub path: &'static str,
    /// Its type.
    pub kind: Kind,
    /// Its unit, as written after a value or a range (empty for a pure number).
    pub unit: &'static str,
    /// The range its value must lie in whatever the rest of the scene says (`None`: no number).
    pub range: Option<(f64, f64)>,
    /// Why the default is what it is.
    pub why: &'static str,
    /// What it means to the shared code, if anything.
    pub role: Option<Role>,
    /// How it reads in the settings line.
    pub brief: Brief,
    /// Its key directly under `[engine]` in the scene layout before per-engine tables (2026-12), if it had one.
    pub was: Option<&'static str>,
    /// The values the built-in sweep grid tries (empty: the sweep keeps the default).
    pub sweep: &'static [Value],
}

impl Field {
    /// A setting of no range, no role, no former key, not swept, shown by its value: the start of a builder.
    pub const fn new(unit: &'static str, why: &'static str) -> Field {
        Field {
            key: "",
            path: "",
            kind: Kind::Real,
            unit,
            range: None,
            why,
            role: None,
            brief: Brief::Omitted,
            was: None,
            sweep: &[],
        }
    }

    /// With the static range `[min, max]`.
    pub const fn range(self, min: f64, max: f64) -> Field {
        Field { range: Some((min, max)), ..self }
    }

    /// With the role `role`.
    pub const fn role(self, role: Role) -> Field {
        Field { role: Some(role), ..self }
    }

    /// Read as `brief` in the settings line.
    pub const fn brief(self, brief: Brief) -> Field {
        Field { brief, ..self }
    }

    /// Formerly written `engine.<key>`.
    pub const fn was(self, key: &'static str) -> Field {
        Field { was: Some(key), ..self }
    }

    /// Swept over `values` by the built-in grid.
    pub const fn sweep(self, values: &'static [Value]) -> Field {
        Field { sweep: values, ..self }
    }
}

/// A type a setting can hold.
pub trait SettingType: Sized {
    /// Its kind.
    const KIND: Kind;
    /// As a [`Value`].
    fn to_value(&self) -> Value;
    /// From a [`Value`] of its kind.
    fn from_value(v: Value) -> Option<Self>;
}

/// `impl SettingType` for a type held by one [`Value`] variant (and, for `f64`, a count read as a number).
macro_rules! setting_type {
    ($ty:ty, $kind:ident, $variant:ident $(, $also:ident => $convert:expr)?) => {
        impl SettingType for $ty {
            const KIND: Kind = Kind::$kind;
            fn to_value(&self) -> Value {
                Value::$variant(*self)
            }
            fn from_value(v: Value) -> Option<Self> {
                match v {
                    Value::$variant(x) => Some(x),
                    $( Value::$also(n) => Some($convert(n)), )?
                    _ => None,
                }
            }
        }
    };
}

setting_type!(usize, Count, Count);
setting_type!(f64, Real, Real, Count => |n: usize| n as f64);
setting_type!(bool, Flag, Flag);
setting_type!(Precision, Precision, Precision);

/// An engine's settings, read and written by key (the code outside the engine sees them this way; the
/// engine reads its own typed fields).
pub trait Settings {
    /// Every setting, in declaration order.
    fn fields(&self) -> &'static [Field];
    /// The value of `key`, if the engine has that setting.
    fn get(&self, key: &str) -> Option<Value>;
    /// Sets `key` to `value`; `false` if there is no such key or the value is of another kind.
    fn set(&mut self, key: &str, value: Value) -> bool;
    /// The settings as a JSON object, in declaration order (summary.json).
    fn to_json(&self) -> serde_json::Map<String, serde_json::Value>;

    /// The value of the setting with role `role`, if the engine has one.
    fn by_role(&self, role: Role) -> Option<Value> {
        self.fields().iter().find(|f| f.role == Some(role)).and_then(|f| self.get(f.key))
    }
}

/// Declares an engine's settings type and its [`Field`] table from one list: per field its doc comment, name,
/// type, default and description (a [`Field`] builder), so that the scene file, its JSON Schema, validation, the
/// starting scene, the docs' field table and the sweep read every setting from one place.
macro_rules! engine_settings {
    (
        $(#[$meta:meta])*
        pub struct $name:ident for $engine:literal {
            $(
                $(#[doc = $doc:literal])*
                $field:ident: $ty:ty = $default:expr, $spec:expr;
            )+
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Debug, PartialEq, ::serde::Serialize, ::serde::Deserialize, ::schemars::JsonSchema)]
        #[serde(default, deny_unknown_fields)]
        pub struct $name {
            $( $(#[doc = $doc])* pub $field: $ty, )+
        }

        impl Default for $name {
            fn default() -> Self {
                $name { $( $field: $default, )+ }
            }
        }

        impl $name {
            /// The engine these settings belong to, as its table is named (`[engine.<name>]`).
            pub const ENGINE: &'static str = $engine;
            /// Every setting, described, in declaration order.
            pub const FIELDS: &'static [$crate::engine_settings::Field] = &[$(
                $crate::engine_settings::Field {
                    key: stringify!($field),
                    path: concat!("engine.", $engine, ".", stringify!($field)),
                    kind: <$ty as $crate::engine_settings::SettingType>::KIND,
                    ..$spec
                },
            )+];
        }

        impl $crate::engine_settings::Settings for $name {
            fn fields(&self) -> &'static [$crate::engine_settings::Field] {
                Self::FIELDS
            }

            fn get(&self, key: &str) -> Option<$crate::engine_settings::Value> {
                use $crate::engine_settings::SettingType;
                match key {
                    $( stringify!($field) => Some(self.$field.to_value()), )+
                    _ => None,
                }
            }

            fn set(&mut self, key: &str, value: $crate::engine_settings::Value) -> bool {
                use $crate::engine_settings::SettingType;
                match key {
                    $( stringify!($field) => match <$ty>::from_value(value) {
                        Some(v) => {
                            self.$field = v;
                            true
                        }
                        None => false,
                    }, )+
                    _ => false,
                }
            }

            fn to_json(&self) -> ::serde_json::Map<String, ::serde_json::Value> {
                let mut map = ::serde_json::Map::new();
                $( map.insert(
                    stringify!($field).into(),
                    ::serde_json::to_value(&self.$field).unwrap_or(::serde_json::Value::Null),
                ); )+
                map
            }
        }
    };
}
