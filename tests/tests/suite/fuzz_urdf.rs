//! Mutation fuzzing of our URDFs: every mutant either fails to load with a typed error or
//! loads into a model whose algorithms give finite numbers (or a typed error) for states in
//! range. Never a panic, never NaN in an `Ok`.
//!
//! 10,000 mutants by default (spread over `urdf/*.urdf`); set `IMPEDANCE_FUZZ_MUTANTS` for
//! more, `IMPEDANCE_FUZZ_SEED` for another sequence.

use impedance_core::random::SplitMix64;
use impedance_core::{
    coriolis, crba, forward_dynamics, frame_jacobian, gravity, rnea, Data, Jacobian, Model,
    ReferenceFrame,
};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

const EXTREMES: &[&str] = &[
    "nan",
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e300",
    "-1",
    "-10",
    "0",
    "-0",
    "1e-320",
    "5e-324",
    "99999999999999999999",
    "",
    "x",
    "1e4",
    "-1e4",
    "1e7",
    "0.5 0.5",
    "1 2 3 4",
];

const TOKENS: &[&str] = &[
    "<link name=\"x\"/>",
    "<joint name=\"j\" type=\"revolute\"/>",
    "type=\"floating\"",
    "type=\"planar\"",
    "type=\"continuous\"",
    "type=\"prismatic\"",
    "<inertial/>",
    "<mass value=\"-1\"/>",
    "<limit effort=\"-1\" velocity=\"-1\"/>",
    "<origin xyz=\"1e308 0 0\"/>",
    "<axis xyz=\"0 0 0\"/>",
    "<dynamics armature=\"-1\" damping=\"nan\"/>",
    "<<",
    "&amp;",
    "&bogus;",
    "<!-- -->",
    "<![CDATA[x]]>",
    "\u{0}",
];

fn pick<'a>(rng: &mut SplitMix64, items: &[&'a str]) -> &'a str {
    items[(rng.next_u64() % items.len() as u64) as usize]
}

fn index(rng: &mut SplitMix64, len: usize) -> usize {
    if len == 0 {
        0
    } else {
        (rng.next_u64() % len as u64) as usize
    }
}

/// A byte offset at a char boundary.
fn boundary(s: &str, mut i: usize) -> usize {
    while i < s.len() && !s.is_char_boundary(i) {
        i += 1;
    }
    i.min(s.len())
}

/// The byte ranges of the numbers in attribute values.
fn numbers(s: &str) -> Vec<(usize, usize)> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() || (b[i] == b'-' && i + 1 < b.len() && b[i + 1].is_ascii_digit()) {
            let start = i;
            i += 1;
            while i < b.len()
                && (b[i].is_ascii_digit() || matches!(b[i], b'.' | b'e' | b'E' | b'-'))
            {
                i += 1;
            }
            out.push((start, i));
        } else {
            i += 1;
        }
    }
    out
}

fn mutate(rng: &mut SplitMix64, base: &str, names: &[String]) -> String {
    let mut s = base.to_string();
    let edits = 1 + index(rng, 3);
    for _ in 0..edits {
        match rng.next_u64() % 9 {
            0..=2 => {
                // Replace a number by an extreme or malformed value.
                let nums = numbers(&s);
                if let Some(&(a, b)) = nums.get(index(rng, nums.len())) {
                    s.replace_range(a..b, pick(rng, EXTREMES));
                }
            }
            3 => {
                // Delete a span.
                let a = boundary(&s, index(rng, s.len()));
                let b = boundary(&s, a + index(rng, 200));
                s.replace_range(a..b, "");
            }
            4 => {
                // Duplicate a span somewhere else.
                let a = boundary(&s, index(rng, s.len()));
                let b = boundary(&s, a + index(rng, 400));
                let piece = s[a..b].to_string();
                let at = boundary(&s, index(rng, s.len()));
                s.insert_str(at, &piece);
            }
            5 => {
                // Insert a token.
                let at = boundary(&s, index(rng, s.len()));
                s.insert_str(at, pick(rng, TOKENS));
            }
            6 => {
                // Rename one name to another (duplicates, loops, dangling references).
                if names.len() >= 2 {
                    let from = &names[index(rng, names.len())];
                    let to = &names[index(rng, names.len())];
                    if let Some(pos) = s.find(&format!("\"{from}\"")) {
                        s.replace_range(pos..pos + from.len() + 2, &format!("\"{to}\""));
                    }
                }
            }
            7 => {
                // Truncate.
                let at = boundary(&s, index(rng, s.len()));
                s.truncate(at);
            }
            _ => {
                // Nest deeply at a random place.
                let depth = 1 + index(rng, 200);
                let at = boundary(&s, index(rng, s.len()));
                let nest = format!("{}{}", "<a>".repeat(depth), "</a>".repeat(depth));
                s.insert_str(at, &nest);
            }
        }
    }
    s
}

