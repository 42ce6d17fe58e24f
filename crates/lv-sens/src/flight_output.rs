//! A flight's outputs as `lvs run` writes them and the Python package returns them: the
//! trajectory rows (`trajectory.csv`, [`TrajectoryLine`]), the summary record
//! (`summary.json`, [`FlightSummary`]) and the falls of what it dropped (`impacts.csv`,
//! [`FallRecord`]).

use crate::record::{CaseStatus, InsertionRecord};
use crate::table::{header, Num, Shown};
use lv_core::dynamics::Dof;
use lv_core::flight::{Flight, FlightEvent, FlightStatus, RowState, TrajectoryRow};
use lv_core::frames::total_angle_of_attack_rad;
use lv_core::guidance::GuidancePhase;
use lv_core::iip::{instantaneous_impact_point, Planet};
use lv_core::impact::{fall, Fall, FallRows};
use lv_core::mission::{Mission, Target};
use lv_core::vehicle::{StageNumber, G0_M_S2};
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// The falls of everything `flight` dropped, in the order they left, keeping `rows` of
/// each. Each fall is a flight of its own (Minotaur-I's four took about 4 ms in turn), so
/// two or more are flown side by side on rayon's pool, which keeps their order; one needs
/// no pool.
pub fn falls(mission: &Mission, flight: &Flight, rows: FallRows) -> Vec<Fall> {
    use rayon::prelude::*;
    let fall_of = |body| fall(mission, body, rows);
    if flight.dropped.len() < 2 {
        flight.dropped.iter().map(fall_of).collect()
    } else {
        flight.dropped.par_iter().map(fall_of).collect()
    }
}

/// Number of numeric columns of a trajectory row (all but `t_s`, `phase`, `stage`).
pub const TRAJECTORY_NUMBERS: usize = 38;

/// Number of the fin columns a finned vehicle's rows add after the others.
pub const FIN_NUMBERS: usize = 3;

/// The columns of a trajectory row that are not numbers of the state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
struct TrajectoryHead {
    t_s: Num,
    phase: Shown<GuidancePhase>,
    stage: Shown<StageNumber>,
}

/// The numeric columns of a trajectory row: SI and degrees, frames as named.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
struct TrajectoryNumbers {
    lat_deg: Num,
    lon_deg: Num,
    alt_geodetic_m: Num,
    x_ecef_m: Num,
    y_ecef_m: Num,
    z_ecef_m: Num,
    vx_ecef_mps: Num,
    vy_ecef_mps: Num,
    vz_ecef_mps: Num,
    v_rel_mps: Num,
    v_inertial_mps: Num,
    gamma_rel_deg: Num,
    gamma_inertial_deg: Num,
    heading_deg: Num,
    mach: Num,
    qbar_pa: Num,
    alpha_deg: Num,
    beta_deg: Num,
    thrust_n: Num,
    mass_kg: Num,
    roll_deg: Num,
    pitch_deg: Num,
    yaw_deg: Num,
    p_radps: Num,
    q_radps: Num,
    r_radps: Num,
    tvc_pitch_deg: Num,
    tvc_yaw_deg: Num,
    axial_accel_g: Num,
    wind_north_mps: Num,
    wind_east_mps: Num,
    wind_down_mps: Num,
    airspeed_mps: Num,
    alpha_total_deg: Num,
    qalpha_pa_deg: Num,
    iip_lat_deg: Num,
    iip_lon_deg: Num,
    iip_time_s: Num,
}

impl TrajectoryNumbers {
    fn of(r: &TrajectoryRow, planet: &Planet) -> Self {
        let d = &r.diagnostics;
        let iip = instantaneous_impact_point(planet, r.t_s, &r.state.r_ecef, &r.state.v_ecef);
        let s = &r.state;
        let alpha_total_rad = total_angle_of_attack_rad(d.alpha_rad, d.beta_rad);
        Self {
            lat_deg: Num(r.geodetic.lat_rad.to_degrees()),
            lon_deg: Num(r.geodetic.lon_rad.to_degrees()),
            alt_geodetic_m: Num(r.geodetic.alt_m),
            x_ecef_m: Num(s.r_ecef.x),
            y_ecef_m: Num(s.r_ecef.y),
            z_ecef_m: Num(s.r_ecef.z),
            vx_ecef_mps: Num(s.v_ecef.x),
            vy_ecef_mps: Num(s.v_ecef.y),
            vz_ecef_mps: Num(s.v_ecef.z),
            v_rel_mps: Num(s.v_ecef.norm()),
            v_inertial_mps: Num(r.v_inertial_ecef.norm()),
            gamma_rel_deg: Num(r.gamma_rel_rad.to_degrees()),
            gamma_inertial_deg: Num(r.gamma_inertial_rad.to_degrees()),
            heading_deg: Num(r.heading_rad.to_degrees()),
            mach: Num(d.mach),
            qbar_pa: Num(d.qbar_pa),
            alpha_deg: Num(d.alpha_rad.to_degrees()),
            beta_deg: Num(d.beta_rad.to_degrees()),
            thrust_n: Num(d.thrust_n),
            mass_kg: Num(d.mass.mass_kg),
            roll_deg: Num(r.euler_ned.roll_rad.to_degrees()),
            pitch_deg: Num(r.euler_ned.pitch_rad.to_degrees()),
            yaw_deg: Num(r.euler_ned.yaw_rad.to_degrees()),
            p_radps: Num(s.w_body_rad_s.x),
            q_radps: Num(s.w_body_rad_s.y),
            r_radps: Num(s.w_body_rad_s.z),
            tvc_pitch_deg: Num(d.tvc_rad[0].to_degrees()),
            tvc_yaw_deg: Num(d.tvc_rad[1].to_degrees()),
            axial_accel_g: Num(d.specific_force_body.x / G0_M_S2),
            wind_north_mps: Num(d.wind_ned_mps.x),
            wind_east_mps: Num(d.wind_ned_mps.y),
            wind_down_mps: Num(d.wind_ned_mps.z),
            airspeed_mps: Num(d.airspeed_mps),
            alpha_total_deg: Num(alpha_total_rad.to_degrees()),
            qalpha_pa_deg: Num(d.qbar_pa * alpha_total_rad.to_degrees()),
            iip_lat_deg: Num(iip.map_or(f64::NAN, |i| i.position.lat_rad.to_degrees())),
            iip_lon_deg: Num(iip.map_or(f64::NAN, |i| i.position.lon_rad.to_degrees())),
            iip_time_s: Num(iip.map_or(f64::NAN, |i| i.time_of_flight_s)),
        }
    }

