//! The `impedance` command line, implemented once: the Rust binary and `python -m impedance`
//! both call [`main`] (same output, same exit codes).
//!
//! ```text
//! impedance list
//! impedance describe <scenario|law> [--json]
//! impedance run <scenario> [--variant NAME] [--out FILE.mcap | --out-dir DIR] [--topics LIST] [--json] [--strict] [--set key=value …] [--duration S] [--seed N] [--backend core|rapier]
//! ```
//!
//! Exit codes: 0 success, 1 the run failed (divergence, a bad configuration found while
//! running, an I/O error), 2 usage error (unknown command, scenario, option, key or value).
//! `--help` works on every command and prints to standard output with exit code 0.

use crate::scenarios::{self, Scenario, ScenarioOptions};
use crate::text::wrap;
use crate::SimError;
use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

const USAGE: &str = "usage:
  impedance list                     list the scenarios
  impedance describe <scenario>      show a scenario's parameters and defaults (--json: as JSON)
  impedance describe <law>           show a law's parameters (cartesian, hogan, joint_pid, adaptive, nullspace, cic, one_dof; limits, tank, friction, limit_avoidance, supervision)
  impedance run <scenario> [--variant NAME] [--out FILE.mcap | --out-dir DIR] [--topics LIST] [--live] [--json] [--strict] [--set key=value ...] [--duration S] [--seed N] [--backend core|rapier]
  impedance check-gains <scenario> [--set key=value ...] [--json]   per axis the stiffness the loop rate allows at the law's damping (kinova-wall, figure-eight, ur5-tracking)
  impedance identify friction sim:<robot> [--plant-friction F.json] [--joints LIST] [--speeds LIST] [--out F.json]
  impedance sweep <scenario> --grid key=start:stop:step|key=a,b,c ... [--jobs N] [--out FILE.csv] [--set key=value ...] [--seed N] [--duration S] [--variant NAME] [--backend core|rapier] [--log-dir DIR [--topics LIST]]
  impedance <command> --help         help on one command";

const SWEEP_USAGE: &str =
    "usage: impedance sweep <scenario> --grid AXIS [--grid AXIS ...] [options]
  --grid key=start:stop:step   a parameter over a range (stop included when on the grid)
  --grid key=a,b,c             a parameter over a list; several --grid: every combination
  --jobs N            threads (default: every core)
  --out FILE.csv      write the table here (default: standard output)
  --set key=value     a parameter fixed for every run
  --seed N            the seed of every run (default: the scenario's; the same for all runs)
  --backend core|rapier  every run on this engine (default: the scenario's fastest)
  --duration S        simulated duration of each run [s]
  --variant NAME      every run starts from this named parameter set
  --log-dir DIR       also log each run (DIR/run-<index>.mcap; default: metrics only)
  --topics LIST       with --log-dir: log only these topics and those below them

One row per run: the grid's parameters, the scalar metrics, `status` (ok, invalid, diverged,
interrupted, failed) and `error`. A failing run is a row, not a failed sweep; exit 0 unless the
sweep itself could not run (2: usage, 130: interrupted). Progress and ETA on standard error.";

const RUN_USAGE: &str = "usage: impedance run <scenario> [options]
  --variant NAME      start from a named parameter set (`impedance describe <scenario>` lists them)
  --out FILE.mcap     write the MCAP log of the scenario's primary run
  --out-dir DIR       write every run's log (DIR/<run id>.mcap) and DIR/manifest.json
                      (run id -> log -> parameters -> metrics)
  --topics LIST       log only these topics and those below them, comma-separated
                      (`/ee/pose,/wrench/contact`; `/ee/pose` includes `/ee/pose/arm1`);
                      what is simulated is the same, the logs are smaller
  --live              serve the run to Foxglove over its WebSocket protocol on
                      ws://127.0.0.1:8765 (waits for a client, then runs in real time;
                      in Foxglove: Open connection -> Foxglove WebSocket; at most 16
                      clients, each dropped after 20 s of silence)
  --live-port N       the same on port N (0: any free port, printed on stderr)
  --json              print the metrics as JSON
  --set key=value     override a parameter (repeatable; `impedance describe <scenario>` lists them)
  --duration S        simulated duration of each run [s]
  --seed N            seed of the random sources
  --backend core|rapier  the engine that integrates the arms (default: the scenario's
                      fastest; `impedance describe <scenario>` lists those it runs on)
  --strict            exit 1 when the run has warnings (most control periods saturated, …)

