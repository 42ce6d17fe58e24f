//! Attitude command laws: where the vehicle's x axis should point, as an attitude
//! `q_body_from_ecef`. The 3DOF model flies these exactly; the 6DOF model's autopilot
//! ([`crate::control`]) follows them.

use crate::closed_loop::{FixedPlane, Steering};
use crate::frames::{
    dcm_from_direction_zero_roll, dcm_from_quat, dcm_from_x_axis_zero_roll, quat_from_dcm,
    quat_from_euler321, Attitude, EarthRotation, Euler321, Matrix3, Quaternion, SinCos, Vector3,
};
use crate::model::{Mission, SteeringLaw};
use std::f64::consts::{FRAC_PI_2, TAU};

/// The law in force, with what it needs.
#[derive(Debug, Clone, PartialEq)]
pub enum GuidanceMode {
    /// Body x along the local vertical, yawed to the launch azimuth.
    Vertical,
    /// Pitch from 90° down by the manoeuvre angle, linearly in time, in the azimuth plane.
    Pitchover,
    /// Zero angle of attack and sideslip (body x along the Earth-relative velocity).
    GravityTurn,
    /// A fixed inertial attitude.
    InertialHold {
        /// The held attitude.
        q_body_from_eci: Quaternion,
    },
    /// Pitch above the local horizontal against time, steering to the target inclination.
    PitchProgram {
        /// Times, s.
        time_s: Vec<f64>,
        /// Pitch, rad.
        pitch_rad: Vec<f64>,
    },
    /// Constant pitch above the local horizontal, steering to the target inclination.
    LocalHorizontal {
        /// Pitch offset, rad.
        pitch_offset_rad: f64,
    },
    /// Pitch and yaw against time in the launch inertial frame.
    InertialProgram {
        /// Times, s (mission times).
        time_s: Vec<f64>,
        /// Elevation above the launch horizontal plane, rad.
        pitch_rad: Vec<f64>,
        /// Azimuth from the launch north toward east, rad.
        yaw_rad: Vec<f64>,
    },
    /// tan θ = (a + b τ) / (c + d τ) in the launch inertial frame, τ = t − origin.
    BilinearTangent {
        /// The phase start, s (mission time).
        origin_s: f64,
        /// a.
        a: f64,
        /// b, 1/s.
        b_per_s: f64,
        /// c.
        c: f64,
        /// d, 1/s.
        d_per_s: f64,
        /// Azimuth from the launch north toward east, rad.
        yaw_rad: f64,
    },
    /// Closed-loop guidance: the latest cycle's solution.
    ClosedLoop {
        /// The law flown until the next cycle.
        steering: Steering,
    },
}

/// The guidance law in force, as the trajectory's `phase` column names it
/// ([`std::fmt::Display`]: `vertical`, `pitchover`, `gravity_turn`, `inertial_hold`,
/// `pitch_program`, `local_horizontal`, `inertial_program`, `bilinear_tangent`,
/// `closed_loop`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GuidancePhase {
    /// [`GuidanceMode::Vertical`].
    Vertical,
    /// [`GuidanceMode::Pitchover`].
    Pitchover,
    /// [`GuidanceMode::GravityTurn`].
    GravityTurn,
    /// [`GuidanceMode::InertialHold`].
    InertialHold,
    /// [`GuidanceMode::PitchProgram`].
    PitchProgram,
    /// [`GuidanceMode::LocalHorizontal`].
    LocalHorizontal,
    /// [`GuidanceMode::InertialProgram`].
    InertialProgram,
    /// [`GuidanceMode::BilinearTangent`].
    BilinearTangent,
    /// [`GuidanceMode::ClosedLoop`].
    ClosedLoop,
}

impl GuidancePhase {
    /// The name in the outputs.
    pub fn name(self) -> &'static str {
        match self {
            Self::Vertical => "vertical",
            Self::Pitchover => "pitchover",
            Self::GravityTurn => "gravity_turn",
            Self::InertialHold => "inertial_hold",
            Self::PitchProgram => "pitch_program",
            Self::LocalHorizontal => "local_horizontal",
            Self::InertialProgram => "inertial_program",
            Self::BilinearTangent => "bilinear_tangent",
            Self::ClosedLoop => "closed_loop",
        }
    }
}