    fn values(&self) -> [f64; TRAJECTORY_NUMBERS] {
        [
            self.lat_deg.0,
            self.lon_deg.0,
            self.alt_geodetic_m.0,
            self.x_ecef_m.0,
            self.y_ecef_m.0,
            self.z_ecef_m.0,
            self.vx_ecef_mps.0,
            self.vy_ecef_mps.0,
            self.vz_ecef_mps.0,
            self.v_rel_mps.0,
            self.v_inertial_mps.0,
            self.gamma_rel_deg.0,
            self.gamma_inertial_deg.0,
            self.heading_deg.0,
            self.mach.0,
            self.qbar_pa.0,
            self.alpha_deg.0,
            self.beta_deg.0,
            self.thrust_n.0,
            self.mass_kg.0,
            self.roll_deg.0,
            self.pitch_deg.0,
            self.yaw_deg.0,
            self.p_radps.0,
            self.q_radps.0,
            self.r_radps.0,
            self.tvc_pitch_deg.0,
            self.tvc_yaw_deg.0,
            self.axial_accel_g.0,
            self.wind_north_mps.0,
            self.wind_east_mps.0,
            self.wind_down_mps.0,
            self.airspeed_mps.0,
            self.alpha_total_deg.0,
            self.qalpha_pa_deg.0,
            self.iip_lat_deg.0,
            self.iip_lon_deg.0,
            self.iip_time_s.0,
        ]
    }
}

/// The fin deflections (pitch, yaw, roll channels; see `lv_core::vehicle::fins`), deg:
/// the last columns of a finned vehicle's rows.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
struct FinNumbers {
    fin_pitch_deg: Num,
    fin_yaw_deg: Num,
    fin_roll_deg: Num,
}

impl FinNumbers {
    fn of(r: &TrajectoryRow) -> Self {
        let [p, y, roll] = r.diagnostics.fin_rad.map(f64::to_degrees);
        Self {
            fin_pitch_deg: Num(p),
            fin_yaw_deg: Num(y),
            fin_roll_deg: Num(roll),
        }
    }
}

/// One `trajectory.csv` row: time, guidance phase, stage, then the numbers of
/// [`trajectory_numbers`] (the shortest round-trip form, so they read back exactly).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrajectoryLine(TrajectoryHead, TrajectoryNumbers);

/// A finned vehicle's `trajectory.csv` row: a [`TrajectoryLine`]'s cells, then the fin
/// deflections of [`fin_numbers`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FinnedTrajectoryLine(TrajectoryHead, TrajectoryNumbers, FinNumbers);

impl TrajectoryLine {
    /// The line of `r`, flown over `planet`.
    pub fn of(r: &TrajectoryRow, planet: &Planet) -> Self {
        Self(
            TrajectoryHead {
                t_s: Num(r.t_s),
                phase: Shown(r.phase),
                stage: Shown(r.stage),
            },
            TrajectoryNumbers::of(r, planet),
        )
    }
}

impl FinnedTrajectoryLine {
    /// The line of `r`, flown over `planet`.
    pub fn of(r: &TrajectoryRow, planet: &Planet) -> Self {
        let TrajectoryLine(head, numbers) = TrajectoryLine::of(r, planet);
        Self(head, numbers, FinNumbers::of(r))
    }
}

/// The fin columns of a trajectory row, in [`fin_columns`] order.
pub fn fin_numbers(r: &TrajectoryRow) -> [f64; FIN_NUMBERS] {
    let f = FinNumbers::of(r);
    [f.fin_pitch_deg.0, f.fin_yaw_deg.0, f.fin_roll_deg.0]
}

/// The names of the fin columns a finned vehicle's trajectory adds.
pub fn fin_columns() -> Vec<String> {
    header(&FinNumbers::default())
}

/// The numeric columns of a trajectory row flown over `planet`, in [`trajectory_columns`]
/// order from `lat_deg`.
pub fn trajectory_numbers(r: &TrajectoryRow, planet: &Planet) -> [f64; TRAJECTORY_NUMBERS] {
    TrajectoryNumbers::of(r, planet).values()
}

/// Header of `trajectory.csv`: the fields of [`TrajectoryLine`].
pub fn trajectory_columns() -> Vec<String> {
    header(&TrajectoryLine(
        TrajectoryHead {
            t_s: Num::default(),
            phase: Shown(GuidancePhase::Vertical),
            stage: Shown(StageNumber::FIRST),
        },
        TrajectoryNumbers::default(),
    ))
}

/// Header of `trajectory.csv` of `flight`: [`trajectory_columns`], with [`fin_columns`]
/// after them when the vehicle has fins.
pub fn trajectory_columns_of(flight: &Flight) -> Vec<String> {
    let mut columns = trajectory_columns();
    if flight.has_fins {
        columns.extend(fin_columns());
    }
    columns
}