The log is written beside FILE and renamed onto it when the run ends, so FILE is never torn;
a killed run leaves FILE.partial-<pid>-<n>, whose complete chunks `read_log` recovers.";

/// Where the command writes, and what stops a run.
pub struct Io<'a> {
    /// Standard output.
    pub out: &'a mut dyn Write,
    /// Standard error.
    pub err: &'a mut dyn Write,
    /// Set to stop a running scenario (Ctrl-C); the log is finalised.
    pub stop: Arc<AtomicBool>,
    /// Called about every 50 ms while a scenario runs; `true` stops it (Python's signal check).
    pub poll: Option<crate::runner::Poll>,
    /// Show progress on standard error.
    pub progress: bool,
}

/// A failed command: exit code and message.
struct Failure(u8, String);

fn usage(message: &str) -> Failure {
    Failure(2, format!("{message}\n{USAGE}"))
}

fn write_failed(e: std::io::Error) -> Failure {
    Failure(1, format!("cannot write the output: {e}"))
}

/// Exit code of a scenario error: the user's input (2) or the run (1).
fn code(e: &SimError) -> u8 {
    match e {
        SimError::UnknownScenario { .. }
        | SimError::UnknownKey { .. }
        | SimError::InvalidValue { .. } => 2,
        SimError::Interrupted { .. } => 130,
        _ => 1,
    }
}

fn flatten(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, String)>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, x, out);
            }
        }
        // A table (a list of records): one row per record, `key=value` pairs.
        serde_json::Value::Array(a) if !a.is_empty() && a.iter().all(|x| x.is_object()) => {
            for (i, x) in a.iter().enumerate() {
                let pairs: Vec<String> = x
                    .as_object()
                    .into_iter()
                    .flatten()
                    .map(|(k, v)| match v {
                        serde_json::Value::String(s) => format!("{k}={s}"),
                        v => format!("{k}={v}"),
                    })
                    .collect();
                out.push((format!("{prefix}[{i}]"), pairs.join(", ")));
            }
        }
        serde_json::Value::String(s) => out.push((prefix.to_string(), s.clone())),
        other => out.push((prefix.to_string(), other.to_string())),
    }
}

fn wants_help(args: &[String]) -> bool {
    args.iter().any(|a| a == "--help" || a == "-h")
}

fn list(io: &mut Io<'_>) -> Result<(), Failure> {
    for s in scenarios::registry() {
        write!(
            io.out,
            "{}\n{}{}",
            s.name(),
            wrap(s.paper(), "    ", 84),
            wrap(s.summary(), "    ", 84)
        )
        .map_err(write_failed)?;
    }
    Ok(())
}

fn describe(io: &mut Io<'_>, s: &dyn Scenario) -> Result<(), Failure> {
    let params = s.params();
    let key_w = params.iter().map(|p| p.key.len()).max().unwrap_or(0);
    let def_w = params
        .iter()
        .map(|p| p.default.chars().count())
        .max()
        .unwrap_or(0)
        .min(24);
    writeln!(
        io.out,
        "{} — {}\n{}\ndefault duration: {} s\nbackends (--backend, the default first): {}\nparameters (--set key=value):",
        s.name(),
        s.paper(),
        s.summary(),
        s.duration(),
        s.backends()
            .iter()
            .map(|b| b.name())
            .collect::<Vec<_>>()
            .join(", ")
    )
    .map_err(write_failed)?;
    for p in params {
        writeln!(
            io.out,
            "  {:<key_w$} = {:<def_w$}  {}",
            p.key, p.default, p.help
        )
        .map_err(write_failed)?;
    }
    if !s.variants().is_empty() {
        writeln!(io.out, "variants (--variant NAME):").map_err(write_failed)?;
    }
    for v in s.variants() {
        let sets: Vec<String> = v.sets.iter().map(|(k, x)| format!("{k}={x}")).collect();
        writeln!(
            io.out,
            "  {}  {}\n      {}",
            v.name,
            v.summary,
            sets.join(" ")
        )
        .map_err(write_failed)?;
    }
    Ok(())
}

