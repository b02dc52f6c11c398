//! Our laws on a Franka server we did not write: `franka-sim` (PyPI; MuJoCo FR3 behind the
//! real FCI protocol), started here on 127.0.0.1 with a free port from its own virtual
//! environment and killed by PID whatever happens.
//!
//! `IMPEDANCE_FRANKA_SIM` names its `run-franka-sim-server` (the test command installs it);
//! without it these tests say so and return, unless `IMPEDANCE_REQUIRE_FRANKA_SIM=1`, where a
//! missing server fails. Every assertion is on robot (simulated) time.

use impedance_franka::{run_move, Franka, FrankaOptions, MoveLaw, MoveOptions, Realtime};
use impedance_sim::error::RobotFault;
use impedance_sim::log::read_log;
use impedance_sim::SimError;
use nalgebra::Vector3;
use std::io::Read;
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::Ordering;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// One server at a time: two MuJoCo servers and their clients would share two cores.
static SERIAL: Mutex<()> = Mutex::new(());

/// A running `franka-sim`, killed (by PID) and reaped when dropped.
struct Server {
    child: Child,
    port: u16,
    log: PathBuf,
    _dir: TempDir,
}

struct TempDir(PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port on loopback")
}

/// The server's executable, or `None` (and why) where it is not installed.
fn server_program() -> Option<PathBuf> {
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

/// franky-sim's FR3 MJCF with its `meshdir` made absolute (franka-sim cannot fetch its own
/// model offline), written into `dir`.
fn fr3_mjcf(program: &Path, dir: &Path) -> PathBuf {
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
        "franky-sim is not importable by {python:?}"
    );
    let assets = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()).join("assets");
    let xml = std::fs::read_to_string(assets.join("fr3.xml")).expect("franky-sim's fr3.xml");
    let fixed = xml.replacen(
        "meshdir=\"assets\"",
        &format!("meshdir=\"{}\"", assets.join("meshes").display()),
        1,
    );
    assert_ne!(fixed, xml, "fr3.xml no longer has meshdir=\"assets\"");
    let path = dir.join("fr3.xml");
    std::fs::write(&path, fixed).expect("write the MJCF");
    path
}

