//! `mc_summary.json`: the statistics of a Monte Carlo, computed from its finished `mc.csv`
//! (so that a resumed run reports the same as one run whole), written by `lvs mc` and read
//! back by `lvs report`.

use super::StudyTable;
use anyhow::Result;
use lv_core::dynamics::Dof;
use lv_core::params::Distribution;
use lv_sens::problem::TargetingProblem;
use lv_sens::record::insertion_columns;
use lv_sens::MonteCarlo;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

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
    /// The statistics of `values`.
    pub fn of(values: &[f64]) -> Self {
        if values.is_empty() {
            return Self::default();
        }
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
            let x = p * (n - 1) as f64;
            let (lo, frac) = (x.floor() as usize, x - x.floor());
            let hi = (lo + 1).min(n - 1);
            sorted[lo] + frac * (sorted[hi] - sorted[lo])
        };
        Self {
            count: n,
            mean: Some(mean),
            std: Some(std),
            min: Some(sorted[0]),
            p01: Some(percentile(0.01)),
            p99: Some(percentile(0.99)),
            max: Some(sorted[n - 1]),
        }
    }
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
    /// The re-targeting, when the samples were re-targeted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub retarget: Option<RetargetSummary>,
}

/// Samples per value of a text column, row 0 (the nominal) left out.
fn counts(values: &[&str]) -> BTreeMap<String, usize> {
    let mut counts = BTreeMap::new();
    for s in values.iter().skip(1) {
        *counts.entry(s.to_string()).or_default() += 1;
    }
    counts
}

/// `n` of `samples` as a fraction (0 without samples).
fn fraction(n: usize, samples: usize) -> f64 {
    if samples == 0 {
        0.0
    } else {
        n as f64 / samples as f64
    }
}

impl McSummary {
    /// The summary of the finished `mc.csv` in `t`, of `study` flown from `mission` with
    /// `dof`, re-targeted with `problem` when given.
    pub fn of(
        t: &StudyTable,
        study: &MonteCarlo,
        mission: &str,
        dof: Dof,
        problem: Option<&TargetingProblem>,
    ) -> Result<Self> {
        let status = t.texts("status")?;
        let samples = status.len().saturating_sub(1);
        let column = |name: &str| -> Result<Statistics> {
            let values: Vec<f64> = t.numbers(name)?.into_iter().skip(1).flatten().collect();
            Ok(Statistics::of(&values))
        };
        let columns = insertion_columns();
        let mut insertion = BTreeMap::new();
        for name in columns.iter().map(String::as_str).chain(DELTA_COLUMNS) {
            insertion.insert(name.to_string(), column(name)?);
        }
        let mut drawn = BTreeMap::new();
        for d in &study.dispersions {
            drawn.insert(d.column_name(), column(&d.column_name())?);
        }
        let status_counts = counts(&status);
        let within = t
            .flags("within_limits")?
            .into_iter()
            .skip(1)
            .filter(|w| *w)
            .count();
        let mut nominal = BTreeMap::new();
        for c in &columns {
            nominal.insert(c.clone(), t.numbers(c)?.first().copied().flatten());
        }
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
            retarget: problem.map(|p| RetargetSummary::of(t, p)).transpose()?,
        })
    }

    /// As JSON, its keys in alphabetical order at every level (the order the file is
    /// written in).
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).expect("a summary is plain data")
    }
}

impl RetargetSummary {
    /// The re-targeting columns of `t` (status counts, the fraction met, and the
    /// statistics of each free parameter's change and of the re-targeted insertion over
    /// the samples met).
    fn of(t: &StudyTable, p: &TargetingProblem) -> Result<Self> {
        let status = t.texts("retarget_status")?;
        let met: Vec<bool> = status.iter().map(|s| *s == "met").collect();
        let over_met = |name: &str| -> Result<Statistics> {
            let values: Vec<f64> = t
                .numbers(name)?
                .into_iter()
                .zip(&met)
                .skip(1)
                .filter(|(_, m)| **m)
                .filter_map(|(v, _)| v)
                .collect();
            Ok(Statistics::of(&values))
        };
        let samples = status.len().saturating_sub(1);
        let mut changes_over_met = BTreeMap::new();
        for f in &p.free {
            let column = format!("change_{}", f.path);
            changes_over_met.insert(column.clone(), over_met(&column)?);
        }
        let mut insertion_over_met = BTreeMap::new();
        for c in insertion_columns() {
            let column = format!("retargeted_{c}");
            insertion_over_met.insert(column.clone(), over_met(&column)?);
        }
        Ok(Self {
            free: p.free.iter().map(|f| f.path.to_string()).collect(),
            status_counts: counts(&status),
            fraction_met: fraction(met.iter().skip(1).filter(|m| **m).count(), samples),
            flights: over_met("retarget_flights")?,
            changes_over_met,
            insertion_over_met,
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
}
