//! Vehicle models: propulsion, mass properties and aerodynamic tables (stages, control
//! effectors (TVC, RCS, fins) and the mission-file vehicle follow). Each takes SI inputs, returns SI outputs.

pub mod aero;
pub mod aerodynamics;
pub mod booster;
pub mod budget;
pub mod control;
pub mod fins;
pub mod liquid;
pub mod mass;
pub mod motor;
pub mod phase_budget;
pub mod stage;
pub mod tables;

pub use aero::{
    AeroCoefficients, AeroGrid, AeroLookup, AeroTable, CoefficientAxes, DampingDerivatives,
};
pub use aerodynamics::{tumbling_cylinder_drag, AeroLoads, Aerodynamics, DragOnly, TUMBLING_CD};
pub use booster::{BoosterGroup, BoosterJettison};
pub use budget::StageBudget;
pub use control::{ControlLimits, TvcKind};
pub use fins::Fins;
pub use liquid::{CutoffCondition, LiquidEngine, RestartBurn, Throttle};
pub use mass::{MassProperties, MassTable, PropellantGrain, PropellantTank};
pub use motor::{Propulsion, SolidMotor, ThrustShape};
pub use phase_budget::PhaseBudget;
pub use stage::{numbered, Fairing, Stage, StageMassModel, StageNumber, Vehicle};

/// Standard gravity g0 used in Isp·g0, m/s² (exact by definition, CGPM 1901).
pub const G0_M_S2: f64 = 9.806_65;

/// Index `i` of the first pair with `xs[i + 1]` not strictly greater than `xs[i]` (NaN
/// included), for checking table axes.
pub(crate) fn first_non_increasing(xs: &[f64]) -> Option<usize> {
    xs.windows(2)
        .position(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
}

/// Index `i` of the interval `[axis[i], axis[i + 1]]` that holds `x` on a strictly
/// increasing axis of two or more nodes, clamped to the first and last intervals.
pub(crate) fn interval_index(axis: &[f64], x: f64) -> usize {
    let interior = &axis[1..axis.len() - 1];
    // The count of interior nodes at or below `x` (none for NaN). On a short axis (an
    // aerodynamic table's 9 to 22 Mach, α and β nodes) counted without branches: the
    // compares cost less than a search's steps. On a long one (a mass or atmosphere table
    // of hundreds of rows) the standard library's binary search, whose halving step is a
    // conditional move: log₂ n compares, 24 ns rather than 180 ns at 915 rows on this
    // project's machine (the two break even near 40 nodes).
    if interior.len() <= LINEAR_SEARCH_MAX_NODES {
        interior.iter().map(|&a| usize::from(x >= a)).sum()
    } else {
        interior.partition_point(|&a| a <= x)
    }
}

/// The most interior nodes [`interval_index`] counts one by one.
const LINEAR_SEARCH_MAX_NODES: usize = 32;

#[cfg(test)]
mod tests {
    use super::interval_index;
    use proptest::prelude::*;

    /// The interval by its definition: the last `i` with `axis[i] <= x`, clamped to the
    /// first and last intervals (0 for NaN).
    fn by_definition(axis: &[f64], x: f64) -> usize {
        let last = axis.len() - 2;
        (1..=last).rev().find(|&i| axis[i] <= x).unwrap_or(0)
    }

    proptest! {
        /// Both ways of finding the interval (counted on short axes, searched on long ones)
        /// give its definition's index, at the nodes, between them, outside the axis and for
        /// the values that are not numbers.
        #[test]
        fn interval_index_is_the_last_node_at_or_below(
            steps in prop::collection::vec(1e-3f64..10.0, 1..300),
            start in -1e3f64..1e3,
            probe in 0usize..1000,
            fraction in 0.0f64..1.0,
        ) {
            let mut axis = vec![start];
            for s in &steps {
                axis.push(axis.last().unwrap() + s);
            }
            let k = probe % axis.len();
            let next = axis.get(k + 1).copied().unwrap_or(axis[k] + 1.0);
            let span = axis[axis.len() - 1] - axis[0];
            for x in [
                axis[k],
                axis[k] + fraction * (next - axis[k]),
                axis[0] - 1.0 - span * fraction,
                axis[axis.len() - 1] + 1.0 + span * fraction,
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ] {
                prop_assert_eq!(interval_index(&axis, x), by_definition(&axis, x), "x = {}", x);
            }
        }
    }
}
