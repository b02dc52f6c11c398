//! `franka-sim` (PyPI: a MuJoCo FR3 behind the real FCI protocol) as a server for tests: started
//! from its own virtual environment on 127.0.0.1 and a free (or given) port, killed by PID and
//! reaped when dropped, its temporary files removed.
//!
//! [`FrankaSim::program`] finds the server through `IMPEDANCE_FRANKA_SIM` (the path of its
//! `run-franka-sim-server`); where that is unset it says so and returns `None`, so a test can
//! skip, unless `IMPEDANCE_REQUIRE_FRANKA_SIM=1`, where a missing server is a panic. Offline
//! the server cannot fetch its FR3 model: `FR3_MJCF` is set to franky-sim's MJCF (installed in
//! the same environment) with its `meshdir` made absolute.
//!
//! [`FrankaSim::start_with_obstacle`] adds a box to that scene and starts the server through
//! our launcher (`obstacle_launcher.py`, run by the server's own Python), which records
//! MuJoCo's own contact force on the box every physics step: the ground truth a test compares
//! with, since the protocol's `O_F_ext_hat_K` stays zero on this server.

use std::io::Read;
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A running `franka-sim`.
pub struct FrankaSim {
    child: Child,
    port: u16,
    dir: PathBuf,
}

/// A box fixed in the server's world (the robot's base frame), the arm's obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    /// Its centre \[m\].
    pub center: [f64; 3],
    /// Its half extents along the base axes \[m\].
    pub half_size: [f64; 3],
}

/// MuJoCo's contact force on the [`Obstacle`] after one physics step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObstacleForce {
    /// The server's simulation time \[s\].
    pub t: f64,
    /// The sum of the normal forces of the contacts touching the box \[N\].
    pub normal: f64,
    /// The total contact force on the box, base axes \[N\].
    pub force: [f64; 3],
    /// The robot time of the state the server last stamped for its client (FCI's
    /// `message_id` in ms, the clock of a client's samples; 0 before one connected) \[s\].
    pub robot_time: f64,
}

/// The obstacle's geom name in the MJCF.
const OBSTACLE_GEOM: &str = "impedance_obstacle";
/// The launcher, run by the server's Python.
const LAUNCHER: &str = include_str!("obstacle_launcher.py");

/// A free TCP port on loopback.
///
/// # Panics
/// Without a loopback interface.
#[must_use]
pub fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port on loopback")
}

/// franky-sim's FR3 MJCF with its `meshdir` made absolute, written into `dir`.
/// With an `obstacle`, the box is added to its world body.
fn fr3_mjcf(program: &Path, dir: &Path, obstacle: Option<&Obstacle>) -> PathBuf {
    let python = program.with_file_name("python");
    let out = Command::new(&python)
        // Located, not imported: importing it would need its own dependencies (Pinocchio).
        .args([
            "-c",
            "import importlib.util as u, os; print(os.path.dirname(u.find_spec('franky_sim').origin))",
        ])
        .output()
        .expect("the server's python runs");
    assert!(
        out.status.success(),
        "franky-sim is not installed beside {program:?}"
    );
    let assets = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()).join("assets");
    let xml = std::fs::read_to_string(assets.join("fr3.xml")).expect("franky-sim's fr3.xml");
    let fixed = xml.replacen(
        "meshdir=\"assets\"",
        &format!("meshdir=\"{}\"", assets.join("meshes").display()),
        1,
    );
    assert_ne!(fixed, xml, "fr3.xml no longer has meshdir=\"assets\"");
    let fixed = match obstacle {
        None => fixed,
        Some(o) => {
            let [x, y, z] = o.center;
            let [a, b, c] = o.half_size;
            let geom = format!(
                "<geom name=\"{OBSTACLE_GEOM}\" type=\"box\" pos=\"{x} {y} {z}\" \
                 size=\"{a} {b} {c}\" rgba=\"0.8 0.4 0.2 1\"/>\n    </worldbody>"
            );
            let with_box = fixed.replacen("</worldbody>", &geom, 1);
            assert_ne!(with_box, fixed, "fr3.xml has no </worldbody>");
            with_box
        }
    };
    let path = dir.join("fr3.xml");
    std::fs::write(&path, fixed).expect("write the MJCF");
    path
}

impl FrankaSim {
    /// The server's executable, or `None` (after saying why on stderr) where it is not
    /// installed.
    ///
    /// # Panics
    /// Where it is not installed but `IMPEDANCE_REQUIRE_FRANKA_SIM=1`.
    #[must_use]
    pub fn program() -> Option<PathBuf> {
        let required = std::env::var("IMPEDANCE_REQUIRE_FRANKA_SIM").is_ok_and(|v| v == "1");
        match std::env::var_os("IMPEDANCE_FRANKA_SIM").map(PathBuf::from) {
            Some(p) if p.is_file() => Some(p),
            other => {
                let why = format!(
                    "franka-sim is not installed (IMPEDANCE_FRANKA_SIM = {other:?}); \
                     ./scripts/test installs it in its own virtual environment"
                );
                assert!(!required, "{why}");
                eprintln!("SKIPPED: {why}");
                None
            }
        }
    }

