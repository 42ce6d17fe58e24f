//! Readers of the CSV tables a mission file may name: aerodynamic coefficients, stage mass
//! properties and thrust shapes. They take the text (the mission loader reads the file)
//! and return validated models; every error says which row and column is wrong.

use super::{AeroCoefficients, AeroGrid, CoefficientAxes, MassTable, ThrustShape};
use crate::error::ModelError;

/// Header of an aerodynamic table: one row per (Mach, α, β) node, in any order.
pub const AERO_COLUMNS: [&str; 9] = [
    "mach",
    "alpha_deg",
    "beta_deg",
    "ca",
    "cy",
    "cn",
    "cl",
    "cm",
    "cln",
];
/// Header of an aerodynamic table with drag and lift in stability axes (CY along body y);
/// `c_lift` is the lift coefficient, `cl` the rolling moment as in [`AERO_COLUMNS`].
pub const AERO_STABILITY_COLUMNS: [&str; 9] = [
    "mach",
    "alpha_deg",
    "beta_deg",
    "cd",
    "cy",
    "c_lift",
    "cl",
    "cm",
    "cln",
];
/// Header of an aerodynamic table with drag, side force and lift in wind axes (drag along
/// the air-relative velocity at any sideslip); `c_side` is the side-force coefficient.
pub const AERO_WIND_COLUMNS: [&str; 9] = [
    "mach",
    "alpha_deg",
    "beta_deg",
    "cd",
    "c_side",
    "c_lift",
    "cl",
    "cm",
    "cln",
];
/// Header of a fin set's control-derivative table: per degree of deflection, the normal
/// force, pitching moment (about the fins' reference point) and rolling moment coefficient
/// increments (see [`super::fins`]).
pub const FIN_COLUMNS: [&str; 5] = [
    "mach",
    "alpha_deg",
    "cn_delta_per_deg",
    "cm_delta_per_deg",
    "cl_delta_per_deg",
];
/// Header of a stage mass table (x_cg from the stage's aft end).
pub const MASS_COLUMNS: [&str; 6] = [
    "propellant_fraction",
    "mass_kg",
    "x_cg_m",
    "ixx_kg_m2",
    "iyy_kg_m2",
    "izz_kg_m2",
];
/// Header of a thrust-shape table.
pub const SHAPE_COLUMNS: [&str; 2] = ["tau", "level"];

/// Reads a numeric CSV with exactly the `expected` header (lines starting with `#` are
/// comments) into rows.
///
/// A plain table (no quote, lines ended by LF or CRLF, N fields on every line) is cut at
/// its commas and line ends directly ([`read_plain_rows`]): the CSV reader's general
/// machinery (quotes, escapes, a record built byte by byte, each field checked as UTF-8)
/// took 18 of the nominal Minotaur-I run's 81 million instructions, for its four
/// aerodynamic tables of 2,574 rows (the whole run now takes 71.5 million). Whatever is not
/// plain, or wrong, goes to the CSV reader, which reads it or says what is wrong and where.
pub(crate) fn read_rows<const N: usize>(
    text: &str,
    expected: &[&str; N],
) -> Result<Vec<[f64; N]>, ModelError> {
    match read_plain_rows(text, expected) {
        Some(rows) => Ok(rows),
        None => read_rows_with_reader(text, expected),
    }
}

