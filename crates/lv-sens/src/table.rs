//! Writing CSV tables: typed rows serialized with the `csv` crate, which quotes a cell only
//! when it must (a comma, a quote or a line break in it) and escapes quotes by doubling
//! them, so free text such as a failure's reason reads back exactly. Numbers are written in
//! their shortest round-trip form through [`Num`]; the column names are the row types'
//! field names ([`header`]), so that no column list is kept beside a row by hand.

use serde::{Serialize, Serializer};
use std::io;

/// A number cell: the shortest text that reads back as the same `f64` (`1`, `0.1`,
/// `1.5e-7`, `2e16`: the shortest round-trip digits, decimal from 1e-5 to 1e16 and in
/// exponent form beyond, without a `.0` after a whole number or a `+` in the exponent: the
/// text Ryū's writer gave), or an empty cell when the value is not finite (no value: a case
/// without insertion, say).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

/// No value: an empty cell.
impl Default for Num {
    fn default() -> Self {
        Self(f64::NAN)
    }
}

impl Serialize for Num {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        if self.0.is_finite() {
            let mut buffer = zmij::Buffer::new();
            let mut text = String::new();
            push_number_text(&mut text, &mut buffer, self.0);
            s.serialize_str(&text)
        } else {
            s.serialize_none()
        }
    }
}

/// Appends the text of a finite number cell ([`Num`]) to `out`, formatted in `buffer`:
/// zmij's shortest round-trip text without the `.0` of a whole number and without the `+`
/// of a positive exponent (`2e16`, not `2e+16`).
fn push_number_text(out: &mut String, buffer: &mut zmij::Buffer, value: f64) {
    let text = buffer.format_finite(value);
    let n = text.len();
    // A `+` is only ever the exponent's sign, followed by one to three digits (`e+308`);
    // looked for at those three places alone (a trajectory writes tens of thousands of
    // numbers: a scan of the last five bytes was a fifth of each one's text).
    let plus = match text.as_bytes() {
        [.., b'+', _] => Some(n - 2),
        [.., b'+', _, _] => Some(n - 3),
        [.., b'+', _, _, _] => Some(n - 4),
        _ => None,
    };
    match plus {
        Some(i) => {
            out.push_str(&text[..i]);
            out.push_str(&text[i + 1..]);
        }
        None => out.push_str(text.strip_suffix(".0").unwrap_or(text)),
    }
}

/// Whether a text cell must be quoted: it holds a comma, a quote or a line break.
fn needs_quotes(value: &str) -> bool {
    value.contains([',', '"', '\n', '\r'])
}

/// One CSV line built cell by cell, the same text as the `csv` crate's serialization of
/// [`Num`] and [`Shown`] cells (a number's [`Num`] form, text quoted only when it must be):
/// for the long tables (a trajectory's rows), where the serializer's per-cell quoting scan
/// and copies were a fifth of a short run. Kept across lines: no allocation per line.
#[derive(Default)]
pub struct LineWriter {
    line: String,
    /// Whether the line has a cell yet (an empty first cell leaves `line` empty).
    has_cell: bool,
    numbers: zmij::Buffer,
}

impl std::fmt::Debug for LineWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LineWriter")
            .field("line", &self.line)
            .finish()
    }
}

impl LineWriter {
    /// A number cell.
    pub fn number(&mut self, value: f64) {
        self.separate();
        if value.is_finite() {
            push_number_text(&mut self.line, &mut self.numbers, value);
        }
    }

    /// A text cell, quoted (quotes inside doubled) when it holds a comma, a quote or a
    /// line break.
    pub fn text(&mut self, value: &str) {
        self.separate();
        self.push_text(value);
    }

    /// A text cell of `value`'s [`std::fmt::Display`] form (as [`Self::text`] of its
    /// `to_string()`), written in place: no allocation a cell.
    pub fn shown(&mut self, value: &impl std::fmt::Display) {
        use std::fmt::Write;
        self.separate();
        let start = self.line.len();
        // Writing to a `String` cannot fail.
        let _ = write!(self.line, "{value}");
        if needs_quotes(&self.line[start..]) {
            let cell = self.line.split_off(start);
            self.push_text(&cell);
        }
    }

    /// `value` as a cell's text, quoted (quotes inside doubled) when it must be.
    fn push_text(&mut self, value: &str) {
        if needs_quotes(value) {
            self.line.push('"');
            self.line.push_str(&value.replace('"', "\"\""));
            self.line.push('"');
        } else {
            self.line.push_str(value);
        }
    }

