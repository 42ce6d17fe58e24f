//! `mc_summary.json`: the statistics of a Monte Carlo, computed from its finished `mc.csv`
//! (so that a resumed run reports the same as one run whole), written by `lvs mc` and read
//! back by `lvs report`.
//!
//! The file is streamed twice and never held: the first pass counts and sums each column,
//! the second sums the squared deviations from the mean and keeps, per column, only the
//! smallest and largest values the 1st and 99th percentiles need (a hundredth of the samples
//! each, in bounded heaps). So the statistics are exact (the same bits as sorting every
//! value), in the same order of additions as a sum over the column, and a million-sample
//! summary needs tens of megabytes, not the file.

use super::impact_dispersion::{impact_dispersions, BodyDispersion};
use anyhow::{Context, Result};
use lv_core::dynamics::Dof;
use lv_core::frames::PlanetShape;
use lv_core::params::Distribution;
use lv_sens::problem::TargetingProblem;
use lv_sens::record::{insertion_columns, GUIDANCE_COLUMNS, LOAD_COLUMNS};
use lv_sens::MonteCarlo;
use serde::{Deserialize, Serialize};
use std::cmp::Reverse;
use std::collections::BTreeMap;
use std::collections::BinaryHeap;
use std::path::Path;

/// The deltas from the nominal the summary gives statistics of, after the insertion
/// columns.
pub const DELTA_COLUMNS: [&str; 3] = ["d_alt_geodetic_m", "d_v_mps", "d_incl_deg"];

/// Mean, sample standard deviation, extremes and the 1st/99th percentiles of the values
/// of one column (linear interpolation between order statistics, NumPy's default); only
/// the count when there are none.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Statistics {
    /// Number of values.
    pub count: usize,
    /// Mean.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean: Option<f64>,
    /// Sample standard deviation (n − 1; 0 for one value).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub std: Option<f64>,
    /// Smallest value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// 1st percentile.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p01: Option<f64>,
    /// 99th percentile.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p99: Option<f64>,
    /// Largest value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
}

impl Statistics {
    /// The statistics of `values`, through the same two passes as a file's column.
    #[cfg(test)]
    pub fn of(values: &[f64]) -> Self {
        let mut c = ColumnPasses::new(0, Rows::Samples);
        for &v in values {
            c.first(v);
        }
        c.start_second();
        for &v in values {
            c.second(v);
        }
        c.finish()
    }
}

/// An `f64` ordered by `total_cmp`, for the heaps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Total(pub(crate) f64);

impl Eq for Total {}

impl PartialOrd for Total {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Total {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// The rows a column's statistics are over.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Rows {
    /// The samples (row 0, the nominal, left out).
    Samples,
    /// The samples whose re-targeting met every goal.
    SamplesMet,
}

/// The index of the order statistics a percentile interpolates between, and the fraction:
/// the p-quantile of n sorted values is v[lo] + frac (v[hi] − v[lo]).
fn quantile_position(p: f64, n: usize) -> (usize, usize, f64) {
    let x = p * (n - 1) as f64;
    let (lo, frac) = (x.floor() as usize, x - x.floor());
    (lo, (lo + 1).min(n - 1), frac)
}

/// One column's statistics over two passes: count and sum, then squared deviations and the
/// two tails.
#[derive(Debug, Clone)]
pub(crate) struct ColumnPasses {
    index: usize,
    rows: Rows,
    count: usize,
    sum: f64,
    mean: f64,
    squares: f64,
    /// The smallest values, largest on top, at most `keep_low`.
    low: BinaryHeap<Total>,
    keep_low: usize,
    /// The largest values, smallest on top, at most `keep_high`.
    high: BinaryHeap<Reverse<Total>>,
    keep_high: usize,
}

impl ColumnPasses {
    /// Statistics of the values handed to it (the column `index` and `rows` only say
    /// where [`column_statistics`] takes them from).
    pub(crate) fn new(index: usize, rows: Rows) -> Self {
        Self {
            index,
            rows,
            count: 0,
            // -0.0 is the identity of +, as in `Iterator::sum`.
            sum: -0.0,
            mean: 0.0,
            squares: -0.0,
            low: BinaryHeap::new(),
            keep_low: 0,
            high: BinaryHeap::new(),
            keep_high: 0,
        }
    }

    pub(crate) fn first(&mut self, v: f64) {
        self.count += 1;
        self.sum += v;
    }

