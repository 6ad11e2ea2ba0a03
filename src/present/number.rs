//! The one number formatter: every number a person reads (terminal, pages, figures, JUnit, Markdown) is
//! written by [`sig`], or by one of the forms built on it here: [`num`], [`precise`], [`signed`], [`pct`],
//! [`seconds`], [`fixed`] for table columns, and the figures' own ([`tick`], [`percent_tick`],
//! [`percent_value`], [`short`]).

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

/// A number for people where a fourth digit tells (the observations: two impulses a few per mille apart):
/// [`sig`] with 4 digits.
pub fn precise(x: f64) -> String {
    sig(x, 4)
}

/// A change, signed: [`sig`] with `+` before a positive value ("+1.5", "-0.25", "0"), for differences and
/// drifts where the direction is the news.
pub fn signed(x: f64, digits: usize) -> String {
    let s = sig(x, digits);
    if x > 0.0 && s != "0" {
        format!("+{s}")
    } else {
        s
    }
}

/// A figure's axis tick on an axis spanning `span`: at most four significant digits, no trailing zeros ("2",
/// "0.05", "1.50e-4"); rounding noise next to zero (below `1e-9` of the span) is zero. Positional up to `1e6`,
/// one decade further than [`sig`]: an axis of run times or counts reads "250000" beside "200000".
pub fn tick(v: f64, span: f64) -> String {
    if v.abs() <= 1e-9 * span.abs() {
        return "0".into();
    }
    if v.abs() < 1e-3 || v.abs() >= 1e6 {
        return format!("{v:.2e}");
    }
    let digits = (3 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A ratio in percent as a tick on a logarithmic axis: "0.1 %", "1 %", "100 %", "1000 %".
pub fn percent_tick(v: f64) -> String {
    format!("{} %", tick(100.0 * v, 100.0 * v))
}

/// A figure marker's value in percent, two significant digits at least: "0.53 %", "5.3 %", "81 %", "9521 %".
pub fn percent_value(v: f64) -> String {
    let p = 100.0 * v;
    let decimals = if p >= 10.0 {
        0
    } else if p >= 1.0 {
        1
    } else {
        2
    };
    format!("{} %", fixed(p, decimals))
}

/// A short value for the label of a figure's cut bar or axis: three decimals, scientific with three digits
/// outside `[1e-2, 1e4)` ("0.250", "1234.500", "1.50e-3").
pub fn short(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-2 || v.abs() >= 1e4) {
        format!("{v:.2e}")
    } else {
        fixed(v, 3)
    }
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
    fn signed_and_precise_numbers() {
        for (x, d, want) in
            [(1.5, 3, "+1.5"), (-0.25, 3, "-0.25"), (0.0, 3, "0"), (1e-15, 3, "0"), (2e-5, 2, "+2.0e-5")]
        {
            println!("signed({x}, {d}) = {}", signed(x, d));
            assert_eq!(signed(x, d), want);
        }
        assert_eq!(precise(0.45152), "0.4515");
        assert_eq!(precise(2.0), "2");
    }

    #[test]
    fn figure_labels() {
        for (v, span, want) in [
            (2.0, 10.0, "2"),
            (0.05, 1.0, "0.05"),
            (1.5e-4, 1e-3, "1.50e-4"),
            (250000.0, 1e6, "250000"),
            (1e-12, 1.0, "0"),
        ] {
            println!("tick({v}, {span}) = {}", tick(v, span));
            assert_eq!(tick(v, span), want);
        }
        assert_eq!([percent_tick(0.001), percent_tick(10.0)], ["0.1 %", "1000 %"]);
        let values = [0.0053, 0.053, 0.81, 95.21].map(percent_value);
        println!("percent values {values:?}");
        assert_eq!(values, ["0.53 %", "5.3 %", "81 %", "9521 %"]);
        assert_eq!([short(0.25), short(1234.5), short(1.5e-3), short(-0.0)], ["0.250", "1234.500", "1.50e-3", "0.000"]);
    }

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
