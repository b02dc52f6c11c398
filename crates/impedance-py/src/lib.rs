//! `impedance_control._impedance`: the Python extension of the impedance toolkit (pyo3, abi3).
//!
//! The public Python API is the pure-Python package `impedance_control` (in `python/`), which
//! re-exports these classes and adds `run`, `Result` and the exceptions. Conventions: numpy
//! float64 arrays in and out (other real dtypes and sequences are converted; results are new
//! arrays, never views of internal buffers), linear-first 6-vectors, SI units.

mod args;
mod control;
mod convert;
mod errors;
mod franka;
mod identify;
mod interrupt;
mod model;
mod params;
mod realtime;
mod realtime_laws;
mod scenarios;
mod sim;
mod springs;

use pyo3::prelude::*;

#[pymodule]
fn _impedance(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MAX_NV", impedance_core::MAX_NV)?;
    m.add_class::<model::PyModel>()?;
    m.add_function(wrap_pyfunction!(model::robots, m)?)?;
    m.add_function(wrap_pyfunction!(model::ready_pose, m)?)?;
    m.add_class::<springs::PySpatialSpring>()?;
    m.add_class::<springs::PyGeometricSpring>()?;
    m.add_class::<control::PyControlOutput>()?;
    m.add_class::<control::support::PySafetyLimits>()?;
    m.add_class::<control::support::PyEnergyTank>()?;
    m.add_function(wrap_pyfunction!(control::support::check_gains, m)?)?;
    m.add_function(wrap_pyfunction!(params::law_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(identify::identify_friction, m)?)?;
    m.add_class::<control::cartesian::PyCartesianImpedance>()?;
    m.add_class::<control::cartesian::PyHoganImpedance>()?;
    m.add_class::<control::joint::PyJointPid>()?;
    m.add_class::<control::joint::PyAdmittanceFilter>()?;
    m.add_class::<control::joint::PyNullspacePosture>()?;
    m.add_class::<control::cooperative::PyCooperativeImpedance>()?;
    m.add_class::<control::adaptive::PyAdaptiveForceTracking>()?;
    m.add_class::<sim::PySim>()?;
    m.add_class::<realtime::PyRealtimeLoop>()?;
    m.add_class::<franka::PyFranka>()?;
    m.add_class::<control::runtime::PyPayload>()?;
    m.add_function(wrap_pyfunction!(scenarios::scenarios_list, m)?)?;
    m.add_function(wrap_pyfunction!(scenarios::describe, m)?)?;
    m.add_function(wrap_pyfunction!(scenarios::gain_guidance, m)?)?;
    m.add_function(wrap_pyfunction!(scenarios::run_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(scenarios::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(scenarios::sweep_points, m)?)?;
    m.add_function(wrap_pyfunction!(scenarios::sweep_table, m)?)?;
    m.add_function(wrap_pyfunction!(scenarios::batch, m)?)?;
    m.add_function(wrap_pyfunction!(scenarios::read_log, m)?)?;
    m.add_function(wrap_pyfunction!(scenarios::cli, m)?)?;
    Ok(())
}
