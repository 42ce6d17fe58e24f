//! `[flight]` and `[initial_state]`: the flight plan.

use super::Checker;
use crate::error::MissionError;
use crate::frames::Vector3;
use crate::mission::config::*;
use crate::model::*;
use crate::vehicle::{numbered, StageNumber, Vehicle};

pub(super) fn build_flight(
    ck: &Checker,
    f: &FlightConfig,
    initial: Option<&InitialStateConfig>,
    vehicle: &Vehicle,
    gravity: &crate::environment::GravityModel,
    (shape, rotation_rad_s, target): (crate::frames::PlanetShape, f64, Option<&Target>),
) -> Result<FlightPlan, MissionError> {
    // A launch from the pad needs an azimuth and a pitch-over; a flight from an initial
    // state may have neither.
    let azimuth = match (f.azimuth_deg, initial) {
        (Some(a), _) => ck.range("flight.azimuth_deg", a, -360.0, 360.0)?,
        (None, Some(_)) => 0.0,
        (None, None) => {
            return Err(ck.err(
                "flight.azimuth_deg",
                "a launch from the pad needs a launch azimuth (or give [initial_state])",
            ))
        }
    };
    let pitchover =
        match (&f.pitchover, initial) {
            (Some(p), _) => {
                let start = ck.non_negative("flight.pitchover.start_s", p.start_s)?;
                let end = ck.non_negative("flight.pitchover.end_s", p.end_s)?;
                if end <= start {
                    return Err(ck.err(
                        "flight.pitchover.end_s",
                        format!("must be later than flight.pitchover.start_s ({start}), got {end}"),
                    ));
                }
                let angle = ck.range("flight.pitchover.angle_deg", p.angle_deg, 0.0, 89.0)?;
                Some(Pitchover {
                    start_s: start,
                    end_s: end,
                    angle_rad: angle.to_radians(),
                })
            }
            (None, Some(_)) => None,
            // A steering law from lift-off (an optimized program) needs no pitch-over.
            (None, None)
                if f.steering
                    .first()
                    .is_some_and(|s| s.start.is_none() && s.start_s == Some(0.0)) =>
            {
                None
            }
            (None, None) => return Err(ck.err(
                "flight.pitchover",
                "a launch from the pad needs a pitch-over (or give [initial_state], or a steering \
                 phase from start_s = 0)",
            )),
        };
    let initial_state = initial
        .map(|i| -> Result<InitialState, MissionError> {
            let finite3 = |k: &str, v: [f64; 3]| {
                if v.iter().all(|x| x.is_finite()) {
                    Ok(Vector3::from(v))
                } else {
                    Err(ck.err(
                        &format!("initial_state.{k}"),
                        format!("must be finite, got {v:?}"),
                    ))
                }
            };
            Ok(InitialState {
                v_ned_mps: finite3("velocity_ned_mps", i.velocity_ned_mps)?,
                euler_ned: crate::frames::Euler321 {
                    yaw_rad: ck
                        .range("initial_state.yaw_deg", i.yaw_deg, -360.0, 360.0)?
                        .to_radians(),
                    pitch_rad: ck
                        .range("initial_state.pitch_deg", i.pitch_deg, -90.0, 90.0)?
                        .to_radians(),
                    roll_rad: ck
                        .range("initial_state.roll_deg", i.roll_deg, -360.0, 360.0)?
                        .to_radians(),
                },
                w_body_rad_s: finite3("body_rate_deg_s", i.body_rate_deg_s)?.map(f64::to_radians),
                body_rate_frame: i.body_rate_relative_to,
            })
        })
        .transpose()?;
    let end_time_s = f
        .end_time_s
        .map(|t| ck.positive("flight.end_time_s", t))
        .transpose()?;
    let n = vehicle.stages.len();
    let mut ignition = vec![None; n];
    let mut separation_after_burnout_s = vec![None; n];
    // Stage 1 lights at 0 s unless the flight starts in the air and names a drop.
    let in_the_air = initial_state.is_some();
    let first = if in_the_air { 1 } else { 2 };
    for (k, ig) in f.ignition.iter().enumerate() {
        let key = format!("flight.ignition[{k}]");
        let stage = StageNumber::new(ig.stage)
            .filter(|s| (first..=n).contains(&s.number()))
            .ok_or_else(|| {
                let why = if ig.stage == 1 {
                    " (stage 1 lifts off at 0 s from the pad; it may ignite later only in a flight that starts in the air, from [initial_state])"
                } else {
                    ""
                };
                ck.err(
                    &format!("{key}.stage"),
                    format!("must be a stage number {first}..={n}, got {}{why}", ig.stage),
                )
            })?;
        if ignition[stage.index()].is_some() {
            return Err(ck.err(
                &format!("{key}.stage"),
                format!("stage {} is ignited twice", ig.stage),
            ));
        }
        if let Some(d) = ig.separation_after_burnout_s {
            let field = format!("{key}.separation_after_burnout_s");
            if stage == StageNumber::FIRST {
                return Err(ck.err(&field, "stage 1 has no stage below to separate"));
            }
            // Later than this ignition (a study may move it): it goes at the ignition.
            let d = ck.range(&field, d, 0.0, 1e6)?;
            separation_after_burnout_s[stage.index() - 1] = Some(d);
        }
        if stage == StageNumber::FIRST {
            // The drop: free fall from the release until stage 1 lights.
            if ig.trigger != IgnitionTrigger::Clock {
                return Err(ck.err(
                    &format!("{key}.trigger"),
                    "stage 1 ignites on the clock (the fall after release, s)",
                ));
            }
            let t = ig.time_s.ok_or_else(|| {
                ck.err(&format!("{key}.time_s"), "the clock trigger needs time_s")
            })?;
            ignition[0] = Some(IgnitionRule::Clock {
                time_s: ck.range(&format!("{key}.time_s"), t, 0.0, 600.0)?,
            });
            continue;
        }
        let rule = match ig.trigger {
            IgnitionTrigger::Clock => {
                let t = ig.time_s.ok_or_else(|| {
                    ck.err(&format!("{key}.time_s"), "the clock trigger needs time_s")
                })?;
                IgnitionRule::Clock {
                    time_s: ck.positive(&format!("{key}.time_s"), t)?,
                }
            }
            IgnitionTrigger::Apogee => {
                if gravity.mu_m3_s2().is_none() {
                    return Err(ck.err(
                        &format!("{key}.trigger"),
                        "the apogee trigger predicts the apogee from the two-body orbit: it needs point_mass or j2 gravity",
                    ));
                }
                let o = ig.apogee_offset_s.ok_or_else(|| {
                    ck.err(
                        &format!("{key}.apogee_offset_s"),
                        "the apogee trigger needs apogee_offset_s",
                    )
                })?;
                IgnitionRule::Apogee {
                    offset_s: ck.range(&format!("{key}.apogee_offset_s"), o, -600.0, 600.0)?,
                }
            }
            IgnitionTrigger::AfterBurnout => {
                let d = ig.burnout_delay_s.ok_or_else(|| {
                    ck.err(
                        &format!("{key}.burnout_delay_s"),
                        "the after_burnout trigger needs burnout_delay_s",
                    )
                })?;
                IgnitionRule::AfterBurnout {
                    delay_s: ck.non_negative(&format!("{key}.burnout_delay_s"), d)?,
                }
            }
        };
        ignition[stage.index()] = Some(rule);
    }
    let stage1_dropped = ignition[0].is_some();
    if !stage1_dropped {
        ignition[0] = Some(IgnitionRule::Clock { time_s: 0.0 });
    }
    let ignition: Vec<IgnitionRule> = numbered(&ignition)
        .map(|(stage, t)| {
            t.ok_or_else(|| ck.err("flight.ignition", format!("no ignition for stage {stage}")))
        })
        .collect::<Result<_, _>>()?;
    // Clock ignitions in stage order, and never a clock ignition after an event-triggered
    // one below it (its time would not be known).
    let mut last_clock = (
        StageNumber::FIRST,
        ignition[0].clock_time_s().unwrap_or(0.0),
    );
    let mut event_below = None;
    for (stage, rule) in numbered(&ignition).skip(1) {
        match rule.clock_time_s() {
            Some(t) => {
                if let Some(e) = event_below {
                    return Err(ck.err(
                        "flight.ignition",
                        format!(
                            "stage {stage} ignites on the clock above stage {e}, which \
                             ignites on an event"
                        ),
                    ));
                }
                if t <= last_clock.1 {
                    return Err(ck.err(
                        "flight.ignition",
                        format!(
                            "stage {stage} must ignite after stage {} ({} s), got {t} s",
                            last_clock.0, last_clock.1
                        ),
                    ));
                }
                last_clock = (stage, t);
            }
            None => event_below = event_below.or(Some(stage)),
        }
    }
    let fairing_jettison = f
        .fairing_jettison
        .as_ref()
        .map(|j| -> Result<FairingJettison, MissionError> {
            if j.time_s.is_none() && j.altitude_m.is_none() && j.qbar_below_pa.is_none() {
                return Err(ck.err(
                    "flight.fairing_jettison",
                    "give time_s, altitude_m or qbar_below_pa",
                ));
            }
            Ok(FairingJettison {
                time_s: j
                    .time_s
                    .map(|v| ck.positive("flight.fairing_jettison.time_s", v))
                    .transpose()?,
                altitude_m: j
                    .altitude_m
                    .map(|v| ck.positive("flight.fairing_jettison.altitude_m", v))
                    .transpose()?,
                qbar_below_pa: j
                    .qbar_below_pa
                    .map(|v| ck.positive("flight.fairing_jettison.qbar_below_pa", v))
                    .transpose()?,
            })
        })
        .transpose()?;
    if fairing_jettison.is_some() && vehicle.fairing.is_none() {
        return Err(ck.err(
            "flight.fairing_jettison",
            "the vehicle has no [vehicle.fairing]",
        ));
    }
    let restarts = build_restarts(ck, f, vehicle, gravity.mu_m3_s2().is_some())?;
    // Each stage's number of burns.
    let burns = |stage: StageNumber| {
        1 + if stage.number() == n {
            restarts.len()
        } else {
            0
        }
    };
    let mut steering = Vec::with_capacity(f.steering.len());
    for (k, ph) in f.steering.iter().enumerate() {
        let key = format!("flight.steering[{k}]");
        let start = match (ph.start_s, ph.start) {
            (Some(t), None) => {
                let start_s = ck.non_negative(&format!("{key}.start_s"), t)?;
                // Phases on the clock in order among themselves.
                let prev = steering
                    .iter()
                    .filter_map(|p: &SteeringPhase| p.start.clock_time_s())
                    .next_back();
                if let Some(prev) = prev {
                    if start_s <= prev {
                        return Err(ck.err(
                            &format!("{key}.start_s"),
                            format!(
                                "must be later than the previous phase on the clock ({prev} s), got {start_s}"
                            ),
                        ));
                    }
                }
                PhaseStart::Clock { time_s: start_s }
            }
            (None, Some(e)) => build_event_start(ck, &key, e, n, stage1_dropped, &burns)?,
            (Some(_), Some(_)) => {
                return Err(ck.err(&key, "give start_s (the clock) or start (an event), not both"))
            }
            (None, None) => {
                return Err(ck.err(
                    &key,
                    "give start_s (s after lift-off) or start = { event = \"ignition\" | \"burnout\" | \"separation\", stage = N, offset_s = ... }",
                ))
            }
        };
        let law = match &ph.law {
            SteeringLawConfig::GravityTurn {} => SteeringLaw::GravityTurn,
            SteeringLawConfig::InertialHold {} => SteeringLaw::InertialHold,
            SteeringLawConfig::LocalHorizontal { pitch_offset_deg } => {
                SteeringLaw::LocalHorizontal {
                    pitch_offset_rad: ck
                        .range(
                            &format!("{key}.law.pitch_offset_deg"),
                            *pitch_offset_deg,
                            -90.0,
                            90.0,
                        )?
                        .to_radians(),
                }
            }
            SteeringLawConfig::PitchProgram { time_s, pitch_deg } => {
                let angles = node_angles_rad(ck, &key, time_s, &[("pitch_deg", pitch_deg, 90.0)])?;
                let [pitch_rad] = <[Vec<f64>; 1]>::try_from(angles).expect("one column");
                SteeringLaw::PitchProgram {
                    time_s: time_s.clone(),
                    pitch_rad,
                }
            }
            SteeringLawConfig::InertialProgram {
                time_s,
                pitch_deg,
                yaw_deg,
                from_current_attitude,
            } => {
                let columns = [("pitch_deg", pitch_deg, 90.0), ("yaw_deg", yaw_deg, 360.0)];
                let angles = node_angles_rad(ck, &key, time_s, &columns)?;
                let [pitch_rad, yaw_rad] = <[Vec<f64>; 2]>::try_from(angles).expect("two columns");
                // The phase start is the first node: the table's must come after it (times
                // on the clock after start_s, times since an event's start after 0).
                let phase_start_s = start.clock_time_s().unwrap_or(0.0);
                if *from_current_attitude && time_s.first().is_some_and(|t| *t <= phase_start_s) {
                    return Err(ck.err(
                        &format!("{key}.law.time_s"),
                        format!(
                            "with from_current_attitude the phase start ({phase_start_s} s) is the first node: every time must be later, got {}",
                            time_s[0]
                        ),
                    ));
                }
                SteeringLaw::InertialProgram {
                    time_s: time_s.clone(),
                    pitch_rad,
                    yaw_rad,
                    from_current_attitude: *from_current_attitude,
                }
            }
            SteeringLawConfig::BilinearTangent {
                a,
                b_per_s,
                c,
                d_per_s,
                yaw_deg,
            } => {
                let law_key = format!("{key}.law");
                for (name, v) in [
                    ("a", a),
                    ("b_per_s", b_per_s),
                    ("c", c),
                    ("d_per_s", d_per_s),
                ] {
                    ck.finite(&format!("{law_key}.{name}"), *v)?;
                }
                if *a == 0.0 && *c == 0.0 {
                    return Err(ck.err(
                        &law_key,
                        "a and c are both 0: no attitude at the phase start",
                    ));
                }
                SteeringLaw::BilinearTangent {
                    a: *a,
                    b_per_s: *b_per_s,
                    c: *c,
                    d_per_s: *d_per_s,
                    yaw_rad: ck
                        .range(&format!("{law_key}.yaw_deg"), *yaw_deg, -360.0, 360.0)?
                        .to_radians(),
                }
            }
            SteeringLawConfig::ClosedLoop {
                cycle_s,
                hold_s,
                predictor_step_s,
                altitude_km,
                speed_mps,
                flight_path_deg,
                inclination_deg,
                node_deg,
                top_ignition,
            } => SteeringLaw::ClosedLoop(super::closed_loop::build_closed_loop(
                ck,
                &format!("{key}.law"),
                &super::closed_loop::ClosedLoopSettings {
                    cycle_s: *cycle_s,
                    hold_s: *hold_s,
                    predictor_step_s: *predictor_step_s,
                    altitude_km: *altitude_km,
                    speed_mps: *speed_mps,
                    flight_path_deg: *flight_path_deg,
                    inclination_deg: *inclination_deg,
                    node_deg: *node_deg,
                    top_ignition: *top_ignition,
                },
                &super::closed_loop::GuidanceContext {
                    shape,
                    rotation_rad_s,
                    gravity,
                    target,
                    vehicle,
                    has_restarts: !f.restart.is_empty(),
                    top_ignition_rule: ignition.last().copied().filter(|_| ignition.len() > 1),
                },
            )?),
        };
        steering.push(SteeringPhase { start, law });
    }
    let steering_inclination = f
        .steering_inclination_deg
        .map(|i| ck.range("flight.steering_inclination_deg", i, 0.0, 180.0))
        .transpose()?;
    Ok(FlightPlan {
        azimuth_rad: azimuth.to_radians(),
        steering_inclination_rad: steering_inclination.map(f64::to_radians),
        pitchover,
        initial_state,
        end_time_s,
        ignition,
        stage1_dropped,
        fairing_jettison,
        steering,
        restarts,
        separation_after_burnout_s,
        guidance_loop: match f.guidance_loop {
            crate::mission::config::GuidanceLoopConfig::Closed => {
                crate::model::GuidanceLoop::Closed
            }
            crate::mission::config::GuidanceLoopConfig::Open => crate::model::GuidanceLoop::Open,
        },
    })
}

