//! `impedance robot franka HOST[:PORT] …`: a law moving a Franka from the command line; the
//! `impedance` binary and `python -m impedance_control` run [`main`], which adds this command
//! to the simulator's (`impedance_sim::cli`).

use crate::{Franka, FrankaOptions, MoveLaw, MoveOptions, Realtime};
use impedance_core::control::params::FrictionDirectionName;
use impedance_sim::cli::{Command, Io};
use impedance_sim::SimError;
use nalgebra::Vector3;
use std::path::PathBuf;

/// The usage text of `impedance robot`.
pub const ROBOT_USAGE: &str = "usage: impedance robot franka HOST[:PORT] [options]
  --law NAME          cartesian (S0, default), hogan (S1), joint (PID holding the start posture)
  --move DX,DY,DZ     a relative move of the end-effector in the base frame [m], ramped
  --duration S        control time (robot time) [s] (default 4)
  --ramp S            time over which the target moves, minimum jerk [s] (default 1)
  --k-t N_PER_M       translational stiffness [N/m] (default 500)
  --k-o NM_PER_RAD    rotational stiffness [N·m/rad] (default 50)
  --friction F.json   compensate joint friction: the `friction` object of a law (what
                      `impedance identify friction franka HOST --out F.json` writes)
  --friction-direction velocity|commanded
                      which way the compensation pushes near rest (default: the file's, else
                      velocity; commanded pushes the way the law pulls, for the last mm)
  --supervision S.json
                      supervise the law: the `supervision` object of a law (contact
                      observer, reactions such as a stop on a pushing force, watchdog, stop;
                      `impedance describe supervision` lists its keys)
  --selection A.json  S0's selected axes (hybrid force/motion): the `selection` object of a
                      cartesian law, e.g. base z force-controlled from the observer (its
                      `force_source` \"observer\" needs --supervision with an observer)
  --admittance A.json S0's admittance: the `admittance` object of a cartesian law (virtual
                      mass, damping, stiffness; `force_source` \"observer\" as above)
  --check-gains       move nothing: print the gain guidance of the cartesian law these options
                      give, at the robot's posture, model and 1 ms period (per axis the task
                      inertia, the damping, the stable and well-sampled stiffness ranges)
  --urdf FILE         use this URDF instead of the one the robot serves
  --realtime MODE     auto (default: ignore on loopback, enforce elsewhere), enforce, ignore
  --out FILE.mcap     write the run's log (the topics of a simulated run)
  --json              print the metrics as JSON

Ctrl-C, an error or the end of the run ramp into a damping-only torque and finish when the
arm is still. Exit codes: 0 done, 1 the robot or the run failed, 2 usage, 130 Ctrl-C.";

/// `impedance robot`, for [`impedance_sim::cli::main_with`].
pub const ROBOT: Command = Command {
    name: "robot",
    usage: "impedance robot franka HOST[:PORT] [--law cartesian|hogan|joint] [--move DX,DY,DZ] [--duration S] [--json] [--out FILE.mcap]",
    run: robot,
};

/// `impedance identify`, for [`impedance_sim::cli::main_with`]: a Franka here, a simulated
/// robot in the simulator's command.
pub const IDENTIFY: Command = Command {
    name: "identify",
    usage: "impedance identify friction sim:ROBOT|franka HOST[:PORT] [--joints …] [--speeds …] [--max-segment S] [--out F.json]",
    run: identify,
};

/// The whole command line: the simulator's commands, `robot` and `identify`.
pub fn main(args: &[String], io: &mut Io<'_>) -> u8 {
    impedance_sim::cli::main_with(args, io, &[ROBOT, IDENTIFY])
}

fn identify(args: &[String], io: &mut Io<'_>) -> Result<(), (u8, String)> {
    use impedance_sim::identify::command::{interruption, parse, report, robot, run, USAGE};
    if args.len() < 2 || args[1] != "franka" || args.iter().any(|a| a == "--help" || a == "-h") {
        return run(args, io);
    }
    robot(args)?;
    let host = args.get(2).ok_or_else(|| {
        (
            2,
            format!("identify friction franka needs HOST[:PORT]\n{USAGE}"),
        )
    })?;
    let mut o = parse(&args[3..], crate::identify::franka_experiment())?;
    if o.plant.is_some() {
        return Err((2, "--plant-friction is for a simulated robot".into()));
    }
    let mut franka =
        Franka::connect(host, &FrankaOptions::default()).map_err(|e| (1, e.to_string()))?;
    if o.experiment.joints.is_empty() {
        o.experiment.joints = (0..7).collect();
    }
    let mut poll = interruption(io);
    let result = crate::identify::identify_friction_realtime(&mut franka, &o.experiment, &mut poll);
    report(io, result, o.out.as_deref())
}

fn usage(m: impl std::fmt::Display) -> (u8, String) {
    (2, format!("{m}\n{ROBOT_USAGE}"))
}

fn number(flag: &str, v: &str) -> Result<f64, (u8, String)> {
    v.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| usage(format!("{flag} needs a finite number, got `{v}`")))
}

