//! The integrator on problems with known solutions: exponential decay, the harmonic
//! oscillator and a Kepler orbit (order of each method and of its dense output, the error
//! estimate against the true error, event times, the controller's limits).

use super::*;
use std::cell::Cell;
use std::convert::Infallible;
use std::f64::consts::PI;

type V<const N: usize> = SVector<f64, N>;

/// y' = −y: y = e^{−t}.
struct Decay;
impl OdeSystem<1> for Decay {
    type Aux = ();
    type Error = Infallible;
    fn derivative(&self, _t: f64, y: &V<1>) -> Result<(V<1>, ()), Infallible> {
        Ok((-y, ()))
    }
}

/// x'' = −x: x = cos t, v = −sin t from (1, 0).
struct Oscillator;
impl OdeSystem<2> for Oscillator {
    type Aux = ();
    type Error = Infallible;
    fn derivative(&self, _t: f64, y: &V<2>) -> Result<(V<2>, ()), Infallible> {
        Ok((V::<2>::new(y[1], -y[0]), ()))
    }
}

/// The planar two-body problem, μ = 1: (x, y, vx, vy). Counts its evaluations.
struct Kepler {
    evaluations: Cell<usize>,
}
impl OdeSystem<4> for Kepler {
    type Aux = ();
    type Error = Infallible;
    fn derivative(&self, _t: f64, s: &V<4>) -> Result<(V<4>, ()), Infallible> {
        self.evaluations.set(self.evaluations.get() + 1);
        let r3 = (s[0] * s[0] + s[1] * s[1]).powf(1.5);
        Ok((V::<4>::new(s[2], s[3], -s[0] / r3, -s[1] / r3), ()))
    }
}

/// An orbit of semi-major axis 1 and eccentricity `e`, starting at periapsis; period 2π.
fn kepler_start(e: f64) -> V<4> {
    V::<4>::new(1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt())
}

fn kepler_energy(s: &V<4>) -> f64 {
    0.5 * (s[2] * s[2] + s[3] * s[3]) - 1.0 / (s[0] * s[0] + s[1] * s[1]).sqrt()
}

/// Fixed steps of `h` from (0, `y0`) to `t_end` (a multiple of `h`).
fn fly_fixed<S: OdeSystem<N, Aux = ()>, const N: usize>(
    system: &S,
    method: Method,
    y0: V<N>,
    t_end: f64,
    h: f64,
) -> V<N>
where
    S::Error: std::fmt::Debug,
{
    let n = (t_end / h).round() as usize;
    let mut p = Point::at(system, 0.0, y0).unwrap();
    for _ in 0..n {
        p = step_fixed(system, method, &p, h).unwrap().end;
    }
    p.y
}

fn options<const N: usize>(rtol: f64, atol: f64) -> StepOptions<N> {
    StepOptions {
        relative_tolerance: rtol,
        absolute_tolerance: V::<N>::repeat(atol),
        min_step_s: 1e-10,
        max_step_s: 1.0,
        max_attempts: 50,
        accept_at_min_step: false,
    }
}

/// The observed order from errors at steps h and h/2.
fn observed_order(e_h: f64, e_half: f64) -> f64 {
    (e_h / e_half).log2()
}

#[test]
fn each_method_converges_at_its_order_on_decay_and_kepler() {
    for (method, order) in [(Method::Rk4, 4.0), (Method::DormandPrince54, 5.0)] {
        assert_eq!(f64::from(method.order()), order);
        let decay_error = |h: f64| {
            (fly_fixed(&Decay, method, V::<1>::new(1.0), 1.0, h)[0] - (-1.0f64).exp()).abs()
        };
        let p = observed_order(decay_error(0.1), decay_error(0.05));
        assert!((p - order).abs() < 0.15, "{method:?} on decay: order {p}");
        let kepler = Kepler {
            evaluations: Cell::new(0),
        };
        let kepler_error = |n: usize| {
            let y = fly_fixed(
                &kepler,
                method,
                kepler_start(0.3),
                2.0 * PI,
                2.0 * PI / n as f64,
            );
            (y - kepler_start(0.3)).norm()
        };
        let p = observed_order(kepler_error(400), kepler_error(800));
        assert!((p - order).abs() < 0.15, "{method:?} on Kepler: order {p}");
    }
}

