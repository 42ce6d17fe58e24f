//! `build()`: every value checked, every model constructed. A [`Mission`] cannot be invalid.

use super::config::*;
use super::MissionDocument;
use crate::environment::{AtmosphereModel, GravityModel};
use crate::error::{MissionError, ModelError};
use crate::frames::{wgs84, EarthRotation, Epoch, Geodetic, Vector3};
use crate::model::*;
use crate::params::{Dispersion, Distribution, KeyPath, NamedParam, Parameter};
use crate::vehicle::tables::{parse_mass_table_csv, parse_thrust_shape_csv};
use crate::vehicle::{
    ControlLimits, Fairing, MassProperties, PropellantGrain, Propulsion, SolidMotor, Stage,
    StageMassModel, ThrustShape, Vehicle,
};

/// Collects the error context (file name) for one build.
struct Checker<'a> {
    source_name: &'a str,
}

impl Checker<'_> {
    fn err(&self, key: &str, reason: impl Into<String>) -> MissionError {
        MissionError {
            source_name: self.source_name.to_string(),
            key_path: key.to_string(),
            reason: reason.into(),
        }
    }

    fn model(&self, key: &str, e: ModelError) -> MissionError {
        self.err(key, e.reason)
    }

    fn range(&self, key: &str, v: f64, lo: f64, hi: f64) -> Result<f64, MissionError> {
        if v.is_finite() && (lo..=hi).contains(&v) {
            Ok(v)
        } else {
            Err(self.err(key, format!("must be within [{lo}, {hi}], got {v}")))
        }
    }

    fn positive(&self, key: &str, v: f64) -> Result<f64, MissionError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format!("must be > 0, got {v}")))
        }
    }

    fn non_negative(&self, key: &str, v: f64) -> Result<f64, MissionError> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format!("must be >= 0, got {v}")))
        }
    }
}

pub(super) fn build(c: &MissionConfig, doc: &MissionDocument) -> Result<Mission, MissionError> {
    let ck = Checker {
        source_name: &doc.source_name,
    };
    let l = &c.launch;
    ck.range("launch.latitude_deg", l.latitude_deg, -90.0, 90.0)?;
    ck.range("launch.longitude_deg", l.longitude_deg, -180.0, 360.0)?;
    ck.range("launch.altitude_m", l.altitude_m, -5_000.0, 10_000.0)?;
    ck.range("launch.ut1_minus_utc_s", l.ut1_minus_utc_s, -0.9, 0.9)?;
    let epoch = Epoch::from_utc_rfc3339(&l.epoch_utc, l.ut1_minus_utc_s)
        .map_err(|r| ck.err("launch.epoch_utc", format!("{r}, got {:?}", l.epoch_utc)))?;
    let gravity = build_gravity(&ck, &c.environment.gravity)?;
    let atmosphere = match c.environment.atmosphere {
        AtmosphereConfig::None {} => AtmosphereModel::None,
        AtmosphereConfig::Us1976 {} => AtmosphereModel::UsStandard1976,
    };
    let target = c
        .target
        .as_ref()
        .map(|t| build_target(&ck, t))
        .transpose()?;
    let vehicle = build_vehicle(&ck, &c.vehicle, doc)?;
    let flight = build_flight(&ck, &c.flight, c.initial_state.as_ref(), &vehicle)?;
    let integrator = build_integrator(&ck, &c.integrator, &c.output)?;
    let a = &c.autopilot;
    let autopilot = AutopilotSettings {
        bandwidth_rad_s: ck.range("autopilot.bandwidth_rad_s", a.bandwidth_rad_s, 0.01, 100.0)?,
        damping_ratio: ck.range("autopilot.damping_ratio", a.damping_ratio, 0.05, 5.0)?,
        actuator_time_constant_s: ck.range(
            "autopilot.actuator_time_constant_s",
            a.actuator_time_constant_s,
            1e-3,
            2.0,
        )?,
    };
    let sensitivity = build_sensitivity(&ck, &c.sensitivity)?;
    let dispersions = build_dispersions(&ck, &c.dispersions, doc)?;
    let estimates = build_estimates(&ck, &c.estimates, doc)?;
    Ok(Mission {
        name: c.name.clone(),
        launch_site: Geodetic::from_degrees(l.latitude_deg, l.longitude_deg, l.altitude_m),
        epoch,
        earth_rotation: EarthRotation::from_epoch(&epoch),
        gravity,
        atmosphere,
        target,
        vehicle,
        flight,
        integrator,
        autopilot,
        variable_mass_terms: build_variable_mass_terms(&ck, &c.dynamics)?,
        sensitivity,
        dispersions,
        estimates,
    })
}