/// [`read_rows`] of a plain table: the rows the CSV reader would read from it, or `None`
/// where the text is not plain or not right (a quote anywhere, a carriage return other than
/// a CRLF's, a header other than `expected`, a line of other than N fields, a cell that is
/// not a finite number, no data rows), which the CSV reader then reads.
fn read_plain_rows<const N: usize>(text: &str, expected: &[&str; N]) -> Option<Vec<[f64; N]>> {
    let bytes = text.as_bytes();
    if bytes.contains(&b'"') {
        return None;
    }
    // The text is cut at its ASCII line ends and commas by position (a `str` split's
    // character searcher cost as much as the numbers' parsing), and each piece is still a
    // `str`: cut at ASCII bytes, valid UTF-8 stays valid.
    let next = |from: usize, to: usize, byte: u8| {
        bytes[from..to]
            .iter()
            .position(|&b| b == byte)
            .map_or(to, |k| from + k)
    };
    let mut header_seen = false;
    // A row of N short numbers takes at least 2N bytes.
    let mut rows = Vec::with_capacity(text.len() / (2 * N));
    let mut line_start = 0;
    // Each line, its end (LF, or the text's end) left out; the piece after the last line
    // end is no line.
    while line_start < bytes.len() {
        let line_end = next(line_start, bytes.len(), b'\n');
        let mut end = line_end;
        if end > line_start && bytes[end - 1] == b'\r' {
            end -= 1;
        }
        let (start, line) = (line_start, &text[line_start..end]);
        line_start = line_end + 1;
        // Empty lines and comments are skipped, as the reader skips them.
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if line.contains('\r') {
            return None;
        }
        // The N fields: each up to the next comma, the last up to the line's end.
        let mut field_start = start;
        let mut field = |k: usize| -> Option<&str> {
            let field_end = next(field_start, end, b',');
            let last = k + 1 == N;
            // The last field ends the line, every other one at a comma.
            if last != (field_end == end) {
                return None;
            }
            let f = &text[field_start..field_end];
            field_start = field_end + 1;
            Some(f.trim_ascii())
        };
        if !header_seen {
            header_seen = true;
            for (k, name) in expected.iter().enumerate() {
                if field(k)? != *name {
                    return None;
                }
            }
        } else {
            let mut row = [0.0; N];
            for (k, cell) in row.iter_mut().enumerate() {
                let v: f64 = field(k)?.parse().ok()?;
                if !v.is_finite() {
                    return None;
                }
                *cell = v;
            }
            rows.push(row);
        }
    }
    (!rows.is_empty()).then_some(rows)
}

/// [`read_rows`] by the CSV reader: any table it can read, and the error (with its line and
/// column) of one it cannot.
fn read_rows_with_reader<const N: usize>(
    text: &str,
    expected: &[&str; N],
) -> Result<Vec<[f64; N]>, ModelError> {
    // The reader (csv-core 0.1) takes a comment on a last line without a line end for a
    // record of one field: such a text is read with its line end.
    let ended;
    let text = if text.is_empty() || text.ends_with('\n') {
        text
    } else {
        ended = format!("{text}\n");
        ended.as_str()
    };
    // Fields are trimmed here, as slices, rather than by the reader (which rebuilds each
    // record to trim it), and one record is read into again and again: the four Minotaur-I
    // aerodynamic tables (550 kB) were half of a 3DOF `lvs run`.
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let header = reader
        .byte_headers()
        .map_err(|e| ModelError::new(format!("cannot read the CSV header: {e}")))?;
    let got: Vec<String> = header
        .iter()
        .map(|f| String::from_utf8_lossy(f.trim_ascii()).into_owned())
        .collect();
    if got != expected.as_slice() {
        return Err(ModelError::new(format!(
            "CSV header must be `{}`, got `{}`",
            expected.join(","),
            got.join(",")
        )));
    }
    // A row of N short numbers takes at least 2N bytes.
    let mut rows = Vec::with_capacity(text.len() / (2 * N));
    let mut record = csv::ByteRecord::new();
    while reader
        .read_byte_record(&mut record)
        .map_err(|e| ModelError::new(format!("CSV: {e}")))?
    {
        let line = record.position().map_or(0, |p| p.line());
        if record.len() != N {
            return Err(ModelError::new(format!(
                "CSV line {line}: {} fields, expected {N}",
                record.len()
            )));
        }
        let mut row = [0.0; N];
        for (k, field) in record.iter().enumerate() {
            let field = field.trim_ascii();
            row[k] = std::str::from_utf8(field)
                .ok()
                .and_then(|f| f.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    ModelError::new(format!(
                        "CSV line {line}, column {}: not a finite number: {:?}",
                        expected[k],
                        String::from_utf8_lossy(field)
                    ))
                })?;
        }
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(ModelError::new("CSV has no data rows"));
    }
    Ok(rows)
}

