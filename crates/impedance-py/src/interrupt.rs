//! Ctrl-C while Rust runs: the runner polls the interpreter's signal handlers about every 50 ms
//! (taking the GIL only for that), stops like the CLI does (logs finalised), and the call then
//! raises the handler's exception (`KeyboardInterrupt`).

use impedance_sim::runner::Poll;
use pyo3::prelude::*;
use std::sync::{Arc, Mutex};

/// The exception a signal handler raised during a run, if any.
#[derive(Clone, Default)]
pub struct Watch(Arc<Mutex<Option<PyErr>>>);

impl Watch {
    /// A poll for `RunOptions::poll` / `ScenarioOptions::poll`.
    pub fn poll(&self) -> Poll {
        let pending = self.0.clone();
        Poll(Arc::new(move || {
            Python::attach(|py| match py.check_signals() {
                Ok(()) => false,
                Err(e) => {
                    if let Ok(mut p) = pending.lock() {
                        *p = Some(e);
                    }
                    true
                }
            })
        }))
    }

    /// `result`, unless a signal handler raised: then its exception.
    pub fn finish<T>(&self, result: PyResult<T>) -> PyResult<T> {
        match self.0.lock().ok().and_then(|mut p| p.take()) {
            Some(e) => Err(e),
            None => result,
        }
    }
}
