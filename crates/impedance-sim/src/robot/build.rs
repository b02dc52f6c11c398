//! Building a [`SimRobot`](super::SimRobot) in a Rapier world: the core model from URDF, the
//! mount, the links at the forward kinematics of `q0`, the colliders, the joints' state and
//! per-DoF parameters (see the parent module's notes).

use super::*;

fn basis(axis: &Vector3<f64>) -> Pose {
    Pose::from_rotation(GenericJoint::complete_ang_frame(vec_glam(axis)))
}

fn shape_of(g: &impedance_core::urdf_rs::Geometry) -> Option<(ColliderBuilder, Isometry3<f64>)> {
    use impedance_core::urdf_rs::Geometry;
    // Rapier's cylinder runs along y, URDF's along z: turn y onto z.
    let y_to_z = Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_scaled_axis(Vector3::x() * core::f64::consts::FRAC_PI_2),
    );
    match g {
        Geometry::Sphere { radius } => {
            Some((ColliderBuilder::ball(*radius), Isometry3::identity()))
        }
        Geometry::Box { size } => Some((
            ColliderBuilder::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0),
            Isometry3::identity(),
        )),
        Geometry::Cylinder { radius, length } => {
            Some((ColliderBuilder::cylinder(length / 2.0, *radius), y_to_z))
        }
        Geometry::Capsule { radius, length } => Some((
            ColliderBuilder::capsule_z(length / 2.0, *radius),
            Isometry3::identity(),
        )),
        Geometry::Mesh { .. } => None,
    }
}

fn iso(o: &impedance_core::urdf_rs::Pose) -> Isometry3<f64> {
    let r = impedance_core::model::rpy_matrix(o.rpy[0], o.rpy[1], o.rpy[2]);
    impedance_core::spatial::pose_from_parts(&r, &Vector3::new(o.xyz[0], o.xyz[1], o.xyz[2]))
}

/// The core model of `xml` with the requested end effector, the URDF, and `q0` (zeros if
/// not given).
pub(super) fn load_model(
    xml: &str,
    options: &RobotOptions,
) -> Result<(Model, impedance_core::urdf_rs::Robot, Vec<f64>)> {
    let (mut model, urdf) =
        Model::from_urdf_str_with_robot(xml, options.ee_frame.as_deref().or(Some("ee")))
            .or_else(|_| Model::from_urdf_str_with_robot(xml, options.ee_frame.as_deref()))?;
    if let Some(name) = &options.ee_frame {
        model = model.with_ee_frame(name)?;
    }
    let nv = model.nv();
    let q0 = if options.q0.is_empty() {
        vec![0.0; nv]
    } else {
        options.q0.clone()
    };
    if q0.len() != nv {
        return Err(config(format!(
            "q0 has {} entries, the robot {} has {nv} joints",
            q0.len(),
            model.name()
        )));
    }
    for (j, x) in model.joints().iter().zip(&q0) {
        let l = j.limits();
        if !(x.is_finite() && l.lower - 1e-9 <= *x && *x <= l.upper + 1e-9) {
            return Err(config(format!(
                "q0 = {x} for joint `{}` of {} is outside its limits [{}, {}]{}",
                j.name(),
                model.name(),
                l.lower,
                l.upper,
                if options.q0.is_empty() {
                    " (q0 was not given, so it was zeros: give a start pose inside the limits, e.g. impedance_core::builtin::ready_pose for a built-in robot)"
                } else {
                    ""
                }
            )));
        }
    }
    Ok((model, urdf, q0))
}

/// The fixed ground at the base pose and, for a compliant base, a sliding body between the
/// ground and the arm.
pub(super) fn insert_mount(world: &mut PhysicsWorld, options: &RobotOptions) -> Result<Placed> {
    let ground = world.insert_body(RigidBodyBuilder::fixed().pose(pose_glam(&options.base)));
    let mut placed = Placed {
        ground,
        root: ground,
        mount: None,
        links: Vec::new(),
        handle: None,
    };
    let Mount::Prismatic { axis, mass } = options.mount else {
        return Ok(placed);
    };
    if !(mass > 0.0 && axis.norm() > 1e-9) {
        return Err(config(
            "a prismatic mount needs a positive mass and a non-zero axis",
        ));
    }
    let axis_w = axis.normalize();
    let axis_local = options.base.rotation.inverse() * axis_w;
    let i = mass * 0.01; // a 0.2 m-ish block; only the sliding DoF moves
    let body = world.insert_body(
        RigidBodyBuilder::dynamic()
            .pose(pose_glam(&options.base))
            .additional_mass_properties(MassProperties::new(
                rapier3d_f64::math::Vector::ZERO,
                mass,
                rapier3d_f64::math::Vector::new(i, i, i),
            ))
            .can_sleep(false),
    );
    let b = basis(&axis_local);
    let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_PRISMATIC_AXES)
        .local_frame1(b)
        .local_frame2(b)
        .contacts_enabled(false);
    let h = world
        .insert_multibody_joint(ground, body, joint)
        .ok_or_else(|| config("the mount joint could not be inserted"))?;
    let (_, link_id) = world
        .multibody_joints
        .get(h)
        .ok_or_else(|| config("multibody lost"))?;
    placed.mount = Some(MountBody {
        body,
        link_id,
        dof: 0,
        axis: axis_w,
    });
    placed.root = body;
    Ok(placed)
}

