//! The environment models over arrays: the US Standard Atmosphere 1976, WGS-84 geodetic
//! and ECEF coordinates, and the WGS-84 + J2 gravitation. Inputs are 1-D arrays (the
//! Python package broadcasts and reshapes); angles are degrees at this edge, as the
//! argument names say.

use crate::errors::{lvs_error, mission_error};
use lv_core::environment::{AtmosphereModel, GravityModel};
use lv_core::frames::geodesy::{ecef_to_geodetic as to_geodetic, geodetic_to_ecef as to_ecef};
use lv_core::frames::{Geodetic, Vector3};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

/// A 1-D float array handed to Python.
type Column<'py> = Bound<'py, PyArray1<f64>>;
/// Four columns.
type Four<'py> = (Column<'py>, Column<'py>, Column<'py>, Column<'py>);
/// Three columns.
type Three<'py> = (Column<'py>, Column<'py>, Column<'py>);

/// US Standard Atmosphere 1976 at geometric altitudes `alt_m` (m, −5 km to 1000 km):
/// temperature (K), pressure (Pa), density (kg/m³) and speed of sound (m/s).
#[pyfunction]
pub fn atmosphere<'py>(py: Python<'py>, alt_m: PyReadonlyArray1<'py, f64>) -> PyResult<Four<'py>> {
    let alt = alt_m.as_array();
    let n = alt.len();
    let mut out = [(); 4].map(|_| Array1::<f64>::zeros(n));
    for (k, h) in alt.iter().enumerate() {
        let s = AtmosphereModel::UsStandard1976
            .state_at(*h)
            .map_err(lvs_error)?;
        out[0][k] = s.temperature_k;
        out[1][k] = s.pressure_pa;
        out[2][k] = s.density_kg_m3;
        out[3][k] = s.speed_of_sound_m_s;
    }
    let [t, p, rho, a] = out;
    Ok((
        t.into_pyarray(py),
        p.into_pyarray(py),
        rho.into_pyarray(py),
        a.into_pyarray(py),
    ))
}

/// WGS-84 geodetic latitude and longitude (deg) and height (m) to ECEF position (m), n × 3.
#[pyfunction]
pub fn geodetic_to_ecef<'py>(
    py: Python<'py>,
    lat_deg: PyReadonlyArray1<'py, f64>,
    lon_deg: PyReadonlyArray1<'py, f64>,
    alt_m: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (lat, lon, alt) = (lat_deg.as_array(), lon_deg.as_array(), alt_m.as_array());
    if lat.len() != lon.len() || lat.len() != alt.len() {
        return Err(mission_error(
            "<call>",
            "lat_deg, lon_deg, alt_m",
            "differ in length",
        ));
    }
    let mut out = Array2::<f64>::zeros((lat.len(), 3));
    for k in 0..lat.len() {
        let r = to_ecef(&Geodetic {
            lat_rad: lat[k].to_radians(),
            lon_rad: lon[k].to_radians(),
            alt_m: alt[k],
        });
        for j in 0..3 {
            out[(k, j)] = r[j];
        }
    }
    Ok(out.into_pyarray(py))
}

/// ECEF position (m), n × 3, to WGS-84 geodetic latitude, longitude (deg) and height (m).
#[pyfunction]
pub fn ecef_to_geodetic<'py>(
    py: Python<'py>,
    r_ecef_m: PyReadonlyArray2<'py, f64>,
) -> PyResult<Three<'py>> {
    let r = r_ecef_m.as_array();
    if r.ncols() != 3 {
        return Err(mission_error("<call>", "r_ecef_m", "must be n x 3"));
    }
    let n = r.nrows();
    let (mut lat, mut lon, mut alt) = (Array1::zeros(n), Array1::zeros(n), Array1::zeros(n));
    for k in 0..n {
        let g = to_geodetic(&Vector3::new(r[(k, 0)], r[(k, 1)], r[(k, 2)]));
        lat[k] = g.lat_rad.to_degrees();
        lon[k] = g.lon_rad.to_degrees();
        alt[k] = g.alt_m;
    }
    Ok((
        lat.into_pyarray(py),
        lon.into_pyarray(py),
        alt.into_pyarray(py),
    ))
}

/// Gravitational acceleration (m/s², ECEF components, no centrifugal term) of WGS-84 μ
/// with the EGM2008 J2 at ECEF positions (m), n × 3.
#[pyfunction]
pub fn gravity_ecef<'py>(
    py: Python<'py>,
    r_ecef_m: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let r = r_ecef_m.as_array();
    if r.ncols() != 3 {
        return Err(mission_error("<call>", "r_ecef_m", "must be n x 3"));
    }
    let model = GravityModel::wgs84_j2();
    let mut out = Array2::<f64>::zeros((r.nrows(), 3));
    for k in 0..r.nrows() {
        let r_k = Vector3::new(r[(k, 0)], r[(k, 1)], r[(k, 2)]);
        // The local down is the uniform model's alone; this field does not use it.
        let g = model
            .acceleration_ecef(&r_k, &Vector3::zeros())
            .map_err(lvs_error)?;
        for j in 0..3 {
            out[(k, j)] = g[j];
        }
    }
    Ok(out.into_pyarray(py))
}
