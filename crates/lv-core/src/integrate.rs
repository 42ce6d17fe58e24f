//! Explicit Runge–Kutta integration, independent of what is integrated.
//!
//! A [`Method`] is a Butcher tableau: classical fourth-order Runge–Kutta (the paper's
//! fixed-step method) and Dormand–Prince 5(4) with its embedded error estimate.
//! [`step_fixed`] takes one step of a given length; [`step_adaptive`] repeats a step until
//! its error estimate meets [`StepOptions`] and proposes the next step ([`StepReport`]).
//! Every [`Step`] carries its dense output ([`Step::interpolate`]), and [`locate_crossing`]
//! finds where a function of the state changes sign on it (the Illinois method), the same
//! for fixed and adaptive steps.
//!
//! The integrated system ([`OdeSystem`]) supplies the derivative, whatever it computes along
//! with it (`Aux`), and a hook applied to every new state (the flight's dynamics scale the
//! attitude quaternion back to unit length there). Nothing here knows of vehicles or
//! missions. Times are in seconds; the state's units are the system's.

use nalgebra::SVector;

/// A system of ordinary differential equations y' = f(t, y) of dimension `N`.
pub trait OdeSystem<const N: usize> {
    /// What the system computes along with the derivative (forces, air data…).
    type Aux;
    /// Why the derivative could not be evaluated.
    type Error;

    /// The derivative at time `t_s` (s) and state `y`, with the quantities computed on the
    /// way.
    fn derivative(
        &self,
        t_s: f64,
        y: &SVector<f64, N>,
    ) -> Result<(SVector<f64, N>, Self::Aux), Self::Error>;

    /// The derivative alone, for a stage whose quantities no one reads. By default the
    /// derivative's, its quantities dropped; a system that can skip computing them
    /// overrides it (they must be the same bits).
    fn rate(&self, t_s: f64, y: &SVector<f64, N>) -> Result<SVector<f64, N>, Self::Error> {
        match self.derivative(t_s, y) {
            Ok((dy, _)) => Ok(dy),
            Err(e) => Err(e),
        }
    }

    /// The point at time `t_s` (s) and state `y`: the state with its derivative and
    /// quantities. By default built from [`Self::derivative`]; a system whose quantities
    /// are large may build it where the caller keeps it (the same bits).
    fn point(&self, t_s: f64, y: SVector<f64, N>) -> Result<Point<N, Self::Aux>, Self::Error> {
        let (dy, aux) = self.derivative(t_s, &y)?;
        Ok(Point { t_s, y, dy, aux })
    }

    /// Applied to every new state (the end of a step, an interpolated state) before its
    /// derivative is evaluated: a projection back onto an invariant. Nothing by default.
    fn post_step(&self, _y: &mut SVector<f64, N>) {}
}

/// A state with its derivative and the system's quantities there.
#[derive(Debug, Clone, PartialEq)]
pub struct Point<const N: usize, A> {
    /// Time, s.
    pub t_s: f64,
    /// State.
    pub y: SVector<f64, N>,
    /// Derivative at (`t_s`, `y`).
    pub dy: SVector<f64, N>,
    /// The system's quantities at (`t_s`, `y`).
    pub aux: A,
}

impl<const N: usize, A> Point<N, A> {
    /// Evaluates the derivative of `system` at (`t_s`, `y`).
    #[inline]
    pub fn at<S>(system: &S, t_s: f64, y: SVector<f64, N>) -> Result<Self, S::Error>
    where
        S: OdeSystem<N, Aux = A>,
    {
        system.point(t_s, y)
    }
}

/// Most stages of any method here.
const MAX_STAGES: usize = 7;

/// How a method's step is interpolated between its ends.
#[derive(Debug, Clone, Copy, PartialEq)]
enum DenseOutput {
    /// Cubic Hermite on the end states and derivatives (third order).
    Hermite,
    /// Shampine's fourth-order continuous extension of Dormand–Prince 5(4) (Hairer, Nørsett
    /// & Wanner, Solving ODEs I, 2nd ed., §II.6, Eq. 6.12, with the coefficients of their
    /// code DOPRI5), the weights `d` of stages 1–7.
    Shampine([f64; MAX_STAGES]),
}

