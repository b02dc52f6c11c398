//! Contact and compliant-base physics: the skin of paper S0 (500 N/m, 0.1 N·s/m) pushed with
//! 5 N settles at 10 mm and reads 5 N; an impact reads exactly k·δ + c·δ̇ (no spike); the
//! compliant base deflects F/K_b and the air-gap base stiffens at the gap; a box rests level on
//! its four corners (objects are pushed at their vertices).

use impedance_sim::env::{BaseLaw, BaseSpring, PenaltySurface, RigidSurface, SprungPlate};
use impedance_sim::{Mount, RobotOptions, Scene, SceneConfig};
use nalgebra::{Isometry3, Vector3};

/// A 1 kg ball on a prismatic joint along +x (damped by `damping` through the URDF).
fn pusher(damping: f64) -> String {
    format!(
        r#"<robot name="pusher">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="slider"><inertial><mass value="1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.02"/></geometry></collision></link>
  <joint name="x" type="prismatic"><parent link="base"/><child link="slider"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="10"/><dynamics damping="{damping}"/></joint>
  <link name="ee"/><joint name="ee_fixed" type="fixed"><parent link="slider"/><child link="ee"/><origin xyz="0.02 0 0"/></joint>
</robot>"#
    )
}

fn zero_g() -> SceneConfig {
    SceneConfig {
        gravity: Vector3::zeros(),
        ..SceneConfig::default()
    }
}

#[test]
fn skin_pushed_with_5n_settles_at_10mm_and_reads_5n() {
    let mut scene = Scene::new(zero_g()).unwrap();
    let r = scene
        .add_robot(
            &pusher(20.0),
            &RobotOptions {
                urdf_damping: true,
                ..Default::default()
            },
        )
        .unwrap();
    // The ball's surface touches x = 0.02 at q = 0; the skin face is there.
    scene.add_surface(PenaltySurface::skin(Vector3::new(0.02, 0.0, 0.0), -Vector3::x()).unwrap());
    for _ in 0..5000 {
        scene.set_torques(r, &[5.0]).unwrap();
        scene.step();
    }
    let s = scene.reading(0);
    assert!(
        (s.penetration - 0.010).abs() < 0.010 * 0.01,
        "δ = {} m",
        s.penetration
    );
    assert!(
        (s.normal_force - 5.0).abs() < 0.05,
        "F = {} N",
        s.normal_force
    );
    // The wrist sensor sees the same 5 N, exerted by the tool along +x.
    let w = scene.wrist_wrench(r);
    assert!(
        (w.force.x - 5.0).abs() < 0.05 && w.force.yz().norm() < 1e-9,
        "{:?}",
        w.force
    );
}

#[test]
fn impact_on_the_skin_has_no_spike() {
    let mut scene = Scene::new(zero_g()).unwrap();
    let r = scene
        .add_robot(&pusher(0.0), &RobotOptions::default())
        .unwrap();
    scene.add_surface(PenaltySurface::skin(Vector3::new(0.05, 0.0, 0.0), -Vector3::x()).unwrap());
    scene.robots[r]
        .set_state(&mut scene.world, &[0.0], &[0.3])
        .unwrap();
    let mut peak: f64 = 0.0;
    for _ in 0..400 {
        scene.set_torques(r, &[0.0]).unwrap();
        scene.step();
        let s = scene.reading(0);
        let model_force = (500.0 * s.penetration + 0.1 * s.penetration_rate).max(0.0);
        assert!(
            (s.normal_force - model_force).abs() < 1e-9,
            "F = {} vs kδ + cδ̇ = {model_force}",
            s.normal_force
        );
        peak = peak.max(s.normal_force);
    }
    // Energy: ½ m v² = ½ k δ² ⇒ δ_max ≈ v √(m/k) = 0.3 · 0.0447 = 13.4 mm, F_max ≈ 6.7 N.
    assert!(peak < 6.8 && peak > 6.5, "peak {peak} N");
    // A 0.1 kg sprung plate of the same material rings at impact: a spike above k·δ.
    let mut scene = Scene::new(zero_g()).unwrap();
    let r = scene
        .add_robot(&pusher(0.0), &RobotOptions::default())
        .unwrap();
    let plate = SprungPlate::new(
        &mut scene.world,
        Vector3::new(0.05, 0.0, 0.0),
        -Vector3::x(),
        0.1,
        500.0,
        0.1,
    )
    .unwrap();
    scene.add(plate);
    scene.robots[r]
        .set_state(&mut scene.world, &[0.0], &[0.3])
        .unwrap();
    let mut spike = 0.0f64;
    let mut spring_peak = 0.0f64;
    for _ in 0..400 {
        scene.set_torques(r, &[0.0]).unwrap();
        scene.step();
        let s = scene.reading(0);
        spike = spike.max(s.normal_force);
        spring_peak = spring_peak.max(500.0 * s.penetration);
    }
    assert!(
        spike > 1.5 * spring_peak,
        "plate contact peak {spike} N vs spring {spring_peak} N"
    );
}

