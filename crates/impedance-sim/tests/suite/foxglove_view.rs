//! What Foxglove's 3D panel reads from a log: a connected `/tf` tree whose chain to `ee`
//! reproduces `/ee/pose`, the robot's collision geometry on its link frames, the wall, the
//! contact force as an arrow, and poses as `foxglove.PoseInFrame`.

use impedance_sim::log::read_messages;
use impedance_sim::scenarios::{self, ScenarioOptions};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde_json::Value;
use std::collections::HashMap;
use std::path::PathBuf;

fn log_of(scenario: &str, duration: f64) -> Vec<impedance_sim::log::LoggedMessage> {
    let dir = std::env::temp_dir().join(format!("impedance-fox-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path: PathBuf = dir.join(format!("{scenario}.mcap"));
    scenarios::run(
        scenario,
        &[],
        &ScenarioOptions {
            out: Some(path.clone()),
            duration: Some(duration),
            ..ScenarioOptions::default()
        },
    )
    .unwrap();
    read_messages(&path).unwrap()
}

fn iso(translation: &Value, rotation: &Value) -> Isometry3<f64> {
    let f = |v: &Value, k: &str| v[k].as_f64().unwrap();
    Isometry3::from_parts(
        Translation3::new(
            f(translation, "x"),
            f(translation, "y"),
            f(translation, "z"),
        ),
        UnitQuaternion::from_quaternion(Quaternion::new(
            f(rotation, "w"),
            f(rotation, "x"),
            f(rotation, "y"),
            f(rotation, "z"),
        )),
    )
}

/// Child frame → (parent, pose in parent) of one `/tf` message.
fn tree(tf: &Value) -> HashMap<String, (String, Isometry3<f64>)> {
    tf["transforms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| {
            (
                x["child_frame_id"].as_str().unwrap().to_string(),
                (
                    x["parent_frame_id"].as_str().unwrap().to_string(),
                    iso(&x["translation"], &x["rotation"]),
                ),
            )
        })
        .collect()
}

fn world_pose(tree: &HashMap<String, (String, Isometry3<f64>)>, frame: &str) -> Isometry3<f64> {
    let mut x = Isometry3::identity();
    let mut f = frame.to_string();
    for _ in 0..64 {
        if f == "world" {
            return x;
        }
        let (parent, rel) = tree
            .get(&f)
            .unwrap_or_else(|| panic!("{f} has no parent in /tf"));
        x = rel * x;
        f = parent.clone();
    }
    panic!("{frame}: /tf has a cycle");
}

#[test]
fn kinova_wall_log_draws_the_arm_the_wall_and_the_force() {
    let msgs = log_of("kinova-wall", 4.0);
    let of = |topic: &'static str| msgs.iter().filter(move |m| m.topic == topic);
    // The /tf tree: every frame reaches the world; base → links → ee, and the wall.
    let first = tree(&of("/tf").next().unwrap().data);
    assert_eq!(first["base"].0, "world");
    assert_eq!(first["ee"].0, "link_7", "{:?}", first["ee"]);
    assert_eq!(first["link_7"].0, "link_6");
    assert_eq!(first["link_1"].0, "base");
    assert!(first.contains_key("skin"), "{:?}", first.keys());
    for f in first.keys() {
        world_pose(&first, f);
    }
    // Its chain to ee is the logged end-effector pose, at every /tf instant.
    let poses: HashMap<u64, &Value> = of("/ee/pose")
        .map(|m| ((m.time * 1e9).round() as u64, &m.data))
        .collect();
    let mut compared = 0;
    for m in of("/tf") {
        let x = world_pose(&tree(&m.data), "ee");
        let p = poses[&((m.time * 1e9).round() as u64)];
        let logged = iso(&p["pose"]["position"], &p["pose"]["orientation"]);
        assert!((x.translation.vector - logged.translation.vector).norm() < 1e-9);
        assert!(x.rotation.angle_to(&logged.rotation) < 1e-9);
        // PoseInFrame and our flat columns say the same.
        let flat = Vector3::new(
            p["position"][0].as_f64().unwrap(),
            p["position"][1].as_f64().unwrap(),
            p["position"][2].as_f64().unwrap(),
        );
        assert!((flat - logged.translation.vector).norm() < 1e-12);
        compared += 1;
    }
    assert!(compared >= 100, "{compared}");
    // The robot's geometry: entities locked to frames that /tf has, with primitives.
    let robot = &of("/scene/robot").next().unwrap().data;
    let entities = robot["entities"].as_array().unwrap();
    assert!(entities.len() >= 7, "{}", entities.len());
    for e in entities {
        let frame = e["frame_id"].as_str().unwrap();
        assert!(first.contains_key(frame), "{frame}");
        assert!(e["frame_locked"].as_bool().unwrap());
        let n: usize = ["cubes", "spheres", "cylinders"]
            .iter()
            .map(|k| e[*k].as_array().unwrap().len())
            .sum();
        assert!(n > 0, "{e}");
    }
    // The wall: a translucent slab whose face is the logged surface plane.
    let env = &of("/scene/environment").next().unwrap().data["entities"][0];
    assert_eq!(env["id"], "environment/skin");
    assert_eq!(env["cubes"].as_array().unwrap().len(), 1);
    // The force arrow: present once in contact, ending at the contact point, 1 cm per newton.
    let contact: HashMap<u64, &Value> = of("/wrench/contact")
        .map(|m| ((m.time * 1e9).round() as u64, &m.data))
        .collect();
    let mut arrows = 0;
    for m in of("/scene/forces") {
        let e = &m.data["entities"][0];
        let a = e["arrows"].as_array().unwrap();
        // The initial view (t = 0) comes before any contact reading.
        let Some(c) = contact.get(&((m.time * 1e9).round() as u64)) else {
            assert!(a.is_empty() && m.time == 0.0);
            continue;
        };
        let f = Vector3::new(
            c["force"][0].as_f64().unwrap(),
            c["force"][1].as_f64().unwrap(),
            c["force"][2].as_f64().unwrap(),
        );
        if f.norm() < 1e-3 {
            assert!(a.is_empty());
            continue;
        }
        let x = iso(&a[0]["pose"]["position"], &a[0]["pose"]["orientation"]);
        let len = a[0]["shaft_length"].as_f64().unwrap() + a[0]["head_length"].as_f64().unwrap();
        assert!((len - 0.01 * f.norm()).abs() < 1e-9);
        let tip = x * nalgebra::Point3::new(len, 0.0, 0.0);
        let point = Vector3::new(
            c["point"][0].as_f64().unwrap(),
            c["point"][1].as_f64().unwrap(),
            c["point"][2].as_f64().unwrap(),
        );
        assert!((tip.coords - point).norm() < 1e-9);
        arrows += 1;
    }
    assert!(arrows > 10, "{arrows}");
}

#[test]
fn dual_arm_log_has_one_tree_per_arm_and_the_object() {
    let msgs = log_of("dual-arm", 0.2);
    let tf = tree(&msgs.iter().find(|m| m.topic == "/tf").unwrap().data);
    for arm in ["arm0", "arm1"] {
        assert_eq!(tf[&format!("{arm}/base")].0, "world");
        world_pose(&tf, &format!("{arm}/ee"));
    }
    assert!(tf.contains_key("object"), "{:?}", tf.keys());
    let robot = &msgs
        .iter()
        .find(|m| m.topic == "/scene/robot")
        .unwrap()
        .data;
    let frames: Vec<&str> = robot["entities"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["frame_id"].as_str().unwrap())
        .collect();
    assert!(frames.iter().any(|f| f.starts_with("arm0/")));
    assert!(frames.iter().any(|f| f.starts_with("arm1/")));
    let obj = msgs.iter().rfind(|m| m.topic == "/object/pose").unwrap();
    assert_eq!(obj.data["frame_id"], "world");
    assert!(obj.data["pose"]["position"]["z"].is_number());
}