/// Writes `trajectory.csv` of `flight`: the header, then per row the cells of its
/// [`TrajectoryLine`] (of its [`FinnedTrajectoryLine`] when the vehicle has fins), the same
/// text as their serialization (tested), built cell by cell.
pub fn write_trajectory<W: std::io::Write>(mut w: W, flight: &Flight) -> std::io::Result<()> {
    let mut text = TrajectoryText::new(flight.planet, flight.has_fins);
    text.header(&mut w)?;
    for r in &flight.rows {
        text.row(&mut w, r)?;
    }
    w.flush()
}

/// The text of `trajectory.csv` a line at a time ([`write_trajectory`]'s), for a writer
/// given the rows one by one.
#[derive(Debug)]
pub struct TrajectoryText {
    line: crate::table::LineWriter,
    planet: Planet,
    has_fins: bool,
}

impl TrajectoryText {
    /// The text of a flight over `planet`, with the fin columns if `has_fins`.
    pub fn new(planet: Planet, has_fins: bool) -> Self {
        Self {
            line: crate::table::LineWriter::default(),
            planet,
            has_fins,
        }
    }

    /// Writes the header line.
    pub fn header<W: std::io::Write + ?Sized>(&mut self, w: &mut W) -> std::io::Result<()> {
        let mut columns = trajectory_columns();
        if self.has_fins {
            columns.extend(fin_columns());
        }
        for column in columns {
            self.line.text(&column);
        }
        self.line.end(w)
    }

    /// Writes the line of `r`.
    pub fn row<W: std::io::Write + ?Sized>(
        &mut self,
        w: &mut W,
        r: &TrajectoryRow,
    ) -> std::io::Result<()> {
        let numbers = trajectory_numbers(r, &self.planet);
        self.row_with_numbers(w, r, &numbers)
    }

    /// Writes the line of `r` whose numeric cells ([`trajectory_numbers`] over this text's
    /// planet) are `numbers`, computed beforehand (by another thread, say).
    pub fn row_with_numbers<W: std::io::Write + ?Sized>(
        &mut self,
        w: &mut W,
        r: &TrajectoryRow,
        numbers: &[f64; TRAJECTORY_NUMBERS],
    ) -> std::io::Result<()> {
        let line = &mut self.line;
        line.number(r.t_s);
        line.text(r.phase.name());
        line.shown(&r.stage);
        for &v in numbers {
            line.number(v);
        }
        if self.has_fins {
            for v in fin_numbers(r) {
                line.number(v);
            }
        }
        line.end(w)
    }
}

/// A row handed from a flight to the thread writing it ([`fly_writing_trajectory`]): as
/// the flight made it, or completed by the flight's own thread with its numeric cells (the
/// impact point above all: most of a line's cost), which it does when it would otherwise
/// wait for the writer. The lists are reused, so the larger variant is not boxed: a box
/// would be an allocation a row.
#[allow(clippy::large_enum_variant)]
enum HandedRow {
    /// As the flight made it.
    Made(RowState),
    /// Completed ([`completed_row`]).
    Completed(TrajectoryRow, [f64; TRAJECTORY_NUMBERS]),
}

/// The row of `r` flown in `mission` and its numeric cells over `planet`: all of its line
/// but the formatting, the same bits on whichever thread.
fn completed_row(
    r: RowState,
    mission: &Mission,
    planet: &Planet,
) -> (TrajectoryRow, [f64; TRAJECTORY_NUMBERS]) {
    let row = TrajectoryRow::of_state(r, mission);
    let numbers = trajectory_numbers(&row, planet);
    (row, numbers)
}

impl HandedRow {
    /// The row completed, with its numeric cells over `planet`.
    fn completed(
        self,
        mission: &Mission,
        planet: &Planet,
    ) -> (TrajectoryRow, [f64; TRAJECTORY_NUMBERS]) {
        match self {
            Self::Made(r) => completed_row(r, mission, planet),
            Self::Completed(row, numbers) => (row, numbers),
        }
    }

    /// Completes a row the flight made; one already completed is left as it is.
    fn complete(&mut self, mission: &Mission, planet: &Planet) {
        if let Self::Made(r) = self {
            let (row, numbers) = completed_row(r.clone(), mission, planet);
            *self = Self::Completed(row, numbers);
        }
    }
}

/// Rows handed from a flight to the thread writing them ([`fly_writing_trajectory`]).
enum RowsMessage {
    Rows(Vec<HandedRow>),
    /// The flight ended: the file is complete.
    End,
}

/// Rows a flight hands over at a time: few enough that the writer starts early, enough
/// that the hand-overs cost nothing beside the text (32 rows are about 25 kB).
const ROWS_PER_MESSAGE: usize = 32;

/// Lists of [`ROWS_PER_MESSAGE`] rows passed between the flight and the writer, and back
/// emptied: a flight ahead of its writer waits for one rather than taking new memory.
const LISTS_IN_TURN: usize = 4;

/// What [`fly_writing_trajectory`] does with the rows once they are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WrittenRows {
    /// The flight returned holds every row, as [`lv_core::flight::fly`]'s does.
    Kept,
    /// The flight returned holds none ([`Flight::rows`] empty; its events, status,
    /// insertion and extremes are whole): for a caller that needs the file and not the
    /// rows (`lvs run`). Keeping them is about 0.8 kB of new memory a row, which cost a
    /// tenth of the bench mission's whole `lvs run`.
    Dropped,
}