/// The embedded solution of a pair, as the error estimate uses it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Embedded {
    /// Its order.
    order: u32,
    /// Weights of the error estimate: solution minus embedded solution.
    error_weights: [f64; MAX_STAGES],
}

/// A Butcher tableau with what the stepper needs to know of it.
#[derive(Debug, Clone, PartialEq)]
struct Tableau {
    stages: usize,
    /// Stage times as fractions of the step.
    c: [f64; MAX_STAGES],
    /// Stage weights, row i for stage i.
    a: [[f64; MAX_STAGES]; MAX_STAGES],
    /// Solution weights, over `b_divisor` (RK4's 1, 2, 2, 1 over 6 keep its arithmetic).
    b: [f64; MAX_STAGES],
    b_divisor: f64,
    /// The embedded solution of the error estimate, when there is one.
    embedded: Option<Embedded>,
    /// Order of the solution.
    order: u32,
    /// First same as last: the last stage is the derivative at the solution.
    fsal: bool,
    dense: DenseOutput,
}

/// Classical fourth-order Runge–Kutta (Hairer, Nørsett & Wanner, Table 1.2, right).
const RK4: Tableau = Tableau {
    stages: 4,
    c: [0.0, 0.5, 0.5, 1.0, 0.0, 0.0, 0.0],
    a: [
        [0.0; MAX_STAGES],
        [0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        [0.0; MAX_STAGES],
        [0.0; MAX_STAGES],
        [0.0; MAX_STAGES],
    ],
    b: [1.0, 2.0, 2.0, 1.0, 0.0, 0.0, 0.0],
    b_divisor: 6.0,
    embedded: None,
    order: 4,
    fsal: false,
    dense: DenseOutput::Hermite,
};

/// Fifth-order solution weights of Dormand–Prince 5(4).
const DORMAND_PRINCE_54_B: [f64; MAX_STAGES] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];

/// Dormand–Prince 5(4) (Dormand & Prince 1980; Hairer, Nørsett & Wanner, Table 5.2).
const DORMAND_PRINCE_54: Tableau = Tableau {
    stages: 7,
    c: [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0],
    a: [
        [0.0; MAX_STAGES],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
            0.0,
        ],
        // First same as last: the last stage is taken at the solution.
        DORMAND_PRINCE_54_B,
    ],
    b: DORMAND_PRINCE_54_B,
    b_divisor: 1.0,
    embedded: Some(Embedded {
        order: 4,
        // b − b̂, b̂ = (5179/57600, 0, 7571/16695, 393/640, −92097/339200, 187/2100, 1/40).
        error_weights: [
            71.0 / 57600.0,
            0.0,
            -71.0 / 16695.0,
            71.0 / 1920.0,
            -17253.0 / 339200.0,
            22.0 / 525.0,
            -1.0 / 40.0,
        ],
    }),
    order: 5,
    fsal: true,
    dense: DenseOutput::Shampine([
        -12715105075.0 / 11282082432.0,
        0.0,
        87487479700.0 / 32700410799.0,
        -10690763975.0 / 1880347072.0,
        701980252875.0 / 199316789632.0,
        -1453857185.0 / 822651844.0,
        69997945.0 / 29380423.0,
    ]),
};

/// An explicit Runge–Kutta method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Classical fourth-order Runge–Kutta: four evaluations a step, no error estimate,
    /// cubic Hermite dense output.
    Rk4,
    /// Dormand–Prince 5(4): fifth-order solution, fourth-order embedded error estimate,
    /// first same as last (six new evaluations a step), fourth-order dense output.
    DormandPrince54,
}

impl Method {
    fn tableau(self) -> &'static Tableau {
        match self {
            Self::Rk4 => &RK4,
            Self::DormandPrince54 => &DORMAND_PRINCE_54,
        }
    }

    /// Order of the solution.
    pub fn order(self) -> u32 {
        self.tableau().order
    }

    /// Order of the error estimate's embedded solution; `None` for a method without one
    /// (which [`step_adaptive`] refuses).
    pub fn embedded_order(self) -> Option<u32> {
        self.tableau().embedded.map(|e| e.order)
    }
}