impl std::fmt::Display for GuidancePhase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl GuidanceMode {
    /// The first time after `t_s` (s) where the law's command has a corner (a node of a
    /// pitch program); infinite if none.
    pub fn next_corner_s(&self, t_s: f64) -> f64 {
        match self {
            Self::PitchProgram { time_s, .. } | Self::InertialProgram { time_s, .. } => time_s
                .iter()
                .copied()
                .find(|&t| t > t_s)
                .unwrap_or(f64::INFINITY),
            _ => f64::INFINITY,
        }
    }

    /// Which law this is, without its data.
    pub fn phase(&self) -> GuidancePhase {
        match self {
            Self::Vertical => GuidancePhase::Vertical,
            Self::Pitchover => GuidancePhase::Pitchover,
            Self::GravityTurn => GuidancePhase::GravityTurn,
            Self::InertialHold { .. } => GuidancePhase::InertialHold,
            Self::PitchProgram { .. } => GuidancePhase::PitchProgram,
            Self::LocalHorizontal { .. } => GuidancePhase::LocalHorizontal,
            Self::InertialProgram { .. } => GuidancePhase::InertialProgram,
            Self::BilinearTangent { .. } => GuidancePhase::BilinearTangent,
            Self::ClosedLoop { .. } => GuidancePhase::ClosedLoop,
        }
    }
}

/// Guidance for one flight: the laws plus the target plane fixed at lift-off.
#[derive(Debug, Clone)]
pub struct Guidance {
    /// The launch azimuth with its sine and cosine.
    azimuth: SinCos,
    pitchover_start_s: f64,
    pitchover_end_s: f64,
    pitchover_angle_rad: f64,
    earth: EarthRotation,
    /// Cosine of the inclination the in-plane steering aims at (None: hold the launch
    /// azimuth); the law needs only the cosine, taken once here.
    aim_cos_inclination: Option<f64>,
    /// The launch inertial frame: the launch site's NED frame at lift-off, fixed in ECI.
    q_launch_ned_from_eci: Quaternion,
    /// The plane fixed in ECI at lift-off that holds the launch site's vertical (through
    /// the planet's centre on a round planet) and the launch azimuth.
    launch_plane: FixedPlane,
}

/// Time constant with which inclination steering turns the inertial velocity onto the
/// target heading, s.
const PLANE_STEERING_TIME_S: f64 = 30.0;
/// Largest yaw the inclination steering commands beyond the target heading, rad.
const PLANE_STEERING_MAX_RAD: f64 = 0.35;

impl Guidance {
    /// Guidance for `mission`.
    pub fn new(mission: &Mission) -> Self {
        let f = &mission.flight;
        let c_ned_from_eci = mission
            .shape
            .dcm_ned_from_ecef(mission.launch_site.lat_rad, mission.launch_site.lon_rad)
            * mission.earth_rotation.dcm_ecef_from_eci(0.0);
        let r_site_eci = mission.earth_rotation.dcm_eci_from_ecef(0.0)
            * mission.shape.geodetic_to_ecef(&mission.launch_site);
        let (north, east) = (
            c_ned_from_eci.row(0).transpose(),
            c_ned_from_eci.row(1).transpose(),
        );
        let along = f.azimuth_rad.cos() * north + f.azimuth_rad.sin() * east;
        let up = if mission.shape.has_orbits() {
            r_site_eci.normalize()
        } else {
            -c_ned_from_eci.row(2).transpose()
        };
        let normal_eci = up.cross(&along).normalize();
        Self {
            azimuth: SinCos::of(f.azimuth_rad),
            // Without a pitch-over the law is never entered.
            pitchover_start_s: f.pitchover.map_or(0.0, |p| p.start_s),
            pitchover_end_s: f.pitchover.map_or(1.0, |p| p.end_s),
            pitchover_angle_rad: f.pitchover.map_or(0.0, |p| p.angle_rad),
            earth: mission.earth_rotation,
            aim_cos_inclination: f
                .steering_inclination_rad
                .or(mission.target.map(|t| t.inclination_rad))
                .map(f64::cos),
            q_launch_ned_from_eci: quat_from_dcm(&c_ned_from_eci),
            launch_plane: FixedPlane {
                normal_eci,
                offset_m: if mission.shape.has_orbits() {
                    0.0
                } else {
                    r_site_eci.dot(&normal_eci)
                },
            },
        }
    }

    /// The launch plane: fixed in ECI at lift-off, holding the launch site's vertical and
    /// the launch azimuth ([`crate::closed_loop::TargetPlane::Launch`]).
    pub fn launch_plane(&self) -> FixedPlane {
        self.launch_plane
    }