fn run(io: &mut Io<'_>, args: &[String]) -> Result<(), Failure> {
    let name = args.first().filter(|a| !a.starts_with('-'));
    if wants_help(args) {
        writeln!(io.out, "{RUN_USAGE}").map_err(write_failed)?;
        if let Some(s) = name.and_then(|n| scenarios::find(n).ok()) {
            writeln!(io.out).map_err(write_failed)?;
            describe(io, s)?;
        }
        return Ok(());
    }
    let name = name.ok_or_else(|| usage("run needs a scenario name"))?;
    let scenario = scenarios::find(name).map_err(|e| Failure(2, e.to_string()))?;
    let mut options = ScenarioOptions::default();
    let mut sets = Vec::new();
    let mut json = false;
    let mut strict = false;
    let mut live_port: Option<u16> = None;
    let mut o = Options { args, i: 1 };
    while let Some(a) = o.next() {
        match a {
            "--json" => json = true,
            "--strict" => strict = true,
            "--out" => options.out = Some(PathBuf::from(o.value(a)?)),
            "--out-dir" => options.out_dir = Some(PathBuf::from(o.value(a)?)),
            "--variant" => options.variant = Some(o.value(a)?),
            "--topics" => options.topics = Some(topics_arg(&o.value(a)?)?),
            "--live" => {
                live_port.get_or_insert(8765);
            }
            "--live-port" => {
                let v = o.value(a)?;
                live_port = Some(
                    v.parse::<u16>()
                        .map_err(|_| usage(&format!("--live-port: `{v}` is not a port number")))?,
                );
            }
            "--duration" => options.duration = Some(duration_arg(&o.value(a)?)?),
            "--seed" => options.seed = Some(seed_arg(&o.value(a)?)?),
            "--backend" => options.backend = Some(backend_arg(&o.value(a)?)?),
            "--set" => sets.push(set_arg(&o.value(a)?)?),
            other => return Err(usage(&format!("unknown option `{other}`"))),
        }
    }
    options.stop = Some(io.stop.clone());
    options.poll = io.poll.clone();
    options.progress = io.progress;
    if let Some(port) = live_port {
        options.live = Some(wait_for_live_client(io, port)?);
    }
    let metrics = scenario
        .run(&sets, &options)
        .map_err(|e| Failure(code(&e), e.to_string()));
    if options.live.is_some() {
        // Let the clients' threads send what is queued before the process ends.
        std::thread::sleep(std::time::Duration::from_millis(300));
    }
    let metrics = metrics?;
    if json {
        let text = serde_json::to_string_pretty(&metrics).unwrap_or_default();
        writeln!(io.out, "{text}").map_err(write_failed)?;
    } else {
        let mut rows = Vec::new();
        flatten("", &metrics, &mut rows);
        let w = rows.iter().map(|(k, _)| k.len()).max().unwrap_or(0).max(3);
        for (k, v) in rows.iter().filter(|(k, _)| k != "warnings") {
            writeln!(io.out, "{k:<w$}  {v}").map_err(write_failed)?;
        }
        if let Some(p) = &options.out {
            writeln!(io.out, "{:<w$}  {}", "log", p.display()).map_err(write_failed)?;
        }
        if let Some(p) = &options.out_dir {
            let manifest = p.join("manifest.json");
            writeln!(io.out, "{:<w$}  {}", "manifest", manifest.display()).map_err(write_failed)?;
        }
    }
    let warnings: Vec<&str> = metrics["warnings"]
        .as_array()
        .map(|w| w.iter().filter_map(|x| x.as_str()).collect())
        .unwrap_or_default();
    for w in &warnings {
        let _ = writeln!(io.err, "warning: {w}");
    }
    if strict && !warnings.is_empty() {
        return Err(Failure(
            1,
            format!("{} warning(s) and --strict", warnings.len()),
        ));
    }
    Ok(())
}

/// `--duration`'s value: a positive, finite number of seconds.
fn duration_arg(v: &str) -> Result<f64, Failure> {
    v.parse::<f64>()
        .ok()
        .filter(|d| *d > 0.0 && d.is_finite())
        .ok_or_else(|| {
            usage(&format!(
                "--duration: `{v}` is not a positive number of seconds"
            ))
        })
}

/// A command's arguments after its name, one option at a time.
struct Options<'a> {
    args: &'a [String],
    i: usize,
}

impl<'a> Options<'a> {
    /// The next option.
    fn next(&mut self) -> Option<&'a str> {
        let a = self.args.get(self.i)?;
        self.i += 1;
        Some(a.as_str())
    }

    /// The value of `option` (the argument after it).
    fn value(&mut self, option: &str) -> Result<String, Failure> {
        let v = self
            .args
            .get(self.i)
            .cloned()
            .ok_or_else(|| usage(&format!("{option} needs a value")))?;
        self.i += 1;
        Ok(v)
    }
}

