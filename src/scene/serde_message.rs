//! What a deserialization error of a scene file says, read from its message text, because nothing else carries it.
//!
//! What was checked (toml 1.2, serde_path_to_error 0.1): toml's `de::Error` has no kind, only `message()`,
//! `span()` and `set_input()`; its `impl serde::de::Error` defines `custom` alone, so serde's `missing_field`,
//! `invalid_type`, `invalid_value`, `invalid_length`, `unknown_field` and `unknown_variant` reach it as the texts
//! of their provided default methods (`missing field `x``, `invalid type: <found>, expected <expected>`, ...),
//! and toml's own overflow errors are `custom` texts too. serde_path_to_error adds the path and keeps that inner
//! error as it is. So the message is read here, in one place, in the few shapes serde and toml write; each shape
//! has a test that makes it with toml itself, so that an upgrade that changes one fails there, not in a user's
//! error message.

/// What a deserialization error's message says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Said<'a> {
    /// A required field is missing (serde reports it at the table that lacks it): its name.
    Missing(&'a str),
    /// A value of the wrong type, an unknown key or an unknown variant: what was found and what was expected.
    Mismatch {
        /// What the file has (`invalid type: string "x"`, `unknown field `y``).
        found: &'a str,
        /// What was expected (`f64`, `one of a, b`).
        expected: &'a str,
    },
    /// A number beyond its type (toml: `integer number overflowed`, `floating-point number overflowed`).
    Overflow,
    /// Any other message (a custom one), whole.
    Other(&'a str),
}

/// Reads `message` (a serde or toml deserialization error's text).
pub(super) fn said(message: &str) -> Said<'_> {
    if let Some(name) = message.strip_prefix("missing field `").and_then(|m| m.strip_suffix('`')) {
        return Said::Missing(name);
    }
    if let Some((found, expected)) = message.split_once(", expected ") {
        return Said::Mismatch { found, expected };
    }
    if message.ends_with("number overflowed") {
        return Said::Overflow;
    }
    Said::Other(message)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)] // read by serde only
    struct T {
        x: f64,
        n: Option<u8>,
        law: Option<crate::model::ImpactLaw>,
        #[serde(default, deserialize_with = "refused")]
        c: (),
    }

    fn refused<'de, D: serde::Deserializer<'de>>(_: D) -> Result<(), D::Error> {
        Err(serde::de::Error::custom("a message of our own"))
    }

    /// The message toml gives for `text` read as `T`.
    fn message(text: &str) -> String {
        toml::from_str::<T>(text).unwrap_err().message().to_string()
    }

    /// Each shape, made by toml and serde themselves.
    #[test]
    fn each_message_shape_is_read() {
        let cases = [
            ("n = 1", Said::Missing("x")),
            ("x = \"a\"", Said::Mismatch { found: "invalid type: string \"a\"", expected: "f64" }),
            ("x = 1.0\nn = 300", Said::Mismatch { found: "invalid value: integer `300`", expected: "u8" }),
            ("x = 1.0\ny = 2", Said::Mismatch { found: "unknown field `y`", expected: "one of `x`, `n`, `law`, `c`" }),
            ("x = 1.0\nn = 9999999999999999999999999999999999999999999", Said::Overflow),
            ("x = 1e999", Said::Overflow),
            ("x = 1.0\nlaw = \"hooke\"", Said::Mismatch { found: "unknown variant `hooke`", expected: "" }),
            ("x = 1.0\nc = 1", Said::Other("a message of our own")),
        ];
        for (text, expected) in cases {
            let m = message(text);
            let read = said(&m);
            println!("{text:?}: {m:?} -> {read:?}");
            match (read, expected) {
                // A variant's list is the enum's names (model::named), whatever their order.
                (Said::Mismatch { found, expected }, Said::Mismatch { found: f, expected: "" }) => {
                    assert_eq!(found, f);
                    assert!(expected.starts_with("one of ") && expected.contains("newton"), "{expected}");
                }
                (read, expected) => assert_eq!(read, expected, "{text:?}: {m:?}"),
            }
        }
    }
}