#[test]
fn rigid_surface_reads_the_pushing_force() {
    let mut scene = Scene::new(zero_g()).unwrap();
    let r = scene
        .add_robot(
            &pusher(20.0),
            &RobotOptions {
                urdf_damping: true,
                ..Default::default()
            },
        )
        .unwrap();
    let s = RigidSurface::new(
        &mut scene.world,
        "wall",
        Vector3::new(0.021, 0.0, 0.0),
        -Vector3::x(),
        0.5,
    )
    .unwrap();
    scene.add(s);
    for _ in 0..3000 {
        scene.set_torques(r, &[5.0]).unwrap();
        scene.step();
    }
    let reading = scene.reading(0);
    assert!(
        (reading.normal_force - 5.0).abs() < 0.05,
        "F = {} N",
        reading.normal_force
    );
    let w = scene.wrist_wrench(r);
    assert!((w.force.x - 5.0).abs() < 0.05, "wrist {:?}", w.force);
}

fn mounted(law: BaseLaw, gravity: f64) -> (f64, f64) {
    let mut scene = Scene::new(SceneConfig {
        gravity: Vector3::new(0.0, 0.0, -gravity),
        ..SceneConfig::default()
    })
    .unwrap();
    let opts = RobotOptions {
        mount: Mount::Prismatic {
            axis: Vector3::z(),
            mass: 10.0,
        },
        base: Isometry3::identity(),
        ..Default::default()
    };
    let r = scene.add_robot(&pusher(50.0), &opts).unwrap();
    scene.add(BaseSpring::new(r, law).unwrap());
    for _ in 0..8000 {
        scene.set_torques(r, &[0.0]).unwrap();
        scene.step();
    }
    let (x, _) = scene.robots[r].mount_state(&scene.world).unwrap();
    // Moving mass: base 10 kg + the pusher's slider 1 kg (its root link is the base body).
    (x, 11.0 * gravity)
}

#[test]
fn base_spring_static_deflection_is_f_over_k() {
    let law = BaseLaw::Linear {
        stiffness: 4000.0,
        damping: 60.0,
    };
    let (x, w) = mounted(law, 9.81);
    let expect = -w / 4000.0;
    assert!(
        (x - expect).abs() < 0.01 * expect.abs(),
        "x = {x} m, F/K = {expect} m"
    );
}

#[test]
fn air_gap_base_stiffens_at_the_gap() {
    let (k, ks, gap) = (4000.0, 2e5, 0.04);
    let law = BaseLaw::Gap {
        stiffness: k,
        gap,
        stop_stiffness: ks,
        damping: 150.0,
    };
    // Below the gap: K_b alone.
    let (x1, w1) = mounted(law, 9.81);
    assert!((x1 + w1 / k).abs() < 0.01 * w1 / k, "below the gap: {x1}");
    // Above: |x| = g + (W − K_b g) / (K_b + K_s).
    let (x2, w2) = mounted(law, 9.81 * 6.0);
    let expect = gap + (w2 - k * gap) / (k + ks);
    assert!(
        (x2.abs() - expect).abs() < 0.01 * expect,
        "above the gap: {} vs {expect}",
        x2.abs()
    );
    assert!(x2.abs() < w2 / k, "the stop carries load");
}

