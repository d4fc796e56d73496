//! A built-in stroke font (Hershey-style: every glyph is a few polylines), so that pictures
//! carry text without a system font and without a font file in the binary.
//!
//! Why strokes and not a bitmap font: the plotters build here has no font backend (no
//! FreeType, no font-kit, no system fonts on a headless machine), and a bitmap font is fixed
//! to one pixel size (a readable tick label and a title need two, a 4× picture another) and
//! needs a few kB of pixel data per size. A stroke font is about 150 lines of coordinates, is
//! drawn with the line segments plotters already has at any size and any rotation (the y-axis
//! title is turned by 90°), and stays legible from 8 px upwards.
//!
//! **Glyph grid.** Each glyph lives on a grid x ∈ [0, 4], y ∈ [0, 8]: baseline y = 2, x-height
//! 6, cap height and ascenders 8, descenders 0. A glyph is a space-separated list of strokes,
//! a stroke a string of digit pairs `xy` (one point each, joined by straight segments). The
//! advance is [`ADVANCE`] grid units; a cap height of h pixels gives a grid unit of h/6 px.
//! Characters without a glyph are drawn as `?`.

use plotters::prelude::*;

/// Horizontal advance of one character (grid units; the glyphs are 4 wide).
pub const ADVANCE: f64 = 5.5;

/// The strokes of `c` (grid coordinates), or `None` for a character without a glyph.
fn strokes(c: char) -> Option<&'static str> {
    Some(match c {
        ' ' => "",
        '0' => "123243473818070312",
        '1' => "172822 1232",
        '2' => "07183847460242",
        '3' => "07183847463515 354443321203",
        '4' => "32380444",
        '5' => "480805354443321203",
        '6' => "38180703123243443505",
        '7' => "084812",
        '8' => "150607183847463515 1504031232434435",
        '9' => "45150607183847433212",
        'A' => "022842 1434",
        'B' => "02083847463505 3544433202",
        'C' => "4738180703123243",
        'D' => "02082846442202",
        'E' => "48080242 0535",
        'F' => "480802 0535",
        'G' => "47381807031232434525",
        'H' => "0802 4842 0545",
        'I' => "1838 2822 1232",
        'J' => "4843321203",
        'K' => "0802 4804 1542",
        'L' => "080242",
        'M' => "0208254842",
        'N' => "02084248",
        'O' => "123243473818070312",
        'P' => "02083847463505",
        'Q' => "123243473818070312 2441",
        'R' => "02083847463505 2542",
        'S' => "473818070615354443321203",
        'T' => "0848 2822",
        'U' => "080312324348",
        'V' => "082248",
        'W' => "0812253248",
        'X' => "0842 0248",
        'Y' => "082548 2522",
        'Z' => "08480242",
        'a' => "16364542 441403123243",
        'b' => "0802 0516364543321203",
        'c' => "4536160503123243",
        'd' => "4842 4536160503123243",
        'e' => "044445361605031242",
        'f' => "38281712 0636",
        'g' => "46413010 4536160504133344",
        'h' => "0802 0516364542",
        'i' => "2622 2827",
        'j' => "36312010 3837",
        'k' => "0802 4603 1442",
        'l' => "18282332",
        'm' => "0602 05162522 25364542",
        'n' => "0602 0516364542",
        'o' => "123243453616050312",
        'p' => "0600 0516364543321203",
        'q' => "4640 4536160503123243",
        'r' => "0602 042646",
        's' => "4616051434433202",
        't' => "18132232 0636",
        'u' => "0603123243 4642",
        'v' => "062246",
        'w' => "0612253246",
        'x' => "0642 0246",
        'y' => "0622 4610",
        'z' => "06460242",
        '.' => "2223",
        ',' => "232211",
        '-' | '–' | '—' | '−' => "0545",
        '+' => "0545 2723",
        '=' => "0444 0646",
        '(' => "382716142332",
        ')' => "182736342312",
        '[' => "38181232",
        ']' => "18383212",
        '/' => "0248",
        ':' => "2223 2526",
        ';' => "232211 2526",
        '%' => "0248 0818170708 3343423233",
        '_' => "0040",
        '<' => "470543",
        '>' => "074503",
        '\'' => "2826",
        '"' => "1817 3837",
        '*' => "2723 0644 0446",
        '·' => "2425",
        '×' => "1634 1436",
        '°' => "1828271718",
        'μ' => "0600 03123243 4642",
        'α' => "42342616050312223446",
        'Δ' => "02284202",
        'λ' => "081842 2502",
        '?' => "07183847462524 2223",
        '!' => "2824 2223",
        '|' => "2820",
        '#' => "1713 3733 0646 0444",
        '&' => "42060718282716033243",
        _ => return None,
    })
}

/// The polylines of `c` in grid coordinates (`?` for a character without a glyph).
pub fn glyph(c: char) -> Vec<Vec<(f64, f64)>> {
    let text = strokes(c).unwrap_or_else(|| strokes('?').expect("the ? glyph"));
    text.split_whitespace()
        .map(|s| {
            s.as_bytes()
                .chunks(2)
                .map(|p| (f64::from(p[0] - b'0'), f64::from(p[1] - b'0')))
                .collect()
        })
        .collect()
}

/// True if `c` has a glyph of its own.
pub fn has_glyph(c: char) -> bool {
    strokes(c).is_some()
}