/// Flies `mission` and writes its `trajectory.csv` at `path` as it flies: the flight hands
/// its rows ([`lv_core::flight::fly_handing_rows`]) to a second thread, which completes
/// them and turns them into text while the flight makes the next ones, so that on two
/// cores the text costs little more than its last rows. Where the flight is ahead of the
/// writer (all its lists are with it), it completes the rows of the list in hand itself
/// until one comes back, and the rows of its last list: the work is shared out as each
/// thread has time, whatever the thread that completes a row the same bits. The file is the bytes
/// [`write_trajectory`] writes of the flight, put in place atomically
/// ([`crate::mission_file::write_atomically`]) once the flight has ended; a flight that
/// panics leaves no file. Returns the flight, with all its rows ([`WrittenRows::Kept`],
/// whatever became of the file) or none ([`WrittenRows::Dropped`]), and how the writing
/// went.
pub fn fly_writing_trajectory(
    mission: &Mission,
    options: lv_core::flight::FlightOptions,
    path: &std::path::Path,
    rows_after: WrittenRows,
) -> (Flight, std::io::Result<()>) {
    fly_writing_trajectory_sharing(mission, options, path, rows_after, Sharing::AsAhead)
}

/// How the flight's thread shares the completion of the rows with the writer
/// ([`fly_writing_trajectory`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Sharing {
    /// Where it is ahead of the writer.
    AsAhead,
    /// Every row (for the tests of the rows it completes).
    #[cfg(test)]
    Always,
}

fn fly_writing_trajectory_sharing(
    mission: &Mission,
    options: lv_core::flight::FlightOptions,
    path: &std::path::Path,
    rows_after: WrittenRows,
    sharing: Sharing,
) -> (Flight, std::io::Result<()>) {
    let planet = Planet::of(mission);
    std::thread::scope(|scope| {
        // Made inside the scope, so that a panic of the flight drops the sender before the
        // scope waits for the writer: the writer then sees no end and keeps no file.
        let (to_writer, from_flight) = std::sync::mpsc::channel::<RowsMessage>();
        let (to_flight, emptied) = std::sync::mpsc::channel::<Vec<HandedRow>>();
        let writer = scope.spawn(move || {
            let mut rows = match rows_after {
                WrittenRows::Kept => Vec::with_capacity(lv_core::flight::expected_rows(mission)),
                WrittenRows::Dropped => Vec::new(),
            };
            let mut ended = false;
            // The rows of a list made whole (each passed to `write`) and kept if asked, the
            // list handed back.
            let keep = |mut list: Vec<HandedRow>,
                        rows: &mut Vec<TrajectoryRow>,
                        write: &mut dyn FnMut(&TrajectoryRow, &[f64; TRAJECTORY_NUMBERS])| {
                for r in list.drain(..) {
                    let (row, numbers) = r.completed(mission, &planet);
                    write(&row, &numbers);
                    if rows_after == WrittenRows::Kept {
                        rows.push(row);
                    }
                }
                let _ = to_flight.send(list);
            };
            let written = crate::mission_file::write_atomically(path, |w| {
                // The numbers the flight completes and the text's are over one planet.
                let mut text = TrajectoryText::new(planet, mission.vehicle.has_fins());
                let mut failed = text.header(w).err();
                for message in from_flight.iter() {
                    match message {
                        RowsMessage::Rows(list) => keep(list, &mut rows, &mut |r, numbers| {
                            if failed.is_none() {
                                failed = text.row_with_numbers(w, r, numbers).err();
                            }
                        }),
                        RowsMessage::End => {
                            ended = true;
                            break;
                        }
                    }
                }
                match (failed, ended) {
                    (Some(e), _) => Err(e),
                    (None, false) => {
                        Err(std::io::Error::other("the flight stopped before its end"))
                    }
                    (None, true) => w.flush(),
                }
            });
            // The rows the file did not take (it could not be made, or failed).
            while !ended {
                match from_flight.recv() {
                    Ok(RowsMessage::Rows(list)) => keep(list, &mut rows, &mut |_, _| {}),
                    Ok(RowsMessage::End) | Err(_) => ended = true,
                }
            }
            (rows, written)
        });
        let mut lists_made = 1;
        let mut list = Vec::with_capacity(ROWS_PER_MESSAGE);
        let mut flight = lv_core::flight::fly_handing_rows(mission, options, &mut |r| {
            list.push(HandedRow::Made(r));
            if list.len() == ROWS_PER_MESSAGE {
                let mut next = emptied.try_recv().ok();
                if next.is_none() && (lists_made == LISTS_IN_TURN || sharing != Sharing::AsAhead) {
                    // All lists are with the writer: complete this one's rows until one
                    // comes back, then wait for one (none if the writer has stopped).
                    for row in list.iter_mut() {
                        if sharing == Sharing::AsAhead {
                            next = emptied.try_recv().ok();
                            if next.is_some() {
                                break;
                            }
                        }
                        row.complete(mission, &planet);
                    }
                    if next.is_none() && lists_made == LISTS_IN_TURN {
                        next = emptied.recv().ok();
                    }
                }
                let next = next.unwrap_or_else(|| {
                    lists_made += 1;
                    Vec::with_capacity(ROWS_PER_MESSAGE)
                });
                // A writer that has stopped returns an error below.
                let _ = to_writer.send(RowsMessage::Rows(std::mem::replace(&mut list, next)));
            }
        });
        // The flight has nothing left to do: it completes its last rows itself.
        for row in list.iter_mut() {
            row.complete(mission, &planet);
        }
        let _ = to_writer.send(RowsMessage::Rows(list));
        let _ = to_writer.send(RowsMessage::End);
        match writer.join() {
            Ok((rows, written)) => {
                flight.rows = rows;
                (flight, written)
            }
            Err(panic) => std::panic::resume_unwind(panic),
        }
    })
}

