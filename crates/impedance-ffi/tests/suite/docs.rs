//! Every code block of `docs/deploy.md` is compiled against our headers and run: C and C++
//! programs (the robot vendors' calls answered by the stand-ins of `tests/standins/` over our
//! simulator), the plain-flags build line, and the CMake project (with `cmake`, which
//! `scripts/test` installs; set `IMPEDANCE_REQUIRE_CMAKE=1` to fail without it).

use crate::common;

use common::{compile, root, run_in, scratch, static_lib};
use std::path::{Path, PathBuf};
use std::process::Command;

/// A fenced block: its language, the rest of its info string, its text.
struct Block {
    lang: String,
    info: String,
    text: String,
    line: usize,
}

fn blocks() -> Vec<Block> {
    let doc = std::fs::read_to_string(root().join("docs/deploy.md")).expect("docs/deploy.md");
    let mut out = Vec::new();
    let mut current: Option<Block> = None;
    for (i, line) in doc.lines().enumerate() {
        if let Some(rest) = line.strip_prefix("```") {
            match current.take() {
                Some(b) => out.push(b),
                None => {
                    let mut words = rest.split_whitespace();
                    current = Some(Block {
                        lang: words.next().unwrap_or("").to_string(),
                        info: words.collect::<Vec<_>>().join(" "),
                        text: String::new(),
                        line: i + 1,
                    });
                }
            }
        } else if let Some(b) = &mut current {
            b.text.push_str(line);
            b.text.push('\n');
        }
    }
    assert!(
        current.is_none(),
        "an unclosed code block in docs/deploy.md"
    );
    out
}

fn standins() -> PathBuf {
    root().join("crates/impedance-ffi/tests/standins")
}

fn urdf_define() -> String {
    format!("-DIMPEDANCE_URDF_DIR=\"{}\"", root().join("urdf").display())
}

/// Compile and run a C or C++ block (with its harness, if its info string names one).
fn build_and_run(b: &Block, dir: &Path, k: usize) -> String {
    let (ext, compiler, std) = match b.lang.as_str() {
        "c" => ("c", "cc", "-std=c11"),
        _ => ("cpp", "c++", "-std=c++17"),
    };
    let src = dir.join(format!("block{k}.{ext}"));
    std::fs::write(&src, &b.text).unwrap();
    let mut sources = vec![src];
    if let Some(h) = b.info.strip_prefix("harness=") {
        sources.push(standins().join(format!("{h}_main.cpp")));
    }
    let include = format!("-I{}", standins().display());
    let define = urdf_define();
    let exe = dir.join(format!("block{k}"));
    compile(
        compiler,
        &[std, "-Wall", "-Wextra", "-Werror", &include, &define],
        &sources,
        &exe,
    );
    run_in(&exe, &[], &root())
}

/// The shell block's `c++` line (run with our library and into `dir`) and the program's run.
fn shell(b: &Block, dir: &Path) -> Option<String> {
    let compile_line = b.text.lines().find(|l| l.starts_with("c++ "))?;
    let exe = dir.join("torque_callback");
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root().join("target"), PathBuf::from);
    let release = target.join("release/libimpedance_ffi.a");
    // scripts/test builds the release library first (the block before); plain `cargo test`
    // links the library built with the tests instead.
    let lib = if std::env::var_os("IMPEDANCE_DOCS_RELEASE").is_some() {
        release
    } else {
        static_lib()
    };
    let line = compile_line
        .replace("target/release/libimpedance_ffi.a", lib.to_str().unwrap())
        .replace("-o torque_callback", &format!("-o {}", exe.display()));
    let status = Command::new("sh")
        .arg("-c")
        .arg(&line)
        .current_dir(root())
        .status()
        .expect("sh");
    assert!(status.success(), "docs/deploy.md line {}: {line}", b.line);
    let run_line = b
        .text
        .lines()
        .find(|l| l.starts_with("./torque_callback"))?;
    let args: Vec<&str> = run_line.split_whitespace().skip(1).collect();
    Some(run_in(&exe, &args, &root()))
}

fn cmake(b: &Block, dir: &Path) -> Option<String> {
    if Command::new("cmake").arg("--version").output().is_err() {
        assert!(
            std::env::var_os("IMPEDANCE_REQUIRE_CMAKE").is_none(),
            "cmake is required (IMPEDANCE_REQUIRE_CMAKE) but not installed"
        );
        eprintln!("cmake is not installed: the CMake block of docs/deploy.md was not built");
        return None;
    }
    let (src, build) = (dir.join("cmake-src"), dir.join("cmake-build"));
    std::fs::create_dir_all(&src).unwrap();
    std::fs::write(src.join("CMakeLists.txt"), &b.text).unwrap();
    let configure = Command::new("cmake")
        .arg("-S")
        .arg(&src)
        .arg("-B")
        .arg(&build)
        .arg(format!("-DIMPEDANCE_ROOT={}", root().display()))
        .arg(format!("-DIMPEDANCE_LIB={}", static_lib().display()))
        .output()
        .expect("cmake");
    assert!(
        configure.status.success(),
        "cmake configure: {}",
        String::from_utf8_lossy(&configure.stderr)
    );
    let built = Command::new("cmake")
        .arg("--build")
        .arg(&build)
        .output()
        .expect("cmake --build");
    assert!(
        built.status.success(),
        "cmake --build: {}{}",
        String::from_utf8_lossy(&built.stdout),
        String::from_utf8_lossy(&built.stderr)
    );
    Some(run_in(
        &build.join("torque_callback"),
        &["--fast", "--seconds", "1"],
        &root(),
    ))
}

#[test]
fn every_code_block_of_the_deployment_guide_builds_and_runs() {
    let dir = scratch("docs");
    let blocks = blocks();
    let mut seen = std::collections::BTreeMap::<String, usize>::new();
    for (k, b) in blocks.iter().enumerate() {
        let out = match b.lang.as_str() {
            "c" | "cpp" => Some(build_and_run(b, &dir, k)),
            "sh" => {
                if b.text.trim() == "cargo build --release -p impedance-ffi" {
                    // scripts/test runs this very command before the tests.
                    Some(String::new())
                } else {
                    Some(shell(b, &dir).unwrap_or_else(|| {
                        panic!(
                            "docs/deploy.md line {}: a shell block we do not run",
                            b.line
                        )
                    }))
                }
            }
            "cmake" => cmake(b, &dir),
            other => panic!(
                "docs/deploy.md line {}: a `{other}` block the test does not build",
                b.line
            ),
        };
        if let Some(out) = out {
            println!("block at line {} ({} {}):\n{out}", b.line, b.lang, b.info);
        }
        *seen.entry(format!("{} {}", b.lang, b.info)).or_default() += 1;
    }
    for expected in [
        "c ",
        "cpp harness=ros2_control",
        "cpp harness=kortex",
        "cpp ",
        "cmake ",
        "sh ",
    ] {
        assert!(
            seen.contains_key(expected),
            "no `{expected}` block: {seen:?}"
        );
    }
    assert_eq!(seen["cpp "], 2, "libfranka and UR");
    std::fs::remove_dir_all(&dir).ok();
}