#[test]
fn rk4_written_out_is_its_tableau_bit_for_bit() {
    let kepler = Kepler {
        evaluations: Cell::new(0),
    };
    let mut p = Point::at(&kepler, 0.3, kepler_start(0.6)).unwrap();
    for h in [0.01, 0.1, 0.37, 1.0] {
        let fast = rk4_attempt(&kepler, &p, h).unwrap();
        let (general, error) = tableau_attempt(&kepler, Method::Rk4, &p, h).unwrap();
        assert!(error.is_none());
        assert_eq!(fast.end, general.end, "h = {h}");
        assert_eq!(
            fast.interpolate(p.t_s + 0.3 * h),
            general.interpolate(p.t_s + 0.3 * h)
        );
        p = fast.end;
    }
}

#[test]
fn the_error_estimate_is_the_embedded_solutions_true_error() {
    // One step from y = 1: the estimate is y5 − y4, and y5 is an order more accurate, so
    // the estimate tends to y4's true error as the step shrinks (ratio 1 + O(h)).
    let mut departures = Vec::new();
    for h in [0.1, 0.05, 0.025] {
        let start = Point::at(&Decay, 0.0, V::<1>::new(1.0)).unwrap();
        let (step, error) = attempt(&Decay, Method::DormandPrince54, &start, h).unwrap();
        let estimate = error.unwrap()[0];
        let y5 = step.end.y[0];
        let y4 = y5 - estimate;
        let exact = (-h).exp();
        let ratio = estimate.abs() / (y4 - exact).abs();
        assert!((y5 - exact).abs() < 0.1 * estimate.abs(), "h = {h}");
        departures.push((ratio - 1.0).abs());
    }
    assert!(departures[2] < 0.01, "{departures:?}");
    for pair in departures.windows(2) {
        let halving = pair[0] / pair[1];
        assert!((1.7..2.3).contains(&halving), "{departures:?}");
    }
    // And on the oscillator it scales as h⁵ (the embedded order plus one).
    let estimate = |h: f64| {
        let start = Point::at(&Oscillator, 0.0, V::<2>::new(1.0, 0.0)).unwrap();
        attempt(&Oscillator, Method::DormandPrince54, &start, h)
            .unwrap()
            .1
            .unwrap()
            .norm()
    };
    let p = observed_order(estimate(0.2), estimate(0.1));
    assert!((p - 5.0).abs() < 0.2, "estimate scales as h^{p}");
}

#[test]
fn the_dense_output_is_exact_at_the_ends_and_of_the_interpolation_order() {
    // Hermite interpolation is third order (local error h⁴), Shampine's fourth (h⁵).
    for (method, local_order) in [(Method::Rk4, 4.0), (Method::DormandPrince54, 5.0)] {
        let mid_error = |h: f64| {
            let start = Point::at(&Oscillator, 0.0, V::<2>::new(1.0, 0.0)).unwrap();
            let step = step_fixed(&Oscillator, method, &start, h).unwrap();
            assert_eq!(step.interpolate(0.0), start.y);
            assert!((step.interpolate(h) - step.end.y).norm() < 1e-15);
            let t = 0.37 * h;
            (step.interpolate(t) - V::<2>::new(t.cos(), -t.sin())).norm()
        };
        let p = observed_order(mid_error(0.4), mid_error(0.2));
        assert!(
            (p - local_order).abs() < 0.3,
            "{method:?}: dense output error scales as h^{p}"
        );
    }
}

