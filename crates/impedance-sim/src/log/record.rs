//! What the runner logs: the initial state of a run and each period's state, targets,
//! wrenches, contacts and controller terms (the topics and their instants: `docs/logs.md`).

use super::foxglove::{self, FrameTransforms, PoseInFrame, SceneUpdate};
use super::topics::*;
use super::{viz, McapLog};
use crate::controller::Controller;
use crate::error::Result;
use crate::scene::Scene;
use nalgebra::Isometry3;

fn pos(x: &Isometry3<f64>) -> [f64; 3] {
    let p = x.translation.vector;
    [p.x, p.y, p.z]
}

/// Log a pose on `topic` as `foxglove.PoseInFrame` (with our flat columns).
pub(crate) fn write_pose(log: &mut McapLog, topic: &str, t: f64, x: &Isometry3<f64>) -> Result<()> {
    log.write(
        topic,
        "foxglove.PoseInFrame",
        foxglove::pose_in_frame_schema(),
        t,
        &PoseInFrame::new(t, "world", x),
    )
}

/// Log Foxglove's view of the scene at `t`: the `/tf` tree, the elements' geometry and the
/// contact-force arrows, each built only when the log records its topic.
fn write_view(log: &mut McapLog, scene: &Scene, t: f64) -> Result<()> {
    if log.wants("/tf") {
        log.write(
            "/tf",
            "foxglove.FrameTransforms",
            foxglove::frame_transforms_schema(),
            t,
            &FrameTransforms {
                transforms: viz::transforms(scene, t),
            },
        )?;
    }
    type Entities = fn(&Scene, f64) -> Vec<foxglove::SceneEntity>;
    let views: [(&str, Entities); 2] = [
        ("/scene/environment", viz::environment_entities),
        ("/scene/forces", viz::force_entities),
    ];
    for (topic, entities) in views {
        if !log.wants(topic) {
            continue;
        }
        let entities = entities(scene, t);
        if !entities.is_empty() {
            log.write(
                topic,
                "foxglove.SceneUpdate",
                foxglove::scene_update_schema(),
                t,
                &SceneUpdate {
                    deletions: [],
                    entities,
                },
            )?;
        }
    }
    Ok(())
}

fn suffix(k: usize, n: usize) -> String {
    if n > 1 {
        format!("/arm{k}")
    } else {
        String::new()
    }
}

/// `/joint_states` and `/ee/pose` of robot `k` at `t`; returns the end-effector pose.
#[allow(clippy::too_many_arguments)]
fn write_robot_state(
    log: &mut McapLog,
    scene: &Scene,
    k: usize,
    sfx: &str,
    t: f64,
    names: &[String],
    tau_cmd: &[f64],
    tau_applied: &[f64],
) -> Result<Isometry3<f64>> {
    let r = &scene.robots[k];
    let nv = r.nv();
    let (mut q, mut qd) = (vec![0.0; nv], vec![0.0; nv]);
    r.read_state(&scene.world, &mut q, &mut qd);
    log.write(
        &format!("/joint_states{sfx}"),
        "impedance.JointStates",
        JOINT_STATES_SCHEMA,
        t,
        &JointStates {
            t,
            name: names,
            q: &q,
            qd: &qd,
            tau_cmd,
            tau_applied,
        },
    )?;
    let ee = scene.ee_pose(k);
    write_pose(log, &format!("/ee/pose{sfx}"), t, &ee)?;
    Ok(ee)
}

/// Log what the run starts from, stamped with its start time: the scene's elements
/// (`/scene/elements`: each surface's plane, size and material), the robots' geometry
/// (`/scene/robot`) and Foxglove's view (`/tf`, `/scene/environment`, `/scene/forces`), and
/// every robot's state (`/joint_states`, nothing commanded yet, and `/ee/pose`).
pub(crate) fn write_initial(log: &mut McapLog, scene: &Scene, names: &[Vec<String>]) -> Result<()> {
    let t = scene.time();
    for e in &scene.elements {
        if let Some(mut d) = e.describe() {
            if let Some(o) = d.as_object_mut() {
                o.insert("t".into(), serde_json::json!(t));
                o.insert("name".into(), serde_json::json!(e.name()));
            }
            log.write(
                "/scene/elements",
                "impedance.SceneElement",
                SCENE_ELEMENT_SCHEMA,
                t,
                &d,
            )?;
        }
    }
    log.write(
        "/scene/robot",
        "foxglove.SceneUpdate",
        foxglove::scene_update_schema(),
        t,
        &SceneUpdate {
            deletions: [],
            entities: viz::robot_entities(scene, t),
        },
    )?;
    write_view(log, scene, t)?;
    let nr = scene.robots.len();
    for (k, r) in scene.robots.iter().enumerate() {
        let zeros = vec![0.0; r.nv()];
        write_robot_state(log, scene, k, &suffix(k, nr), t, &names[k], &zeros, &zeros)?;
    }
    Ok(())
}