    /// The mode for a steering law of the flight plan; an inertial hold takes the attitude
    /// the vehicle has at the phase start (`q_body_from_ecef` at time `t_s`).
    /// The mode of `law` entered at `t_s` with the attitude `q_body_from_ecef`; a pitch
    /// program's times count from `program_origin_s` (0: they are mission times).
    pub fn mode_for(
        &self,
        law: &SteeringLaw,
        t_s: f64,
        program_origin_s: f64,
        q_body_from_ecef: &Quaternion,
    ) -> GuidanceMode {
        match law {
            SteeringLaw::GravityTurn => GuidanceMode::GravityTurn,
            SteeringLaw::InertialHold => GuidanceMode::InertialHold {
                q_body_from_eci: q_body_from_ecef * self.q_ecef_from_eci(t_s),
            },
            SteeringLaw::PitchProgram { time_s, pitch_rad } => GuidanceMode::PitchProgram {
                time_s: time_s.iter().map(|t| program_origin_s + t).collect(),
                pitch_rad: pitch_rad.clone(),
            },
            SteeringLaw::LocalHorizontal { pitch_offset_rad } => GuidanceMode::LocalHorizontal {
                pitch_offset_rad: *pitch_offset_rad,
            },
            SteeringLaw::InertialProgram {
                time_s,
                pitch_rad,
                yaw_rad,
                from_current_attitude,
            } => {
                let mut times: Vec<f64> = time_s.iter().map(|t| program_origin_s + t).collect();
                let (mut pitch_rad, mut yaw_rad) = (pitch_rad.clone(), yaw_rad.clone());
                if *from_current_attitude {
                    let (pitch, yaw) = self.launch_pitch_yaw_rad(q_body_from_ecef, t_s);
                    // The yaw taken within half a turn of the first node's, so that the
                    // interpolation turns the short way.
                    let next = yaw_rad.first().copied().unwrap_or(yaw);
                    let yaw = next + (yaw - next + std::f64::consts::PI).rem_euclid(TAU)
                        - std::f64::consts::PI;
                    times.insert(0, t_s);
                    pitch_rad.insert(0, pitch);
                    yaw_rad.insert(0, yaw);
                }
                GuidanceMode::InertialProgram {
                    time_s: times,
                    pitch_rad,
                    yaw_rad,
                }
            }
            SteeringLaw::BilinearTangent {
                a,
                b_per_s,
                c,
                d_per_s,
                yaw_rad,
            } => GuidanceMode::BilinearTangent {
                origin_s: t_s,
                a: *a,
                b_per_s: *b_per_s,
                c: *c,
                d_per_s: *d_per_s,
                yaw_rad: *yaw_rad,
            },
            // Until the first solution (at once): along the body x axis now.
            SteeringLaw::ClosedLoop(_) => GuidanceMode::ClosedLoop {
                steering: Steering {
                    t_ref_s: t_s,
                    lambda_v_eci: self.earth.dcm_eci_from_ecef(t_s)
                        * dcm_from_quat(q_body_from_ecef).row(0).transpose(),
                    lambda_r_eci: Vector3::zeros(),
                },
            },
        }
    }

    /// The attitude `q_body_from_ecef` at time `t_s` whose body x axis has elevation
    /// `pitch_rad` and azimuth `yaw_rad` in the launch inertial frame, with zero roll: Euler
    /// angles (yaw, pitch, roll 0) from the launch NED frame, which is fixed in ECI (defined
    /// straight up too, as the vertical rise's).
    fn launch_attitude(&self, pitch_rad: f64, yaw_rad: f64, t_s: f64) -> Quaternion {
        let q_body_from_launch_ned = quat_from_euler321(&Euler321 {
            yaw_rad,
            pitch_rad,
            roll_rad: 0.0,
        });
        q_body_from_launch_ned * self.q_launch_ned_from_eci * self.q_ecef_from_eci(t_s).inverse()
    }

    /// The elevation and azimuth of the body x axis of `q_body_from_ecef` at time `t_s` in
    /// the launch inertial frame, rad: the angles of [`GuidanceMode::InertialProgram`].
    pub fn launch_pitch_yaw_rad(&self, q_body_from_ecef: &Quaternion, t_s: f64) -> (f64, f64) {
        let q_body_from_launch_ned =
            q_body_from_ecef * self.q_ecef_from_eci(t_s) * self.q_launch_ned_from_eci.inverse();
        // The body x axis in launch NED axes: the first row of C_body_from_ned.
        let x_ned = dcm_from_quat(&q_body_from_launch_ned).row(0).transpose();
        let pitch = (-x_ned.z).clamp(-1.0, 1.0).asin();
        let yaw = x_ned.y.atan2(x_ned.x).rem_euclid(TAU);
        (pitch, yaw)
    }