/// Every upward sign change of `g` over (0, `t_end`), located on the dense output of
/// adaptive (Dormand–Prince) or fixed (RK4) steps.
fn crossings<S: OdeSystem<N, Aux = (), Error = Infallible>, const N: usize>(
    system: &S,
    method: Method,
    y0: V<N>,
    t_end: f64,
    g: impl Fn(&V<N>) -> f64,
) -> Vec<f64> {
    let opts = options::<N>(1e-12, 1e-14);
    let mut p = Point::at(system, 0.0, y0).unwrap();
    let mut h = 0.01;
    let mut found = Vec::new();
    while p.t_s < t_end {
        let step = match method {
            Method::Rk4 => step_fixed(system, method, &p, h).unwrap(),
            Method::DormandPrince54 => {
                let AdaptiveStep { step, report } =
                    step_adaptive(system, method, &p, h, &opts).unwrap();
                h = report.h_next_s;
                step
            }
        };
        let (g0, g1) = (g(&p.y), g(&step.end.y));
        if g0 < 0.0 && g1 >= 0.0 {
            let c = locate_crossing(
                |t| Ok::<_, Infallible>(g(&step.interpolate(t))),
                (step.t0_s, g0),
                (step.t1_s(), g1),
                1e-13,
            )
            .unwrap();
            assert!(g(&step.interpolate(c.t_below_s)) < 0.0);
            assert!(g(&step.interpolate(c.t_at_or_above_s)) >= 0.0);
            assert!(c.t_at_or_above_s - c.t_below_s <= 1e-13);
            found.push(c.t_at_or_above_s);
        }
        p = step.end;
    }
    found
}

#[test]
fn event_times_on_the_oscillator_to_a_nanosecond() {
    // x = cos t falls through zero at π/2, 5π/2, …: g = −x rises through zero there.
    for method in [Method::Rk4, Method::DormandPrince54] {
        let times = crossings(&Oscillator, method, V::<2>::new(1.0, 0.0), 10.0, |y| -y[0]);
        assert_eq!(times.len(), 2, "{method:?}");
        for (t, exact) in times.iter().zip([PI / 2.0, 5.0 * PI / 2.0]) {
            assert!((t - exact).abs() < 1e-9, "{method:?}: {t} vs {exact}");
        }
    }
}

#[test]
fn apoapsis_times_of_a_kepler_orbit_to_a_nanosecond() {
    // Radial velocity r·v falls through zero at apoapsis, t = π, 3π, 5π (period 2π).
    let kepler = Kepler {
        evaluations: Cell::new(0),
    };
    let start = kepler_start(0.5);
    let times = crossings(&kepler, Method::DormandPrince54, start, 6.0 * PI, |s| {
        -(s[0] * s[2] + s[1] * s[3])
    });
    assert_eq!(times.len(), 3);
    for (t, exact) in times.iter().zip([PI, 3.0 * PI, 5.0 * PI]) {
        assert!((t - exact).abs() < 1e-9, "{t} vs {exact}");
    }
}

#[test]
fn the_adaptive_step_meets_its_tolerance_and_conserves_kepler_energy() {
    let mut errors: Vec<f64> = Vec::new();
    for rtol in [1e-6, 1e-9, 1e-12] {
        let kepler = Kepler {
            evaluations: Cell::new(0),
        };
        let opts = options::<4>(rtol, rtol);
        let mut p = Point::at(&kepler, 0.0, kepler_start(0.5)).unwrap();
        // A first trial far too long: it must be rejected, not taken.
        let mut h: f64 = 3.0;
        let mut rejections = 0;
        let t_end = 2.0 * PI;
        while p.t_s < t_end {
            let AdaptiveStep { step, report } = step_adaptive(
                &kepler,
                Method::DormandPrince54,
                &p,
                h.min(t_end - p.t_s),
                &opts,
            )
            .unwrap();
            assert!(report.error_norm <= 1.0);
            rejections += report.attempts - 1;
            h = report.h_next_s;
            p = step.end;
        }
        assert!(rejections > 0);
        let position_error = (p.y - kepler_start(0.5)).norm();
        let energy_error = (kepler_energy(&p.y) - kepler_energy(&kepler_start(0.5))).abs();
        // The energy error stays at the local tolerance; the position error (mostly phase,
        // which grows along the orbit) below a thousand, and falls with the tolerance.
        assert!(energy_error < 10.0 * rtol, "rtol {rtol}: {energy_error}");
        assert!(
            position_error < 1000.0 * rtol,
            "rtol {rtol}: {position_error}"
        );
        if let Some(previous) = errors.last() {
            assert!(
                position_error < 2e-3 * previous,
                "{errors:?}, {position_error}"
            );
        }
        errors.push(position_error);
    }
}