fn robot(args: &[String], io: &mut Io<'_>) -> Result<(), (u8, String)> {
    if args.iter().any(|a| a == "--help" || a == "-h") {
        return writeln!(io.out, "{ROBOT_USAGE}").map_err(|e| (1, e.to_string()));
    }
    match args.first().map(String::as_str) {
        Some("franka") => {}
        Some(other) => return Err(usage(format!("unknown robot `{other}` (known: franka)"))),
        None => return Err(usage("robot needs a kind (franka) and an address")),
    }
    let host = args
        .get(1)
        .ok_or_else(|| usage("robot franka needs HOST[:PORT]"))?;
    let mut o = MoveOptions {
        stop: io.stop.clone(),
        poll: io.poll.clone(),
        ..MoveOptions::default()
    };
    let mut connect = FrankaOptions::default();
    let mut json = false;
    let mut check_gains = false;
    let mut direction = None;
    let mut it = args[2..].iter();
    while let Some(a) = it.next() {
        let mut value = || it.next().ok_or_else(|| usage(format!("{a} needs a value")));
        match a.as_str() {
            "--json" => json = true,
            "--check-gains" => check_gains = true,
            "--law" => o.law = MoveLaw::parse(value()?).map_err(usage)?,
            "--move" => {
                let v = value()?;
                let parts: Vec<f64> = v
                    .split(',')
                    .map(|x| number("--move", x.trim()))
                    .collect::<Result<_, _>>()?;
                if parts.len() != 3 {
                    return Err(usage(format!("--move needs DX,DY,DZ, got `{v}`")));
                }
                o.offset = Vector3::new(parts[0], parts[1], parts[2]);
            }
            "--duration" => o.duration = number(a, value()?)?,
            "--ramp" => o.ramp = number(a, value()?)?,
            "--k-t" => o.k_t = number(a, value()?)?,
            "--k-o" => o.k_o = number(a, value()?)?,
            "--out" => o.out = Some(PathBuf::from(value()?)),
            "--friction-direction" => {
                direction = Some(match value()?.as_str() {
                    "velocity" => FrictionDirectionName::Velocity,
                    "commanded" => FrictionDirectionName::Commanded,
                    other => {
                        return Err(usage(format!(
                            "--friction-direction: velocity or commanded, not `{other}`"
                        )))
                    }
                });
            }
            "--friction" => o.friction = Some(json_file(a, value()?)?),
            "--supervision" => o.supervision = Some(json_file(a, value()?)?),
            "--selection" => o.selection = Some(json_file(a, value()?)?),
            "--admittance" => o.admittance = Some(json_file(a, value()?)?),
            "--urdf" => {
                let path = value()?;
                let text = std::fs::read_to_string(path)
                    .map_err(|e| (2, format!("cannot read `{path}`: {e}")))?;
                connect.urdf = Some(text);
            }
            "--realtime" => {
                connect.realtime = match value()?.as_str() {
                    "auto" => Realtime::Auto,
                    "enforce" => Realtime::Enforce,
                    "ignore" => Realtime::Ignore,
                    other => {
                        return Err(usage(format!(
                            "--realtime: auto, enforce or ignore, not `{other}`"
                        )))
                    }
                }
            }
            other => return Err(usage(format!("unknown option `{other}`"))),
        }
    }
    match (&mut o.friction, direction) {
        (Some(f), Some(d)) => f.direction = d,
        (None, Some(_)) => return Err(usage("--friction-direction needs --friction F.json")),
        _ => {}
    }
    let mut franka = Franka::connect(host, &connect).map_err(fail)?;
    if check_gains {
        return print_guidance(&mut franka, &o, json, io);
    }
    let report = crate::run_move(franka, &o).map_err(fail)?;
    let written = if json {
        serde_json::to_string_pretty(&report)
            .map_err(|e| (1, e.to_string()))
            .and_then(|s| writeln!(io.out, "{s}").map_err(|e| (1, e.to_string())))
    } else {
        let v = serde_json::to_value(&report).map_err(|e| (1, e.to_string()))?;
        v.as_object()
            .into_iter()
            .flatten()
            .try_for_each(|(k, x)| writeln!(io.out, "{k:<24} {x}"))
            .map_err(|e| (1, e.to_string()))
    };
    written?;
    if report.interrupted {
        return Err((130, "interrupted: the arm was brought to rest".into()));
    }
    Ok(())
}

/// The JSON file `path` given to `option`, read into its description type.
fn json_file<T: serde::de::DeserializeOwned>(option: &str, path: &str) -> Result<T, (u8, String)> {
    let text =
        std::fs::read_to_string(path).map_err(|e| (2, format!("cannot read `{path}`: {e}")))?;
    serde_json::from_str(&text).map_err(|e| (2, format!("{option} {path}: {e}")))
}

/// `--check-gains`: the guidance of S0 as `o` describes it, at the robot's posture.
fn print_guidance(
    franka: &mut Franka,
    o: &MoveOptions,
    json: bool,
    io: &mut Io,
) -> Result<(), (u8, String)> {
    use impedance_sim::realtime::{Reading, RealtimeRobot};
    if o.law != MoveLaw::Cartesian {
        return Err(usage(
            "--check-gains covers the cartesian law (--law cartesian)",
        ));
    }
    let model = franka.model().clone();
    let mut now = Reading::new(model.nv());
    franka.read_now(&mut now).map_err(fail)?;
    let mut v = impedance_sim::scenarios::gain_guidance::law_guidance(
        &model,
        &now.q[..model.nv()],
        &crate::metrics::cartesian(o),
        crate::DT,
    )
    .map_err(fail)?;
    v["robot"] = serde_json::json!(format!("franka {}", franka.address()));
    let text = if json {
        serde_json::to_string_pretty(&v).map_err(|e| (1, e.to_string()))? + "\n"
    } else {
        impedance_sim::scenarios::gain_guidance::render(&v)
    };
    write!(io.out, "{text}").map_err(|e| (1, e.to_string()))
}

/// Exit code 2 for what the user gave, 1 for what the robot or the run did.
fn fail(e: SimError) -> (u8, String) {
    match e {
        SimError::InvalidValue { .. } | SimError::InvalidConfig { .. } => (2, e.to_string()),
        other => (1, other.to_string()),
    }
}
