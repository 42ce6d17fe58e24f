//! The exception tree: `LvsError` is the base of every lvs error; `MissionError` is bad
//! input and carries the file (`source_name`), the key path (`key_path`) and the reason.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(
    _lvs,
    LvsError,
    PyException,
    "Base class of every error lvs raises."
);
create_exception!(
    _lvs,
    MissionError,
    LvsError,
    "Bad input: a mission file, parameter or value that cannot be used. Attributes: \
     source_name (the file), key_path (the offending key, `<file>` when not one key), \
     reason."
);

/// A `MissionError` with its attributes set.
pub fn mission_error(source_name: &str, key_path: &str, reason: &str) -> PyErr {
    Python::with_gil(|py| {
        let err = MissionError::new_err(format!("{source_name}: {key_path}: {reason}"));
        let value = err.value(py);
        // Setting attributes on a fresh exception object cannot fail.
        let _ = value.setattr("source_name", source_name);
        let _ = value.setattr("key_path", key_path);
        let _ = value.setattr("reason", reason);
        err
    })
}

/// From lv-core's mission error.
pub fn from_mission(e: lv_core::MissionError) -> PyErr {
    mission_error(&e.source_name, &e.key_path, &e.reason)
}

/// Any other lvs failure.
pub fn lvs_error(e: impl std::fmt::Display) -> PyErr {
    LvsError::new_err(e.to_string())
}
