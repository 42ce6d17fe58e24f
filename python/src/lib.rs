//! `lvs._lvs`: the compiled core of the Python package `lvs`, the same engine as the
//! `lvs` command line (lv-core and lv-sens), not a second one.
//!
//! Kept thin: missions and their flights ([`mission`]), studies run in parallel in Rust
//! with the GIL released ([`studies`]), trajectory optimization ([`optimize`]), the environment models vectorized over arrays
//! ([`environment`]) and the exception tree ([`errors`]). Tables come back as the CLI's
//! own CSV text or as NumPy arrays; the pure-Python package turns them into pandas.

mod environment;
mod errors;
mod mission;
mod optimize;
mod studies;

use pyo3::prelude::*;

#[pymodule]
fn _lvs(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("LvsError", py.get_type::<errors::LvsError>())?;
    m.add("MissionError", py.get_type::<errors::MissionError>())?;
    m.add_class::<mission::Mission>()?;
    m.add_function(wrap_pyfunction!(studies::sweep_csv, m)?)?;
    m.add_function(wrap_pyfunction!(studies::monte_carlo_csv, m)?)?;
    m.add_function(wrap_pyfunction!(studies::evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(optimize::optimize, m)?)?;
    m.add_function(wrap_pyfunction!(environment::atmosphere, m)?)?;
    m.add_function(wrap_pyfunction!(environment::geodetic_to_ecef, m)?)?;
    m.add_function(wrap_pyfunction!(environment::ecef_to_geodetic, m)?)?;
    m.add_function(wrap_pyfunction!(environment::gravity_ecef, m)?)?;
    m.add("INSERTION_COLUMNS", lv_sens::record::insertion_columns())?;
    m.add(
        "TRAJECTORY_COLUMNS",
        lv_sens::flight_output::trajectory_columns(),
    )?;
    m.add("FIN_COLUMNS", lv_sens::flight_output::fin_columns())?;
    Ok(())
}
