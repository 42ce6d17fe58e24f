//! Case generation: numbered cases, each a list of parameter changes from nominal.
//!
//! A [`CaseSource`] hands out case `i` on demand, so a 100,000-sample Monte Carlo never
//! holds its cases in memory and a resumed study regenerates exactly the cases it skipped.

use lv_core::params::Parameter;

/// One case: changes of parameters from nominal (none, for the nominal case).
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Case number, 0 for the nominal.
    pub index: usize,
    /// What the case is: the parameter name for an OAT case, `nominal`, or `sample`.
    pub label: String,
    /// Each change in the parameter's unit (per cent for Isp, s, kg, deg, or the key path's
    /// field unit).
    pub changes: Vec<(Parameter, f64)>,
}

impl Case {
    /// The nominal case, number 0.
    pub fn nominal() -> Self {
        Self {
            index: 0,
            label: "nominal".into(),
            changes: Vec::new(),
        }
    }
}

/// Numbered cases `0..len()`, case 0 being the nominal; `case(i)` depends on `i` alone.
pub trait CaseSource: Sync {
    /// Number of cases, the nominal included.
    fn len(&self) -> usize;
    /// Case `index` (< `len()`).
    fn case(&self, index: usize) -> Case;
    /// No cases at all.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A list of cases held in memory (an OAT study).
impl CaseSource for Vec<Case> {
    fn len(&self) -> usize {
        self.as_slice().len()
    }
    fn case(&self, index: usize) -> Case {
        self[index].clone()
    }
}

/// `steps` evenly spaced values from `from` to `to` inclusive (the middle one lands on 0
/// exactly when the range is symmetric and `steps` is odd).
pub fn linspace(from: f64, to: f64, steps: usize) -> Vec<f64> {
    if steps <= 1 {
        return vec![from];
    }
    let n = (steps - 1) as f64;
    (0..steps)
        .map(|i| {
            if i + 1 == steps {
                to
            } else {
                from + (to - from) * i as f64 / n
            }
        })
        .collect()
}

/// The OAT study: the nominal case, then every value of every parameter in the order given,
/// one parameter changed at a time.
pub fn oat_cases(sweeps: &[(Parameter, Vec<f64>)]) -> Vec<Case> {
    let mut cases = vec![Case::nominal()];
    for (p, deltas) in sweeps {
        for d in deltas {
            cases.push(Case {
                index: cases.len(),
                label: p.to_string(),
                changes: vec![(p.clone(), *d)],
            });
        }
    }
    cases
}

#[cfg(test)]
mod tests {
    use super::*;
    use lv_core::params::NamedParam;

    #[test]
    fn grid_ends_exactly_and_centres_on_zero() {
        let v = linspace(-4.0, 4.0, 21);
        assert_eq!(v[0], -4.0);
        assert_eq!(v[20], 4.0);
        assert_eq!(v[10], 0.0);
        let cases = oat_cases(&[(
            Parameter::Named(NamedParam::Glow),
            linspace(-100.0, 50.0, 3),
        )]);
        assert_eq!(cases.len(), 4);
        assert!(cases[0].changes.is_empty());
        assert_eq!(cases[3].index, 3);
        assert_eq!(cases[3].label, "glow");
        assert_eq!(cases.case(3).changes[0].1, 50.0);
    }
}