fn build_gravity(ck: &Checker, g: &GravityConfig) -> Result<GravityModel, MissionError> {
    Ok(match *g {
        GravityConfig::None {} => GravityModel::None,
        GravityConfig::PointMass { mu_m3_s2 } => GravityModel::PointMass {
            mu_m3_s2: ck.positive(
                "environment.gravity.mu_m3_s2",
                mu_m3_s2.unwrap_or(wgs84::GM_M3_S2),
            )?,
        },
        GravityConfig::J2 {
            mu_m3_s2,
            j2,
            radius_m,
        } => GravityModel::J2 {
            mu_m3_s2: ck.positive(
                "environment.gravity.mu_m3_s2",
                mu_m3_s2.unwrap_or(wgs84::GM_M3_S2),
            )?,
            j2: ck.range(
                "environment.gravity.j2",
                j2.unwrap_or(wgs84::J2_EGM2008),
                -0.01,
                0.01,
            )?,
            radius_m: ck.positive(
                "environment.gravity.radius_m",
                radius_m.unwrap_or(wgs84::A_M),
            )?,
        },
    })
}

fn build_target(ck: &Checker, t: &TargetConfig) -> Result<Target, MissionError> {
    Ok(Target {
        mean_altitude_m: 1000.0 * ck.range("target.altitude_km", t.altitude_km, 80.0, 100_000.0)?,
        velocity_mps: ck.positive("target.velocity_mps", t.velocity_mps)?,
        inclination_rad: ck
            .range("target.inclination_deg", t.inclination_deg, 0.0, 180.0)?
            .to_radians(),
        eccentricity: ck.range("target.eccentricity", t.eccentricity, 0.0, 0.999)?,
        altitude_tolerance_m: 1000.0
            * ck.positive("target.accuracy.altitude_km", t.accuracy.altitude_km)?,
        inclination_tolerance_rad: ck
            .positive(
                "target.accuracy.inclination_deg",
                t.accuracy.inclination_deg,
            )?
            .to_radians(),
    })
}

fn build_vehicle(
    ck: &Checker,
    v: &VehicleConfig,
    doc: &MissionDocument,
) -> Result<Vehicle, MissionError> {
    if v.stage.is_empty() {
        return Err(ck.err(
            "vehicle.stage",
            "a vehicle needs at least one [[vehicle.stage]]",
        ));
    }
    let mut stages = Vec::with_capacity(v.stage.len());
    let mut x_aft_m = 0.0;
    for (i, s) in v.stage.iter().enumerate() {
        let stage = build_stage(ck, i, s, x_aft_m, doc)?;
        x_aft_m += stage.length_m;
        stages.push(stage);
    }
    let top_m = x_aft_m;
    let payload = match &v.payload {
        Some(p) => MassProperties::point(
            ck.non_negative("vehicle.payload.mass_kg", p.mass_kg)?,
            top_m
                + ck.non_negative(
                    "vehicle.payload.cg_above_top_stage_m",
                    p.cg_above_top_stage_m,
                )?,
        ),
        None => MassProperties::zero(),
    };
    let fairing = v
        .fairing
        .as_ref()
        .map(|f| -> Result<Fairing, MissionError> {
            let mass = ck.positive("vehicle.fairing.mass_kg", f.mass_kg)?;
            let length = ck.positive("vehicle.fairing.length_m", f.length_m)?;
            let diameter = ck.positive("vehicle.fairing.diameter_m", f.diameter_m)?;
            Ok(Fairing {
                properties: MassProperties::cylinder_shell(mass, 0.5 * diameter, length, top_m),
                length_m: length,
                diameter_m: diameter,
            })
        })
        .transpose()?;
    if let (Some(f), Some(p)) = (&fairing, &v.payload) {
        if p.cg_above_top_stage_m > f.length_m {
            return Err(ck.err(
                "vehicle.payload.cg_above_top_stage_m",
                format!(
                    "the payload's centre of mass ({} m) must lie inside the fairing ({} m long)",
                    p.cg_above_top_stage_m, f.length_m
                ),
            ));
        }
    }
    Ok(Vehicle {
        stages,
        payload,
        fairing,
    })
}

