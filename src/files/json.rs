//! JSON as every output file writes it (summary.json, figure data, stress results, `validate --format json`):
//! serde_json's, but for zero, which is written `0.0` whatever its sign. `-0.0` is a real f64 (a floor's
//! normal `[-0.0, 1.0]`, a phase that starts at `-0.0 * dt`), but in a file it only reads as a negative number
//! that is not.

use std::io;

use serde::Serialize;
use serde_json::ser::{CompactFormatter, Formatter, PrettyFormatter};

/// A formatter that writes `-0.0` as `0.0` and is otherwise `F`.
struct NoNegativeZero<F>(F);

impl<F: Formatter> Formatter for NoNegativeZero<F> {
    fn write_f64<W: ?Sized + io::Write>(&mut self, writer: &mut W, value: f64) -> io::Result<()> {
        // `-0.0 + 0.0` is `+0.0`; every other value is unchanged.
        self.0.write_f64(writer, value + 0.0)
    }

    fn write_f32<W: ?Sized + io::Write>(&mut self, writer: &mut W, value: f32) -> io::Result<()> {
        self.0.write_f32(writer, value + 0.0)
    }

    fn begin_array<W: ?Sized + io::Write>(&mut self, writer: &mut W) -> io::Result<()> {
        self.0.begin_array(writer)
    }

    fn end_array<W: ?Sized + io::Write>(&mut self, writer: &mut W) -> io::Result<()> {
        self.0.end_array(writer)
    }

    fn begin_array_value<W: ?Sized + io::Write>(&mut self, writer: &mut W, first: bool) -> io::Result<()> {
        self.0.begin_array_value(writer, first)
    }

    fn end_array_value<W: ?Sized + io::Write>(&mut self, writer: &mut W) -> io::Result<()> {
        self.0.end_array_value(writer)
    }

    fn begin_object<W: ?Sized + io::Write>(&mut self, writer: &mut W) -> io::Result<()> {
        self.0.begin_object(writer)
    }

    fn end_object<W: ?Sized + io::Write>(&mut self, writer: &mut W) -> io::Result<()> {
        self.0.end_object(writer)
    }

    fn begin_object_key<W: ?Sized + io::Write>(&mut self, writer: &mut W, first: bool) -> io::Result<()> {
        self.0.begin_object_key(writer, first)
    }

    fn end_object_key<W: ?Sized + io::Write>(&mut self, writer: &mut W) -> io::Result<()> {
        self.0.end_object_key(writer)
    }

    fn begin_object_value<W: ?Sized + io::Write>(&mut self, writer: &mut W) -> io::Result<()> {
        self.0.begin_object_value(writer)
    }

    fn end_object_value<W: ?Sized + io::Write>(&mut self, writer: &mut W) -> io::Result<()> {
        self.0.end_object_value(writer)
    }
}

fn write<T: Serialize + ?Sized, F: Formatter>(value: &T, formatter: F) -> String {
    let mut out = Vec::with_capacity(4096);
    let mut ser = serde_json::Serializer::with_formatter(&mut out, NoNegativeZero(formatter));
    value.serialize(&mut ser).expect("the project's output types serialize to JSON (string keys, no I/O)");
    String::from_utf8(out).expect("serde_json writes UTF-8")
}

/// `value` as compact JSON, zeros unsigned.
pub fn to_json<T: Serialize + ?Sized>(value: &T) -> String {
    write(value, CompactFormatter)
}

/// `value` as indented JSON (two spaces), zeros unsigned.
pub fn to_json_pretty<T: Serialize + ?Sized>(value: &T) -> String {
    write(value, PrettyFormatter::new())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_zero_is_written_as_zero_and_nothing_else_changes() {
        let v = serde_json::json!({"normal": [-0.0, 1.0], "t": -0.0, "x": -1.5e-300, "n": [1, -2], "s": "-0.0"});
        let compact = to_json(&v);
        println!("{compact}");
        assert_eq!(compact, r#"{"normal":[0.0,1.0],"t":0.0,"x":-1.5e-300,"n":[1,-2],"s":"-0.0"}"#);
        assert!(serde_json::to_string(&v).unwrap().contains("-0.0,1.0"), "serde_json alone keeps the sign");
        // Pretty output is serde_json's own layout.
        let plain = serde_json::to_string_pretty(&serde_json::json!({"a": [1.0, 2.0]})).unwrap();
        assert_eq!(to_json_pretty(&serde_json::json!({"a": [1.0, 2.0]})), plain);
        assert!(!to_json_pretty(&v).contains("-0.0,") && !to_json_pretty(&v).contains("-0.0\n"));
    }
}