    fn q_ecef_from_eci(&self, t_s: f64) -> Quaternion {
        quat_from_dcm(&self.earth.dcm_ecef_from_eci(t_s))
    }

    /// The commanded attitude `body_from_ecef` at time `t_s` and state (`r_ecef`, `v_ecef`),
    /// with `v_air_ecef` the air-relative velocity (the gravity turn flies along it, at
    /// zero angle of attack and sideslip; equal to `v_ecef` in calm air) and `c_ned_ecef` the
    /// NED frame at the current position (the caller has both); `accel_m_s2` is the current
    /// thrust acceleration (for the inclination steering). It comes in the form its law
    /// builds it: a DCM where the law gives the body x axis, a quaternion where it gives
    /// angles.
    #[allow(clippy::too_many_arguments)]
    pub fn command(
        &self,
        mode: &GuidanceMode,
        t_s: f64,
        r_ecef: &Vector3,
        v_ecef: &Vector3,
        v_air_ecef: &Vector3,
        c_ned_ecef: &Matrix3,
        accel_m_s2: f64,
    ) -> Attitude {
        let c_ned_ecef = *c_ned_ecef;
        // A law given in NED angles, at the launch azimuth: its DCM or quaternion is built
        // only where it is asked for.
        let ned = |pitch_rad: f64| Attitude::YawPitchFrom {
            yaw: self.azimuth,
            pitch_rad,
            dcm_n_from_a: c_ned_ecef,
        };
        match mode {
            GuidanceMode::Vertical => ned(FRAC_PI_2),
            GuidanceMode::Pitchover => {
                let s = ((t_s - self.pitchover_start_s)
                    / (self.pitchover_end_s - self.pitchover_start_s))
                    .clamp(0.0, 1.0);
                ned(FRAC_PI_2 - s * self.pitchover_angle_rad)
            }
            GuidanceMode::GravityTurn => {
                let down_ecef = c_ned_ecef.row(2).transpose();
                let speed = v_air_ecef.norm();
                if speed < 1.0 || v_air_ecef.dot(&down_ecef) < -0.999_999 * speed {
                    // At rest or straight up: the launch azimuth sets the roll.
                    ned(FRAC_PI_2)
                } else {
                    Attitude::Dcm(dcm_from_direction_zero_roll(v_air_ecef, speed, &down_ecef))
                }
            }
            GuidanceMode::InertialHold { q_body_from_eci } => {
                Attitude::Quat(q_body_from_eci * self.q_ecef_from_eci(t_s).inverse())
            }
            GuidanceMode::PitchProgram { time_s, pitch_rad } => {
                let pitch = interpolate(time_s, pitch_rad, t_s);
                self.in_plane(pitch, t_s, r_ecef, v_ecef, accel_m_s2, &c_ned_ecef, ned)
            }
            GuidanceMode::InertialProgram {
                time_s,
                pitch_rad,
                yaw_rad,
            } => Attitude::Quat(self.launch_attitude(
                interpolate(time_s, pitch_rad, t_s),
                interpolate(time_s, yaw_rad, t_s),
                t_s,
            )),
            GuidanceMode::BilinearTangent {
                origin_s,
                a,
                b_per_s,
                c,
                d_per_s,
                yaw_rad,
            } => {
                let tau = t_s - origin_s;
                // atan2 keeps θ continuous where the denominator passes through zero.
                let pitch = (a + b_per_s * tau).atan2(c + d_per_s * tau);
                Attitude::Quat(self.launch_attitude(pitch, *yaw_rad, t_s))
            }
            GuidanceMode::ClosedLoop { steering } => {
                let dir_ecef = self.earth.dcm_ecef_from_eci(t_s) * steering.direction_eci(t_s);
                Attitude::Dcm(dcm_from_x_axis_zero_roll(
                    &dir_ecef,
                    &c_ned_ecef.row(2).transpose(),
                ))
            }
            GuidanceMode::LocalHorizontal { pitch_offset_rad } => self.in_plane(
                *pitch_offset_rad,
                t_s,
                r_ecef,
                v_ecef,
                accel_m_s2,
                &c_ned_ecef,
                ned,
            ),
        }
    }