/// Log one period. `t_obs` is the time of the observation the controller computed from (the
/// start of the period): its target and internal terms are stamped with it, the state after
/// the step with `scene.time()` (see the topic table in `crate::log`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn write_step(
    log: &mut McapLog,
    scene: &Scene,
    controller: &dyn Controller,
    t_obs: f64,
    names: &[Vec<String>],
    tau: &[Vec<f64>],
    tf: bool,
) -> Result<()> {
    let t = scene.time();
    let nr = scene.robots.len();
    for (k, r) in scene.robots.iter().enumerate() {
        let sfx = suffix(k, nr);
        let ee = write_robot_state(log, scene, k, &sfx, t, &names[k], &tau[k], r.torques())?;
        if let Some(target) = controller.target(k) {
            write_pose(log, &format!("/ee/target{sfx}"), t_obs, &target)?;
        }
        let p_e = pos(&ee);
        let mut wrenches = vec![
            (
                "/wrench/ideal_contact",
                "ideal contact wrench",
                scene.wrist_wrench(k),
            ),
            (
                "/wrench/flange",
                "flange F/T sensor",
                scene.flange_wrench(k),
            ),
        ];
        if *scene.sensors() != crate::scene::SensorConfig::default() {
            wrenches.push((
                "/wrench/ideal_contact_true",
                "ideal contact wrench, noise-free",
                scene.wrist_wrench_true(k),
            ));
        }
        for (topic, source, w) in wrenches {
            log.write(
                &format!("{topic}{sfx}"),
                "impedance.Wrench",
                WRENCH_SCHEMA,
                t,
                &WrenchMsg {
                    t,
                    source: format!("{source} {k}"),
                    force: [w.force.x, w.force.y, w.force.z],
                    torque: [w.torque.x, w.torque.y, w.torque.z],
                    normal_force: 0.0,
                    penetration: 0.0,
                    point: p_e,
                },
            )?;
        }
        if let Some((x, xd)) = r.mount_state(&scene.world) {
            let force = scene
                .elements_of::<crate::env::BaseSpring>()
                .find(|b| b.robot == k)
                .map_or(0.0, |b| b.force);
            log.write(
                &format!("/base/state{sfx}"),
                "impedance.BaseState",
                BASE_SCHEMA,
                t,
                &BaseMsg { t, x, xd, force },
            )?;
        }
    }
    let contact = |source: &str, r: &crate::env::ContactReading| WrenchMsg {
        t,
        source: source.to_string(),
        force: [r.force.x, r.force.y, r.force.z],
        torque: [0.0; 3],
        normal_force: r.normal_force,
        penetration: r.penetration,
        point: [r.point.x, r.point.y, r.point.z],
    };
    for e in &scene.elements {
        if let Some(r) = e.reading() {
            log.write(
                "/wrench/contact",
                "impedance.Wrench",
                WRENCH_SCHEMA,
                t,
                &contact(e.name(), r),
            )?;
        }
        let mut contacts = Vec::new();
        e.collider_contacts(&mut |c| {
            contacts.push(ColliderContactMsg {
                collider: c.label.clone(),
                force: [c.force.x, c.force.y, c.force.z],
                point: [c.point.x, c.point.y, c.point.z],
                penetration: c.penetration,
            });
        });
        if !contacts.is_empty() {
            log.write(
                "/contact/colliders",
                "impedance.ColliderContacts",
                COLLIDER_CONTACTS_SCHEMA,
                t,
                &ColliderContacts {
                    t,
                    surface: e.name(),
                    contacts,
                },
            )?;
        }
    }
    if let Some(g) = scene.grasp() {
        write_pose(log, "/object/pose", t, &g.pose(&scene.world))?;
    }
    if let Some(mut fields) = controller.log_fields() {
        if let Some(o) = fields.as_object_mut() {
            o.insert("t".into(), serde_json::json!(t_obs));
        }
        log.write(
            &format!("/controller/{}", controller.name()),
            "impedance.Controller",
            CONTROLLER_SCHEMA,
            t_obs,
            &fields,
        )?;
    }
    if tf {
        write_view(log, scene, t)?;
    }
    Ok(())
}