#[test]
fn dormand_prince_reuses_its_last_stage() {
    // Six new evaluations per accepted first attempt (first same as last), and the end
    // point's derivative is the system's at the end state.
    let kepler = Kepler {
        evaluations: Cell::new(0),
    };
    let start = Point::at(&kepler, 0.0, kepler_start(0.1)).unwrap();
    kepler.evaluations.set(0);
    let AdaptiveStep { step, report } = step_adaptive(
        &kepler,
        Method::DormandPrince54,
        &start,
        1e-3,
        &options(1e-6, 1e-6),
    )
    .unwrap();
    assert_eq!(report.attempts, 1);
    assert_eq!(kepler.evaluations.get(), 6);
    assert_eq!(
        step.end.dy,
        kepler.derivative(step.end.t_s, &step.end.y).unwrap().0
    );
    // RK4 has no stage at the end: three new stages and the end's derivative.
    kepler.evaluations.set(0);
    step_fixed(&kepler, Method::Rk4, &start, 1e-3).unwrap();
    assert_eq!(kepler.evaluations.get(), 4);
}

/// Rotation on the unit circle, with the post-step hook projecting back onto it.
struct UnitCircle;
impl OdeSystem<2> for UnitCircle {
    type Aux = ();
    type Error = Infallible;
    fn derivative(&self, _t: f64, y: &V<2>) -> Result<(V<2>, ()), Infallible> {
        Ok((V::<2>::new(-y[1], y[0]), ()))
    }
    fn post_step(&self, y: &mut V<2>) {
        *y /= y.norm();
    }
}

#[test]
fn the_post_step_hook_applies_to_every_new_state() {
    let mut p = Point::at(&UnitCircle, 0.0, V::<2>::new(1.0, 0.0)).unwrap();
    for _ in 0..1000 {
        let end = step_fixed(&UnitCircle, Method::Rk4, &p, 0.3).unwrap().end;
        assert!((end.y.norm() - 1.0).abs() < 1e-15);
        assert_eq!(end.dy, UnitCircle.derivative(end.t_s, &end.y).unwrap().0);
        p = end;
    }
}

/// y' = −10⁶ y: stiff, so an explicit method needs steps below 2.8 µs.
struct Stiff;
impl OdeSystem<1> for Stiff {
    type Aux = ();
    type Error = Infallible;
    fn derivative(&self, _t: f64, y: &V<1>) -> Result<(V<1>, ()), Infallible> {
        Ok((-1e6 * y, ()))
    }
}