/// One event of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EventSummary {
    /// The event's name (`stage2_ignition`, …).
    pub name: String,
    /// Mission time, s.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub t_s: f64,
    /// Geodetic altitude, m.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub alt_geodetic_m: f64,
    /// Earth-relative speed, m/s.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub v_rel_mps: f64,
    /// Inertial speed, m/s.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub v_inertial_mps: f64,
}

impl EventSummary {
    /// The summary of `e`.
    pub fn of(e: &FlightEvent) -> Self {
        Self {
            name: e.name(),
            t_s: e.t_s,
            alt_geodetic_m: e.alt_geodetic_m,
            v_rel_mps: e.v_rel_mps,
            v_inertial_mps: e.v_inertial_mps,
        }
    }
}

/// The orbit reached against the target, in `summary.json` (altitudes above the
/// equatorial radius).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TargetSummary {
    /// Target mean altitude, m.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub mean_alt_m: f64,
    /// Target perigee altitude, m.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub perigee_alt_m: f64,
    /// Target apogee altitude, m.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub apogee_alt_m: f64,
    /// Target inertial speed at insertion, m/s.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub velocity_mps: f64,
    /// Target inclination, deg.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub inclination_deg: f64,
    /// Mean altitude reached less the target's, m.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub d_mean_alt_m: f64,
    /// Perigee altitude reached less the target's, m.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub d_perigee_alt_m: f64,
    /// Apogee altitude reached less the target's, m.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub d_apogee_alt_m: f64,
    /// Inertial speed at insertion less the target's, m/s.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub d_v_mps: f64,
    /// Inclination reached less the target's, deg.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub d_incl_deg: f64,
    /// The orbit within the injection accuracy limits ([`within_limits`]).
    pub within_limits: bool,
}

/// `summary.json`: the outcome of one flight (also what the Python API returns as
/// `flight.summary`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlightSummary {
    /// Mission name.
    pub mission: String,
    /// Model flown.
    pub dof: Dof,
    /// How the flight ended.
    pub status: CaseStatus,
    /// Why it diverged (`None` otherwise).
    pub reason: Option<String>,
    /// The timeline.
    pub events: Vec<EventSummary>,
    /// Largest dynamic pressure, Pa.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub max_qbar_pa: f64,
    /// When, s.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub max_qbar_t_s: f64,
    /// Largest axial acceleration, g0.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub max_axial_accel_g: f64,
    /// When, s.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub max_axial_accel_t_s: f64,
    /// Largest q̄·α_t (dynamic pressure times total angle of attack), Pa·deg.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub max_qalpha_pa_deg: f64,
    /// When, s.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub max_qalpha_t_s: f64,
    /// Steps that ended with Mach, α or β outside the aero table.
    pub aero_outside_table_count: usize,
    /// The flight time those steps cover, s.
    #[serde(default)]
    pub aero_outside_table_s: f64,
    /// The insertion, when the last stage burnt out.
    pub insertion: Option<InsertionRecord>,
    /// The orbit against the target, when the mission has one and the flight inserted.
    pub target: Option<TargetSummary>,
    /// Where what the vehicle dropped came down, in the order it left.
    #[serde(default)]
    pub impacts: Vec<FallRecord>,
    /// What closed-loop guidance did, when a phase flew it.
    #[serde(default)]
    pub guidance: Option<GuidanceSummary>,
}

/// `summary.json`'s `guidance`: closed-loop guidance in one flight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GuidanceSummary {
    /// The guided steering phase, from 1.
    pub phase: usize,
    /// Cycles that found a solution.
    pub cycles: u32,
    /// Cycles that found none (the previous solution flown on).
    pub failed_cycles: u32,
    /// Predictions flown in all.
    pub predictions: u64,
    /// Whether the top stage cut off on the target's energy (false: its propellant ran out
    /// first, or the flight ended before).
    pub cut_off_on_target: bool,
    /// The last solution's cutoff time, s.
    pub predicted_cutoff_t_s: Option<f64>,
    /// The propellant the last solution lacked to reach the target, kg (0: within reach).
    pub shortfall_kg: f64,
    /// The top stage's propellant to spare at the target, kg (negative: short; see
    /// `lv_core::closed_loop::GuidanceReport::propellant_margin_kg`).
    pub propellant_margin_kg: Option<f64>,
    /// The navigation error when guidance ended, ECI (`None`: perfect navigation):
    /// position, m.
    pub nav_dr_eci_m: Option<[f64; 3]>,
    /// Velocity, m/s.
    pub nav_dv_eci_mps: Option<[f64; 3]>,
    /// The navigation frame's attitude error (rotation vector), rad.
    pub nav_phi_eci_rad: Option<[f64; 3]>,
}

impl GuidanceSummary {
    /// The summary of a flight's guidance report.
    pub fn of(r: &lv_core::closed_loop::GuidanceReport) -> Self {
        Self {
            phase: r.phase,
            cycles: r.cycles,
            failed_cycles: r.failed_cycles,
            predictions: r.predictions,
            cut_off_on_target: r.cut_off_on_target,
            predicted_cutoff_t_s: r.last.map(|s| s.cutoff_s),
            shortfall_kg: r.shortfall_kg(),
            propellant_margin_kg: r.propellant_margin_kg,
            nav_dr_eci_m: r.navigation_error.map(|n| n.dr_eci_m.into()),
            nav_dv_eci_mps: r.navigation_error.map(|n| n.dv_eci_mps.into()),
            nav_phi_eci_rad: r.navigation_error.map(|n| n.phi_eci_rad.into()),
        }
    }
}