/// One step taken: its start, its stages (and so its dense output) and its end point.
#[derive(Debug, Clone, PartialEq)]
pub struct Step<const N: usize, A> {
    method: Method,
    /// Start time, s.
    pub t0_s: f64,
    /// Length, s.
    pub h_s: f64,
    /// State at the start.
    pub y0: SVector<f64, N>,
    /// Derivative at the start.
    dy0: SVector<f64, N>,
    /// The interpolant's stage term (Shampine's h·Σ dⱼkⱼ; zero for Hermite).
    stage_term: SVector<f64, N>,
    /// The end: state (after the system's post-step hook), derivative and quantities.
    pub end: Point<N, A>,
}

impl<const N: usize, A> Step<N, A> {
    /// End time, s.
    pub fn t1_s(&self) -> f64 {
        self.t0_s + self.h_s
    }

    /// The dense output at `t_s` within the step (before any post-step hook), at the
    /// method's interpolation order; exact at both ends.
    pub fn interpolate(&self, t_s: f64) -> SVector<f64, N> {
        let theta = (t_s - self.t0_s) / self.h_s;
        let h = self.h_s;
        let dy0 = &self.dy0;
        match self.method.tableau().dense {
            DenseOutput::Hermite => {
                let t2 = theta * theta;
                let t3 = t2 * theta;
                (2.0 * t3 - 3.0 * t2 + 1.0) * self.y0
                    + ((t3 - 2.0 * t2 + theta) * h) * dy0
                    + (3.0 * t2 - 2.0 * t3) * self.end.y
                    + ((t3 - t2) * h) * self.end.dy
            }
            DenseOutput::Shampine(_) => {
                let r2 = self.end.y - self.y0;
                let r3 = h * dy0 - r2;
                let r4 = r2 - h * self.end.dy - r3;
                let u = 1.0 - theta;
                self.y0 + theta * (r2 + u * (r3 + theta * (r4 + u * self.stage_term)))
            }
        }
    }
}

/// The error estimate of a step, solution minus embedded solution, in the state's units.
type ErrorEstimate<const N: usize> = Option<SVector<f64, N>>;

/// One step of length `h_s` from `start`, and its error estimate when the method has one.
#[inline]
fn attempt<S, const N: usize>(
    system: &S,
    method: Method,
    start: &Point<N, S::Aux>,
    h_s: f64,
) -> Result<(Step<N, S::Aux>, ErrorEstimate<N>), S::Error>
where
    S: OdeSystem<N>,
{
    match method {
        // The paper's method, stepped ~10⁴ times a flight: written out, bit for bit the
        // tableau's arithmetic (tested), without the general loop's stage array.
        Method::Rk4 => Ok((rk4_attempt(system, start, h_s)?, None)),
        Method::DormandPrince54 => tableau_attempt(system, method, start, h_s),
    }
}

/// The derivative alone, for a stage ([`OdeSystem::rate`]).
#[inline(always)]
fn rate<S, const N: usize>(
    system: &S,
    t_s: f64,
    y: &SVector<f64, N>,
) -> Result<SVector<f64, N>, S::Error>
where
    S: OdeSystem<N>,
{
    system.rate(t_s, y)
}

