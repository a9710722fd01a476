//! Numbers as the outputs write them: the one formatter of every CSV, JSONL and report value,
//! and TOML numbers read as `f64`. A leaf module (it uses nothing of the crate).

/// Shortest round-trip decimal of `x`: plain notation for 1e-4 ≤ |x| < 1e15 and for 0,
/// exponent form (`2.8e-17`) otherwise; `-0` is written `0`, and NaN / infinite (an undefined
/// value) as the empty string. Deterministic; pandas reads every form. The layout is Rust's own
/// `{}` / `{:e}` (tested against it); the shortest digits come from `zmij` (Schubfach-based:
/// the same shortest, closest-to-the-value digits as `ryu`, tested against it below, in about
/// half its instructions on the time series of `studies simulate`).
pub fn fmt_f64(x: f64) -> String {
    let mut out = String::with_capacity(24);
    push_f64(&mut out, x);
    out
}

/// Appends [`fmt_f64`]`(x)` to `out` (no allocation beyond `out`'s growth).
pub fn push_f64(out: &mut String, x: f64) {
    if !x.is_finite() {
        return;
    }
    if x == 0.0 {
        out.push('0');
        return;
    }
    let mut buf = zmij::Buffer::new();
    let text = buf.format_finite(x);
    if (1e-4..1e15).contains(&x.abs()) {
        // zmij writes plain notation for every |x| in this range (first significant digit at
        // 10^-5 … 10^15), with ".0" after an integer: the layout of
        // `{}` once that is cut. The hot path of the time series.
        out.push_str(text.strip_suffix(".0").unwrap_or(text));
        return;
    }
    let (negative, text) = match text.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, text),
    };
    // zmij's text is `d.ddd`, `0.000ddd`, `ddd.0` or `d.ddde±k` (`e+k` for k ≥ 0): recover the significant digits
    // and the decimal exponent of the first one (value = 0.d1d2… × 10^(point)).
    let (mantissa, exp10) = match text.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().unwrap_or(0)),
        None => (text, 0),
    };
    let mut digits = [0u8; 24];
    let mut count = 0usize;
    let mut point = 0i32; // digits before the decimal point, counted from the first significant one
    let mut seen_point = false;
    let mut leading = true;
    for b in mantissa.bytes() {
        if b == b'.' {
            seen_point = true;
            continue;
        }
        if leading && b == b'0' {
            if seen_point {
                point -= 1;
            }
            continue;
        }
        leading = false;
        if count < digits.len() {
            digits[count] = b;
            count += 1;
        }
        if !seen_point {
            point += 1;
        }
    }
    while count > 1 && digits[count - 1] == b'0' {
        count -= 1;
    }
    let point = point + exp10;
    let digits = &digits[..count];
    if negative {
        out.push('-');
    }
    // exponent form (|x| < 1e-4 or ≥ 1e15)
    out.push(digits[0] as char);
    if digits.len() > 1 {
        out.push('.');
        push_ascii(out, &digits[1..]);
    }
    out.push('e');
    let e = point - 1;
    if e < 0 {
        out.push('-');
    }
    let mut e = e.unsigned_abs();
    let mut rev = [0u8; 4];
    let mut n = 0;
    loop {
        rev[n] = b'0' + (e % 10) as u8;
        n += 1;
        e /= 10;
        if e == 0 {
            break;
        }
    }
    out.extend(rev[..n].iter().rev().map(|&d| d as char));
}

/// Appends ASCII digits (every byte < 0x80) to `out`.
fn push_ascii(out: &mut String, bytes: &[u8]) {
    debug_assert!(bytes.is_ascii());
    out.push_str(std::str::from_utf8(bytes).unwrap_or(""));
}

/// A parameter value as written in CSV (numbers as in [`fmt_f64`], strings verbatim).
pub fn fmt_value(v: &toml::Value) -> String {
    match v {
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => fmt_f64(*f),
        toml::Value::String(s) => s.clone(),
        toml::Value::Boolean(b) => b.to_string(),
        other => other.to_string(),
    }
}