    pub(crate) fn start_second(&mut self) {
        let n = self.count;
        if n == 0 {
            return;
        }
        self.mean = self.sum / n as f64;
        let (_, hi01, _) = quantile_position(0.01, n);
        let (lo99, _, _) = quantile_position(0.99, n);
        self.keep_low = hi01 + 1;
        self.keep_high = n - lo99;
    }

    pub(crate) fn second(&mut self, v: f64) {
        self.squares += (v - self.mean).powi(2);
        if self.low.len() < self.keep_low {
            self.low.push(Total(v));
        } else if self.low.peek().is_some_and(|top| Total(v) < *top) {
            self.low.pop();
            self.low.push(Total(v));
        }
        keep_largest(&mut self.high, self.keep_high, v);
    }

    /// Hands `v` to the pass it was read in.
    pub(crate) fn take(&mut self, pass: Pass, v: f64) {
        match pass {
            Pass::First => self.first(v),
            Pass::Second => self.second(v),
        }
    }

    pub(crate) fn finish(self) -> Statistics {
        let n = self.count;
        if n == 0 {
            return Statistics::default();
        }
        let std = if n > 1 {
            (self.squares / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        // Ascending: low[i] is order statistic i; high[j] is order statistic lo99 + j.
        let low: Vec<f64> = self
            .low
            .into_sorted_vec()
            .into_iter()
            .map(|t| t.0)
            .collect();
        let high: Vec<f64> = self
            .high
            .into_sorted_vec()
            .into_iter()
            .rev()
            .map(|t| t.0 .0)
            .collect();
        let (lo01, hi01, f01) = quantile_position(0.01, n);
        let (lo99, hi99, f99) = quantile_position(0.99, n);
        let (a, b) = (high[0], high[hi99 - lo99]);
        Statistics {
            count: n,
            mean: Some(self.mean),
            std: Some(std),
            min: Some(low[0]),
            p01: Some(low[lo01] + f01 * (low[hi01] - low[lo01])),
            p99: Some(a + f99 * (b - a)),
            max: Some(high[high.len() - 1]),
        }
    }
}

/// Which of a file's two readings a record comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Pass {
    /// The first: counts and sums.
    First,
    /// The second: deviations from the first's means, tails.
    Second,
}

/// What [`read_twice`] hands over.
pub(crate) enum Reading<'a> {
    /// A record, with its row number (0: the nominal) and pass.
    Record {
        pass: Pass,
        row: usize,
        record: &'a csv::StringRecord,
    },
    /// The first reading is over.
    FirstDone,
}

/// Reads the CSV file at `path` twice, handing each record to `each`, and
/// [`Reading::FirstDone`] between the readings: the file is streamed, never held.
pub(crate) fn read_twice(path: &Path, mut each: impl FnMut(Reading<'_>)) -> Result<()> {
    let context = || format!("reading {}", path.display());
    for pass in [Pass::First, Pass::Second] {
        let mut reader = csv::Reader::from_path(path).with_context(context)?;
        let mut record = csv::StringRecord::new();
        let mut row = 0_usize;
        while reader.read_record(&mut record).with_context(context)? {
            each(Reading::Record {
                pass,
                row,
                record: &record,
            });
            row += 1;
        }
        if pass == Pass::First {
            each(Reading::FirstDone);
        }
    }
    Ok(())
}

/// Pushes `v` into `heap`, which keeps the `keep` largest values (smallest on top).
pub(crate) fn keep_largest(heap: &mut BinaryHeap<Reverse<Total>>, keep: usize, v: f64) {
    if heap.len() < keep {
        heap.push(Reverse(Total(v)));
    } else if heap.peek().is_some_and(|top| Total(v) > top.0) {
        heap.pop();
        heap.push(Reverse(Total(v)));
    }
}

/// Streams `path` (whose header is `headers`) twice into the statistics of `columns`
/// (name and rows), handing each record to `each_row` once, with its row number.
fn column_statistics(
    path: &Path,
    headers: &[String],
    columns: &[(String, Rows)],
    met_column: Option<usize>,
    mut each_row: impl FnMut(usize, &csv::StringRecord),
) -> Result<Vec<(String, Statistics)>> {
    let mut passes: Vec<ColumnPasses> = columns
        .iter()
        .map(|(name, rows)| Ok(ColumnPasses::new(column_of(headers, name, path)?, *rows)))
        .collect::<Result<_>>()?;
    read_twice(path, |reading| match reading {
        Reading::Record { pass, row, record } => {
            if pass == Pass::First {
                each_row(row, record);
            }
            let met = met_column.is_some_and(|i| record.get(i) == Some("met"));
            for c in &mut passes {
                let take = match c.rows {
                    Rows::Samples => row > 0,
                    Rows::SamplesMet => row > 0 && met,
                };
                let value = record.get(c.index).and_then(|v| v.parse::<f64>().ok());
                if let (true, Some(v)) = (take, value) {
                    c.take(pass, v);
                }
            }
        }
        Reading::FirstDone => passes.iter_mut().for_each(ColumnPasses::start_second),
    })?;
    Ok(columns
        .iter()
        .zip(passes)
        .map(|((name, _), c)| (name.clone(), c.finish()))
        .collect())
}

/// The header of a CSV file.
fn read_headers(path: &Path) -> Result<Vec<String>> {
    let context = || format!("reading {}", path.display());
    let mut reader = csv::Reader::from_path(path).with_context(context)?;
    Ok(reader
        .headers()
        .with_context(context)?
        .iter()
        .map(str::to_string)
        .collect())
}

/// One dispersed parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DispersionSummary {
    /// The parameter as written in `[dispersions]`.
    pub param: String,
    /// Its column in `mc.csv`.
    pub column: String,
    /// What it is drawn from.
    #[serde(flatten)]
    pub distribution: Distribution,
}

/// The re-targeting over the samples (`lvs mc --retarget`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RetargetSummary {
    /// The free parameters' key paths.
    pub free: Vec<String>,
    /// Samples per re-targeting status (`met`, `not_met`, …).
    pub status_counts: BTreeMap<String, usize>,
    /// Fraction of the samples that met every goal.
    pub fraction_met: f64,
    /// Flights per sample, over the samples met.
    pub flights: Statistics,
    /// Each `change_<key path>` column over the samples met.
    pub changes_over_met: BTreeMap<String, Statistics>,
    /// Each `retargeted_<column>` over the samples met.
    pub insertion_over_met: BTreeMap<String, Statistics>,
}