/// [`tableau_attempt`] for RK4, written out.
#[inline(always)]
fn rk4_attempt<S, const N: usize>(
    system: &S,
    start: &Point<N, S::Aux>,
    h_s: f64,
) -> Result<Step<N, S::Aux>, S::Error>
where
    S: OdeSystem<N>,
{
    let (t0, y0, k1) = (start.t_s, &start.y, &start.dy);
    let half = 0.5 * h_s;
    let k2 = rate(system, t0 + half, &(y0 + half * k1))?;
    let k3 = rate(system, t0 + half, &(y0 + half * k2))?;
    let k4 = rate(system, t0 + h_s, &(y0 + h_s * k3))?;
    let mut y1 = y0 + (h_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    system.post_step(&mut y1);
    Ok(Step {
        method: Method::Rk4,
        t0_s: t0,
        h_s,
        y0: *y0,
        dy0: *k1,
        stage_term: SVector::zeros(),
        end: Point::at(system, t0 + h_s, y1)?,
    })
}

/// `acc += Σ (scale·wᵢ) kᵢ` over the nonzero weights (a tableau row, its solution or error
/// weights, the dense-output weights).
fn add_weighted<const N: usize>(
    acc: &mut SVector<f64, N>,
    scale: f64,
    weights: &[f64],
    k: &[SVector<f64, N>],
) {
    for (w, ki) in weights.iter().zip(k) {
        if *w != 0.0 {
            *acc += (scale * w) * ki;
        }
    }
}

/// One step of any tableau, from its coefficients.
fn tableau_attempt<S, const N: usize>(
    system: &S,
    method: Method,
    start: &Point<N, S::Aux>,
    h_s: f64,
) -> Result<(Step<N, S::Aux>, ErrorEstimate<N>), S::Error>
where
    S: OdeSystem<N>,
{
    let tab = method.tableau();
    let mut k = [SVector::<f64, N>::zeros(); MAX_STAGES];
    k[0] = start.dy;
    // With FSAL the last stage is the end point's derivative, evaluated below.
    let explicit_stages = if tab.fsal { tab.stages - 1 } else { tab.stages };
    for s in 1..explicit_stages {
        let mut ys = start.y;
        add_weighted(&mut ys, h_s, &tab.a[s][..s], &k);
        k[s] = rate(system, start.t_s + tab.c[s] * h_s, &ys)?;
    }
    let mut sum = SVector::<f64, N>::zeros();
    add_weighted(&mut sum, 1.0, &tab.b[..explicit_stages], &k);
    let mut y1 = start.y + (h_s / tab.b_divisor) * sum;
    system.post_step(&mut y1);
    let end = Point::at(system, start.t_s + h_s, y1)?;
    if tab.fsal {
        k[tab.stages - 1] = end.dy;
    }
    let error = tab.embedded.map(|e| {
        let mut err = SVector::<f64, N>::zeros();
        add_weighted(&mut err, h_s, &e.error_weights[..tab.stages], &k);
        err
    });
    let mut stage_term = SVector::<f64, N>::zeros();
    if let DenseOutput::Shampine(d) = tab.dense {
        add_weighted(&mut stage_term, h_s, &d, &k);
    }
    let step = Step {
        method,
        t0_s: start.t_s,
        h_s,
        y0: start.y,
        dy0: start.dy,
        stage_term,
        end,
    };
    Ok((step, error))
}

/// One step of length `h_s` (s) from `start`.
#[inline]
pub fn step_fixed<S, const N: usize>(
    system: &S,
    method: Method,
    start: &Point<N, S::Aux>,
    h_s: f64,
) -> Result<Step<N, S::Aux>, S::Error>
where
    S: OdeSystem<N>,
{
    match method {
        // Built where the caller keeps it (the step is about a kilobyte).
        Method::Rk4 => rk4_attempt(system, start, h_s),
        Method::DormandPrince54 => Ok(tableau_attempt(system, method, start, h_s)?.0),
    }
}

/// Tolerances and limits of the adaptive step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepOptions<const N: usize> {
    /// Relative tolerance on each state component.
    pub relative_tolerance: f64,
    /// Absolute tolerance of each state component, in its units.
    pub absolute_tolerance: SVector<f64, N>,
    /// Shortest step the controller may shrink to, s.
    pub min_step_s: f64,
    /// Longest step it may propose, s.
    pub max_step_s: f64,
    /// Most attempts at one step.
    pub max_attempts: u32,
    /// At the shortest step, accept a step whose error is still above tolerance (and say
    /// so in its report) instead of failing: the choice of a simulation that must go on
    /// through a discontinuity it cannot land on.
    pub accept_at_min_step: bool,
}