/// `[[flight.restart]]`: later burns of the top stage, which must be liquid; each with its
/// trigger's field and a cutoff (a time and at most one condition, no residual of its
/// own). `has_mu`: the gravity model gives the two-body orbit the apogee trigger needs.
fn build_restarts(
    ck: &Checker,
    f: &FlightConfig,
    vehicle: &Vehicle,
    has_mu: bool,
) -> Result<Vec<Restart>, MissionError> {
    let n = vehicle.stages.len();
    let mut restarts = Vec::with_capacity(f.restart.len());
    for (i, r) in f.restart.iter().enumerate() {
        let key = |name: &str| format!("flight.restart[{i}].{name}");
        if r.stage != n {
            return Err(ck.err(
                &key("stage"),
                format!("only the top stage (stage {n}) restarts, got {}", r.stage),
            ));
        }
        if vehicle.stages[n - 1].propulsion.liquid().is_none() {
            return Err(ck.err(
                &key("stage"),
                format!("stage {n} has no liquid engine: a solid motor does not restart"),
            ));
        }
        let rule = match r.trigger {
            RestartTrigger::AfterCutoff => {
                let c = r.coast_s.ok_or_else(|| {
                    ck.err(&key("coast_s"), "the after_cutoff trigger needs coast_s")
                })?;
                RestartRule::AfterCutoff {
                    coast_s: ck.range(&key("coast_s"), c, 0.0, 1e6)?,
                }
            }
            RestartTrigger::Apogee => {
                if !has_mu {
                    return Err(ck.err(
                        &key("trigger"),
                        "the apogee trigger predicts the apogee from the two-body orbit: it needs point_mass or j2 gravity",
                    ));
                }
                let o = r.apogee_offset_s.ok_or_else(|| {
                    ck.err(
                        &key("apogee_offset_s"),
                        "the apogee trigger needs apogee_offset_s",
                    )
                })?;
                RestartRule::Apogee {
                    offset_s: ck.range(&key("apogee_offset_s"), o, -3600.0, 3600.0)?,
                }
            }
        };
        let cutoff = r.cutoff.clone().unwrap_or_default();
        if cutoff.propellant_left_kg.is_some() {
            return Err(ck.err(
                &key("cutoff.propellant_left_kg"),
                "the residual is the engine's (vehicle.stage[].engine.cutoff.propellant_left_kg), the same for every burn",
            ));
        }
        let cutoff_time_s = cutoff
            .time_s
            .map(|t| ck.positive(&key("cutoff.time_s"), t))
            .transpose()?;
        let cutoff_condition =
            super::vehicle::cutoff_condition(ck, &cutoff, &|name| key(&format!("cutoff.{name}")))?;
        restarts.push(Restart {
            rule,
            cutoff_time_s,
            cutoff_condition,
        });
    }
    Ok(restarts)
}

