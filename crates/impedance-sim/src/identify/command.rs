//! `impedance identify friction ROBOT`: the friction identification of [`identify_friction`]
//! from the command line, written as the `friction` object a law takes.

use super::{identify_friction, FrictionExperiment, IdentifiedFriction, JointFit};
use crate::cli::{CommandResult, Io};
use crate::robot::RobotOptions;
use crate::scene::{Scene, SceneConfig};
use std::sync::atomic::Ordering;

/// The command's usage.
pub const USAGE: &str = "usage: impedance identify friction ROBOT [options]
  ROBOT               sim:NAME, one of our robots (kinova_gen3, ur5, kuka_iiwa14, franka_panda,
                      beyhan_3dof) simulated from its ready pose, or franka HOST[:PORT], a Franka
                      from where it stands (torque control: clear the joints' travel first)
  --plant-friction F.json  the simulated joints' true friction (the same JSON as --out writes);
                      default: the URDF's
  --joints 0,3,...    the joints to drive (default: all)
  --speeds a,b,...    the segments' speeds [rad/s] (default 0.01 … 0.8)
  --max-segment S     the longest segment [s] (default 2); each travels at most 0.8 rad
  --out F.json        write the result: {coulomb, stiction, stribeck_velocity, viscous}, one value
                      per joint, the `friction` object every law takes
Each joint in turn is driven out and back at each speed by a joint PID holding the others;
friction = the torque beyond the rigid-body dynamics in the last third of each segment; the
Stribeck curve is fitted by least squares (the plain Coulomb + viscous curve unless the dip
is physical and clearly better). Segments that stick and slip are dropped (listed).
A Franka's defaults are for its plant: speeds 0.05,0.1,0.2,0.4, segments of 1 s, a looser loop
(bandwidth 25 rad/s, gains for at least 0.1 kg·m² per joint: its URDF has no rotor inertia).";

fn fail(code: u8, message: impl Into<String>) -> (u8, String) {
    (code, message.into())
}

fn list<T: std::str::FromStr>(text: &str, what: &str) -> Result<Vec<T>, (u8, String)> {
    text.split(',')
        .map(|x| {
            x.trim()
                .parse()
                .map_err(|_| fail(2, format!("{what}: `{x}` is not a number")))
        })
        .collect()
}

/// The options after `identify friction ROBOT`.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// The experiment (joints, speeds).
    pub experiment: FrictionExperiment,
    /// `--plant-friction`: the simulated joints' true friction (a simulated robot only).
    pub plant: Option<String>,
    /// `--out`.
    pub out: Option<String>,
}

/// The options after `identify friction ROBOT` (`args` start after ROBOT), over the robot's
/// own default experiment `base`.
///
/// # Errors
/// `(2, usage)` for a bad option.
pub fn parse(args: &[String], base: FrictionExperiment) -> Result<Options, (u8, String)> {
    let mut o = Options {
        experiment: base,
        ..Options::default()
    };
    let mut rest = args.iter();
    while let Some(flag) = rest.next() {
        let mut value = || {
            rest.next()
                .ok_or_else(|| fail(2, format!("{flag} needs a value\n{USAGE}")))
        };
        match flag.as_str() {
            "--plant-friction" => o.plant = Some(value()?.clone()),
            "--joints" => o.experiment.joints = list(value()?, "--joints")?,
            "--speeds" => o.experiment.speeds = list(value()?, "--speeds")?,
            "--max-segment" => {
                let v: Vec<f64> = list(value()?, "--max-segment")?;
                match v[..] {
                    [x] if x.is_finite() && x > 0.0 => o.experiment.max_segment = x,
                    _ => return Err(fail(2, "--max-segment needs one positive number [s]")),
                }
            }
            "--out" => o.out = Some(value()?.clone()),
            other => return Err(fail(2, format!("unknown option `{other}`\n{USAGE}"))),
        }
    }
    Ok(o)
}

/// The robot named after `identify friction`, checked to be `friction` first.
///
/// # Errors
/// `(2, usage)` when it is not `identify friction ROBOT`.
pub fn robot(args: &[String]) -> Result<&str, (u8, String)> {
    if args[0] != "friction" {
        return Err(fail(
            2,
            format!("identify what? `{}` (only `friction`)\n{USAGE}", args[0]),
        ));
    }
    args.get(1)
        .map(String::as_str)
        .ok_or_else(|| fail(2, format!("identify friction needs a robot\n{USAGE}")))
}

