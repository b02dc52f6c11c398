//! `impedance identify friction ROBOT`: the friction identification of [`identify_friction`]
//! from the command line, written as the `friction` object a law takes.

use super::{identify_friction, FrictionExperiment, IdentifiedFriction};
use crate::cli::{CommandResult, Io};
use crate::robot::RobotOptions;
use crate::scene::{Scene, SceneConfig};
use std::sync::atomic::Ordering;

/// The command's usage.
pub const USAGE: &str = "usage: impedance identify friction sim:ROBOT [options]
  ROBOT               one of our robots (kinova_gen3, ur5, kuka_iiwa14, franka_panda, beyhan_3dof),
                      simulated from its ready pose
  --plant-friction F.json  the simulated joints' true friction (the same JSON as --out writes);
                      default: the URDF's
  --joints 0,3,...    the joints to drive (default: all)
  --speeds a,b,...    the segments' speeds [rad/s] (default 0.01 … 0.8)
  --out F.json        write the result: {coulomb, stiction, stribeck_velocity, viscous}, one value
                      per joint, the `friction` object every law takes
Each joint in turn is driven out and back at each speed by a joint PID holding the others;
friction = the torque beyond the rigid-body dynamics in the last third of each segment; the
Stribeck curve is fitted by least squares. Segments that stick and slip are dropped (listed).";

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

/// Run `impedance identify …` on `args` (after `identify`).
///
/// # Errors
/// `(2, usage)` for bad arguments, `(1, message)` for a failed run, `(130, …)` interrupted.
pub fn run(args: &[String], io: &mut Io<'_>) -> CommandResult {
    let write = |e: std::io::Error| fail(1, format!("cannot write the output: {e}"));
    if args.is_empty() || args.iter().any(|a| a == "--help" || a == "-h") {
        return writeln!(io.out, "{USAGE}").map_err(write);
    }
    if args[0] != "friction" {
        return Err(fail(
            2,
            format!("identify what? `{}` (only `friction`)\n{USAGE}", args[0]),
        ));
    }
    let robot = args
        .get(1)
        .ok_or_else(|| fail(2, format!("identify friction needs a robot\n{USAGE}")))?;
    let Some(name) = robot.strip_prefix("sim:") else {
        return Err(fail(
            2,
            format!(
                "`{robot}`: only simulated robots (`sim:ROBOT`) are identified so far; a real \
                 arm (`franka HOST`) is not supported yet\n{USAGE}"
            ),
        ));
    };
    let mut experiment = FrictionExperiment::default();
    let (mut plant, mut out) = (None, None);
    let mut rest = args[2..].iter();
    while let Some(flag) = rest.next() {
        let mut value = || {
            rest.next()
                .ok_or_else(|| fail(2, format!("{flag} needs a value\n{USAGE}")))
        };
        match flag.as_str() {
            "--plant-friction" => plant = Some(value()?.clone()),
            "--joints" => experiment.joints = list(value()?, "--joints")?,
            "--speeds" => experiment.speeds = list(value()?, "--speeds")?,
            "--out" => out = Some(value()?.clone()),
            other => return Err(fail(2, format!("unknown option `{other}`\n{USAGE}"))),
        }
    }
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
    let stop = io.stop.clone();
    let poll = io.poll.clone();
    let mut interrupted = || stop.load(Ordering::SeqCst) || poll.as_ref().is_some_and(|p| (p.0)());
    let (found, fits) =
        identify_friction(&mut scene, 0, &experiment, &mut interrupted).map_err(|e| match e {
            crate::error::SimError::Interrupted { .. } => fail(130, "interrupted"),
            other => fail(1, other.to_string()),
        })?;
    writeln!(
        io.out,
        "joint  F_c [N·m]  F_s [N·m]  v_s [rad/s]  F_v [N·m·s/rad]  rms [N·m]  dropped"
    )
    .map_err(write)?;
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
        .map_err(write)?;
    }
    if let Some(path) = out {
        let text = serde_json::to_string_pretty(&found).map_err(|e| fail(1, e.to_string()))?;
        std::fs::write(&path, text + "\n").map_err(|e| fail(1, format!("{path}: {e}")))?;
        writeln!(io.out, "wrote {path}").map_err(write)?;
    }
    Ok(())
}