/// `--topics LIST`.
fn topics_arg(list: &str) -> Result<crate::log::TopicFilter, Failure> {
    crate::log::TopicFilter::parse(list).map_err(|e| usage(&format!("--topics: {e}")))
}

/// `--set key=value`.
fn set_arg(v: &str) -> Result<(String, String), Failure> {
    let (k, x) = v
        .split_once('=')
        .ok_or_else(|| usage(&format!("--set expects key=value, got `{v}`")))?;
    Ok((k.trim().to_string(), x.trim().to_string()))
}

/// `impedance check-gains <scenario> [--set key=value ...] [--json]`.
fn check_gains(io: &mut Io<'_>, args: &[String]) -> Result<(), Failure> {
    let (mut name, mut sets, mut json) = (None, Vec::new(), false);
    let mut o = Options { args, i: 0 };
    while let Some(a) = o.next() {
        match a {
            "--json" => json = true,
            "--set" => sets.push(set_arg(&o.value(a)?)?),
            other if other.starts_with('-') => {
                return Err(usage(&format!("unknown option `{other}`")))
            }
            other if name.is_none() => name = Some(other.to_string()),
            other => {
                return Err(usage(&format!(
                    "check-gains takes one scenario, got `{other}` too"
                )))
            }
        }
    }
    let name = name.ok_or_else(|| usage("check-gains needs a scenario"))?;
    let v =
        scenarios::gain_guidance::guidance(&name, &sets).map_err(|e| Failure(2, e.to_string()))?;
    if json {
        writeln!(
            io.out,
            "{}",
            serde_json::to_string_pretty(&v).unwrap_or_default()
        )
        .map_err(write_failed)
    } else {
        write!(io.out, "{}", scenarios::gain_guidance::render(&v)).map_err(write_failed)
    }
}

/// `--seed`'s value: a non-negative integer.
fn backend_arg(v: &str) -> Result<crate::plant::Backend, Failure> {
    crate::plant::Backend::parse(v).map_err(|e| usage(&e.to_string()))
}

fn seed_arg(v: &str) -> Result<u64, Failure> {
    v.parse::<u64>()
        .map_err(|_| usage(&format!("--seed: `{v}` is not a non-negative integer")))
}