/// Where the anchor point lies on the text.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Anchor {
    /// Left end, vertical middle of the capitals.
    Left,
    /// Centre, vertical middle of the capitals.
    Centre,
    /// Right end, vertical middle of the capitals.
    Right,
}

/// Width in pixels of `text` at cap height `size` (pixels).
pub fn text_width(text: &str, size: f64) -> f64 {
    let n = text.chars().count() as f64;
    if n == 0.0 {
        return 0.0;
    }
    (n * ADVANCE - (ADVANCE - 4.0)) * size / 6.0
}

/// The polylines (pixel coordinates) of `text` at cap height `size` px, anchored at `at`,
/// turned counter-clockwise by 90° if `vertical` (reading upwards).
pub fn layout(
    text: &str,
    at: (f64, f64),
    size: f64,
    anchor: Anchor,
    vertical: bool,
) -> Vec<Vec<(f64, f64)>> {
    let unit = size / 6.0;
    let width = text_width(text, size);
    let start = match anchor {
        Anchor::Left => 0.0,
        Anchor::Centre => -0.5 * width,
        Anchor::Right => -width,
    };
    let mut out = Vec::new();
    for (k, c) in text.chars().enumerate() {
        for stroke in glyph(c) {
            out.push(
                stroke
                    .into_iter()
                    .map(|(gx, gy)| {
                        // Along the text u, across it v (up positive); the cap middle is y = 5.
                        let u = start + (k as f64 * ADVANCE + gx) * unit;
                        let v = (gy - 5.0) * unit;
                        if vertical {
                            (at.0 - v, at.1 - u)
                        } else {
                            (at.0 + u, at.1 - v)
                        }
                    })
                    .collect(),
            );
        }
    }
    out
}

/// Draw `text` on `area` (pixel coordinates) at cap height `size` px in `colour`.
pub fn draw_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    text: &str,
    at: (f64, f64),
    size: f64,
    anchor: Anchor,
    vertical: bool,
    colour: RGBColor,
) -> Result<(), String> {
    let stroke = ((size / 9.0).round() as u32).max(1);
    for line in layout(text, at, size, anchor, vertical) {
        let pts: Vec<(i32, i32)> = line
            .iter()
            .map(|&(x, y)| (x.round() as i32, y.round() as i32))
            .collect();
        let pts = if pts.len() == 2 && pts[0] == pts[1] {
            vec![pts[0], (pts[0].0, pts[0].1 - 1)]
        } else {
            pts
        };
        area.draw(&PathElement::new(pts, colour.stroke_width(stroke)))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every glyph parses to points on the grid x ∈ [0, 4], y ∈ [0, 8], every stroke has at
    /// least two points (a digit pair per point, none left over).
    #[test]
    fn glyphs_lie_on_the_grid() {
        let chars = (' '..='~').chain("–—−·×°μαΔλ".chars());
        for c in chars.filter(|&c| has_glyph(c)) {
            let text = strokes(c).unwrap();
            for s in text.split_whitespace() {
                assert!(s.len() >= 4 && s.len() % 2 == 0, "{c:?}: stroke {s:?}");
                assert!(s.bytes().all(|b| b.is_ascii_digit()), "{c:?}: {s:?}");
            }
            for (x, y) in glyph(c).into_iter().flatten() {
                assert!(
                    (0.0..=4.0).contains(&x) && (0.0..=8.0).contains(&y),
                    "{c:?}"
                );
            }
        }
        // Every digit, letter and the punctuation of axis labels has a glyph of its own.
        for c in ('0'..='9')
            .chain('a'..='z')
            .chain('A'..='Z')
            .chain(".,-+()/:%=[]".chars())
        {
            assert!(has_glyph(c), "{c:?}");
        }
        assert_eq!(glyph('~'), glyph('?'));
    }

    /// Layout: the text's width is n·advance − 1.5 units, anchors shift it by 0, ½ and 1
    /// width, and a vertical text is the horizontal one turned by 90° about the anchor.
    #[test]
    fn layout_anchors_and_turns() {
        let size = 12.0;
        let w = text_width("L1", size);
        assert!((w - (2.0 * ADVANCE - 1.5) * 2.0).abs() < 1e-12);
        let xs = |a| {
            layout("L1", (100.0, 50.0), size, a, false)
                .into_iter()
                .flatten()
                .map(|p| p.0)
                .fold(f64::INFINITY, f64::min)
        };
        assert!((xs(Anchor::Left) - 100.0).abs() < 1e-12);
        assert!((xs(Anchor::Centre) - (100.0 - 0.5 * w)).abs() < 1e-12);
        assert!((xs(Anchor::Right) - (100.0 - w)).abs() < 1e-12);
        // 'L' starts at the cap top (0, 8) → 3 units above the anchor line.
        let h = layout("L", (0.0, 0.0), size, Anchor::Left, false);
        assert_eq!(h[0][0], (0.0, -3.0 * size / 6.0));
        let v = layout("L", (0.0, 0.0), size, Anchor::Left, true);
        assert_eq!(v[0][0], (-3.0 * size / 6.0, 0.0));
        // Along a vertical text the characters advance upwards (smaller pixel y).
        let v2 = layout("LL", (0.0, 0.0), size, Anchor::Left, true);
        assert!(v2[1][0].1 < v2[0][0].1);
    }
}