    /// The line so far is ended and written to `w`, and a new one begun.
    pub fn end<W: io::Write + ?Sized>(&mut self, w: &mut W) -> io::Result<()> {
        self.line.push('\n');
        w.write_all(self.line.as_bytes())?;
        self.line.clear();
        self.has_cell = false;
        Ok(())
    }

    fn separate(&mut self) {
        if self.has_cell {
            self.line.push(',');
        }
        self.has_cell = true;
    }
}

/// A text cell written as its [`std::fmt::Display`] form (a guidance phase, a stage
/// number).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shown<T>(pub T);

impl<T: std::fmt::Display> Serialize for Shown<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(&self.0)
    }
}

/// Reads a JSON number that may have been written as `null`: serde_json writes a
/// non-finite `f64` (an escape orbit's apogee, say) as `null`, which reads back as NaN.
pub fn f64_or_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    use serde::Deserialize;
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// A CSV writer for rows whose header is written separately (its columns from [`header`],
/// written with `write_record`): `\n` line ends, cells quoted only when necessary.
pub fn writer<W: io::Write>(w: W) -> csv::Writer<W> {
    csv::WriterBuilder::new()
        .has_headers(false)
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(w)
}

/// The column names of a row type: the field names of `sample`, a struct or a tuple of
/// structs with a scalar in each field, in order.
///
/// # Panics
/// When `sample` is of a type whose fields are not all scalars, which is a programming
/// error caught by every test that writes such a row.
pub fn header<T: Serialize>(sample: &T) -> Vec<String> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(true)
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    w.serialize(sample)
        .expect("a row type of structs with scalar fields");
    let bytes = w.into_inner().expect("writing to memory");
    let text = String::from_utf8(bytes).expect("field names are UTF-8");
    let line = text.lines().next().unwrap_or_default();
    // The writer quotes a name only where it must (a comma, a quote or a line break in
    // it): a line without a quote splits at its commas. A CSV reader (its parser's tables
    // built for it, about 40 µs at start-up) reads the rest.
    if !line.contains('"') {
        return line.split(',').map(String::from).collect();
    }
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(line.as_bytes());
    reader
        .records()
        .next()
        .and_then(Result::ok)
        .map(|r| r.iter().map(String::from).collect())
        .unwrap_or_default()
}

/// The header line of `columns` as text, without its line end (a study's fingerprint and
/// its `--resume` check compare it).
pub fn header_line(columns: &[String]) -> String {
    let mut w = writer(Vec::new());
    w.write_record(columns).expect("writing to memory");
    let bytes = w.into_inner().expect("writing to memory");
    String::from_utf8(bytes)
        .expect("column names are UTF-8")
        .trim_end_matches('\n')
        .to_string()
}

