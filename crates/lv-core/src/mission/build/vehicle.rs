//! `[vehicle]`: stages (motor, mass model, aerodynamics, control), payload and fairing.

use super::Checker;
use crate::error::MissionError;
use crate::frames::Vector3;
use crate::mission::config::*;
use crate::mission::MissionDocument;
use crate::vehicle::tables::{parse_mass_table_csv, parse_thrust_shape_csv};
use crate::vehicle::{
    Aerodynamics, BoosterGroup, BoosterJettison, ControlLimits, DragOnly, Fairing, Fins,
    MassProperties, PropellantGrain, Propulsion, SolidMotor, Stage, StageMassModel, ThrustShape,
    Vehicle,
};

pub(super) fn build_vehicle(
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
                spent_drag: build_spent_drag(
                    ck,
                    f.spent_aero.as_ref(),
                    "vehicle.fairing.spent_aero",
                    length,
                    diameter,
                )?,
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
    let boosters = v
        .booster
        .iter()
        .enumerate()
        .map(|(i, b)| build_booster(ck, i, b, doc))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Vehicle {
        stages,
        payload,
        fairing,
        boosters,
    })
}

/// `[[vehicle.booster]]` number `i`, beside stage 1.
fn build_booster(
    ck: &Checker,
    i: usize,
    b: &BoosterConfig,
    doc: &MissionDocument,
) -> Result<BoosterGroup, MissionError> {
    let key = |k: &str| format!("vehicle.booster[{i}].{k}");
    if !(2..=64).contains(&b.count) {
        return Err(ck.err(
            &key("count"),
            format!(
                "must be within [2, 64] (a ring about the axis: one booster's off-axis thrust is not modelled), got {}",
                b.count
            ),
        ));
    }
    let gross_mass_kg = ck.positive(&key("gross_mass_kg"), b.gross_mass_kg)?;
    let (propulsion, _) = build_propulsion(
        ck,
        b.motor.as_ref(),
        b.engine.as_ref(),
        gross_mass_kg,
        &key,
        doc,
    )?;
    if matches!(propulsion, Propulsion::None) {
        return Err(ck.err(&key("motor"), "a booster needs a motor or an engine"));
    }
    if propulsion
        .liquid()
        .is_some_and(|e| e.cutoff_condition.is_some())
    {
        return Err(ck.err(
            &key("engine.cutoff"),
            "a booster's burn ends at depletion, a time or a residual: not on a condition",
        ));
    }
    let ignition_s = ck.non_negative(&key("ignition_s"), b.ignition_s)?;
    let jettison = match (b.jettison_after_burnout_s, b.jettison_time_s) {
        (None, None) => BoosterJettison::AfterBurnout { delay_s: 0.0 },
        (Some(d), None) => BoosterJettison::AfterBurnout {
            delay_s: ck.non_negative(&key("jettison_after_burnout_s"), d)?,
        },
        (None, Some(t)) => BoosterJettison::AtTime {
            time_s: ck.positive(&key("jettison_time_s"), t)?,
        },
        (Some(_), Some(_)) => {
            return Err(ck.err(
                &key("jettison_time_s"),
                "give jettison_after_burnout_s or jettison_time_s, not both",
            ))
        }
    };
    let length_m = ck.positive(&key("length_m"), b.length_m)?;
    let diameter_m = ck.positive(&key("diameter_m"), b.diameter_m)?;
    let spent_drag = build_spent_drag(
        ck,
        b.spent_aero.as_ref(),
        &key("spent_aero"),
        length_m,
        diameter_m,
    )?;
    let group = BoosterGroup {
        name: b.name.clone(),
        length_m,
        diameter_m,
        spent_drag,
        count: b.count,
        gross_mass_kg,
        propulsion,
        ignition_s,
        jettison,
        x_cg_m: ck.range(&key("x_cg_m"), b.x_cg_m, 0.0, 1e3)?,
        radius_m: ck.positive(&key("radius_m"), b.radius_m)?,
    };
    if group.jettison_s() < group.ignition_s {
        return Err(ck.err(
            &key("jettison_time_s"),
            format!("the group is jettisoned before it ignites at {ignition_s} s"),
        ));
    }
    Ok(group)
}