/// A steering phase's start after a stage's event: the stage one the vehicle has, an event
/// that happens to it (no separation of the top stage; stage 1's ignition only after a
/// drop, `dropped`), a finite offset ≥ 0.
fn build_event_start(
    ck: &Checker,
    key: &str,
    e: PhaseStartConfig,
    stages: usize,
    dropped: bool,
    burns: &dyn Fn(StageNumber) -> usize,
) -> Result<PhaseStart, MissionError> {
    // On a condition of the flight: one, alone.
    let event_fields = e.event.is_some() || e.stage.is_some() || e.burn.is_some();
    match (e.altitude_m, e.qbar_below_pa, event_fields) {
        (None, None, _) => {}
        (Some(a), None, false) => {
            return Ok(PhaseStart::Altitude {
                m: ck.range(&format!("{key}.start.altitude_m"), a, -5_000.0, 1e9)?,
            })
        }
        (None, Some(q), false) => {
            return Ok(PhaseStart::QbarBelow {
                pa: ck.positive(&format!("{key}.start.qbar_below_pa"), q)?,
            })
        }
        _ => {
            return Err(ck.err(
                &format!("{key}.start"),
                "give one of: event and stage (with offset_s, burn), altitude_m, qbar_below_pa",
            ))
        }
    }
    let (Some(event_config), Some(stage_number)) = (e.event, e.stage) else {
        return Err(ck.err(
            &format!("{key}.start"),
            "a start on an event needs event and stage",
        ));
    };
    let stage = StageNumber::new(stage_number)
        .filter(|s| s.number() <= stages)
        .ok_or_else(|| {
            ck.err(
                &format!("{key}.start.stage"),
                format!("must be a stage number 1..={stages}, got {stage_number}"),
            )
        })?;
    let event = match event_config {
        StageEventConfig::Ignition => StageEvent::Ignition,
        StageEventConfig::Burnout => StageEvent::Burnout,
        StageEventConfig::Separation => StageEvent::Separation,
    };
    if event == StageEvent::Ignition && stage == StageNumber::FIRST && !dropped {
        return Err(ck.err(
            &format!("{key}.start"),
            "stage 1 lights at lift-off: start the phase on the clock (start_s)",
        ));
    }
    if event == StageEvent::Separation && stage.number() == stages {
        return Err(ck.err(
            &format!("{key}.start"),
            format!("stage {stage} is the top stage: it does not separate"),
        ));
    }
    let burn = e.burn.unwrap_or(1);
    let most = if event == StageEvent::Separation {
        1
    } else {
        burns(stage)
    };
    if burn == 0 || burn as usize > most {
        return Err(ck.err(
            &format!("{key}.start.burn"),
            format!("stage {stage} has burns 1..={most} here, got {burn}"),
        ));
    }
    Ok(PhaseStart::AfterEvent {
        event,
        stage,
        offset_s: ck.non_negative(&format!("{key}.start.offset_s"), e.offset_s)?,
        burn,
    })
}

