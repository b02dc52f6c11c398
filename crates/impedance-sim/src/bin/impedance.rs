//! `impedance`: run the papers' experiments from the command line.
//!
//! ```text
//! impedance list
//! impedance describe <scenario>
//! impedance run <scenario> [--out FILE.mcap] [--json] [--set key=value …] [--duration S] [--seed N]
//! ```

use impedance_sim::scenarios::{self, ScenarioOptions};
use impedance_sim::SimError;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

const USAGE: &str = "usage:
  impedance list                     list the scenarios
  impedance describe <scenario>      show a scenario's parameters and defaults
  impedance run <scenario> [--out FILE.mcap] [--json] [--set key=value ...] [--duration S] [--seed N]";

fn flatten(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, String)>) {
    match v {
        serde_json::Value::Object(m) if prefix != "parameters" => {
            for (k, x) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, x, out);
            }
        }
        serde_json::Value::String(s) => out.push((prefix.to_string(), s.clone())),
        other => out.push((prefix.to_string(), other.to_string())),
    }
}

fn run(args: &[String]) -> Result<(), (u8, String)> {
    let usage = |m: &str| (2u8, format!("{m}\n{USAGE}"));
    match args.first().map(String::as_str) {
        None | Some("help" | "-h" | "--help") => {
            println!("{USAGE}");
            Ok(())
        }
        Some("list") => {
            for s in scenarios::list() {
                println!("{:<16} {:<48} {}", s.name, s.paper, s.summary);
            }
            Ok(())
        }
        Some("describe") => {
            let name = args
                .get(1)
                .ok_or_else(|| usage("describe needs a scenario name"))?;
            let info = scenarios::info(name).map_err(|e| (2, e.to_string()))?;
            println!(
                "{} — {}\n{}\ndefault duration: {} s\nparameters (--set key=value):",
                info.name, info.paper, info.summary, info.duration
            );
            for p in info.params {
                println!("  {:<22} = {:<12} {}", p.key, p.default, p.help);
            }
            Ok(())
        }
        Some("run") => {
            let name = args
                .get(1)
                .filter(|a| !a.starts_with("--"))
                .ok_or_else(|| usage("run needs a scenario name"))?;
            let mut options = ScenarioOptions::default();
            let mut sets = Vec::new();
            let mut json = false;
            let mut i = 2;
            while i < args.len() {
                let a = args[i].as_str();
                let mut value = || -> Result<String, (u8, String)> {
                    i += 1;
                    args.get(i)
                        .cloned()
                        .ok_or_else(|| usage(&format!("{a} needs a value")))
                };
                match a {
                    "--json" => json = true,
                    "--out" => options.out = Some(PathBuf::from(value()?)),
                    "--duration" => {
                        let v = value()?;
                        let d = v
                            .parse::<f64>()
                            .ok()
                            .filter(|d| *d > 0.0 && d.is_finite())
                            .ok_or_else(|| {
                                usage(&format!(
                                    "--duration: `{v}` is not a positive number of seconds"
                                ))
                            })?;
                        options.duration = Some(d);
                    }
                    "--seed" => {
                        let v = value()?;
                        options.seed = Some(v.parse::<u64>().map_err(|_| {
                            usage(&format!("--seed: `{v}` is not a non-negative integer"))
                        })?);
                    }
                    "--set" => {
                        let v = value()?;
                        let (k, x) = v
                            .split_once('=')
                            .ok_or_else(|| usage(&format!("--set expects key=value, got `{v}`")))?;
                        sets.push((k.trim().to_string(), x.trim().to_string()));
                    }
                    other => return Err(usage(&format!("unknown option `{other}`"))),
                }
                i += 1;
            }
            let stop = Arc::new(AtomicBool::new(false));
            {
                let stop = stop.clone();
                let _ = ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst));
            }
            options.stop = Some(stop.clone());
            options.progress = std::io::stderr().is_terminal();
            let metrics = scenarios::run(name, &sets, &options).map_err(|e| match e {
                SimError::UnknownScenario { .. }
                | SimError::UnknownKey { .. }
                | SimError::InvalidValue { .. } => (2, e.to_string()),
                other => (1, other.to_string()),
            })?;
            if json {
                println!(
                    "{}",
                    serde_json::to_string_pretty(&metrics).unwrap_or_default()
                );
            } else {
                let mut rows = Vec::new();
                flatten("", &metrics, &mut rows);
                let w = rows.iter().map(|(k, _)| k.len()).max().unwrap_or(0);
                for (k, v) in rows {
                    println!("{k:<w$}  {v}");
                }
                if let Some(p) = &options.out {
                    println!("{:<w$}  {}", "log", p.display());
                }
            }
            if stop.load(Ordering::SeqCst) {
                eprintln!("interrupted: the log was finalised");
            }
            Ok(())
        }
        Some(other) => Err(usage(&format!("unknown command `{other}`"))),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err((code, message)) => {
            eprintln!("error: {message}");
            ExitCode::from(code)
        }
    }
}