/// How an adaptive step went.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Length of the accepted step, s.
    pub h_s: f64,
    /// Attempts, the accepted one included.
    pub attempts: u32,
    /// Error norm of the accepted step (≤ 1: within tolerance).
    pub error_norm: f64,
    /// Proposed length of the next step, s.
    pub h_next_s: f64,
    /// Whether the error is within tolerance; false only for a step accepted at the
    /// shortest step ([`StepOptions::accept_at_min_step`]).
    pub tolerance_met: bool,
}

/// An accepted adaptive step and how it went.
#[derive(Debug, Clone, PartialEq)]
pub struct AdaptiveStep<const N: usize, A> {
    /// The step.
    pub step: Step<N, A>,
    /// Its attempts, error and the next step proposed.
    pub report: StepReport,
}

/// Why an adaptive step could not be taken.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError<E> {
    /// The system's derivative failed.
    #[error(transparent)]
    System(E),
    /// The method has no error estimate.
    #[error("{method:?} has no error estimate for an adaptive step")]
    NoErrorEstimate {
        /// The method asked for.
        method: Method,
    },
    /// The error stayed above tolerance at the shortest step allowed.
    #[error(
        "at t = {t_s} s: the error estimate of state component {component} is \
         {error_norm:.3} times its tolerance at the shortest step allowed, {h_s} s"
    )]
    BelowMinimumStep {
        /// Index of the state component with the largest error.
        component: usize,
        /// Start of the step, s.
        t_s: f64,
        /// Step, s.
        h_s: f64,
        /// Error norm at that step.
        error_norm: f64,
    },
    /// The step was rejected `attempts` times.
    #[error("at t = {t_s} s: the step was rejected {attempts} times")]
    TooManyAttempts {
        /// Start of the step, s.
        t_s: f64,
        /// Attempts made.
        attempts: u32,
    },
}

/// Safety factor on the step the error estimate predicts.
const STEP_SAFETY: f64 = 0.9;
/// Most a step may grow over the previous one.
const MAX_GROWTH: f64 = 5.0;
/// Least an accepted step's successor may be, as a fraction of it.
const MIN_GROWTH: f64 = 0.2;
/// Most and least a rejected step is shrunk by (as a factor of it).
const REJECT_SHRINK_RANGE: (f64, f64) = (0.1, 0.9);

/// The error norm, the largest component of `error` over its tolerance
/// `atol + rtol · max(|y0|, |y1|)`, and that component's index.
fn error_norm<const N: usize>(
    error: &SVector<f64, N>,
    y0: &SVector<f64, N>,
    y1: &SVector<f64, N>,
    options: &StepOptions<N>,
) -> (f64, usize) {
    let mut worst = (0.0, 0);
    for i in 0..N {
        let tol = options.absolute_tolerance[i]
            + options.relative_tolerance * y0[i].abs().max(y1[i].abs());
        let ratio = error[i].abs() / tol;
        if ratio.is_nan() {
            return (ratio, i);
        }
        if ratio > worst.0 {
            worst = (ratio, i);
        }
    }
    worst
}