/// A free 2 kg box set flat on a penalty surface (10⁴ N/m, 200 N·s/m per contact spring).
/// Returns its settled height of the bottom face's centre [m], its tilt [rad] and the reading.
fn box_on_surface(tilt_about_x: f64) -> (f64, f64, impedance_sim::env::ContactReading) {
    use impedance_sim::convert::{pose_glam, pose_na};
    use rapier3d_f64::prelude::{ColliderBuilder, RigidBodyBuilder};
    let mut scene = Scene::new(SceneConfig::default()).unwrap();
    let he = Vector3::new(0.1, 0.15, 0.05);
    let start = Isometry3::new(
        Vector3::new(0.0, 0.0, he.z + 1e-4),
        Vector3::x() * tilt_about_x,
    );
    let body = scene.world.insert_body(
        RigidBodyBuilder::dynamic()
            .pose(pose_glam(&start))
            .can_sleep(false),
    );
    let collider = scene.world.insert_collider(
        ColliderBuilder::cuboid(he.x, he.y, he.z).mass(2.0),
        Some(body),
    );
    let mut surface =
        PenaltySurface::new("table", Vector3::zeros(), Vector3::z(), 0.5, 1e4, 200.0).unwrap();
    surface.touch_collider(collider, &scene.world);
    scene.add_surface(surface);
    for _ in 0..3000 {
        scene.step();
    }
    let x = pose_na(scene.world.bodies[body].position());
    let up = x.rotation * Vector3::z();
    (
        (x * nalgebra::Point3::new(0.0, 0.0, -he.z)).z,
        up.angle(&Vector3::z()),
        scene.reading(0),
    )
}

/// A cuboid is carried at its vertices: flat, by four springs (δ = m g / 4k), level, reading
/// m g; tilted onto one edge it is set back down flat by the restoring moment of its corners
/// (a single deepest-point force would jump between the corners of the edge).
#[test]
fn a_box_rests_level_on_its_four_corners() {
    let w = 2.0 * 9.81;
    let (z, tilt, s) = box_on_surface(0.0);
    assert!(
        (z + w / 4e4).abs() < 0.01 * w / 4e4,
        "bottom at {z} m, expected {} m",
        -w / 4e4
    );
    assert!(tilt < 1e-6, "tilt {tilt} rad");
    assert!(
        (s.normal_force - w).abs() < 1e-3 * w,
        "F = {} N",
        s.normal_force
    );
    let (z, tilt, s) = box_on_surface(0.05);
    assert!(
        tilt < 1e-4,
        "a box dropped on an edge settles flat: tilt {tilt} rad"
    );
    assert!(
        (z + w / 4e4).abs() < 0.02 * w / 4e4 && (s.normal_force - w).abs() < 1e-3 * w,
        "{z} m, {} N",
        s.normal_force
    );
}

#[test]
fn a_surface_says_what_it_pushes_and_refuses_to_start_with_links_inside() {
    use impedance_sim::robots;
    let mut scene = Scene::new(SceneConfig::default()).unwrap();
    let opts = RobotOptions {
        q0: robots::ready_pose("franka_panda").unwrap().to_vec(),
        ..RobotOptions::default()
    };
    scene
        .add_robot(robots::urdf("franka_panda").unwrap(), &opts)
        .unwrap();
    let tool = scene.ee_pose(0).translation.vector;
    let floor = |half: f64, thick: f64| {
        PenaltySurface::new(
            "floor",
            tool - Vector3::z() * 0.02,
            Vector3::z(),
            half,
            2000.0,
            0.0,
        )
        .unwrap()
        .with_thickness(thick)
        .unwrap()
    };
    // 1 m square and 0.5 m deep: the base and the shoulder start inside it.
    let err = scene
        .add_surface_checked(floor(0.5, 0.5), 0.01)
        .unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("arm0/base") && text.contains("arm0/link_2"),
        "{text}"
    );
    assert!(scene.elements.is_empty());
    // A smaller, thinner one is clear of them; pushing the tool link only.
    let i = scene
        .add_surface_checked(floor(0.2, 0.05).pushing(vec!["ee".into()]), 0.01)
        .unwrap();
    let s = scene.element::<PenaltySurface>(i).unwrap();
    assert_eq!(s.pushed_colliders().collect::<Vec<_>>(), ["arm0/ee"]);
    assert!(s.penetrations(&scene.world).iter().all(|(_, d)| *d == 0.0));
}

#[test]
fn a_start_outside_the_joint_limits_is_an_error() {
    let mut scene = Scene::new(SceneConfig::default()).unwrap();
    let xml = impedance_sim::robots::urdf("franka_panda").unwrap();
    let err = scene.add_robot(xml, &RobotOptions::default()).unwrap_err();
    assert!(err.to_string().contains("joint_4"), "{err}");
    assert!(scene.robots.is_empty());
}