/// `mc_summary.json`. Row 0 of `mc.csv` is the nominal; the statistics are over the
/// samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct McSummary {
    /// Mission name.
    pub mission: String,
    /// Model flown.
    pub dof: Dof,
    /// Seed of the draws.
    pub seed: u64,
    /// Samples (the nominal not counted).
    pub samples: usize,
    /// What was drawn, in the file's order.
    pub dispersions: Vec<DispersionSummary>,
    /// The nominal's insertion columns (`null` where it has none).
    pub nominal: BTreeMap<String, Option<f64>>,
    /// Samples per status.
    pub status_counts: BTreeMap<String, usize>,
    /// Fraction of the samples that reached orbit.
    pub fraction_orbit: f64,
    /// Fraction within the injection accuracy limits.
    pub fraction_within_limits: f64,
    /// Each insertion column and each of [`DELTA_COLUMNS`].
    pub insertion: BTreeMap<String, Statistics>,
    /// Each drawn change, by column.
    pub drawn: BTreeMap<String, Statistics>,
    /// Each of the load columns ([`LOAD_COLUMNS`]: the largest dynamic pressure and q·α of
    /// each sample), over the samples that flew.
    #[serde(default)]
    pub loads: BTreeMap<String, Statistics>,
    /// Closed-loop guidance over the samples, when the mission flies it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub guidance: Option<GuidanceStatistics>,
    /// The re-targeting, when the samples were re-targeted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub retarget: Option<RetargetSummary>,
    /// Each dropped body's impact dispersion, when the falls were flown (`--impacts`; see
    /// [`super::impact_dispersion`]).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub impacts: BTreeMap<String, BodyDispersion>,
}

/// Closed-loop guidance over a Monte Carlo's samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GuidanceStatistics {
    /// Samples whose top stage ended on the target.
    pub on_target: usize,
    /// Samples whose margin ran out: not on the target, and short of propellant.
    pub margin_ran_out: usize,
    /// `margin_ran_out` over the samples.
    pub fraction_margin_ran_out: f64,
    /// Each of [`GUIDANCE_COLUMNS`] (the shortfall, the propellant margin, the navigation
    /// errors at the end of guidance), over the guided samples.
    pub columns: BTreeMap<String, Statistics>,
}

/// `n` of `samples` as a fraction (0 without samples).
fn fraction(n: usize, samples: usize) -> f64 {
    if samples == 0 {
        0.0
    } else {
        n as f64 / samples as f64
    }
}