fn sweep(io: &mut Io<'_>, args: &[String]) -> Result<(), Failure> {
    use crate::scenarios::batch::{run_batch, BatchOptions, Grid};
    let name = args
        .first()
        .ok_or_else(|| usage("sweep needs a scenario name"))?;
    scenarios::find(name).map_err(|e| Failure(2, e.to_string()))?;
    let (mut specs, mut sets, mut out, mut seed) = (Vec::new(), Vec::new(), None, None);
    let mut options = BatchOptions::default();
    let mut o = Options { args, i: 1 };
    while let Some(a) = o.next() {
        match a {
            "--grid" => specs.push(o.value(a)?),
            "--set" => sets.push(set_arg(&o.value(a)?)?),
            "--out" => out = Some(PathBuf::from(o.value(a)?)),
            "--log-dir" => options.out_dir = Some(PathBuf::from(o.value(a)?)),
            "--topics" => options.topics = Some(topics_arg(&o.value(a)?)?),
            "--variant" => options.variant = Some(o.value(a)?),
            "--jobs" => {
                let v = o.value(a)?;
                options.jobs =
                    v.parse::<usize>().ok().filter(|n| *n > 0).ok_or_else(|| {
                        usage(&format!("--jobs: `{v}` is not a positive integer"))
                    })?;
            }
            "--seed" => seed = Some(seed_arg(&o.value(a)?)?),
            "--backend" => options.backend = Some(backend_arg(&o.value(a)?)?),
            "--duration" => options.duration = Some(duration_arg(&o.value(a)?)?),
            other => return Err(usage(&format!("unknown option `{other}`"))),
        }
    }
    if specs.is_empty() {
        return Err(usage("sweep needs at least one --grid"));
    }
    if options.topics.is_some() && options.out_dir.is_none() {
        return Err(usage(
            "--topics chooses what --log-dir logs: give --log-dir too",
        ));
    }
    // Refused before the runs rather than after them.
    if let Some(p) = &out {
        crate::log::check_replaceable(p).map_err(|e| Failure(1, e.to_string()))?;
    }
    let grid = Grid::parse(&specs).map_err(|e| Failure(2, e.to_string()))?;
    let runs = grid
        .runs_with(&sets, seed)
        .map_err(|e| Failure(2, e.to_string()))?;
    options.stop = Some(io.stop.clone());
    options.poll = io.poll.clone();
    let started = std::time::Instant::now();
    if io.progress {
        options.progress = Some(std::sync::Arc::new(move |done: usize, total: usize| {
            let elapsed = started.elapsed().as_secs_f64();
            let rate = done as f64 / elapsed.max(1e-9);
            let eta = (total - done) as f64 / rate.max(1e-9);
            let filled = 30 * done / total.max(1);
            eprint!(
                "\r  [{}{}] {done}/{total} runs  {rate:.1} runs/s  ETA {eta:.0} s   ",
                "#".repeat(filled),
                ".".repeat(30 - filled)
            );
            if done == total {
                eprintln!();
            }
        }));
    }
    // The pool runs on threads of its own; this (the calling) thread polls, because a poll such
    // as Python's signal check only sees Ctrl-C from the thread that called us.
    let poll = options.poll.take();
    let stop = io.stop.clone();
    let results = std::thread::scope(|s| {
        let pool = s.spawn(|| run_batch(name, &runs, &options));
        while !pool.is_finished() {
            std::thread::sleep(std::time::Duration::from_millis(20));
            if poll.as_ref().is_some_and(|p| (p.0)()) {
                stop.store(true, std::sync::atomic::Ordering::SeqCst);
            }
        }
        pool.join()
    })
    .map_err(|_| Failure(1, "a sweep worker panicked".into()))?
    .map_err(|e| Failure(code(&e), e.to_string()))?;
    let table = crate::scenarios::sweep::SweepTable::new(&grid, &results);
    let csv = table.to_csv();
    match &out {
        Some(p) => crate::log::replace_file(p, csv.as_bytes())
            .map_err(|e| Failure(1, format!("cannot write the table: {e}")))?,
        None => write!(io.out, "{csv}").map_err(write_failed)?,
    }
    let ok = results.iter().filter(|r| r.is_ok()).count();
    let secs = started.elapsed().as_secs_f64();
    let _ = writeln!(
        io.err,
        "{} runs ({ok} ok, {} failed) in {secs:.1} s: {:.2} runs/s on {} threads{}",
        results.len(),
        results.len() - ok,
        results.len() as f64 / secs.max(1e-9),
        crate::scenarios::batch::threads(options.jobs, results.len()),
        out.as_ref()
            .map_or(String::new(), |p| format!("; wrote {}", p.display()))
    );
    if io.stop.load(std::sync::atomic::Ordering::SeqCst) {
        return Err(Failure(
            130,
            "interrupted: the table lists the runs that completed".into(),
        ));
    }
    Ok(())
}