/// One dynamic body per moving joint at the core's forward kinematics, with the URDF
/// inertias, joined to its parent by a multibody joint with the URDF limits.
pub(super) fn insert_links(
    world: &mut PhysicsWorld,
    model: &Model,
    data: &Data,
    options: &RobotOptions,
    placed: &mut Placed,
) -> Result<()> {
    for (i, j) in model.joints().iter().enumerate() {
        let x_wb = options.base * data.body_pose(i)?;
        let ine = j.inertia();
        let body = world.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(pose_glam(&x_wb))
                .additional_mass_properties(MassProperties::with_inertia_matrix(
                    vec_glam(&ine.com),
                    ine.mass,
                    mat_glam(&ine.rotational),
                ))
                .can_sleep(false),
        );
        let (parent_body, parent_dynamic) = match j.parent() {
            Some(p) => (placed.links[p].body, true),
            None => (placed.root, placed.mount.is_some()),
        };
        let b = basis(&j.axis());
        let (mask, axis_id) = match j.kind() {
            JointKind::Prismatic => (JointAxesMask::LOCKED_PRISMATIC_AXES, JointAxis::LinX),
            _ => (JointAxesMask::LOCKED_REVOLUTE_AXES, JointAxis::AngX),
        };
        let mut builder = GenericJointBuilder::new(mask)
            .local_frame1(pose_glam(&j.placement()) * b)
            .local_frame2(b)
            .contacts_enabled(false);
        let l = j.limits();
        if j.kind() != JointKind::Continuous && l.lower.is_finite() && l.upper.is_finite() {
            builder = builder.limits(axis_id, [l.lower, l.upper]);
        }
        let h = world
            .insert_multibody_joint(parent_body, body, builder)
            .ok_or_else(|| {
                config(format!(
                    "joint `{}` could not be inserted (loop?)",
                    j.name()
                ))
            })?;
        placed.handle.get_or_insert(h);
        let (_, link_id) = world
            .multibody_joints
            .get(h)
            .ok_or_else(|| config("multibody lost"))?;
        placed.links.push(Link {
            body,
            link_id,
            dof: 0,
            kind: j.kind(),
            axis: j.axis(),
            parent_body,
            parent_dynamic,
        });
    }
    Ok(())
}

/// The URDF collision primitives as massless, frictionless colliders on their link's body,
/// in the robot interaction group (they touch the environment only).
pub(super) fn attach_colliders(
    world: &mut PhysicsWorld,
    urdf: &impedance_core::urdf_rs::Robot,
    model: &Model,
    placed: &Placed,
) -> Result<Vec<RobotCollider>> {
    let mut colliders = Vec::new();
    for link in &urdf.links {
        let Ok(frame) = model.frame_id(&link.name) else {
            continue;
        };
        let f = *model.frame(frame)?;
        for c in &link.collision {
            let Some((builder, pre)) = shape_of(&c.geometry) else {
                continue;
            };
            let local = f.placement() * iso(&c.origin) * pre;
            let parent = match f.parent() {
                Some(b) => placed.links[b].body,
                None => placed.root,
            };
            let collider = builder
                .position(pose_glam(&local))
                .density(0.0)
                .friction(0.0)
                .collision_groups(InteractionGroups::new(
                    ROBOT_GROUP,
                    ENV_GROUP,
                    InteractionTestMode::And,
                ));
            let h = world.insert_collider(collider, Some(parent));
            colliders.push(RobotCollider {
                handle: h,
                body: f.parent(),
                link: link.name.clone(),
            });
        }
    }
    Ok(colliders)
}

/// DoF indices, the joint state `q0`, armature (and optionally URDF damping and friction) per
/// DoF; Rapier's default joint damping and self-contacts switched off.
pub(super) fn initialise_joints(
    world: &mut PhysicsWorld,
    handle: MultibodyJointHandle,
    model: &Model,
    friction: &[super::JointFriction],
    q0: &[f64],
    placed: &mut Placed,
) -> Result<()> {
    let (mb, _) = world
        .multibody_joints
        .get_mut(handle)
        .ok_or_else(|| config("multibody lost"))?;
    mb.forward_kinematics(&world.bodies, true);
    for l in &mut placed.links {
        l.dof = mb.link(l.link_id).map(|k| k.assembly_id()).unwrap_or(0);
    }
    if let Some(m) = &mut placed.mount {
        m.dof = mb.link(m.link_id).map(|k| k.assembly_id()).unwrap_or(0);
    }
    let n = mb.ndofs();
    let mut disp = vec![0.0; n];
    for (l, q) in placed.links.iter().zip(q0) {
        disp[l.dof] = *q;
    }
    mb.apply_displacements(&disp);
    mb.forward_kinematics(&world.bodies, true);
    mb.update_rigid_bodies(&mut world.bodies, true);
    mb.damping_mut().fill(0.0);
    for ((l, j), f) in placed.links.iter().zip(model.joints()).zip(friction) {
        mb.armature_mut()[l.dof] = j.armature();
        mb.damping_mut()[l.dof] = f.viscous;
        let level = f.level(mb.generalized_velocity()[l.dof]);
        if level > 0.0 {
            mb.frictions_mut()[l.dof] = level;
        }
    }
    mb.set_self_contacts_enabled(false);
    Ok(())
}
