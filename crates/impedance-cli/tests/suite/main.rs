//! impedance-cli's integration tests, one binary for the modules below (one link instead of one
//! per file).

mod hostile_cli;
mod identify_command;
mod live;
mod sweep_command;