/// The column of `name` in `headers`.
fn column_of(headers: &[String], name: &str, path: &Path) -> Result<usize> {
    headers
        .iter()
        .position(|h| h == name)
        .with_context(|| format!("{}: no column {name}", path.display()))
}

impl McSummary {
    /// The summary of the finished `mc.csv` at `path`, of `study` flown from `mission`
    /// with `dof` over a planet of `shape`, re-targeted with `problem` when given.
    pub fn of(
        path: &Path,
        study: &MonteCarlo,
        mission: &str,
        shape: &PlanetShape,
        dof: Dof,
        problem: Option<&TargetingProblem>,
    ) -> Result<Self> {
        let headers = read_headers(path)?;
        let impacts = impact_dispersions(path, &headers, shape)?;
        let status_at = column_of(&headers, "status", path)?;
        let within_at = column_of(&headers, "within_limits", path)?;
        let insertion_columns = insertion_columns();
        let nominal_at: Vec<usize> = insertion_columns
            .iter()
            .map(|c| column_of(&headers, c, path))
            .collect::<Result<_>>()?;
        let drawn_names: Vec<String> = study.dispersions.iter().map(|d| d.column_name()).collect();
        let mut columns: Vec<(String, Rows)> = insertion_columns
            .iter()
            .cloned()
            .chain(DELTA_COLUMNS.map(String::from))
            .chain(drawn_names.iter().cloned())
            .chain(LOAD_COLUMNS.map(String::from))
            .map(|c| (c, Rows::Samples))
            .collect();
        // The guidance columns, in a file of a guided mission (files before them lack them).
        let guided_at = headers.iter().position(|h| h == "guidance_on_target");
        let shortfall_at = headers.iter().position(|h| h == "guidance_shortfall_kg");
        if guided_at.is_some() {
            columns.extend(GUIDANCE_COLUMNS.map(|c| (c.to_string(), Rows::Samples)));
        }
        let retarget = problem
            .map(|p| RetargetColumns::of(p, &headers, path))
            .transpose()?;
        if let Some(r) = &retarget {
            columns.extend(r.columns.iter().map(|c| (c.clone(), Rows::SamplesMet)));
        }
        let mut status_counts = BTreeMap::new();
        let mut retarget_counts = BTreeMap::new();
        let mut rows = 0_usize;
        let mut within = 0_usize;
        let mut met = 0_usize;
        let (mut guided, mut on_target, mut ran_out) = (0_usize, 0_usize, 0_usize);
        let mut nominal: BTreeMap<String, Option<f64>> = insertion_columns
            .iter()
            .map(|c| (c.clone(), None))
            .collect();
        let stats = column_statistics(
            path,
            &headers,
            &columns,
            retarget.as_ref().map(|r| r.status_at),
            |row, record| {
                rows += 1;
                let cell = |i: usize| record.get(i).unwrap_or_default();
                if row == 0 {
                    for (c, &i) in insertion_columns.iter().zip(&nominal_at) {
                        nominal.insert(c.clone(), cell(i).parse::<f64>().ok());
                    }
                    return;
                }
                *status_counts
                    .entry(cell(status_at).to_string())
                    .or_default() += 1;
                within += usize::from(cell(within_at) == "true");
                if let (Some(g), Some(s)) = (guided_at, shortfall_at) {
                    let shortfall_kg = cell(s).parse::<f64>().unwrap_or(0.0);
                    match cell(g) {
                        "true" => on_target += 1,
                        "false" => ran_out += usize::from(shortfall_kg > 0.0),
                        _ => {}
                    }
                    guided += usize::from(!cell(g).is_empty());
                }
                if let Some(r) = &retarget {
                    let s = cell(r.status_at);
                    met += usize::from(s == "met");
                    *retarget_counts.entry(s.to_string()).or_default() += 1;
                }
            },
        )?;
        let samples = rows.saturating_sub(1);
        let mut stats = stats.into_iter();
        let mut take =
            |n: usize| -> BTreeMap<String, Statistics> { stats.by_ref().take(n).collect() };
        let insertion = take(insertion_columns.len() + DELTA_COLUMNS.len());
        let drawn = take(drawn_names.len());
        let loads = take(LOAD_COLUMNS.len());
        let guidance = (guided_at.is_some() && guided > 0).then(|| GuidanceStatistics {
            on_target,
            margin_ran_out: ran_out,
            fraction_margin_ran_out: fraction(ran_out, samples),
            columns: take(GUIDANCE_COLUMNS.len()),
        });
        if guided_at.is_some() && guided == 0 {
            take(GUIDANCE_COLUMNS.len());
        }
        let retarget = match (problem, retarget) {
            (Some(p), Some(r)) => {
                let mut flights = take(1);
                Some(RetargetSummary {
                    free: p.free.iter().map(|f| f.path.to_string()).collect(),
                    status_counts: retarget_counts,
                    fraction_met: fraction(met, samples),
                    flights: flights.remove("retarget_flights").unwrap_or_default(),
                    changes_over_met: take(r.changes),
                    insertion_over_met: take(insertion_columns.len()),
                })
            }
            _ => None,
        };
        Ok(Self {
            mission: mission.to_string(),
            dof,
            seed: study.seed,
            samples,
            dispersions: study
                .dispersions
                .iter()
                .map(|d| DispersionSummary {
                    param: d.param.to_string(),
                    column: d.column_name(),
                    distribution: d.distribution,
                })
                .collect(),
            nominal,
            fraction_orbit: fraction(status_counts.get("orbit").copied().unwrap_or(0), samples),
            status_counts,
            fraction_within_limits: fraction(within, samples),
            insertion,
            drawn,
            loads,
            guidance,
            retarget,
            impacts,
        })
    }