fn build_stage(
    ck: &Checker,
    i: usize,
    s: &StageConfig,
    x_aft_m: f64,
    doc: &MissionDocument,
) -> Result<Stage, MissionError> {
    let key = |k: &str| format!("vehicle.stage[{i}].{k}");
    let length_m = ck.positive(&key("length_m"), s.length_m)?;
    let diameter_m = ck.positive(&key("diameter_m"), s.diameter_m)?;
    let gross_mass_kg = ck.positive(&key("gross_mass_kg"), s.gross_mass_kg)?;
    let (propulsion, quoted_thrust_n) = match s.motor.as_ref().map(|m| (m.kind, m)) {
        None => (Propulsion::None, None),
        Some((MotorKind::Solid, motor)) => {
            let MotorConfig {
                propellant_mass_kg,
                isp_vac_s,
                burn_time_s,
                nozzle_exit_area_m2,
                thrust_shape,
                quoted_thrust_kn,
                ..
            } = motor;
            let m_p = ck.positive(&key("motor.propellant_mass_kg"), *propellant_mass_kg)?;
            let isp = ck.positive(&key("motor.isp_vac_s"), *isp_vac_s)?;
            let t_b = ck.positive(&key("motor.burn_time_s"), *burn_time_s)?;
            let a_e = ck.non_negative(&key("motor.nozzle_exit_area_m2"), *nozzle_exit_area_m2)?;
            let shape_key = key("motor.thrust_shape");
            let shape = match thrust_shape {
                None => ThrustShape::flat(),
                Some(ThrustShapeConfig {
                    tau: Some(tau),
                    level: Some(level),
                    csv: None,
                }) => ThrustShape::new(tau, level).map_err(|e| ck.model(&shape_key, e))?,
                Some(ThrustShapeConfig {
                    tau: None,
                    level: None,
                    csv: Some(csv),
                }) => {
                    let csv_key = format!("{shape_key}.csv");
                    let text = doc.read_table(&csv_key, csv)?;
                    parse_thrust_shape_csv(&text)
                        .map_err(|e| ck.err(&csv_key, format!("{csv}: {}", e.reason)))?
                }
                Some(_) => {
                    return Err(ck.err(
                        &shape_key,
                        "give `tau` and `level` together, or `csv` alone",
                    ))
                }
            };
            if m_p >= gross_mass_kg {
                return Err(ck.err(
                    &key("gross_mass_kg"),
                    format!(
                        "must exceed the motor's propellant mass ({m_p} kg), got {gross_mass_kg}"
                    ),
                ));
            }
            let quoted = quoted_thrust_kn
                .map(|q| {
                    ck.positive(&key("motor.quoted_thrust_kn"), q)
                        .map(|q| q * 1000.0)
                })
                .transpose()?;
            let motor = SolidMotor::new(isp, m_p, t_b, a_e, shape)
                .map_err(|e| ck.model(&key("motor"), e))?;
            (Propulsion::Solid(motor), quoted)
        }
    };
    let m_p = propulsion.propellant_mass_kg();
    let mass_model = match &s.mass_model {
        MassModelConfig::Geometry {
            grain_length_fraction,
        } => {
            let f = ck.range(
                &key("mass_model.grain_length_fraction"),
                *grain_length_fraction,
                0.05,
                1.0,
            )?;
            let grain_length = f * length_m;
            StageMassModel::Geometry {
                inert: MassProperties::cylinder_shell(
                    gross_mass_kg - m_p,
                    0.5 * diameter_m,
                    length_m,
                    x_aft_m,
                ),
                grain: PropellantGrain {
                    loaded_mass_kg: m_p,
                    outer_radius_m: 0.5 * diameter_m,
                    length_m: grain_length,
                    x_aft_m: x_aft_m + 0.5 * (length_m - grain_length),
                },
            }
        }
        MassModelConfig::Table { csv } => {
            let k = key("mass_model.csv");
            let text = doc.read_table(&k, csv)?;
            let table = parse_mass_table_csv(&text, x_aft_m)
                .map_err(|e| ck.err(&k, format!("{csv}: {}", e.reason)))?;
            let full = table.properties(1.0).mass_kg;
            let empty = table.properties(0.0).mass_kg;
            if (full - gross_mass_kg).abs() > 1e-3 * gross_mass_kg
                || (full - empty - m_p).abs() > 1e-3 * m_p
            {
                return Err(ck.err(
                    &k,
                    format!(
                        "{csv}: table mass {full} kg full / {empty} kg empty disagrees with gross mass \
                         {gross_mass_kg} kg and propellant {m_p} kg (0.1 % allowed)"
                    ),
                ));
            }
            StageMassModel::Table(table)
        }
        MassModelConfig::Rigid {
            x_cg_m,
            ixx_kg_m2,
            iyy_kg_m2,
            izz_kg_m2,
            ixy_kg_m2,
            ixz_kg_m2,
            iyz_kg_m2,
        } => {
            if m_p > 0.0 {
                return Err(ck.err(
                    &key("mass_model"),
                    "a rigid mass model is for a stage without propellant; use `table`",
                ));
            }
            let x = ck.range(&key("mass_model.x_cg_m"), *x_cg_m, -1e3, 1e3)?;
            let ixx = ck.positive(&key("mass_model.ixx_kg_m2"), *ixx_kg_m2)?;
            let iyy = ck.positive(&key("mass_model.iyy_kg_m2"), *iyy_kg_m2)?;
            let izz = ck.positive(&key("mass_model.izz_kg_m2"), *izz_kg_m2)?;
            let (ixy, ixz, iyz) = (*ixy_kg_m2, *ixz_kg_m2, *iyz_kg_m2);
            for (name, v) in [("ixy_kg_m2", ixy), ("ixz_kg_m2", ixz), ("iyz_kg_m2", iyz)] {
                ck.range(&key(&format!("mass_model.{name}")), v, -1e12, 1e12)?;
            }
            // Positive-integral products (Ixy = ∫xy dm) enter the tensor with a minus sign.
            let inertia = crate::frames::Matrix3::new(
                ixx, -ixy, -ixz, //
                -ixy, iyy, -iyz, //
                -ixz, -iyz, izz,
            );
            if inertia.symmetric_eigenvalues().iter().any(|&e| e <= 0.0)
                || ixx + iyy < izz
                || iyy + izz < ixx
                || ixx + izz < iyy
            {
                return Err(ck.err(
                    &key("mass_model"),
                    "the inertia tensor is not that of a body (positive definite, each \
                     principal moment at most the sum of the other two)",
                ));
            }
            StageMassModel::Rigid(MassProperties {
                mass_kg: gross_mass_kg,
                cg_body_m: Vector3::new(x_aft_m + x, 0.0, 0.0),
                inertia_cg_kg_m2: inertia,
            })
        }
    };
    let aero = match &s.aero {
        None => None,
        Some(a) => {
            let aero_key = key("aero.table_csv");
            let area = ck.positive(&key("aero.reference_area_m2"), a.reference_area_m2)?;
            let lref = ck.positive(&key("aero.reference_length_m"), a.reference_length_m)?;
            let mrp = ck.range(
                &key("aero.moment_reference_x_m"),
                a.moment_reference_x_m,
                -1e3,
                1e3,
            )?;
            let grid = doc.aero_grid(&aero_key, &a.table_csv)?;
            let mut table =
                crate::vehicle::AeroTable::from_grid(grid, area, lref, Vector3::new(mrp, 0.0, 0.0))
                    .map_err(|e| ck.model(&key("aero"), e))?;
            if let Some(d) = a.damping {
                let derivative = |name: &str, v: f64| {
                    ck.range(&key(&format!("aero.damping.{name}")), v, -1e4, 1e4)
                };
                table.damping = crate::vehicle::DampingDerivatives {
                    clp: derivative("clp", d.clp)?,
                    cmq: derivative("cmq", d.cmq)?,
                    cnr: derivative("cnr", d.cnr)?,
                };
            }
            Some(table)
        }
    };
    let control = match &s.control {
        None => ControlLimits::none(),
        Some(ctl) => ControlLimits {
            tvc_kind: ctl.tvc,
            tvc_max_rad: ck
                .range(&key("control.tvc_max_deg"), ctl.tvc_max_deg, 0.0, 30.0)?
                .to_radians(),
            tvc_rate_max_rad_s: ck
                .positive(&key("control.tvc_rate_max_deg_s"), ctl.tvc_rate_max_deg_s)?
                .to_radians(),
            rcs_torque_max_nm: ck
                .non_negative(&key("control.rcs_torque_max_nm"), ctl.rcs_torque_max_nm)?,
        },
    };
    Ok(Stage {
        name: s.name.clone(),
        length_m,
        diameter_m,
        x_aft_m,
        gross_mass_kg,
        propulsion,
        mass_model,
        aero,
        control,
        quoted_thrust_n,
    })
}