fn quoted_names(s: &str) -> Vec<String> {
    s.split("name=\"")
        .skip(1)
        .filter_map(|rest| rest.split('"').next())
        .map(str::to_string)
        .collect()
}

/// Every algorithm on a loaded model, at random states in range: an error or finite numbers.
fn exercise(model: &Model, rng: &mut SplitMix64) -> Result<(), String> {
    let nv = model.nv();
    let mut data = Data::new(model);
    let mut q = vec![0.0; nv];
    let mut qd = vec![0.0; nv];
    let mut tau = vec![0.0; nv];
    let finite = |what: &str, v: &[f64]| {
        if v.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(format!("{what} returned Ok with NaN/inf: {v:?}"))
        }
    };
    for _ in 0..2 {
        rng.fill_range(&mut q, -3.0, 3.0);
        rng.fill_range(&mut qd, -5.0, 5.0);
        rng.fill_range(&mut tau, -50.0, 50.0);
        if let Ok(g) = gravity(model, &mut data, &q) {
            finite("gravity", g)?;
        }
        if let Ok(t) = rnea(model, &mut data, &q, &qd, &tau) {
            finite("rnea", t)?;
        }
        if let Ok(c) = coriolis(model, &mut data, &q, &qd) {
            finite("coriolis", c)?;
        }
        if let Ok(m) = crba(model, &mut data, &q) {
            let m: Vec<f64> = m.iter().copied().collect();
            finite("crba", &m)?;
        }
        if let Ok(a) = forward_dynamics(model, &mut data, &q, &qd, &tau) {
            finite("forward_dynamics", a)?;
        }
        let mut jac = Jacobian::zeros();
        let ee = model.ee_frame();
        if frame_jacobian(
            model,
            &mut data,
            &q,
            ee,
            ReferenceFrame::WorldAligned,
            &mut jac,
        )
        .is_ok()
        {
            finite("frame_jacobian", jac.as_slice())?;
        }
    }
    Ok(())
}

#[test]
fn mutated_urdfs_never_panic_and_loaded_models_never_give_nan() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdf");
    let mut bases: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "urdf").then(|| {
                (
                    p.display().to_string(),
                    std::fs::read_to_string(&p).unwrap(),
                )
            })
        })
        .collect();
    bases.sort();
    assert!(bases.len() >= 5, "our URDFs are found");
    let mutants: usize = std::env::var("IMPEDANCE_FUZZ_MUTANTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000);
    let seed: u64 = std::env::var("IMPEDANCE_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0x1e_da_5c);
    let mut rng = SplitMix64::new(seed);
    let names: Vec<Vec<String>> = bases.iter().map(|(_, s)| quoted_names(s)).collect();
    let (mut loaded, mut refused) = (0usize, 0usize);
    let mut failures = Vec::new();
    for k in 0..mutants {
        let which = k % bases.len();
        let (path, text) = &bases[which];
        let mutant = mutate(&mut rng, text, &names[which]);
        let mut local = SplitMix64::new(rng.next_u64());
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            match Model::from_urdf_str(&mutant, None) {
                Ok(model) => exercise(&model, &mut local).map(|()| true),
                Err(e) => {
                    // Every error displays (and names what it is about).
                    assert!(!e.to_string().is_empty());
                    Ok(false)
                }
            }
        }));
        match outcome {
            Ok(Ok(true)) => loaded += 1,
            Ok(Ok(false)) => refused += 1,
            Ok(Err(why)) => failures.push(format!("mutant {k} of {path}: {why}")),
            Err(_) => failures.push(format!("mutant {k} of {path}: PANIC")),
        }
        if failures.len() >= 5 {
            break;
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
    // The mutations reach both outcomes (a fuzzer that only produces junk tests nothing).
    assert!(
        loaded > mutants / 20,
        "only {loaded} of {mutants} mutants loaded"
    );
    assert!(
        refused > mutants / 20,
        "only {refused} of {mutants} mutants were refused"
    );
    eprintln!("{mutants} mutants: {loaded} loaded, {refused} refused with a typed error");
}