pub(super) fn build_stage(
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
    let (propulsion, quoted_thrust_n) = build_propulsion(
        ck,
        s.motor.as_ref(),
        s.engine.as_ref(),
        gross_mass_kg,
        &key,
        doc,
    )?;
    let m_p = propulsion.propellant_mass_kg();
    let mass_model = match &s.mass_model {
        MassModelConfig::Geometry { .. } if propulsion.liquid().is_some() => {
            return Err(ck.err(
                &key("mass_model.model"),
                "\"geometry\" models a solid grain: a liquid stage uses \"tank\" or \"table\"",
            ))
        }
        MassModelConfig::Tank { .. } if propulsion.solid().is_some() => {
            return Err(ck.err(
                &key("mass_model.model"),
                "\"tank\" models a liquid's column: a solid stage uses \"geometry\" or \"table\"",
            ))
        }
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
        MassModelConfig::Tank {
            tank_length_fraction,
        } => {
            let f = ck.range(
                &key("mass_model.tank_length_fraction"),
                *tank_length_fraction,
                0.05,
                1.0,
            )?;
            let tank_length = f * length_m;
            StageMassModel::Tank {
                inert: MassProperties::cylinder_shell(
                    gross_mass_kg - m_p,
                    0.5 * diameter_m,
                    length_m,
                    x_aft_m,
                ),
                tank: crate::vehicle::PropellantTank {
                    loaded_mass_kg: m_p,
                    radius_m: 0.5 * diameter_m,
                    length_m: tank_length,
                    x_aft_m: x_aft_m + 0.5 * (length_m - tank_length),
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
    let aero = s
        .aero
        .as_ref()
        .map(|a| build_aero(ck, a, doc, &key, "aero"))
        .transpose()?;
    let aero_power_off = match (&s.aero_power_off, &aero) {
        (Some(_), None) => {
            return Err(ck.err(
                &key("aero_power_off"),
                "needs the stage's aero (its power-on aerodynamics) beside it",
            ))
        }
        (Some(a), Some(_)) => Some(build_aero(ck, a, doc, &key, "aero_power_off")?),
        (None, _) => None,
    };
    let control = match &s.control {
        None => ControlLimits::none(),
        Some(ctl) if ctl.tvc == TvcKind::None && ctl.tvc_max_deg != 0.0 => {
            return Err(ck.err(
                &key("control.tvc_max_deg"),
                format!(
                    "tvc = \"none\" does not deflect: give 0 (or a TVC kind), got {}",
                    ctl.tvc_max_deg
                ),
            ))
        }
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
    let fins = s
        .control
        .as_ref()
        .and_then(|c| c.fins.as_ref())
        .map(|f| build_fins(ck, f, doc, &key))
        .transpose()?;
    let spent_drag = build_spent_drag(
        ck,
        s.spent_aero.as_ref(),
        &key("spent_aero"),
        length_m,
        diameter_m,
    )?;
    Ok(Stage {
        name: s.name.clone(),
        length_m,
        diameter_m,
        x_aft_m,
        gross_mass_kg,
        propulsion,
        mass_model,
        aero,
        aero_power_off,
        control,
        fins,
        spent_drag,
        quoted_thrust_n,
    })
}

/// `spent_aero` of a body of `length_m` and `diameter_m` that leaves the vehicle, at key
/// path `path`: a drag coefficient on an area or a ballistic coefficient; a tumbling
/// cylinder when the file gives none.
fn build_spent_drag(
    ck: &Checker,
    a: Option<&SpentAeroConfig>,
    path: &str,
    length_m: f64,
    diameter_m: f64,
) -> Result<DragOnly, MissionError> {
    let k = |name: &str| format!("{path}.{name}");
    match a {
        None => Ok(crate::vehicle::tumbling_cylinder_drag(length_m, diameter_m)),
        Some(SpentAeroConfig {
            cd: None,
            reference_area_m2: None,
            ballistic_coefficient_kg_m2: Some(beta),
        }) => Ok(DragOnly::Ballistic {
            ballistic_coefficient_kg_m2: ck.positive(&k("ballistic_coefficient_kg_m2"), *beta)?,
        }),
        Some(SpentAeroConfig {
            cd: Some(cd),
            reference_area_m2: Some(area),
            ballistic_coefficient_kg_m2: None,
        }) => Ok(DragOnly::Constant {
            cd: ck.range(&k("cd"), *cd, 0.0, 100.0)?,
            reference_area_m2: ck.positive(&k("reference_area_m2"), *area)?,
        }),
        Some(_) => Err(ck.err(
            path,
            "give cd with reference_area_m2, or ballistic_coefficient_kg_m2 (one of them)",
        )),
    }
}

/// `[vehicle.stage.control.fins]`: the derivative table with its reference quantities and
/// the actuator limits, each checked with its key path.
fn build_fins(
    ck: &Checker,
    f: &FinsConfig,
    doc: &MissionDocument,
    key: &dyn Fn(&str) -> String,
) -> Result<Fins, MissionError> {
    let k = |name: &str| key(&format!("control.fins.{name}"));
    let area = ck.positive(&k("reference_area_m2"), f.reference_area_m2)?;
    let length = ck.positive(&k("reference_length_m"), f.reference_length_m)?;
    let mrp = ck.range(
        &k("moment_reference_x_m"),
        f.moment_reference_x_m,
        -1e3,
        1e3,
    )?;
    let max_deg = ck.range(&k("max_deg"), f.max_deg, 0.0, 45.0)?;
    if max_deg == 0.0 {
        return Err(ck.err(
            &k("max_deg"),
            "must be > 0: fins that cannot deflect are none",
        ));
    }
    let rate = ck.positive(&k("rate_max_deg_s"), f.rate_max_deg_s)?;
    let grid = doc.fin_grid(&k("table_csv"), &f.table_csv)?;
    let derivatives =
        crate::vehicle::AeroTable::from_grid(grid, area, length, Vector3::new(mrp, 0.0, 0.0))
            .map_err(|e| ck.model(&k("table_csv"), e))?;
    Ok(Fins {
        derivatives,
        max_rad: max_deg.to_radians(),
        rate_max_rad_s: rate.to_radians(),
    })
}

/// `[vehicle.stage.aero]` (or `aero_power_off`, the table `section` of the stage at
/// `stage_key`): a table, a constant drag coefficient or a ballistic coefficient, whichever
/// keys the file gives (and only those of one kind).
fn build_aero(
    ck: &Checker,
    a: &AeroConfig,
    doc: &MissionDocument,
    stage_key: &dyn Fn(&str) -> String,
    section: &str,
) -> Result<Aerodynamics, MissionError> {
    let key = |name: &str| stage_key(&format!("{section}.{name}"));
    let table_keys = [
        ("table_csv", a.table_csv.is_some()),
        ("reference_length_m", a.reference_length_m.is_some()),
        ("moment_reference_x_m", a.moment_reference_x_m.is_some()),
        ("damping", a.damping.is_some()),
    ];
    let refuse = |present: &[(&str, bool)], kind: &str| -> Result<(), MissionError> {
        match present.iter().find(|(_, p)| *p) {
            Some((name, _)) => Err(ck.err(
                &key(name),
                format!("is not used by {kind}: give a table, cd, or ballistic_coefficient_kg_m2"),
            )),
            None => Ok(()),
        }
    };
    if let Some(beta) = a.ballistic_coefficient_kg_m2 {
        refuse(&table_keys, "a ballistic coefficient")?;
        refuse(
            &[
                ("cd", a.cd.is_some()),
                ("reference_area_m2", a.reference_area_m2.is_some()),
            ],
            "a ballistic coefficient",
        )?;
        return Ok(Aerodynamics::Drag(DragOnly::Ballistic {
            ballistic_coefficient_kg_m2: ck.positive(&key("ballistic_coefficient_kg_m2"), beta)?,
        }));
    }
    let area = |a: Option<f64>| {
        let k = key("reference_area_m2");
        ck.positive(&k, a.ok_or_else(|| ck.err(&k, "is missing"))?)
    };
    if let Some(cd) = a.cd {
        refuse(&table_keys, "a constant drag coefficient")?;
        return Ok(Aerodynamics::Drag(DragOnly::Constant {
            cd: ck.range(&key("cd"), cd, 0.0, 100.0)?,
            reference_area_m2: area(a.reference_area_m2)?,
        }));
    }
    let aero_key = key("table_csv");
    let csv = a.table_csv.as_ref().ok_or_else(|| {
        ck.err(
            &aero_key,
            "is missing: give a table (table_csv, reference_area_m2, reference_length_m, moment_reference_x_m), cd with reference_area_m2, or ballistic_coefficient_kg_m2",
        )
    })?;
    let required = |name: &str, v: Option<f64>| {
        let k = key(name);
        v.ok_or_else(|| ck.err(&k, "is missing (a table needs it)"))
    };
    let area = area(a.reference_area_m2)?;
    let lref = ck.positive(
        &key("reference_length_m"),
        required("reference_length_m", a.reference_length_m)?,
    )?;
    let mrp = ck.range(
        &key("moment_reference_x_m"),
        required("moment_reference_x_m", a.moment_reference_x_m)?,
        -1e3,
        1e3,
    )?;
    let grid = doc.aero_grid(&aero_key, csv)?;
    let mut table =
        crate::vehicle::AeroTable::from_grid(grid, area, lref, Vector3::new(mrp, 0.0, 0.0))
            .map_err(|e| ck.model(&stage_key(section), e))?;
    if let Some(d) = a.damping {
        let derivative =
            |name: &str, v: f64| ck.range(&key(&format!("damping.{name}")), v, -1e4, 1e4);
        table.damping = crate::vehicle::DampingDerivatives {
            clp: derivative("clp", d.clp)?,
            cmq: derivative("cmq", d.cmq)?,
            cnr: derivative("cnr", d.cnr)?,
        };
    }
    Ok(Aerodynamics::Table(table))
}

/// Sea-level standard pressure, Pa: an engine's exit area from its sea-level and vacuum
/// thrust, A_e = (T_vac − T_sl)/p0.
const SEA_LEVEL_PRESSURE_PA: f64 = 101_325.0;

/// `[vehicle.stage.engine]`: the totals of its engines, the throttle schedule and the
/// cutoff, each value checked with its key path.
fn build_engine(
    ck: &Checker,
    e: &EngineConfig,
    gross_mass_kg: f64,
    key: &dyn Fn(&str) -> String,
) -> Result<(Propulsion, Option<f64>), MissionError> {
    let k = |name: &str| key(&format!("engine.{name}"));
    let count = e.count.unwrap_or(1);
    if !(1..=100).contains(&count) {
        return Err(ck.err(&k("count"), format!("must be within [1, 100], got {count}")));
    }
    let n = f64::from(count);
    let thrust_vac = ck.positive(&k("thrust_vac_n"), e.thrust_vac_n)?;
    let mass_flow = match (e.isp_vac_s, e.mass_flow_kg_s) {
        (Some(isp), None) => {
            thrust_vac / (ck.positive(&k("isp_vac_s"), isp)? * crate::vehicle::G0_M_S2)
        }
        (None, Some(mdot)) => ck.positive(&k("mass_flow_kg_s"), mdot)?,
        _ => {
            return Err(ck.err(
                &k("isp_vac_s"),
                "give isp_vac_s or mass_flow_kg_s (one of them)",
            ))
        }
    };
    let exit_area = match (e.thrust_sl_n, e.nozzle_exit_area_m2) {
        (None, None) => 0.0,
        (None, Some(a)) => ck.non_negative(&k("nozzle_exit_area_m2"), a)?,
        (Some(t_sl), None) => {
            let t_sl = ck.positive(&k("thrust_sl_n"), t_sl)?;
            if t_sl > thrust_vac {
                return Err(ck.err(
                    &k("thrust_sl_n"),
                    format!("must not exceed thrust_vac_n ({thrust_vac} N), got {t_sl}"),
                ));
            }
            (thrust_vac - t_sl) / SEA_LEVEL_PRESSURE_PA
        }
        (Some(_), Some(_)) => {
            return Err(ck.err(
                &k("thrust_sl_n"),
                "give thrust_sl_n or nozzle_exit_area_m2, not both",
            ))
        }
    };
    let m_p = ck.positive(&k("propellant_mass_kg"), e.propellant_mass_kg)?;
    if m_p >= gross_mass_kg {
        return Err(ck.err(
            &key("gross_mass_kg"),
            format!("must exceed the engine's propellant mass ({m_p} kg), got {gross_mass_kg}"),
        ));
    }
    let throttle = match &e.throttle {
        None => crate::vehicle::Throttle::full(),
        Some(t) => crate::vehicle::Throttle::new(&t.time_s, &t.level)
            .map_err(|err| ck.model(&k("throttle"), err))?,
    };
    let cutoff = e.cutoff.clone().unwrap_or_default();
    let left = cutoff
        .propellant_left_kg
        .map(|l| ck.range(&k("cutoff.propellant_left_kg"), l, 0.0, m_p * (1.0 - 1e-9)))
        .transpose()?
        .unwrap_or(0.0);
    let cutoff_time = cutoff
        .time_s
        .map(|t| ck.positive(&k("cutoff.time_s"), t))
        .transpose()?;
    let condition = cutoff_condition(ck, &cutoff, &|name| k(&format!("cutoff.{name}")))?;
    let engine = crate::vehicle::LiquidEngine::new(
        count,
        n * thrust_vac,
        n * mass_flow,
        n * exit_area,
        m_p,
        m_p - left,
        throttle,
        cutoff_time,
        condition,
    )
    .map_err(|err| ck.model(&key("engine"), err))?;
    let quoted = e
        .quoted_thrust_kn
        .map(|q| ck.positive(&k("quoted_thrust_kn"), q).map(|q| q * 1000.0))
        .transpose()?;
    Ok((Propulsion::Liquid(engine), quoted))
}

/// The condition of a `cutoff = { ... }` table, if it gives one (at most one; `key` makes
/// a field's key path).
pub(super) fn cutoff_condition(
    ck: &Checker,
    cutoff: &crate::mission::config::CutoffConfig,
    key: &dyn Fn(&str) -> String,
) -> Result<Option<crate::vehicle::CutoffCondition>, MissionError> {
    use crate::vehicle::CutoffCondition;
    let conditions = [
        cutoff
            .velocity_inertial_mps
            .map(|v| ck.positive(&key("velocity_inertial_mps"), v))
            .transpose()?
            .map(|mps| CutoffCondition::InertialVelocity { mps }),
        cutoff
            .apogee_altitude_km
            .map(|h| ck.range(&key("apogee_altitude_km"), h, 0.0, 1e6))
            .transpose()?
            .map(|h| CutoffCondition::ApogeeAltitude { m: 1000.0 * h }),
        cutoff
            .orbital_energy_j_kg
            .map(|e| ck.range(&key("orbital_energy_j_kg"), e, -1e9, 1e9))
            .transpose()?
            .map(|j_kg| CutoffCondition::OrbitalEnergy { j_kg }),
        cutoff
            .perigee_altitude_km
            .map(|h| ck.range(&key("perigee_altitude_km"), h, 0.0, 1e6))
            .transpose()?
            .map(|h| CutoffCondition::PerigeeAltitude { m: 1000.0 * h }),
    ];
    let mut given = conditions.iter().flatten();
    let condition = given.next().copied();
    if given.next().is_some() {
        let whole = key("");
        return Err(ck.err(
            whole.trim_end_matches('.'),
            "give at most one condition (velocity_inertial_mps, apogee_altitude_km, perigee_altitude_km or orbital_energy_j_kg)",
        ));
    }
    Ok(condition)
}

/// The propulsion of a stage or a booster: a solid `motor`, liquid `engine`s, or neither;
/// with the thrust its source quotes (N), a check value.
fn build_propulsion(
    ck: &Checker,
    motor: Option<&MotorConfig>,
    engine: Option<&EngineConfig>,
    gross_mass_kg: f64,
    key: &dyn Fn(&str) -> String,
    doc: &MissionDocument,
) -> Result<(Propulsion, Option<f64>), MissionError> {
    if motor.is_some() && engine.is_some() {
        return Err(ck.err(
            &key("engine"),
            "a stage has a solid motor or liquid engines, not both",
        ));
    }
    Ok(match motor.map(|m| (m.kind, m)) {
        None => match engine {
            None => (Propulsion::None, None),
            Some(e) => build_engine(ck, e, gross_mass_kg, &key)?,
        },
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
    })
}