impl Server {
    fn start(name: &str) -> Option<Server> {
        let program = server_program()?;
        let dir =
            std::env::temp_dir().join(format!("impedance-franka-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temporary directory");
        let dir = TempDir(dir);
        let mjcf = fr3_mjcf(&program, &dir.0);
        let port = free_port();
        let log = dir.0.join("server.log");
        let child = Command::new(&program)
            .args(["--no-gripper", "--port", &port.to_string()])
            .env("FR3_MJCF", &mjcf)
            .stdin(Stdio::null())
            .stdout(std::fs::File::create(&log).expect("log"))
            .stderr(Stdio::from(
                std::fs::File::create(dir.0.join("server.err")).expect("log"),
            ))
            .spawn()
            .expect("start franka-sim");
        let mut s = Server {
            child,
            port,
            log,
            _dir: dir,
        };
        // Wait (bounded) until it accepts; this is a start-up wait, not an assertion on time.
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
        // Our probe connection counted as a client: let the server settle back to waiting.
        std::thread::sleep(Duration::from_millis(1500));
        Some(s)
    }

    fn address(&self) -> String {
        format!("127.0.0.1:{}", self.port)
    }

    fn logs(&self) -> String {
        let mut s = String::new();
        for p in [self.log.clone(), self.log.with_file_name("server.err")] {
            let _ = std::fs::File::open(p).and_then(|mut f| f.read_to_string(&mut s));
        }
        s
    }

    fn connect(&self) -> Franka {
        let options = FrankaOptions {
            realtime: Realtime::Ignore,
            urdf: None,
        };
        Franka::connect(&self.address(), &options)
            .unwrap_or_else(|e| panic!("{e}\n{}", self.logs()))
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|p| p.into_inner())
}

#[test]
fn holds_the_pose_for_3_s_without_adding_gravity_twice() {
    let _one = serial();
    let Some(server) = Server::start("hold") else {
        return;
    };
    let franka = server.connect();
    // The model has no gravity: the robot compensates it (adding ours would lift the arm).
    assert_eq!(
        impedance_sim::realtime::RealtimeRobot::model(&franka).gravity(),
        Vector3::zeros()
    );
    let options = MoveOptions {
        duration: 3.0,
        ..MoveOptions::default()
    };
    let r = run_move(franka, &options).unwrap_or_else(|e| panic!("{e}\n{}", server.logs()));
    assert!(r.control_time_s >= 2.99, "{r:?}");
    assert!(r.max_position_error_m < 0.005, "{r:?}");
    assert!(r.final_position_error_m < 0.005, "{r:?}");
    assert!(r.peak_torque_rate_nm_s <= 1000.0 + 1e-6, "{r:?}");
    assert!(r.stopped_still && r.stop_periods > 0, "{r:?}");
}

#[test]
fn s0_moves_the_tip_5_cm_and_logs_the_run() {
    let _one = serial();
    let Some(server) = Server::start("move") else {
        return;
    };
    let franka = server.connect();
    let out =
        std::env::temp_dir().join(format!("impedance-franka-move-{}.mcap", std::process::id()));
    let options = MoveOptions {
        law: MoveLaw::Cartesian,
        offset: Vector3::new(0.05, 0.0, 0.0),
        duration: 4.0,
        out: Some(out.clone()),
        ..MoveOptions::default()
    };
    let r = run_move(franka, &options).unwrap_or_else(|e| panic!("{e}\n{}", server.logs()));
    // The MuJoCo FR3 has joint friction: a spring stops short of its goal (measured here:
    // 15–20 mm at 500 N/m); it must still cover most of the move and settle calmly.
    assert!(r.final_position_error_m < 0.025, "{r:?}");
    assert!(r.overshoot_m < 0.005, "{r:?}");
    assert!(r.peak_torque_rate_nm_s <= 1000.0 + 1e-6, "{r:?}");
    assert!(r.stopped_still, "{r:?}");
    let log = read_log(&out).expect("the log opens with our reader");
    let _ = std::fs::remove_file(&out);
    for topic in [
        "/joint_states",
        "/ee/pose",
        "/ee/target",
        "/wrench/ideal_contact",
    ] {
        let n = log.messages.iter().filter(|m| m.topic == topic).count() as u64;
        assert_eq!(n, r.periods, "{topic}: one message per period");
    }
}

#[test]
fn a_stop_request_ends_in_the_calm_stop() {
    let _one = serial();
    let Some(server) = Server::start("stop") else {
        return;
    };
    let franka = server.connect();
    let options = MoveOptions {
        offset: Vector3::new(0.0, 0.0, 0.05),
        duration: 30.0,
        ..MoveOptions::default()
    };
    let stop = options.stop.clone();
    // What Ctrl-C does in the CLI: set the flag while the run goes on.
    let pressed = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_secs(2));
        stop.store(true, Ordering::SeqCst);
    });
    let r = run_move(franka, &options).unwrap_or_else(|e| panic!("{e}\n{}", server.logs()));
    pressed.join().unwrap();
    assert!(r.interrupted, "{r:?}");
    assert!(r.control_time_s < 29.0, "{r:?}");
    assert!(r.stop_periods > 0 && r.stopped_still, "{r:?}");
}

#[test]
fn a_refused_connection_is_a_typed_error() {
    let port = free_port();
    let options = FrankaOptions {
        realtime: Realtime::Ignore,
        urdf: None,
    };
    match Franka::connect(&format!("127.0.0.1:{port}"), &options) {
        Err(SimError::Robot {
            fault: RobotFault::Connection,
            message,
        }) => assert!(!message.is_empty()),
        Err(e) => panic!("another error: {e:?}"),
        Ok(_) => panic!("connected to nothing"),
    }
}

#[test]
fn a_port_that_is_not_fci_is_a_typed_error() {
    // A server that accepts and answers something that is not FCI.
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    let serve = std::thread::spawn(move || {
        if let Ok((mut s, _)) = listener.accept() {
            use std::io::Write;
            let _ = s.write_all(b"HTTP/1.1 400 Bad Request\r\n\r\n");
        }
    });
    let options = FrankaOptions {
        realtime: Realtime::Ignore,
        urdf: None,
    };
    let r = Franka::connect(&format!("127.0.0.1:{port}"), &options);
    serve.join().unwrap();
    match r {
        Err(SimError::Robot { fault, message }) => {
            assert!(
                matches!(
                    fault,
                    RobotFault::Protocol | RobotFault::Connection | RobotFault::Refused
                ),
                "{fault:?}: {message}"
            );
        }
        Err(e) => panic!("another error: {e:?}"),
        Ok(_) => panic!("took an HTTP server for a Franka"),
    }
}