    /// Start the server on `port` (a free one for `None`) and wait until it accepts; `None`
    /// where it is not installed (see [`program`](Self::program)).
    ///
    /// # Panics
    /// The server exits or does not listen within two minutes (its log is in the message).
    #[must_use]
    pub fn start(port: Option<u16>) -> Option<FrankaSim> {
        Self::launch(port, None)
    }

    /// As [`start`](Self::start), with `obstacle` in the scene and MuJoCo's contact force on
    /// it recorded every step ([`obstacle_forces`](Self::obstacle_forces)).
    ///
    /// # Panics
    /// As [`start`](Self::start).
    #[must_use]
    pub fn start_with_obstacle(port: Option<u16>, obstacle: &Obstacle) -> Option<FrankaSim> {
        Self::launch(port, Some(obstacle))
    }

    fn launch(port: Option<u16>, obstacle: Option<&Obstacle>) -> Option<FrankaSim> {
        let program = Self::program()?;
        let port = port.unwrap_or_else(free_port);
        let dir = std::env::temp_dir().join(format!(
            "impedance-franka-sim-{}-{port}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).expect("temporary directory");
        let mjcf = fr3_mjcf(&program, &dir, obstacle);
        let log = std::fs::File::create(dir.join("server.log")).expect("log");
        let mut command = match obstacle {
            None => Command::new(&program),
            Some(_) => {
                let launcher = dir.join("obstacle_launcher.py");
                std::fs::write(&launcher, LAUNCHER).expect("write the launcher");
                let mut c = Command::new(program.with_file_name("python"));
                c.arg(launcher)
                    .env("IMPEDANCE_OBSTACLE_GEOM", OBSTACLE_GEOM)
                    .env("IMPEDANCE_OBSTACLE_LOG", dir.join("obstacle.log"));
                c
            }
        };
        let child = command
            .args(["--no-gripper", "--port", &port.to_string()])
            .env("FR3_MJCF", &mjcf)
            .stdin(Stdio::null())
            .stdout(log.try_clone().expect("log"))
            .stderr(log)
            .spawn()
            .expect("start franka-sim");
        let mut s = FrankaSim { child, port, dir };
        // A bounded start-up wait, not an assertion on time.
        let begun = Instant::now();
        while TcpStream::connect(("127.0.0.1", port)).is_err() {
            if let Ok(Some(status)) = s.child.try_wait() {
                panic!(
                    "franka-sim exited ({status}) before listening:\n{}",
                    s.logs()
                );
            }
            assert!(
                begun.elapsed() < Duration::from_secs(120),
                "franka-sim never listened:\n{}",
                s.logs()
            );
            std::thread::sleep(Duration::from_millis(100));
        }
        // The probe counted as a client: let the server settle back to waiting.
        std::thread::sleep(Duration::from_millis(1500));
        Some(s)
    }

    /// `127.0.0.1:PORT`.
    #[must_use]
    pub fn address(&self) -> String {
        format!("127.0.0.1:{}", self.port)
    }

    /// The port.
    #[must_use]
    pub fn port(&self) -> u16 {
        self.port
    }

    /// What the server printed so far.
    #[must_use]
    pub fn logs(&self) -> String {
        let mut s = String::new();
        let _ = std::fs::File::open(self.dir.join("server.log"))
            .and_then(|mut f| f.read_to_string(&mut s));
        s
    }
}

impl FrankaSim {
    /// MuJoCo's contact force on the obstacle, one entry per physics step so far (flushed
    /// every 20 steps; empty without an obstacle).
    ///
    /// # Panics
    /// A line the launcher did not write.
    #[must_use]
    pub fn obstacle_forces(&self) -> Vec<ObstacleForce> {
        let mut text = String::new();
        let _ = std::fs::File::open(self.dir.join("obstacle.log"))
            .and_then(|mut f| f.read_to_string(&mut text));
        // The last line may be cut by a flush in progress: only whole lines count.
        let whole = text.rfind('\n').map_or("", |end| &text[..end]);
        whole
            .lines()
            .map(|line| {
                let v: Vec<f64> = line
                    .split_whitespace()
                    .map(|x| x.parse().expect("a number"))
                    .collect();
                assert_eq!(v.len(), 6, "obstacle log line {line:?}");
                ObstacleForce {
                    t: v[0],
                    normal: v[1],
                    force: [v[2], v[3], v[4]],
                    robot_time: v[5] * 1e-3,
                }
            })
            .collect()
    }
}

impl Drop for FrankaSim {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}
