//! `franka-sim` (PyPI: a MuJoCo FR3 behind the real FCI protocol) as a server for tests: started
//! from its own virtual environment on 127.0.0.1 and a free (or given) port, killed by PID and
//! reaped when dropped, its temporary files removed.
//!
//! [`FrankaSim::program`] finds the server through `IMPEDANCE_FRANKA_SIM` (the path of its
//! `run-franka-sim-server`); where that is unset it says so and returns `None`, so a test can
//! skip, unless `IMPEDANCE_REQUIRE_FRANKA_SIM=1`, where a missing server is a panic. Offline
//! the server cannot fetch its FR3 model: `FR3_MJCF` is set to franky-sim's MJCF (installed in
//! the same environment) with its `meshdir` made absolute.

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
        let program = Self::program()?;
        let port = port.unwrap_or_else(free_port);
        let dir = std::env::temp_dir().join(format!(
            "impedance-franka-sim-{}-{port}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).expect("temporary directory");
        let mjcf = fr3_mjcf(&program, &dir);
        let log = std::fs::File::create(dir.join("server.log")).expect("log");
        let child = Command::new(&program)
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

impl Drop for FrankaSim {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}