fn build_flight(
    ck: &Checker,
    f: &FlightConfig,
    initial: Option<&InitialStateConfig>,
    vehicle: &Vehicle,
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
    let pitchover = match (&f.pitchover, initial) {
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
        (None, None) => {
            return Err(ck.err(
                "flight.pitchover",
                "a launch from the pad needs a pitch-over (or give [initial_state])",
            ))
        }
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
    ignition[0] = Some(IgnitionRule::Clock { time_s: 0.0 });
    for (k, ig) in f.ignition.iter().enumerate() {
        let key = format!("flight.ignition[{k}]");
        if !(2..=n).contains(&ig.stage) {
            return Err(ck.err(
                &format!("{key}.stage"),
                format!("must be a stage number 2..={n}, got {}", ig.stage),
            ));
        }
        if ignition[ig.stage - 1].is_some() {
            return Err(ck.err(
                &format!("{key}.stage"),
                format!("stage {} is ignited twice", ig.stage),
            ));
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
        ignition[ig.stage - 1] = Some(rule);
    }
    let ignition: Vec<IgnitionRule> = ignition
        .into_iter()
        .enumerate()
        .map(|(i, t)| {
            t.ok_or_else(|| {
                ck.err(
                    "flight.ignition",
                    format!("no ignition for stage {}", i + 1),
                )
            })
        })
        .collect::<Result<_, _>>()?;
    // Clock ignitions in stage order, and never a clock ignition after an event-triggered
    // one below it (its time would not be known).
    let mut last_clock = (1, 0.0);
    let mut event_below = None;
    for (k, rule) in ignition.iter().enumerate().skip(1) {
        match rule.clock_time_s() {
            Some(t) => {
                if let Some(e) = event_below {
                    return Err(ck.err(
                        "flight.ignition",
                        format!(
                            "stage {} ignites on the clock above stage {e}, which ignites on \
                             an event",
                            k + 1
                        ),
                    ));
                }
                if t <= last_clock.1 {
                    return Err(ck.err(
                        "flight.ignition",
                        format!(
                            "stage {} must ignite after stage {} ({} s), got {t} s",
                            k + 1,
                            last_clock.0,
                            last_clock.1
                        ),
                    ));
                }
                last_clock = (k + 1, t);
            }
            None => event_below = event_below.or(Some(k + 1)),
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
    let mut steering = Vec::with_capacity(f.steering.len());
    for (k, ph) in f.steering.iter().enumerate() {
        let key = format!("flight.steering[{k}]");
        let start_s = ck.non_negative(&format!("{key}.start_s"), ph.start_s)?;
        if let Some(prev) = steering.last().map(|p: &SteeringPhase| p.start_s) {
            if start_s <= prev {
                return Err(ck.err(
                    &format!("{key}.start_s"),
                    format!("must be later than the previous phase ({prev} s), got {start_s}"),
                ));
            }
        }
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
                if time_s.len() != pitch_deg.len() || time_s.is_empty() {
                    return Err(ck.err(
                        &format!("{key}.law"),
                        "time_s and pitch_deg need the same, non-zero number of entries",
                    ));
                }
                if let Some(j) = crate::vehicle::first_non_increasing(time_s) {
                    return Err(ck.err(
                        &format!("{key}.law.time_s[{}]", j + 1),
                        "times must increase strictly",
                    ));
                }
                for (j, v) in pitch_deg.iter().enumerate() {
                    ck.range(&format!("{key}.law.pitch_deg[{j}]"), *v, -90.0, 90.0)?;
                }
                SteeringLaw::PitchProgram {
                    time_s: time_s.clone(),
                    pitch_rad: pitch_deg.iter().map(|v| v.to_radians()).collect(),
                }
            }
        };
        steering.push(SteeringPhase { start_s, law });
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
        fairing_jettison,
        steering,
    })
}

fn build_integrator(
    ck: &Checker,
    i: &IntegratorConfig,
    o: &OutputConfig,
) -> Result<IntegratorSettings, MissionError> {
    let max_time_s = ck.range(
        "integrator.max_time_s",
        i.max_time_s,
        1e-3,
        MAX_TIME_LIMIT_S,
    )?;
    let output_interval_s = ck.positive("output.interval_s", o.interval_s)?;
    if max_time_s / output_interval_s > MAX_OUTPUT_ROWS {
        return Err(ck.err(
            "output.interval_s",
            format!(
                "would write more than {MAX_OUTPUT_ROWS} rows over integrator.max_time_s = \
                 {max_time_s} s: needs >= {}, got {output_interval_s}",
                max_time_s / MAX_OUTPUT_ROWS
            ),
        ));
    }
    if !(1..=MAX_STEPS_LIMIT).contains(&i.max_steps) {
        return Err(ck.err(
            "integrator.max_steps",
            format!("must be within [1, {MAX_STEPS_LIMIT}], got {}", i.max_steps),
        ));
    }
    Ok(IntegratorSettings {
        method: i.method,
        step_s: ck.range("integrator.step_s", i.step_s, 1e-6, 10.0)?,
        relative_tolerance: ck.range(
            "integrator.relative_tolerance",
            i.relative_tolerance,
            1e-14,
            1e-2,
        )?,
        max_time_s,
        coast_step_s: ck.range("integrator.coast_step_s", i.coast_step_s, 1e-6, 60.0)?,
        step_3dof_s: ck.range("integrator.step_3dof_s", i.step_3dof_s, 1e-6, 60.0)?,
        max_steps: i.max_steps,
        output_interval_s,
    })
}

fn build_sensitivity(ck: &Checker, s: &SensitivityConfig) -> Result<Vec<SweepRange>, MissionError> {
    NamedParam::ALL
        .iter()
        .map(|&param| {
            let (from, to, steps) = match s.range.get(&param) {
                Some(r) => (r.from, r.to, r.steps),
                None => {
                    let (a, b) = param.paper_range();
                    (a, b, 21)
                }
            };
            let key = format!("sensitivity.range.{}", param.name());
            if !(from.is_finite() && to.is_finite() && from < to) {
                return Err(ck.err(
                    &key,
                    format!("needs finite from < to, got from = {from}, to = {to}"),
                ));
            }
            if steps < 2 {
                return Err(ck.err(
                    &format!("{key}.steps"),
                    format!("must be >= 2, got {steps}"),
                ));
            }
            Ok(SweepRange {
                param,
                from,
                to,
                steps,
            })
        })
        .collect()
}

/// `[dynamics]`: the variable-mass terms.
fn build_variable_mass_terms(
    ck: &Checker,
    d: &DynamicsConfig,
) -> Result<VariableMassTerms, MissionError> {
    match (d.variable_mass_terms, d.inertia_rate_factor) {
        (true, Some(_)) => Err(ck.err(
            "dynamics.inertia_rate_factor",
            "variable_mass_terms already includes the whole -(dJ/dt) w term: give one or the other",
        )),
        (true, None) => Ok(VariableMassTerms {
            jet_damping: true,
            inertia_rate_factor: 1.0,
        }),
        (false, k) => Ok(VariableMassTerms {
            jet_damping: false,
            inertia_rate_factor: ck.range(
                "dynamics.inertia_rate_factor",
                k.unwrap_or(0.0),
                0.0,
                1.0,
            )?,
        }),
    }
}

/// `[dispersions]`: each key a named parameter or a key path to a numeric value of the
/// document, each distribution finite with σ > 0 and min < max.
fn build_dispersions(
    ck: &Checker,
    dispersions: &std::collections::BTreeMap<String, DispersionConfig>,
    doc: &MissionDocument,
) -> Result<Vec<Dispersion>, MissionError> {
    let mut out = Vec::new();
    for (name, d) in dispersions {
        let key = crate::params::key_in_table("dispersions", name);
        let param = Parameter::parse(name).map_err(|e| ck.err(&key, e.to_string()))?;
        param
            .nominal(&doc.value)
            .map_err(|e| ck.err(&key, e.to_string()))?;
        let finite = |field: &str, v: f64| {
            if v.is_finite() {
                Ok(v)
            } else {
                Err(ck.err(
                    &format!("{key}.{field}"),
                    format!("must be finite, got {v}"),
                ))
            }
        };
        let sigma_ok = |v: f64| {
            ck.positive(&format!("{key}.sigma"), v)?;
            finite("sigma", v)
        };
        let bounds = |min: f64, max: f64| -> Result<(), MissionError> {
            finite("min", min)?;
            finite("max", max)?;
            if min < max {
                Ok(())
            } else {
                Err(ck.err(
                    &key,
                    format!("needs min < max, got min = {min}, max = {max}"),
                ))
            }
        };
        let distribution = match *d {
            DispersionConfig::Normal { mean, sigma } => Distribution::Normal {
                mean: finite("mean", mean)?,
                sigma: sigma_ok(sigma)?,
            },
            DispersionConfig::Uniform { min, max } => {
                bounds(min, max)?;
                Distribution::Uniform { min, max }
            }
            DispersionConfig::TruncatedNormal {
                mean,
                sigma,
                min,
                max,
            } => {
                let mean = finite("mean", mean)?;
                let sigma = sigma_ok(sigma)?;
                bounds(min, max)?;
                if !(min <= mean && mean <= max && max - min >= sigma) {
                    return Err(ck.err(
                        &key,
                        format!(
                            "a truncated normal needs min <= mean <= max and max - min >= sigma \
                             (so that draws are accepted often), got mean = {mean}, sigma = \
                             {sigma}, min = {min}, max = {max}"
                        ),
                    ));
                }
                Distribution::TruncatedNormal {
                    mean,
                    sigma,
                    min,
                    max,
                }
            }
        };
        out.push(Dispersion {
            param,
            distribution,
        });
    }
    Ok(out)
}

/// `[estimates]`: key path → reasoning, for values that come from no source. Each key path
/// must name an existing value so that the list cannot go stale.
fn build_estimates(
    ck: &Checker,
    estimates: &std::collections::BTreeMap<String, String>,
    doc: &MissionDocument,
) -> Result<Vec<(String, String)>, MissionError> {
    let mut out = Vec::new();
    for (path, reason) in estimates {
        let key = format!("estimates.{path:?}");
        let exists = KeyPath::parse(path)
            .ok()
            .and_then(|k| k.get(&doc.value).map(|_| ()))
            .is_some();
        if !exists {
            return Err(ck.err(&key, "names no value in this mission"));
        }
        out.push((path.clone(), reason.to_string()));
    }
    Ok(out)
}