    /// The angular velocity of the commanded attitude relative to the Earth, ECEF axes,
    /// rad/s, where the law gives it: closed-loop guidance's command turns at its steering's
    /// rate less the Earth's, which the autopilot then tracks without lag. `None` for the
    /// attitude programs, whose command the autopilot follows as an attitude alone.
    pub fn command_rate_ecef(&self, mode: &GuidanceMode, t_s: f64) -> Option<Vector3> {
        match mode {
            GuidanceMode::ClosedLoop { steering } => Some(
                self.earth.dcm_ecef_from_eci(t_s) * steering.turn_rate_eci(t_s)
                    - self.earth.omega_ecef(),
            ),
            _ => None,
        }
    }

    /// Attitude at `pitch_rad` above the local horizontal, headed so that the inertial
    /// velocity turns onto the heading that gives the target inclination at the current
    /// latitude (cos i = cos φ sin ψ); the node is left free. Without a target, the launch
    /// azimuth is held.
    #[allow(clippy::too_many_arguments)]
    fn in_plane(
        &self,
        pitch_rad: f64,
        t_s: f64,
        r_ecef: &Vector3,
        v_ecef: &Vector3,
        accel_m_s2: f64,
        c_ned_ecef: &crate::frames::Matrix3,
        ned: impl Fn(f64) -> Attitude,
    ) -> Attitude {
        let Some(cos_inclination) = self.aim_cos_inclination else {
            return ned(pitch_rad);
        };
        let _ = t_s;
        // Geocentric local frame and inertial velocity, both in ECEF axes (a heading is the
        // same in ECI and ECEF: the frames differ by a rotation about z).
        let v_i = self.earth.v_inertial_ecef(r_ecef, v_ecef);
        // up = r/|r|, east = ẑ × up normalized = (−y, x, 0)/p with p the distance from the
        // polar axis, and cos(latitude) = p/|r|: two independent roots, not three chained.
        let p2 = r_ecef.x * r_ecef.x + r_ecef.y * r_ecef.y;
        let (p, r) = (p2.sqrt(), (p2 + r_ecef.z * r_ecef.z).sqrt());
        let up = r_ecef / r;
        let east = Vector3::new(-r_ecef.y / p, r_ecef.x / p, 0.0);
        let north = up.cross(&east);
        let v_h = v_i - v_i.dot(&up) * up;
        // The velocity's heading h as the pair (cos h, sin h)·|v_h| (north if it has no
        // horizontal part, as atan2(0, 0) = 0 would give).
        let speed_h = v_h.norm();
        let (hn, he) = if speed_h > 0.0 {
            (v_h.dot(&north), v_h.dot(&east))
        } else {
            (1.0, 0.0)
        };
        let cos_lat = p / r;
        // The two headings with the target inclination, a = asin(s) and π − a: sin is `s`
        // for both, cos ±c. The nearer to h is the one whose cos(target − h) is larger,
        // c·cos h against −c·cos h: a where the velocity heads north of east–west.
        let s = (cos_inclination / cos_lat).clamp(-1.0, 1.0);
        let c = (1.0 - s * s).sqrt();
        let cos_target = if c * hn >= 0.0 { c } else { -c };
        // target − h in (−π, π], from its sine and cosine (scaled alike by |v_h|).
        let error = crate::math::atan2(s * hn - cos_target * he, cos_target * hn + s * he);
        let yaw = if accel_m_s2 > 1e-3 {
            (speed_h * error / (accel_m_s2 * PLANE_STEERING_TIME_S))
                .clamp(-PLANE_STEERING_MAX_RAD, PLANE_STEERING_MAX_RAD)
        } else {
            0.0
        };
        // Target heading direction, turned by the yaw (clockwise seen from above).
        let along = cos_target * north + s * east;
        let horizontal = if yaw == 0.0 {
            along
        } else {
            let (sy, cy) = crate::math::sin_cos(yaw);
            cy * along + sy * along.cross(&up)
        };
        let (sin_pitch, cos_pitch) = crate::math::sin_cos(pitch_rad);
        let dir_ecef = cos_pitch * horizontal + sin_pitch * up;
        let _ = ned;
        let down_ecef = c_ned_ecef.row(2).transpose();
        Attitude::Dcm(dcm_from_x_axis_zero_roll(&dir_ecef, &down_ecef))
    }
}

/// Piecewise-linear interpolation, held constant outside the table.
pub fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[xs.len() - 1] {
        return ys[ys.len() - 1];
    }
    let i = xs.partition_point(|&a| a <= x) - 1;
    ys[i] + (ys[i + 1] - ys[i]) * (x - xs[i]) / (xs[i + 1] - xs[i])
}
