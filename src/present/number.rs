//! The one number formatter: every number a person reads (terminal, pages, figures, JUnit, Markdown) is
//! written by [`sig`].

/// `x` to `digits` significant digits (at least 1): scientific with `digits - 1` decimals outside
/// `[1e-3, 1e5)`, else positional with trailing zeros dropped; what would print as zero (below `1e-12` in
/// magnitude) is `0`, never `-0`; `NaN`, `inf` and `-inf` as such.
///
/// `sig(0.33333, 3)` is `0.333`, `sig(93.3, 3)` is `93.3`, `sig(2e-5, 3)` is `2.00e-5`, `sig(-1e-15, 3)` is `0`.
pub fn sig(x: f64, digits: usize) -> String {
    let digits = digits.max(1);
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    let a = x.abs();
    if a < 1e-12 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&a) {
        return format!("{x:.*e}", digits - 1);
    }
    let decimals = (digits as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    // A value that rounds to zero at this many decimals (-0.0004 at 3 digits cannot: it is scientific).
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// `x` with `decimals` decimals, as in a fixed-width table column: `format!("{x:.decimals$}")`, but a value that
/// rounds to zero prints without a sign (`-0.00004` at 4 decimals is `0.0000`, never `-0.0000`).
pub fn fixed(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
        _ => s,
    }
}

/// A number for people: [`sig`] with 3 digits.
pub fn num(x: f64) -> String {
    sig(x, 3)
}

/// A ratio as a percentage for people ("33.3 %", "1.4 %", "9330 %").
pub fn pct(x: f64) -> String {
    format!("{} %", num(100.0 * x))
}

/// A time in seconds for people ("0.452 s", "0 s": never "-0 s").
pub fn seconds(t: f64) -> String {
    format!("{} s", num(t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_decimals_never_print_a_negative_zero() {
        for (x, d, want) in [(-0.0, 4, "0.0000"), (-4e-5, 4, "0.0000"), (-5e-4, 3, "-0.001"), (1.23456, 2, "1.23")] {
            println!("fixed({x}, {d}) = {}", fixed(x, d));
            assert_eq!(fixed(x, d), want);
        }
        assert_eq!(fixed(f64::NAN, 4), "NaN");
    }

    #[test]
    fn numbers_print_without_negative_zero_or_noise() {
        for (x, d, s) in [
            (0.0, 3, "0"),
            (-0.0, 3, "0"),
            (-1e-15, 3, "0"),
            (0.33333, 3, "0.333"),
            (93.3, 3, "93.3"),
            (1.5, 3, "1.5"),
            (2e-5, 3, "2.00e-5"),
            (123456.0, 3, "1.23e5"),
            (2.91, 4, "2.91"),
            (0.0123456, 4, "0.01235"),
            (f64::NAN, 3, "NaN"),
            (f64::NEG_INFINITY, 3, "-inf"),
        ] {
            println!("sig({x}, {d}) = {}", sig(x, d));
            assert_eq!(sig(x, d), s);
        }
        assert_eq!(pct(0.333), "33.3 %");
        assert_eq!(pct(93.3), "9330 %");
        assert_eq!(seconds(-0.0), "0 s");
    }
}