/// Run `impedance identify …` on `args` (after `identify`) on a simulated robot.
///
/// # Errors
/// `(2, usage)` for bad arguments, `(1, message)` for a failed run, `(130, …)` interrupted.
pub fn run(args: &[String], io: &mut Io<'_>) -> CommandResult {
    if args.is_empty() || args.iter().any(|a| a == "--help" || a == "-h") {
        return writeln!(io.out, "{USAGE}").map_err(write_failed);
    }
    let robot = robot(args)?;
    let Some(name) = robot.strip_prefix("sim:") else {
        return Err(fail(
            2,
            format!(
                "`{robot}`: this build identifies simulated robots (`sim:ROBOT`); a Franka \
                 (`franka HOST[:PORT]`) needs the `impedance` binary's robot support\n{USAGE}"
            ),
        ));
    };
    let Options {
        mut experiment,
        plant,
        out,
        ..
    } = parse(&args[2..], FrictionExperiment::default())?;
    let xml = crate::robots::urdf(name).map_err(|e| fail(2, e.to_string()))?;
    let q0 = crate::robots::ready_pose(name).map_err(|e| fail(2, e.to_string()))?;
    let friction = match &plant {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| fail(2, format!("--plant-friction {path}: {e}")))?;
            let f: IdentifiedFriction = serde_json::from_str(&text)
                .map_err(|e| fail(2, format!("--plant-friction {path}: {e}")))?;
            f.joints().map_err(|e| fail(2, e.to_string()))?
        }
        None => Vec::new(),
    };
    let options = RobotOptions {
        q0: q0.to_vec(),
        friction,
        ..RobotOptions::default()
    };
    let mut scene = Scene::new(SceneConfig::default()).map_err(|e| fail(1, e.to_string()))?;
    scene
        .add_robot(xml, &options)
        .map_err(|e| fail(2, e.to_string()))?;
    if experiment.joints.is_empty() {
        experiment.joints = (0..scene.robots[0].nv()).collect();
    }
    let mut interrupted = interruption(io);
    let result = identify_friction(&mut scene, 0, &experiment, &mut interrupted);
    report(io, result, out.as_deref())
}

/// Ctrl-C or the Python signal check, as the experiment's `poll`.
pub fn interruption(io: &Io<'_>) -> impl FnMut() -> bool {
    let stop = io.stop.clone();
    let poll = io.poll.clone();
    move || stop.load(Ordering::SeqCst) || poll.as_ref().is_some_and(|p| (p.0)())
}

fn write_failed(e: std::io::Error) -> (u8, String) {
    fail(1, format!("cannot write the output: {e}"))
}

/// Print an identification's table (and write `out`): the command's output for any robot.
///
/// # Errors
/// `(1, message)` for a failed run, `(130, …)` interrupted, an unwritable output.
pub fn report(
    io: &mut Io<'_>,
    result: crate::error::Result<(IdentifiedFriction, Vec<JointFit>)>,
    out: Option<&str>,
) -> CommandResult {
    let (found, fits) = result.map_err(|e| match e {
        crate::error::SimError::Interrupted { .. } => fail(130, "interrupted"),
        other => fail(1, other.to_string()),
    })?;
    writeln!(
        io.out,
        "joint  F_c [N·m]  F_s [N·m]  v_s [rad/s]  F_v [N·m·s/rad]  rms [N·m]  dropped"
    )
    .map_err(write_failed)?;
    for f in &fits {
        let dropped: Vec<String> = f.dropped.iter().map(|v| format!("{v}")).collect();
        writeln!(
            io.out,
            "{:>5}  {:>9.4}  {:>9.4}  {:>11.4}  {:>15.4}  {:>9.4}  {}",
            f.joint,
            f.fit.coulomb,
            f.fit.stiction,
            f.fit.stribeck_velocity,
            f.fit.viscous,
            f.fit.rms,
            if dropped.is_empty() {
                "-".into()
            } else {
                dropped.join(",")
            }
        )
        .map_err(write_failed)?;
    }
    if let Some(path) = out {
        let text = serde_json::to_string_pretty(&found).map_err(|e| fail(1, e.to_string()))?;
        std::fs::write(path, text + "\n").map_err(|e| fail(1, format!("{path}: {e}")))?;
        writeln!(io.out, "wrote {path}").map_err(write_failed)?;
    }
    Ok(())
}