#[test]
fn the_controller_stops_at_its_limits_and_refuses_a_method_without_estimate() {
    let start = Point::at(&Stiff, 0.0, V::<1>::new(1.0)).unwrap();
    let mut opts = options::<1>(1e-9, 1e-12);
    opts.min_step_s = 1e-3;
    assert!(matches!(
        step_adaptive(&Stiff, Method::DormandPrince54, &start, 1.0, &opts),
        Err(StepError::BelowMinimumStep { h_s, .. }) if h_s == 1e-3
    ));
    // Or, when told to, takes the step at the shortest length and says it missed.
    opts.accept_at_min_step = true;
    let report = step_adaptive(&Stiff, Method::DormandPrince54, &start, 1.0, &opts)
        .expect("accepted at the minimum step")
        .report;
    assert_eq!(report.h_s, 1e-3);
    assert!(!report.tolerance_met && report.error_norm > 1.0);
    opts.accept_at_min_step = false;
    opts.min_step_s = 1e-12;
    opts.max_attempts = 2;
    assert!(matches!(
        step_adaptive(&Stiff, Method::DormandPrince54, &start, 1.0, &opts),
        Err(StepError::TooManyAttempts { attempts: 2, .. })
    ));
    assert!(matches!(
        step_adaptive(&Stiff, Method::Rk4, &start, 1.0, &opts),
        Err(StepError::NoErrorEstimate {
            method: Method::Rk4
        })
    ));
}

#[test]
fn the_root_finder_keeps_its_bracket_and_converges_fast() {
    let evaluations = Cell::new(0);
    let g = |t: f64| {
        evaluations.set(evaluations.get() + 1);
        Ok::<_, Infallible>(t * t * t - 2.0)
    };
    let c = locate_crossing(g, (0.0, -2.0), (2.0, 6.0), 1e-12).unwrap();
    let root = 2f64.cbrt();
    assert!(c.t_below_s < root && root <= c.t_at_or_above_s + 1e-15);
    assert!(c.t_at_or_above_s - c.t_below_s <= 1e-12);
    assert!(evaluations.get() < 40, "{} evaluations", evaluations.get());
    // A flat root (fifth power) defeats plain regula falsi; the bracket still closes.
    let c = locate_crossing(
        |t: f64| Ok::<_, Infallible>((t - 0.3).powi(5)),
        (0.0, -(0.3f64.powi(5))),
        (1.0, 0.7f64.powi(5)),
        1e-12,
    )
    .unwrap();
    assert!(c.t_below_s < 0.3 && 0.3 <= c.t_at_or_above_s);
    assert!(c.t_at_or_above_s - c.t_below_s <= 1e-12);
    // Errors of the function are passed on.
    let failed = locate_crossing(|_| Err("no"), (0.0, -1.0), (1.0, 1.0), 1e-9);
    assert_eq!(failed, Err("no"));
}

/// y' = −y, defined only for y ≥ 0.5 (an atmosphere's floor, say): a trial stage below it
/// fails.
struct DecayAboveFloor;
impl OdeSystem<1> for DecayAboveFloor {
    type Aux = ();
    type Error = &'static str;
    fn derivative(&self, _t: f64, y: &V<1>) -> Result<(V<1>, ()), &'static str> {
        if y[0] < 0.5 {
            return Err("below the floor");
        }
        Ok((-y, ()))
    }
}

#[test]
fn a_trial_step_that_leaves_the_model_is_shortened_not_fatal() {
    // From y = 1 a step of 2 s reaches y < 0.5 in its stages: the controller shortens it
    // (as a step with too large an error) and takes a step that stays inside, with the
    // solution's accuracy.
    let start = Point::at(&DecayAboveFloor, 0.0, V::<1>::new(1.0)).unwrap();
    let mut opts = options::<1>(1e-10, 1e-12);
    opts.max_step_s = 10.0;
    let taken = step_adaptive(
        &DecayAboveFloor,
        Method::DormandPrince54,
        &start,
        2.0,
        &opts,
    )
    .expect("a shorter step");
    let h = taken.report.h_s;
    assert!(h < 0.69 && taken.report.attempts > 1, "{:?}", taken.report);
    assert!((taken.step.end.y[0] - (-h).exp()).abs() < 1e-9);
    // At the shortest step the model's own error is the answer.
    opts.min_step_s = 2.0;
    assert_eq!(
        step_adaptive(
            &DecayAboveFloor,
            Method::DormandPrince54,
            &start,
            2.0,
            &opts
        ),
        Err(StepError::System("below the floor"))
    );
}