/// One dropped body's fall (`summary.json`'s `impacts`, a row of `impacts.csv`): the
/// separation, the end of the fall (the impact point, or where it was after
/// `lv_core::impact::MAX_FALL_S`), and the vacuum impact point of its separation state.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct FallRecord {
    /// The body: `stage1`, `stage2`, …, `fairing`.
    pub body: String,
    /// `impact`, `stays_up` or `diverged`.
    pub status: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Mission time of the separation, s.
    pub separation_t_s: f64,
    /// Mission time of the impact (of the fall's end otherwise), s.
    pub end_t_s: f64,
    /// Geodetic latitude there, deg.
    pub lat_deg: f64,
    /// Longitude there, deg.
    pub lon_deg: f64,
    /// Earth-relative speed there, m/s.
    pub v_rel_mps: f64,
    /// The separation state's vacuum impact point (its IIP): latitude, deg (NaN/null
    /// when its arc has none).
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub iip_lat_deg: f64,
    /// Its longitude, deg.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub iip_lon_deg: f64,
    /// Its mission time, s.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub iip_t_s: f64,
}

impl FallRecord {
    /// The record of `fall`.
    pub fn of(fall: &Fall) -> Self {
        let iip = fall.iip_at_separation;
        Self {
            body: fall.body.clone(),
            status: fall.status.name().to_string(),
            mass_kg: fall.mass_kg,
            separation_t_s: fall.separation_t_s,
            end_t_s: fall.end_t_s,
            lat_deg: fall.end.lat_rad.to_degrees(),
            lon_deg: fall.end.lon_rad.to_degrees(),
            v_rel_mps: fall.end_v_rel_mps,
            iip_lat_deg: iip.map_or(f64::NAN, |i| i.position.lat_rad.to_degrees()),
            iip_lon_deg: iip.map_or(f64::NAN, |i| i.position.lon_rad.to_degrees()),
            iip_t_s: iip.map_or(f64::NAN, |i| fall.separation_t_s + i.time_of_flight_s),
        }
    }
}

/// One row of `impacts.csv`: a [`FallRecord`]'s fields as cells.
#[derive(Debug, Clone, PartialEq, Serialize)]
struct FallLine {
    body: String,
    status: String,
    mass_kg: Num,
    separation_t_s: Num,
    end_t_s: Num,
    lat_deg: Num,
    lon_deg: Num,
    v_rel_mps: Num,
    iip_lat_deg: Num,
    iip_lon_deg: Num,
    iip_t_s: Num,
}

impl FallLine {
    fn of(r: &FallRecord) -> Self {
        Self {
            body: r.body.clone(),
            status: r.status.clone(),
            mass_kg: Num(r.mass_kg),
            separation_t_s: Num(r.separation_t_s),
            end_t_s: Num(r.end_t_s),
            lat_deg: Num(r.lat_deg),
            lon_deg: Num(r.lon_deg),
            v_rel_mps: Num(r.v_rel_mps),
            iip_lat_deg: Num(r.iip_lat_deg),
            iip_lon_deg: Num(r.iip_lon_deg),
            iip_t_s: Num(r.iip_t_s),
        }
    }
}

/// Writes `impacts.csv`: the header, then one row per fall, in the order the bodies left.
pub fn write_impacts<W: std::io::Write>(w: W, falls: &[Fall]) -> csv::Result<()> {
    let mut out = crate::table::writer(w);
    out.write_record(header(&FallLine::of(&FallRecord::default())))?;
    for f in falls {
        out.serialize(FallLine::of(&FallRecord::of(f)))?;
    }
    out.flush()?;
    Ok(())
}

impl FlightSummary {
    /// The summary of `flight`, flown from `mission` with `dof`, with the `falls` of what it
    /// dropped.
    pub fn of(mission: &Mission, flight: &Flight, falls: &[Fall], dof: Dof) -> Self {
        let target = match (&mission.target, &flight.insertion) {
            (Some(t), Some(i)) => {
                let e = &i.elements;
                Some(TargetSummary {
                    mean_alt_m: t.mean_altitude_m,
                    perigee_alt_m: t.perigee_altitude_m(),
                    apogee_alt_m: t.apogee_altitude_m(),
                    velocity_mps: t.velocity_mps,
                    inclination_deg: t.inclination_rad.to_degrees(),
                    d_mean_alt_m: e.mean_altitude_m() - t.mean_altitude_m,
                    d_perigee_alt_m: e.perigee_altitude_m() - t.perigee_altitude_m(),
                    d_apogee_alt_m: e.apogee_altitude_m() - t.apogee_altitude_m(),
                    d_v_mps: i.v_inertial_mps - t.velocity_mps,
                    d_incl_deg: (e.inclination_rad - t.inclination_rad).to_degrees(),
                    within_limits: within_limits(t, flight),
                })
            }
            _ => None,
        };
        let reason = flight.status.reason().map(str::to_string);
        Self {
            mission: mission.name.clone(),
            dof,
            status: CaseStatus::of(&flight.status),
            reason,
            events: flight.events.iter().map(EventSummary::of).collect(),
            max_qbar_pa: flight.max_qbar.0,
            max_qbar_t_s: flight.max_qbar.1,
            max_axial_accel_g: flight.max_axial_accel_g.0,
            max_axial_accel_t_s: flight.max_axial_accel_g.1,
            max_qalpha_pa_deg: flight.max_qalpha_pa_deg.0,
            max_qalpha_t_s: flight.max_qalpha_pa_deg.1,
            aero_outside_table_count: flight.aero_outside_table_count,
            aero_outside_table_s: flight.aero_outside_table_s,
            insertion: InsertionRecord::from_flight(flight),
            target,
            impacts: falls.iter().map(FallRecord::of).collect(),
            guidance: flight.guidance.as_ref().map(GuidanceSummary::of),
        }
    }

    /// As JSON, its keys in alphabetical order at every level (the order `summary.json`
    /// is written in).
    pub fn to_json(&self) -> Value {
        serde_json::to_value(self).expect("a summary is plain data")
    }
}