    /// As JSON, its keys in alphabetical order at every level (the order the file is
    /// written in).
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).expect("a summary is plain data")
    }
}

/// The re-targeting columns of `mc.csv`: `retarget_status` and the columns whose
/// statistics over the samples met are given, in summary order (`retarget_flights`, the
/// changes, the re-targeted insertion).
struct RetargetColumns {
    status_at: usize,
    columns: Vec<String>,
    changes: usize,
}

impl RetargetColumns {
    fn of(p: &TargetingProblem, headers: &[String], path: &Path) -> Result<Self> {
        let changes: Vec<String> = p
            .free
            .iter()
            .map(|f| format!("change_{}", f.path))
            .collect();
        let mut columns = vec!["retarget_flights".to_string()];
        columns.extend(changes.iter().cloned());
        columns.extend(
            insertion_columns()
                .iter()
                .map(|c| format!("retargeted_{c}")),
        );
        Ok(Self {
            status_at: column_of(headers, "retarget_status", path)?,
            columns,
            changes: changes.len(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_match_numpys_on_one_to_a_hundred() {
        // numpy: mean 50.5, std(ddof=1) 29.011491975882016, percentile 1 and 99 (linear)
        // 1.99 and 99.01.
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        let s = Statistics::of(&v);
        assert_eq!(s.count, 100);
        assert_eq!(s.mean, Some(50.5));
        assert!((s.std.unwrap() - 29.011491975882016).abs() < 1e-12);
        assert!((s.p01.unwrap() - 1.99).abs() < 1e-12);
        assert!((s.p99.unwrap() - 99.01).abs() < 1e-12);
        assert_eq!((s.min, s.max), (Some(1.0), Some(100.0)));
        // No values: only the count, as the file has it.
        let none = serde_json::to_value(Statistics::of(&[])).unwrap();
        assert_eq!(none, serde_json::json!({ "count": 0 }));
        let back: Statistics = serde_json::from_value(none).unwrap();
        assert_eq!(back, Statistics::default());
    }

    /// The statistics as they were computed before streaming: every value sorted.
    fn sorted_reference(values: &[f64]) -> Statistics {
        let n = values.len();
        let mean = values.iter().sum::<f64>() / n as f64;
        let std = if n > 1 {
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let percentile = |p: f64| {
            let (lo, hi, frac) = quantile_position(p, n);
            sorted[lo] + frac * (sorted[hi] - sorted[lo])
        };
        Statistics {
            count: n,
            mean: Some(mean),
            std: Some(std),
            min: Some(sorted[0]),
            p01: Some(percentile(0.01)),
            p99: Some(percentile(0.99)),
            max: Some(sorted[n - 1]),
        }
    }

    #[test]
    fn streamed_statistics_are_the_sorted_ones_bit_for_bit() {
        // A deterministic scramble with ties and negative values.
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let mut values = Vec::new();
        for n in [1_usize, 2, 3, 99, 100, 101, 250, 4_321] {
            values.clear();
            for _ in 0..n {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                values.push(((x % 2_000) as f64 - 1_000.0) * 0.37);
            }
            let streamed = Statistics::of(&values);
            let reference = sorted_reference(&values);
            assert_eq!(format!("{streamed:?}"), format!("{reference:?}"), "n = {n}");
        }
    }
}