/// Start the live server on `port` and wait until a client connects (or the command is
/// stopped).
fn wait_for_live_client(io: &mut Io<'_>, port: u16) -> Result<crate::live::LiveServer, Failure> {
    let live = crate::live::LiveServer::start(port).map_err(|e| Failure(1, e.to_string()))?;
    let _ = writeln!(
        io.err,
        "live view on {} — waiting for a client (Foxglove: Open connection → Foxglove WebSocket)",
        live.url()
    );
    let _ = io.err.flush();
    let mut last_poll = std::time::Instant::now();
    while live.clients() == 0 {
        let polled = last_poll.elapsed().as_millis() >= 50
            && io.poll.as_ref().is_some_and(|p| {
                last_poll = std::time::Instant::now();
                (p.0)()
            });
        if polled || io.stop.load(std::sync::atomic::Ordering::SeqCst) {
            return Err(Failure(
                130,
                "interrupted while waiting for a live client".into(),
            ));
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let _ = writeln!(io.err, "live client connected: running in real time");
    Ok(live)
}

/// What an added [`Command`] returns: `Err((exit code, message))` on failure.
pub type CommandResult = std::result::Result<(), (u8, String)>;

/// A command another crate adds to this command line (`impedance robot …` from
/// `impedance-franka`, which the core and the simulator do not depend on).
pub struct Command {
    /// Its name (`"robot"`).
    pub name: &'static str,
    /// Its line in the usage text.
    pub usage: &'static str,
    /// Run it on the arguments after its name: `Err((exit code, message))` on failure.
    pub run: fn(&[String], &mut Io<'_>) -> CommandResult,
}

fn dispatch(io: &mut Io<'_>, args: &[String], extra: &[Command]) -> Result<(), Failure> {
    let rest = args.get(1..).unwrap_or(&[]);
    if let Some(c) = extra
        .iter()
        .find(|c| Some(c.name) == args.first().map(String::as_str))
    {
        return (c.run)(rest, io).map_err(|(code, m)| Failure(code, m));
    }
    match args.first().map(String::as_str) {
        None | Some("help" | "-h" | "--help") => {
            writeln!(io.out, "{USAGE}").map_err(write_failed)?;
            extra
                .iter()
                .try_for_each(|c| writeln!(io.out, "  {}", c.usage))
                .map_err(write_failed)
        }
        Some("list") if wants_help(rest) => writeln!(io.out, "usage: impedance list\n  every scenario: name, paper, summary").map_err(write_failed),
        Some("list") if !rest.is_empty() => Err(usage(&format!("list takes no arguments, got `{}`", rest[0]))),
        Some("list") => list(io),
        Some("describe") if wants_help(rest) => {
            writeln!(io.out, "usage: impedance describe <scenario|law> [--json]\n  a scenario: its paper, summary, default duration, parameters (key, default, units) and variants\n  a law (cartesian, hogan, joint_pid, adaptive, nullspace, cic, one_dof) or a piece every law has (limits, tank, friction, limit_avoidance, supervision): its parameters (name, default, units), as Python's keywords and the C ABI's JSON keys\n  --json  the same as JSON").map_err(write_failed)
        }
        Some("describe") => {
            let json = rest.iter().any(|a| a == "--json");
            let names: Vec<&String> = rest.iter().filter(|a| *a != "--json").collect();
            if let Some(other) = names.iter().find(|a| a.starts_with('-')) {
                return Err(usage(&format!("unknown option `{other}`")));
            }
            let name = names.first().ok_or_else(|| usage("describe needs a scenario or law name"))?;
            if names.len() > 1 {
                return Err(usage(&format!("describe takes one name, got `{}` too", names[1])));
            }
            let s = match (scenarios::find(name), crate::law_params::find(name)) {
                (Ok(s), _) => s,
                (Err(_), Ok(law)) if json => {
                    let text = serde_json::to_string_pretty(&crate::law_params::description(law)).unwrap_or_default();
                    return writeln!(io.out, "{text}").map_err(write_failed);
                }
                (Err(_), Ok(law)) => return write!(io.out, "{}", crate::law_params::render(law)).map_err(write_failed),
                (Err(e), Err(_)) => {
                    let laws: Vec<&str> = crate::law_params::LAWS.iter().map(|l| l.kind).collect();
                    return Err(Failure(2, format!("{e}; or a law: {}", laws.join(", "))));
                }
            };
            if json {
                let text = serde_json::to_string_pretty(&scenarios::description(s)).unwrap_or_default();
                writeln!(io.out, "{text}").map_err(write_failed)
            } else {
                describe(io, s)
            }
        }
        Some("run") => run(io, rest),
        Some("sweep") if wants_help(rest) => writeln!(io.out, "{SWEEP_USAGE}").map_err(write_failed),
        Some("sweep") => sweep(io, rest),
        Some("identify") => crate::identify::command::run(rest, io).map_err(|(c, m)| Failure(c, m)),
        Some("check-gains") => check_gains(io, rest),
        Some(other) => Err(usage(&format!("unknown command `{other}`"))),
    }
}

/// Run the command line `args` (without the program name); returns the exit code.
pub fn main(args: &[String], io: &mut Io<'_>) -> u8 {
    main_with(args, io, &[])
}

/// As [`main`], with commands of other crates.
pub fn main_with(args: &[String], io: &mut Io<'_>, extra: &[Command]) -> u8 {
    match dispatch(io, args, extra) {
        Ok(()) => match io.out.flush() {
            Ok(()) => 0,
            Err(e) => {
                let _ = writeln!(io.err, "error: cannot write the output: {e}");
                1
            }
        },
        Err(Failure(code, message)) => {
            let _ = io.out.flush();
            let _ = writeln!(io.err, "error: {message}");
            code
        }
    }
}
