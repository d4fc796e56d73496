//! TOML errors in the user's terms: serde's type names (`usize`, `f64`, `i128`) become what
//! the user writes ("a whole number ≥ 0", "a number"), and an error that serde reports at a
//! table header (inside a table tagged by `kind`, serde loses the key's position) names the
//! key whose value it quotes.

/// The message of a TOML parse error of `text`, rewritten for the user: `line N, column M`,
/// the key when it can be found, the offending line and the translated reason.
pub fn user_message(e: &toml::de::Error, text: &str) -> String {
    let reason = translate(e.message());
    let Some(span) = e.span() else {
        return reason;
    };
    let start = span.start.min(text.len());
    let line_no = text[..start].matches('\n').count() + 1;
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let column = text[line_start..start].chars().count() + 1;
    let line = text[line_start..].lines().next().unwrap_or("").trim_end();
    let mut located = format!("line {line_no}, column {column}");
    let mut shown = line.to_string();
    // At a table header: find the key in that table whose value the message quotes.
    if line.trim_start().starts_with('[')
        && let Some(value) = quoted(e.message())
        && let Some((n, key_line)) = key_with_value(&text[line_start..], &value)
    {
        let key = key_line.split('=').next().unwrap_or("").trim();
        let table = line.trim().trim_matches(['[', ']']);
        located = format!("line {}, key {table}.{key}", line_no + n);
        shown = key_line.trim_end().to_string();
    }
    format!("{located}: {reason}\n    {shown}")
}

/// The first backquoted value of a serde message (`2.5` in "floating point `2.5`").
fn quoted(message: &str) -> Option<String> {
    let a = message.find('`')?;
    let b = message[a + 1..].find('`')?;
    Some(message[a + 1..a + 1 + b].to_string())
}

/// The first `key = value` line of the table that starts at `table` whose value is `value`,
/// with its offset in lines from the header.
fn key_with_value<'a>(table: &'a str, value: &str) -> Option<(usize, &'a str)> {
    for (n, l) in table.lines().enumerate().skip(1) {
        let t = l.trim_start();
        if t.starts_with('[') {
            return None;
        }
        if let Some((_, v)) = t.split_once('=') {
            let v = v.split('#').next().unwrap_or("").trim().trim_matches('"');
            if v == value {
                return Some((n, l));
            }
        }
    }
    None
}

/// serde's words replaced by the user's.
fn translate(message: &str) -> String {
    let mut m = message.trim().to_string();
    // "integer `99999999999999999999` as i128, expected any value": too large a number.
    if let Some(i) = m.find(" as i128") {
        let head = &m[..i];
        return format!(
            "{} is too large for this key",
            head.trim_start_matches("invalid type: ")
        );
    }
    for (rust, user) in [
        ("expected usize", "expected a whole number ≥ 0"),
        ("expected u64", "expected a whole number ≥ 0"),
        ("expected u32", "expected a whole number ≥ 0"),
        ("expected u8", "expected a whole number ≥ 0"),
        ("expected i64", "expected a whole number"),
        ("expected i32", "expected a whole number"),
        ("expected f64", "expected a number"),
        ("expected a boolean", "expected true or false"),
        ("expected a string", "expected a text in quotes"),
        ("expected a sequence", "expected a list [ ... ]"),
        ("expected an array of length", "expected a list of length"),
        ("expected a map", "expected a table"),
        ("invalid type: ", ""),
        ("invalid value: ", ""),
    ] {
        m = m.replace(rust, user);
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize, Debug)]
    #[allow(dead_code)]
    struct T {
        n: usize,
    }

    #[test]
    fn rust_type_names_become_the_users_words() {
        let text = "n = -1\n";
        let e = toml::from_str::<T>(text).unwrap_err();
        let m = user_message(&e, text);
        assert!(
            m.contains("line 1") && m.contains("a whole number ≥ 0"),
            "{m}"
        );
        assert!(!m.contains("usize"), "{m}");
        let text = "n = 99999999999999999999\n";
        let m = user_message(&toml::from_str::<T>(text).unwrap_err(), text);
        assert!(m.contains("too large") && !m.contains("i128"), "{m}");
    }
}
