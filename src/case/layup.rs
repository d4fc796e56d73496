//! Layup strings: `[0_8]`, `[0_3/90_3/0_3]`, `[0/45/-45/90]s`, `[0_2/90]2s`.
//!
//! Grammar: `[` angle(`_`count)? (`/` angle(`_`count)?)* `]` (repeat)? (`s`)?
//! — angles in degrees, `_n` repeats a ply n times, a trailing integer repeats the whole
//! sequence, a trailing `s` mirrors it (symmetric laminate). Plies are listed bottom to top.

use crate::{Error, Result};

/// A ply group: adjacent plies of the same angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlyGroup {
    /// Fibre angle θ (degrees).
    pub angle_deg: f64,
    /// Number of plies.
    pub plies: usize,
}

/// Most plies a layup may have: real laminates have tens to a few hundred; the count is
/// checked before the plies are expanded, so `[0_1000000000]` is refused at once.
pub const MAX_PLIES: usize = 10_000;

/// Largest magnitude of a fibre angle (degrees): angles are meant within one turn.
pub const MAX_ANGLE_DEG: f64 = 360.0;

/// Parse a layup into its plies (bottom to top), one angle per ply.
pub fn parse_layup(field: &str, text: &str) -> Result<Vec<f64>> {
    let bad = |why: &str| Error::invalid(field, format!("\"{text}\""), why.to_string());
    let t = text.trim();
    let open = t
        .strip_prefix('[')
        .ok_or_else(|| bad("a layup such as \"[0_3/90_3/0_3]\" starting with '['"))?;
    let close = open.find(']').ok_or_else(|| bad("a closing ']'"))?;
    let (body, suffix) = (&open[..close], open[close + 1..].trim());
    if body.trim().is_empty() {
        return Err(bad("at least one ply (the layup is empty)"));
    }
    let mut items = Vec::new();
    for item in body.split('/') {
        let item = item.trim();
        let (angle, count) = match item.split_once('_') {
            Some((a, n)) => (
                a,
                n.trim()
                    .parse::<usize>()
                    .map_err(|_| bad(&format!("a positive ply count after '_' in \"{item}\"")))?,
            ),
            None => (item, 1),
        };
        let angle: f64 = angle
            .trim()
            .parse()
            .map_err(|_| bad(&format!("a ply angle in degrees, not \"{angle}\"")))?;
        if !angle.is_finite() || count == 0 {
            return Err(bad(&format!(
                "a finite angle and a positive count in \"{item}\""
            )));
        }
        if angle.abs() > MAX_ANGLE_DEG {
            return Err(bad(&format!(
                "ply angles between -{MAX_ANGLE_DEG} and {MAX_ANGLE_DEG} degrees, not {angle} in \"{item}\""
            )));
        }
        items.push((angle, count));
    }
    let (repeat, symmetric) = match suffix.strip_suffix('s') {
        Some(r) => (r, true),
        None => (suffix, false),
    };
    let repeat = if !repeat.is_empty() {
        let n: usize = repeat
            .parse()
            .map_err(|_| bad("only a repeat count and/or 's' after ']'"))?;
        if n == 0 {
            return Err(bad("a positive repeat count"));
        }
        n
    } else {
        1
    };
    let total = items
        .iter()
        .try_fold(0usize, |sum, &(_, count)| sum.checked_add(count))
        .and_then(|t| t.checked_mul(repeat))
        .and_then(|t| t.checked_mul(if symmetric { 2 } else { 1 }));
    match total {
        Some(t) if t <= MAX_PLIES => {}
        _ => {
            let shown = total.map_or("more than 2^64".to_string(), |t| t.to_string());
            return Err(bad(&format!(
                "at most {MAX_PLIES} plies (this layup has {shown})"
            )));
        }
    }
    let mut plies = Vec::new();
    for &(angle, count) in &items {
        plies.extend(std::iter::repeat_n(angle, count));
    }
    if repeat > 1 {
        plies = plies.repeat(repeat);
    }
    if symmetric {
        let mirror: Vec<f64> = plies.iter().rev().copied().collect();
        plies.extend(mirror);
    }
    Ok(plies)
}

/// Group adjacent plies of equal angle.
pub fn group_plies(plies: &[f64]) -> Vec<PlyGroup> {
    let mut groups: Vec<PlyGroup> = Vec::new();
    for &a in plies {
        match groups.last_mut() {
            Some(g) if g.angle_deg == a => g.plies += 1,
            _ => groups.push(PlyGroup {
                angle_deg: a,
                plies: 1,
            }),
        }
    }
    groups
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layups_parse_and_group() {
        assert_eq!(parse_layup("l", "[0_8]").unwrap(), vec![0.0; 8]);
        let p = parse_layup("l", "[0_3/90_3/0_3]").unwrap();
        assert_eq!(p.len(), 9);
        assert_eq!(
            group_plies(&p),
            vec![
                PlyGroup {
                    angle_deg: 0.0,
                    plies: 3
                },
                PlyGroup {
                    angle_deg: 90.0,
                    plies: 3
                },
                PlyGroup {
                    angle_deg: 0.0,
                    plies: 3
                }
            ]
        );
        assert_eq!(
            parse_layup("l", "[0/45/-45/90]s").unwrap(),
            vec![0.0, 45.0, -45.0, 90.0, 90.0, -45.0, 45.0, 0.0]
        );
        assert_eq!(
            parse_layup("l", "[0/90]2").unwrap(),
            vec![0.0, 90.0, 0.0, 90.0]
        );
        assert_eq!(parse_layup("l", "[0_2/90]2s").unwrap().len(), 12);
    }

    #[test]
    fn bad_layups_name_the_field_and_value() {
        for bad in ["[]", "0_8", "[0_8", "[0_x]", "[a/90]", "[0_0]", "[0]x"] {
            let e = parse_layup("laminate.layup", bad).unwrap_err().to_string();
            assert!(e.contains("laminate.layup") && e.contains(bad), "{e}");
        }
    }
}