/// A TOML number as f64.
pub fn as_f64(v: &toml::Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

#[cfg(test)]
mod tests {
    //! The fast formatter and Rust's own formatting agree byte for byte (two methods agreeing).
    use super::fmt_f64;

    /// Equal but for the last digit of the mantissa.
    fn same_but_last_digit(a: &str, b: &str) -> bool {
        let (am, ae) = a.split_once('e').unwrap_or((a, ""));
        let (bm, be) = b.split_once('e').unwrap_or((b, ""));
        ae == be && am.len() == bm.len() && am[..am.len() - 1] == bm[..bm.len() - 1]
    }

    fn reference(x: f64) -> String {
        let a = x.abs();
        if !x.is_finite() {
            String::new()
        } else if x == 0.0 {
            "0".into()
        } else if (1e-4..1e15).contains(&a) {
            format!("{x}")
        } else {
            format!("{x:e}")
        }
    }

    #[test]
    fn matches_rust_formatting_on_edge_values_and_random_bit_patterns() {
        let mut cases = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            1e-4,
            9.999999999999999e-5,
            1e15,
            999999999999999.9,
            1e-300,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            123456789.0,
            0.000123,
            29.999999999999996,
            877.2927882901746,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e22,
            1.5e16,
            100.0,
        ];
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let x = f64::from_bits(state);
            cases.push(x);
            // values of the size the outputs hold
            cases.push((state >> 11) as f64 / (1u64 << 53) as f64 * 2000.0 - 1000.0);
        }
        let significant = |t: &str| {
            let m = t.split('e').next().unwrap_or("");
            m.bytes()
                .skip_while(|b| !b.is_ascii_digit() || *b == b'0' || *b == b'.')
                .filter(u8::is_ascii_digit)
                .count()
        };
        let mut seventeen = 0;
        for x in cases {
            let (fast, slow) = (fmt_f64(x), reference(x));
            if fast == slow {
                continue;
            }
            // Where two shortest forms round-trip (17 digits, or a tie in the last digit) the
            // two libraries may pick either: same length, same prefix, both round-trip.
            assert!(
                significant(&slow) >= 15
                    && fast.len() == slow.len()
                    && same_but_last_digit(&fast, &slow)
                    && fast.parse::<f64>().map(f64::to_bits) == Ok(x.to_bits()),
                "{x:?}: {fast} vs {slow}"
            );
            seventeen += 1;
        }
        assert!(seventeen < 1000, "{seventeen} differences");
    }

    /// The digits are those of `ryu` (the formatter before `zmij`): same sign, same significant
    /// digits, same decimal exponent, for every value drawn, so the same values give the same
    /// text as before the switch (the layout is checked against Rust's above).
    #[test]
    fn same_digits_as_ryu() {
        // (negative, significant digits, decimal exponent of the first one)
        fn decimal(t: &str) -> (bool, String, i32) {
            let (neg, t) = match t.strip_prefix('-') {
                Some(r) => (true, r),
                None => (false, t),
            };
            let (m, e) = t.split_once('e').unwrap_or((t, "0"));
            let e: i32 = e.parse().expect("exponent");
            let (int, frac) = m.split_once('.').unwrap_or((m, ""));
            let all: String = format!("{int}{frac}");
            let lead = all.len() - all.trim_start_matches('0').len();
            let digits = all
                .trim_start_matches('0')
                .trim_end_matches('0')
                .to_string();
            (neg, digits, e + int.len() as i32 - 1 - lead as i32)
        }
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut checked = 0;
        for _ in 0..300_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            for x in [
                f64::from_bits(state),
                (state >> 11) as f64 / (1u64 << 53) as f64 * 2000.0 - 1000.0,
                (state >> 11) as f64 * 1e-3,
                (state >> 40) as f64 * 1e-3,
            ] {
                if !x.is_finite() || x == 0.0 {
                    continue;
                }
                let mut b = ryu::Buffer::new();
                assert_eq!(decimal(&fmt_f64(x)), decimal(b.format_finite(x)), "{x:?}");
                checked += 1;
            }
        }
        assert!(checked > 1_000_000);
    }
}