/// A steering table's angle columns (name, degrees, largest magnitude) in rad, checked
/// against its node times: as many entries as times (at least one), times increasing
/// strictly, each angle within ± its limit; errors name `{key}.law…`.
fn node_angles_rad(
    ck: &Checker,
    key: &str,
    time_s: &[f64],
    columns: &[(&str, &Vec<f64>, f64)],
) -> Result<Vec<Vec<f64>>, MissionError> {
    if time_s.is_empty() || columns.iter().any(|(_, c, _)| c.len() != time_s.len()) {
        let names: Vec<&str> = columns.iter().map(|(n, _, _)| *n).collect();
        return Err(ck.err(
            &format!("{key}.law"),
            format!(
                "time_s and {} need the same, non-zero number of entries",
                names.join(" and ")
            ),
        ));
    }
    if let Some(j) = crate::vehicle::first_non_increasing(time_s) {
        return Err(ck.err(
            &format!("{key}.law.time_s[{}]", j + 1),
            "times must increase strictly",
        ));
    }
    columns
        .iter()
        .map(|(name, values, limit)| {
            values
                .iter()
                .enumerate()
                .map(|(j, v)| {
                    ck.range(&format!("{key}.law.{name}[{j}]"), *v, -limit, *limit)
                        .map(f64::to_radians)
                })
                .collect()
        })
        .collect()
}