/// The summary record as JSON ([`FlightSummary::to_json`]).
pub fn summary_json(mission: &Mission, flight: &Flight, falls: &[Fall], dof: Dof) -> Value {
    FlightSummary::of(mission, flight, falls, dof).to_json()
}

/// The verdict on a flight against its target ([`lv_core::mission::Target::within_limits`]):
/// false unless it reached orbit.
pub fn within_limits(target: &Target, flight: &Flight) -> bool {
    flight.insertion.as_ref().is_some_and(|i| {
        let e = &i.elements;
        target.within_limits(
            flight.status == FlightStatus::Orbit,
            e.perigee_altitude_m(),
            e.apogee_altitude_m(),
            e.inclination_rad,
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use lv_core::flight::{fly, FlightOptions};

    fn flown() -> (Mission, Flight) {
        let m = Mission::default_mission().unwrap();
        let f = fly(&m, FlightOptions { dof: Dof::Three });
        (m, f)
    }

    /// Pegasus XL: a vehicle with fins.
    fn finned_mission() -> Mission {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../missions/pegasus_xl.toml");
        Mission::from_file(&path).unwrap()
    }

    #[test]
    fn the_trajectory_file_is_its_lines_serialized() {
        // The file written cell by cell against the csv crate's serialization of each
        // row's TrajectoryLine (FinnedTrajectoryLine with fins), byte for byte.
        let (m, _) = flown();
        let finned = finned_mission();
        for (m, dof) in [(m, Dof::Three), (finned, Dof::Six)] {
            let f = fly(&m, FlightOptions { dof });
            let mut written = Vec::new();
            write_trajectory(&mut written, &f).unwrap();
            let mut expected = crate::table::writer(Vec::new());
            expected.write_record(trajectory_columns_of(&f)).unwrap();
            for r in &f.rows {
                if f.has_fins {
                    expected
                        .serialize(FinnedTrajectoryLine::of(r, &f.planet))
                        .unwrap();
                } else {
                    expected
                        .serialize(TrajectoryLine::of(r, &f.planet))
                        .unwrap();
                }
            }
            let expected = expected.into_inner().unwrap();
            assert!(f.rows.len() > 100);
            assert_eq!(f.has_fins, dof == Dof::Six);
            assert!(written == expected, "{}", m.name);
        }
    }

    #[test]
    fn the_trajectory_written_while_flying_is_the_file_of_the_flight() {
        // The file the second thread writes as the rows come is write_trajectory's of the
        // finished flight, byte for byte, with and without fins; and the flight is fly's.
        let (m, _) = flown();
        let finned = finned_mission();
        let dir = std::env::temp_dir().join(format!("lvs-while-flying-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("trajectory.csv");
        for (m, dof) in [(m, Dof::Three), (finned, Dof::Six)] {
            let options = FlightOptions { dof };
            let (f, written) = fly_writing_trajectory(&m, options, &path, WrittenRows::Kept);
            written.unwrap();
            let mut expected = Vec::new();
            write_trajectory(&mut expected, &f).unwrap();
            assert!(f.rows.len() > 3 * ROWS_PER_MESSAGE, "several hand-overs");
            assert!(std::fs::read(&path).unwrap() == expected, "{}", m.name);
            assert!(f == fly(&m, options), "{}", m.name);
            // Without the rows, over the file just written: the same file, and the flight
            // but its rows.
            let (g, written) = fly_writing_trajectory(&m, options, &path, WrittenRows::Dropped);
            written.unwrap();
            assert!(std::fs::read(&path).unwrap() == expected, "{}", m.name);
            assert!(g.rows.is_empty(), "{}", m.name);
            // Every row completed on the flight's thread: the same file and rows.
            std::fs::remove_file(&path).unwrap();
            let (h, written) = fly_writing_trajectory_sharing(
                &m,
                options,
                &path,
                WrittenRows::Kept,
                Sharing::Always,
            );
            written.unwrap();
            assert!(std::fs::read(&path).unwrap() == expected, "{}", m.name);
            assert!(h == f, "{}", m.name);
            assert!(g == Flight { rows: vec![], ..f }, "{}", m.name);
        }
        // Nothing else is left in the folder (no partial file).
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["trajectory.csv"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_trajectory_that_cannot_be_written_leaves_the_flight_whole() {
        let (m, f) = flown();
        let path = std::env::temp_dir()
            .join(format!("lvs-no-such-folder-{}", std::process::id()))
            .join("trajectory.csv");
        let options = FlightOptions { dof: Dof::Three };
        let (g, written) = fly_writing_trajectory(&m, options, &path, WrittenRows::Kept);
        assert!(written.is_err());
        assert!(g == f);
        assert!(!path.exists());
        let (g, written) = fly_writing_trajectory(&m, options, &path, WrittenRows::Dropped);
        assert!(written.is_err());
        assert!(g == Flight { rows: vec![], ..f });
        assert!(!path.exists());
    }

    #[test]
    fn every_trajectory_cell_sits_under_its_column() {
        let (_, f) = flown();
        let columns = trajectory_columns();
        assert_eq!(columns.len(), 3 + TRAJECTORY_NUMBERS);
        assert_eq!(&columns[..4], ["t_s", "phase", "stage", "lat_deg"]);
        let r = &f.rows[f.rows.len() / 2];
        let line = crate::table::row_line(&TrajectoryLine::of(r, &f.planet)).unwrap();
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), columns.len());
        assert_eq!(cells[0].parse::<f64>().unwrap(), r.t_s);
        assert_eq!(cells[1], r.phase.to_string());
        assert_eq!(cells[2], r.stage.to_string());
        for (cell, v) in cells[3..].iter().zip(trajectory_numbers(r, &f.planet)) {
            assert_eq!(cell.parse::<f64>().unwrap(), v);
        }
        // Named checks against the state itself.
        let at = |name: &str| cells[columns.iter().position(|c| c == name).unwrap()];
        assert_eq!(at("x_ecef_m").parse::<f64>().unwrap(), r.state.r_ecef.x);
        assert_eq!(
            at("mass_kg").parse::<f64>().unwrap(),
            r.diagnostics.mass.mass_kg
        );
        assert_eq!(at("qbar_pa").parse::<f64>().unwrap(), r.diagnostics.qbar_pa);
        let alpha_total_deg = at("alpha_total_deg").parse::<f64>().unwrap();
        // The attitude flown (in 3DOF the guidance command, not the state's quaternion).
        let v_air_body = lv_core::frames::dcm_from_quat(&r.diagnostics.q_body_from_ecef)
            * (r.state.v_ecef
                - r.diagnostics.dcm_ned_from_ecef.transpose() * r.diagnostics.wind_ned_mps);
        let expected = (v_air_body.x / v_air_body.norm()).acos().to_degrees();
        assert!(
            (alpha_total_deg - expected).abs() < 1e-9,
            "{alpha_total_deg} {expected}"
        );
        assert_eq!(
            at("qalpha_pa_deg").parse::<f64>().unwrap(),
            r.diagnostics.qbar_pa * alpha_total_deg
        );
        let airspeed = at("airspeed_mps").parse::<f64>().unwrap();
        assert!((airspeed - v_air_body.norm()).abs() < 1e-9 * airspeed);
    }

    #[test]
    fn every_row_carries_the_iip_of_its_own_state() {
        let (m, f) = flown();
        let columns = trajectory_columns();
        let col = |name: &str| columns.iter().position(|c| c == name).unwrap();
        let (lat, lon, tof) = (col("iip_lat_deg"), col("iip_lon_deg"), col("iip_time_s"));
        let mut with_iip = 0;
        for r in &f.rows {
            let line = crate::table::row_line(&TrajectoryLine::of(r, &f.planet)).unwrap();
            let cells: Vec<&str> = line.split(',').collect();
            let iip = instantaneous_impact_point(
                &Planet::of(&m),
                r.t_s,
                &r.state.r_ecef,
                &r.state.v_ecef,
            );
            match iip {
                None => {
                    assert!(cells[lat].is_empty() && cells[lon].is_empty() && cells[tof].is_empty())
                }
                Some(i) => {
                    with_iip += 1;
                    assert_eq!(
                        cells[lat].parse::<f64>().unwrap(),
                        i.position.lat_rad.to_degrees()
                    );
                    assert_eq!(
                        cells[lon].parse::<f64>().unwrap(),
                        i.position.lon_rad.to_degrees()
                    );
                    assert_eq!(cells[tof].parse::<f64>().unwrap(), i.time_of_flight_s);
                }
            }
        }
        // Suborbital until the top stage's burn, in orbit after it.
        assert!(
            with_iip > 100 && with_iip < f.rows.len(),
            "{with_iip} of {}",
            f.rows.len()
        );
    }

    #[test]
    fn a_finned_vehicle_writes_its_fin_deflections_last_in_every_row() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../missions/pegasus_xl.toml");
        let m = Mission::from_file(&path).unwrap();
        let f = fly(&m, FlightOptions { dof: Dof::Six });
        let mut bytes = Vec::new();
        write_trajectory(&mut bytes, &f).unwrap();
        let text = String::from_utf8(bytes).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header.len(), 3 + TRAJECTORY_NUMBERS + FIN_NUMBERS);
        assert_eq!(
            &header[header.len() - 3..],
            ["fin_pitch_deg", "fin_yaw_deg", "fin_roll_deg"]
        );
        assert_eq!(&header[..3 + TRAJECTORY_NUMBERS], trajectory_columns());
        let mut deflected = 0;
        for (line, r) in lines.zip(&f.rows) {
            // An empty cell is no value (the IIP of a state in orbit).
            let cells: Vec<f64> = line
                .split(',')
                .skip(3)
                .map(|c| {
                    if c.is_empty() {
                        f64::NAN
                    } else {
                        c.parse().unwrap()
                    }
                })
                .collect();
            for (cell, v) in cells.iter().zip(trajectory_numbers(r, &f.planet)) {
                assert!(*cell == v || (cell.is_nan() && v.is_nan()), "{cell} {v}");
            }
            let fins = &cells[TRAJECTORY_NUMBERS..];
            for (cell, rad) in fins.iter().zip(r.state.fin_rad) {
                assert_eq!(*cell, rad.to_degrees(), "{} s", r.t_s);
            }
            deflected += usize::from(fins.iter().any(|d| *d != 0.0));
        }
        assert!(deflected > 50, "{deflected}");
    }

    #[test]
    fn the_summary_reads_back_as_written_with_a_non_finite_value_as_nan() {
        let (m, f) = flown();
        let mut s = FlightSummary::of(&m, &f, &[], Dof::Three);
        let back: FlightSummary = serde_json::from_value(s.to_json()).unwrap();
        assert_eq!(back, s);
        assert_eq!(s.to_json()["dof"], "3dof");
        assert_eq!(s.to_json()["status"], "orbit");
        // An escape orbit has no apogee: written as null, read back as NaN.
        let i = s.insertion.as_mut().unwrap();
        i.apogee_alt_m = f64::INFINITY;
        let json = s.to_json();
        assert!(json["insertion"]["apogee_alt_m"].is_null());
        let back: FlightSummary = serde_json::from_value(json).unwrap();
        assert!(back.insertion.unwrap().apogee_alt_m.is_nan());
    }
}