/// Whether the header of a CSV table (its first line that is neither blank nor a `#`
/// comment) has the column `name`: how a table with optional or alternative columns says
/// which it has.
pub(crate) fn header_has(text: &str, name: &str) -> bool {
    text.lines()
        .find(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty())
        .is_some_and(|h| h.split(',').any(|c| c.trim() == name))
}

fn sorted_unique(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// Parses an aerodynamic table (columns [`AERO_COLUMNS`], or [`AERO_STABILITY_COLUMNS`]
/// for drag and lift in stability axes, or [`AERO_WIND_COLUMNS`] for wind axes); the nodes
/// must fill the full (Mach × α × β) grid exactly once.
pub fn parse_aero_csv(text: &str) -> Result<AeroGrid, ModelError> {
    // The header says which axes the forces are in.
    let has = |name: &str| header_has(text, name);
    let axes = if has("c_side") {
        CoefficientAxes::Wind
    } else if has("c_lift") {
        CoefficientAxes::Stability
    } else {
        CoefficientAxes::Body
    };
    let rows = match axes {
        CoefficientAxes::Body => read_rows(text, &AERO_COLUMNS)?,
        CoefficientAxes::Stability => read_rows(text, &AERO_STABILITY_COLUMNS)?,
        CoefficientAxes::Wind => read_rows(text, &AERO_WIND_COLUMNS)?,
    };
    let mach = sorted_unique(rows.iter().map(|r| r[0]));
    let alpha = sorted_unique(rows.iter().map(|r| r[1]));
    let beta = sorted_unique(rows.iter().map(|r| r[2]));
    let n = mach.len() * alpha.len() * beta.len();
    if rows.len() != n {
        return Err(ModelError::new(format!(
            "aero table has {} rows but its axes ({} Mach × {} alpha × {} beta) need {n}",
            rows.len(),
            mach.len(),
            alpha.len(),
            beta.len()
        )));
    }
    let index = |axis: &[f64], x: f64| axis.binary_search_by(|a| a.total_cmp(&x)).unwrap();
    let mut values: Vec<Option<AeroCoefficients>> = vec![None; n];
    for r in &rows {
        let k = (index(&mach, r[0]) * alpha.len() + index(&alpha, r[1])) * beta.len()
            + index(&beta, r[2]);
        if values[k].is_some() {
            return Err(ModelError::new(format!(
                "aero table node (mach {}, alpha {}, beta {}) appears twice",
                r[0], r[1], r[2]
            )));
        }
        values[k] = Some(AeroCoefficients {
            ca: r[3],
            cy: r[4],
            cn: r[5],
            cl: r[6],
            cm: r[7],
            cn_yaw: r[8],
        });
    }
    let mut grid = AeroGrid::new(
        mach,
        alpha.iter().map(|a| a.to_radians()).collect(),
        beta.iter().map(|b| b.to_radians()).collect(),
        values
            .into_iter()
            .map(|v| v.expect("grid filled"))
            .collect(),
    )?;
    grid.axes = axes;
    Ok(grid)
}

/// Parses a fin set's control-derivative table (columns [`FIN_COLUMNS`]) into a (Mach, α)
/// grid with one β node, derivatives per radian in the `cn`, `cm` and `cl` slots; the
/// nodes must fill the full (Mach × α) grid exactly once.
pub fn parse_fin_csv(text: &str) -> Result<AeroGrid, ModelError> {
    let rows = read_rows(text, &FIN_COLUMNS)?;
    let mach = sorted_unique(rows.iter().map(|r| r[0]));
    let alpha = sorted_unique(rows.iter().map(|r| r[1]));
    let n = mach.len() * alpha.len();
    if rows.len() != n {
        return Err(ModelError::new(format!(
            "fin table has {} rows but its axes ({} Mach × {} alpha) need {n}",
            rows.len(),
            mach.len(),
            alpha.len()
        )));
    }
    let index = |axis: &[f64], x: f64| axis.binary_search_by(|a| a.total_cmp(&x)).unwrap();
    let per_rad = 180.0 / std::f64::consts::PI;
    let mut values: Vec<Option<AeroCoefficients>> = vec![None; n];
    for r in &rows {
        let k = index(&mach, r[0]) * alpha.len() + index(&alpha, r[1]);
        if values[k].is_some() {
            return Err(ModelError::new(format!(
                "fin table node (mach {}, alpha {}) appears twice",
                r[0], r[1]
            )));
        }
        values[k] = Some(AeroCoefficients {
            cn: r[2] * per_rad,
            cm: r[3] * per_rad,
            cl: r[4] * per_rad,
            ..Default::default()
        });
    }
    AeroGrid::new(
        mach,
        alpha.iter().map(|a| a.to_radians()).collect(),
        vec![0.0],
        values
            .into_iter()
            .map(|v| v.expect("grid filled"))
            .collect(),
    )
}

/// Parses a stage mass table (columns [`MASS_COLUMNS`], rows in increasing propellant
/// fraction); `x_aft_m` moves x_cg from stage-relative to vehicle stations.
pub fn parse_mass_table_csv(text: &str, x_aft_m: f64) -> Result<MassTable, ModelError> {
    let rows = read_rows(text, &MASS_COLUMNS)?;
    MassTable::new(
        rows.iter().map(|r| r[0]).collect(),
        rows.iter()
            .map(|r| [r[1], r[2] + x_aft_m, r[3], r[4], r[5]])
            .collect(),
    )
}

/// Parses a thrust shape (columns [`SHAPE_COLUMNS`]).
pub fn parse_thrust_shape_csv(text: &str) -> Result<ThrustShape, ModelError> {
    let rows = read_rows(text, &SHAPE_COLUMNS)?;
    let tau: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let level: Vec<f64> = rows.iter().map(|r| r[1]).collect();
    ThrustShape::new(&tau, &level)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::Vector3;
    use crate::vehicle::AeroTable;
    use proptest::prelude::*;

    /// Cells a generated table is made of: mostly numbers, now and then one that is not.
    fn table_piece() -> impl Strategy<Value = String> {
        prop_oneof![
            60 => (-1e6f64..1e6, -5i32..5).prop_map(|(v, e)| format!("{}", v * 10f64.powi(e))),
            4 => Just(" 1.5 ".to_string()),
            4 => Just("-0".to_string()),
            4 => Just("2e-3".to_string()),
            1 => Just("\"3\"".to_string()),
            1 => Just("".to_string()),
            1 => Just("x".to_string()),
            1 => Just("inf".to_string()),
            1 => Just("NaN".to_string()),
            1 => Just("1\r2".to_string()),
        ]
    }

    /// Lines of a generated table: mostly three cells, now and then one that is not plain.
    fn table_line() -> impl Strategy<Value = String> {
        prop_oneof![
            40 => prop::collection::vec(table_piece(), 3).prop_map(|f| f.join(",")),
            1 => prop::collection::vec(table_piece(), 2).prop_map(|f| f.join(",")),
            1 => prop::collection::vec(table_piece(), 4).prop_map(|f| f.join(",")),
            4 => Just("# a comment, with commas".to_string()),
            1 => Just(" # not a comment".to_string()),
            1 => Just("".to_string()),
            1 => Just("   ".to_string()),
        ]
    }

    proptest! {
        /// The plain-table reader reads what the CSV reader reads from every table it
        /// takes, the same rows bit for bit, and leaves to it the rest (each of which the
        /// CSV reader reads or refuses by itself): over tables of plain and not plain
        /// lines, with LF or CRLF line ends, a header that is right or not, and a last
        /// line with or without its end.
        #[test]
        fn a_plain_table_is_read_as_the_csv_reader_reads_it(
            comments in prop::collection::vec(Just("# comment".to_string()), 0..3),
            header in prop_oneof![
                6 => Just("a,b,c".to_string()),
                1 => Just(" a , b,c ".to_string()),
                1 => Just("a,b".to_string()),
                1 => Just("a,b,d".to_string()),
            ],
            body in prop::collection::vec(table_line(), 0..12),
            crlf in any::<bool>(),
            last_end in any::<bool>(),
        ) {
            let end = if crlf { "\r\n" } else { "\n" };
            let mut lines = comments;
            lines.push(header);
            lines.extend(body);
            let mut text = lines.join(end);
            if last_end {
                text.push_str(end);
            }
            let expected = ["a", "b", "c"];
            let by_reader = read_rows_with_reader(&text, &expected);
            if let Some(rows) = read_plain_rows(&text, &expected) {
                let read = by_reader.expect("the CSV reader reads what the plain reader reads");
                let bits = |r: &[[f64; 3]]| -> Vec<[u64; 3]> {
                    r.iter().map(|row| row.map(f64::to_bits)).collect()
                };
                prop_assert_eq!(bits(&rows), bits(&read), "{:?}", text);
            }
            prop_assert_eq!(
                read_rows(&text, &expected).map_err(|e| e.to_string()),
                read_rows_with_reader(&text, &expected).map_err(|e| e.to_string())
            );
        }
    }

    const AERO: &str = "# test\nmach,alpha_deg,beta_deg,ca,cy,cn,cl,cm,cln
0.5,0,0,0.3,0,0,0,0,0
0.5,10,0,0.32,0,0.35,0,-0.5,0
2.0,0,0,0.25,0,0,0,0,0
2.0,10,0,0.27,0,0.40,0,-0.6,0
";

    #[test]
    fn stability_axis_tables_turn_drag_and_lift_into_body_axes_at_the_flight_alpha() {
        // CD 0.3 and CL 0.1/deg·α, linear between α = 0 and 10°: at 6.5° the body-axis
        // coefficients are exactly CA = CD cos α − CL sin α, CN = CD sin α + CL cos α.
        let text = "mach,alpha_deg,beta_deg,cd,cy,c_lift,cl,cm,cln
0,0,0,0.3,0,0,0,0,0
0,10,0,0.3,0,1.0,0,-0.3,0
";
        let grid = std::sync::Arc::new(parse_aero_csv(text).unwrap());
        assert_eq!(grid.axes, crate::vehicle::CoefficientAxes::Stability);
        let t = AeroTable::from_grid(grid, 1.0, 1.0, Vector3::zeros()).unwrap();
        let a = 6.5f64.to_radians();
        let c = t.lookup(0.0, a, 0.0).coefficients;
        let (cd, cl) = (0.3, 0.65);
        assert!((c.ca - (cd * a.cos() - cl * a.sin())).abs() < 1e-15);
        assert!((c.cn - (cd * a.sin() + cl * a.cos())).abs() < 1e-15);
        assert!((c.cm + 0.195).abs() < 1e-15);
        // A body-axis file is read as body axes.
        let body = parse_aero_csv(AERO).unwrap();
        assert_eq!(body.axes, crate::vehicle::CoefficientAxes::Body);
        // And one with a side-force column as wind axes: pure drag lies along −v̂.
        let text = "mach,alpha_deg,beta_deg,cd,c_side,c_lift,cl,cm,cln
0,0,0,0.3,0,0,0,0,0
";
        let grid = std::sync::Arc::new(parse_aero_csv(text).unwrap());
        assert_eq!(grid.axes, crate::vehicle::CoefficientAxes::Wind);
        let t = AeroTable::from_grid(grid, 1.0, 1.0, Vector3::zeros()).unwrap();
        let (a, b) = (0.1_f64, 0.2_f64);
        let c = t.lookup(0.0, a, b).coefficients;
        let v_hat = Vector3::new(a.cos() * b.cos(), b.sin(), a.sin() * b.cos());
        let force = Vector3::new(-c.ca, c.cy, -c.cn);
        assert!((force + 0.3 * v_hat).norm() < 1e-15, "{force}");
    }

    #[test]
    fn aero_csv_fills_the_grid_in_any_row_order() {
        let grid = std::sync::Arc::new(parse_aero_csv(AERO).unwrap());
        let t = AeroTable::from_grid(grid.clone(), 1.0, 1.0, Vector3::zeros()).unwrap();
        let c = t.lookup(2.0, 10f64.to_radians(), 0.0).coefficients;
        assert_eq!(c.cn, 0.40);
        let shuffled: String = {
            let mut lines: Vec<&str> = AERO.lines().collect();
            lines[2..].reverse();
            lines.join("\n")
        };
        assert_eq!(parse_aero_csv(&shuffled).unwrap(), *grid);
    }

    #[test]
    fn aero_csv_errors_name_the_row_and_column() {
        let e = parse_aero_csv(&AERO.replace("0.32", "abc")).unwrap_err();
        assert!(e.reason.contains("line 4, column ca"), "{e}");
        let e = parse_aero_csv(&AERO.replace("2.0,10,0", "2.0,0,0")).unwrap_err();
        assert!(e.reason.contains("twice"), "{e}");
        let missing: String = AERO.lines().take(5).collect::<Vec<_>>().join("\n");
        let e = parse_aero_csv(&missing).unwrap_err();
        assert!(e.reason.contains("need 4"), "{e}");
        let e = parse_aero_csv(&AERO.replace("cln", "cn2")).unwrap_err();
        assert!(e.reason.contains("header"), "{e}");
        let e = parse_aero_csv(&AERO.replace("0.25", "nan")).unwrap_err();
        assert!(e.reason.contains("finite"), "{e}");
    }

    #[test]
    fn numeric_csv_rows_are_trimmed_and_comments_skipped_and_bad_lines_named() {
        let text = "# a comment\n tau , level\n0, 1\n# between\n 1 ,0.5 \n\n2,0\n";
        let rows = read_rows(text, &SHAPE_COLUMNS).unwrap();
        assert_eq!(rows, vec![[0.0, 1.0], [1.0, 0.5], [2.0, 0.0]]);
        let e = read_rows("tau,level\n0,1\n1,2,3\n", &SHAPE_COLUMNS).unwrap_err();
        assert!(
            e.reason.contains("line: 3") && e.reason.contains("3 fields"),
            "{e}"
        );
        let e = read_rows("tau,level\n0,1\n1, x1 \n", &SHAPE_COLUMNS).unwrap_err();
        assert_eq!(
            e.reason,
            "CSV line 3, column level: not a finite number: \"x1\""
        );
        let e = read_rows("tau,level\n0,\u{ff}\n", &SHAPE_COLUMNS).unwrap_err();
        assert!(
            e.reason.contains("column level: not a finite number"),
            "{e}"
        );
        let e = read_rows("tau,lvl\n0,1\n", &SHAPE_COLUMNS).unwrap_err();
        assert_eq!(e.reason, "CSV header must be `tau,level`, got `tau,lvl`");
        assert!(read_rows("tau,level\n", &SHAPE_COLUMNS).is_err());
    }

    #[test]
    fn mass_and_shape_tables() {
        let m = parse_mass_table_csv(
            "propellant_fraction,mass_kg,x_cg_m,ixx_kg_m2,iyy_kg_m2,izz_kg_m2\n0,100,2,1,10,10\n1,1100,1.5,11,100,100\n",
            5.0,
        )
        .unwrap();
        assert_eq!(m.properties(0.0).cg_body_m.x, 7.0);
        let e = parse_mass_table_csv(
            "propellant_fraction,mass_kg,x_cg_m,ixx_kg_m2,iyy_kg_m2,izz_kg_m2\n0,100,2,1,10,10\n0,1100,1.5,11,100,100\n",
            0.0,
        )
        .unwrap_err();
        assert!(
            e.reason.contains("from 0 to 1") || e.reason.contains("increase"),
            "{e}"
        );
        let s = parse_thrust_shape_csv("tau,level\n0,0.5\n1,1.5\n").unwrap();
        assert!((s.level_at(0.0) - 0.5).abs() < 1e-12);
    }
}