/// One row as text, without its line end.
pub fn row_line<T: Serialize>(row: &T) -> csv::Result<String> {
    let mut w = writer(Vec::new());
    w.serialize(row)?;
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8(bytes)
        .expect("cells are UTF-8")
        .trim_end_matches('\n')
        .to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Row<'a> {
        case: usize,
        value: Num,
        reason: &'a str,
    }

    #[test]
    fn numbers_keep_their_shortest_form_and_text_is_quoted_only_when_needed() {
        let line = |value: f64, reason: &str| {
            row_line(&Row {
                case: 3,
                value: Num(value),
                reason,
            })
            .unwrap()
        };
        assert_eq!(line(1.0, ""), "3,1,");
        assert_eq!(line(0.1 + 0.2, "x"), "3,0.30000000000000004,x");
        assert_eq!(line(f64::NAN, "a, b"), "3,,\"a, b\"");
        assert_eq!(
            line(-1e-7, "key \"x\": bad"),
            "3,-1e-7,\"key \"\"x\"\": bad\""
        );
        assert_eq!(line(120.0, ""), "3,120,");
        assert_eq!(line(-0.0, ""), "3,-0,");
        assert_eq!(line(1.5e-21, ""), "3,1.5e-21,");
        assert_eq!(line(2e16, ""), "3,2e16,");
        assert_eq!(line(12_345.678, ""), "3,12345.678,");
        // Every number written reads back as the same f64, whole ones and extremes too.
        for v in [
            1.0,
            1e15,
            9_007_199_254_740_993.0,
            5e-324,
            f64::MAX,
            -f64::MIN_POSITIVE,
            0.1 + 0.2,
        ] {
            let text = line(v, "");
            let cell = text.split(',').nth(1).unwrap();
            assert_eq!(
                cell.parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{cell}"
            );
        }
        // What is written reads back as it was.
        let text = line(-1e-7, "key \"x\", bad");
        let mut r = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(text.as_bytes());
        let rec = r.records().next().unwrap().unwrap();
        assert_eq!(rec[1].parse::<f64>().unwrap(), -1e-7);
        assert_eq!(&rec[2], "key \"x\", bad");
    }

    #[test]
    fn a_shown_cell_is_the_text_cell_of_its_display_form() {
        for value in ["gravity_turn", "a, b", "say \"x\"", "", "7"] {
            let (mut shown, mut text) = (LineWriter::default(), LineWriter::default());
            shown.number(1.0);
            shown.shown(&value);
            text.number(1.0);
            text.text(value);
            let (mut a, mut b) = (Vec::new(), Vec::new());
            shown.end(&mut a).unwrap();
            text.end(&mut b).unwrap();
            assert_eq!(a, b, "{value:?}");
        }
    }

    #[test]
    fn a_line_built_by_hand_is_the_serializer_s() {
        let mut w = LineWriter::default();
        let mut out = Vec::new();
        for (value, reason) in [
            (1.0, ""),
            (f64::NAN, "a, b"),
            (-1e-7, "key \"x\": bad"),
            (0.1 + 0.2, "line\nbreak"),
            (-0.0, "plain"),
        ] {
            w.number(3.0);
            w.number(value);
            w.text(reason);
            w.end(&mut out).unwrap();
            let by_serde = row_line(&Row {
                case: 3,
                value: Num(value),
                reason,
            })
            .unwrap();
            let text = String::from_utf8(std::mem::take(&mut out)).unwrap();
            assert_eq!(text, by_serde + "\n");
        }
        // An empty first cell still has its separator after it.
        w.number(f64::NAN);
        w.text("");
        w.number(2.0);
        w.end(&mut out).unwrap();
        assert_eq!(String::from_utf8(out).unwrap(), ",,2\n");
    }

    #[test]
    fn a_header_is_the_field_names_of_the_row_types() {
        #[derive(Serialize)]
        struct Tail {
            within_limits: bool,
        }
        let sample = (
            Row {
                case: 0,
                value: Num(f64::NAN),
                reason: "",
            },
            Tail {
                within_limits: false,
            },
        );
        assert_eq!(
            header(&sample),
            ["case", "value", "reason", "within_limits"]
        );
        assert_eq!(
            header_line(&["a".into(), "b,c".into()]),
            "a,\"b,c\"".to_string()
        );
        // A name the writer must quote is read back whole.
        #[derive(Serialize)]
        struct Quoted {
            #[serde(rename = "x, \"y\"")]
            x: f64,
            z: f64,
        }
        assert_eq!(header(&Quoted { x: 0.0, z: 0.0 }), ["x, \"y\"", "z"]);
    }

    #[test]
    fn val_number_text_is_ryus_for_random_and_edge_values() {
        // Oracle: the ryu crate's shortest round-trip text (without its `.0`), which the
        // tables were written with before; the new writer must give the same bytes.
        let mut ryu_buffer = ryu::Buffer::new();
        let mut zmij_buffer = zmij::Buffer::new();
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        let mut next = || {
            // splitmix64
            state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        let edges = [
            0.0,
            -0.0,
            1.0,
            1e-5,
            9.999_999_999_999_999e-6,
            1e15,
            1e16,
            1.234_567_890_123_456_8e17,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            -f64::MAX,
        ];
        let random_bits: Vec<f64> = (0..200_000).map(|_| f64::from_bits(next())).collect();
        // Numbers of a trajectory's scale: a decimal mantissa times 10^-30..10^30.
        let scaled: Vec<f64> = (0..200_000)
            .map(|i| {
                let mantissa = (next() >> 11) as f64 / (1u64 << 53) as f64;
                mantissa * 10f64.powi(i % 61 - 30)
            })
            .collect();
        let mut text = String::new();
        for v in edges.into_iter().chain(random_bits).chain(scaled) {
            if !v.is_finite() {
                continue;
            }
            let expected = ryu_buffer.format_finite(v);
            let expected = expected.strip_suffix(".0").unwrap_or(expected);
            text.clear();
            push_number_text(&mut text, &mut zmij_buffer, v);
            assert_eq!(text, expected, "{v:e}");
        }
    }
}
