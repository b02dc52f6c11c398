//! `impedance`: run the papers' experiments and drive real robots from the command line (see
//! [`impedance_franka::cli`], which `python -m impedance_control` calls too).

use impedance_franka::cli;
use impedance_sim::cli::Io;
use std::io::IsTerminal;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

fn main() -> ExitCode {
    let args: Vec<String> = match std::env::args_os()
        .skip(1)
        .map(|a| a.into_string())
        .collect()
    {
        Ok(a) => a,
        Err(bad) => {
            eprintln!("error: argument {bad:?} is not valid UTF-8");
            return ExitCode::from(2);
        }
    };
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst));
    }
    let (mut out, mut err) = (std::io::stdout().lock(), std::io::stderr());
    let progress = err.is_terminal();
    let mut io = Io {
        out: &mut out,
        err: &mut err,
        stop,
        poll: None,
        progress,
    };
    ExitCode::from(cli::main(&args, &mut io))
}