/// One step of at most `h_trial_s` (s) from `start` whose error estimate is within
/// `options`: shortened and retried until it is, then the next step proposed from the
/// error (the standard controller, exponent 1/(q + 1) for an embedded order q).
pub fn step_adaptive<S, const N: usize>(
    system: &S,
    method: Method,
    start: &Point<N, S::Aux>,
    h_trial_s: f64,
    options: &StepOptions<N>,
) -> Result<AdaptiveStep<N, S::Aux>, StepError<S::Error>>
where
    S: OdeSystem<N>,
{
    let Some(q) = method.embedded_order() else {
        return Err(StepError::NoErrorEstimate { method });
    };
    let exponent = -1.0 / f64::from(q + 1);
    let mut h = h_trial_s;
    for attempts in 1..=options.max_attempts {
        // The start's derivative is known, so a failing derivative comes from a stage state
        // the trial step reached outside the model (below the atmosphere's floor, say): the
        // step is too long, like one whose error is too large.
        let (step, error) = match attempt(system, method, start, h) {
            Ok(attempted) => attempted,
            Err(e) if h <= options.min_step_s => return Err(StepError::System(e)),
            Err(_) => {
                h = (h * REJECT_SHRINK_RANGE.0).max(options.min_step_s);
                continue;
            }
        };
        let Some(error) = error else {
            return Err(StepError::NoErrorEstimate { method });
        };
        let (norm, component) = error_norm(&error, &step.y0, &step.end.y, options);
        let at_min_step = h <= options.min_step_s;
        if norm <= 1.0 || (at_min_step && options.accept_at_min_step && norm.is_finite()) {
            let growth = if norm > 0.0 {
                STEP_SAFETY * norm.powf(exponent)
            } else {
                MAX_GROWTH
            };
            let report = StepReport {
                h_s: h,
                attempts,
                error_norm: norm,
                h_next_s: (h * growth.clamp(MIN_GROWTH, MAX_GROWTH)).min(options.max_step_s),
                tolerance_met: norm <= 1.0,
            };
            return Ok(AdaptiveStep { step, report });
        }
        // NaN lands here too: shrink.
        if at_min_step {
            return Err(StepError::BelowMinimumStep {
                t_s: start.t_s,
                h_s: h,
                error_norm: norm,
                component,
            });
        }
        let (least, most) = REJECT_SHRINK_RANGE;
        let shrink = (STEP_SAFETY * norm.powf(exponent)).clamp(least, most);
        h = (h * if shrink.is_nan() { least } else { shrink }).max(options.min_step_s);
    }
    Err(StepError::TooManyAttempts {
        t_s: start.t_s,
        attempts: options.max_attempts,
    })
}

/// Where a function changes sign: `g(t_below_s) < 0 ≤ g(t_at_or_above_s)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Latest time found with g < 0.
    pub t_below_s: f64,
    /// Earliest time found with g ≥ 0: the event.
    pub t_at_or_above_s: f64,
}

/// Most evaluations [`locate_crossing`] makes.
const MAX_CROSSING_ITERATIONS: usize = 200;

/// Narrows a sign change of `g` from `g(t_lo_s) = g_lo < 0` to `g(t_hi_s) = g_hi ≥ 0` to a
/// bracket no wider than `tolerance_s`, by the Illinois variant of regula falsi (Dowell &
/// Jarratt 1971), bisecting whenever an iteration pair fails to halve the bracket.
/// `g` is evaluated strictly inside the bracket; its errors are passed on.
pub fn locate_crossing<E>(
    mut g: impl FnMut(f64) -> Result<f64, E>,
    (t_lo_s, g_lo): (f64, f64),
    (t_hi_s, g_hi): (f64, f64),
    tolerance_s: f64,
) -> Result<Crossing, E> {
    debug_assert!(g_lo < 0.0 && g_hi >= 0.0, "no sign change to locate");
    let (mut a, mut ga, mut b, mut gb) = (t_lo_s, g_lo, t_hi_s, g_hi);
    // Which end the last iteration moved: -1 the lower, +1 the upper.
    let mut last_moved = 0;
    let mut width_two_ago = b - a;
    for i in 0..MAX_CROSSING_ITERATIONS {
        if b - a <= tolerance_s {
            break;
        }
        let bisect = i % 2 == 0 && i > 0 && b - a > 0.5 * width_two_ago;
        if i % 2 == 0 {
            width_two_ago = b - a;
        }
        let secant = b - gb * (b - a) / (gb - ga);
        let t = if bisect || !(secant > a && secant < b) {
            0.5 * (a + b)
        } else {
            secant
        };
        if !(t > a && t < b) {
            break; // no float strictly between the ends
        }
        let gt = g(t)?;
        if gt >= 0.0 {
            (b, gb) = (t, gt);
            if last_moved == 1 {
                ga *= 0.5;
            }
            last_moved = 1;
        } else {
            (a, ga) = (t, gt);
            if last_moved == -1 {
                gb *= 0.5;
            }
            last_moved = -1;
        }
    }
    Ok(Crossing {
        t_below_s: a,
        t_at_or_above_s: b,
    })
}

#[cfg(test)]
mod tests;
