//! `ImpSim`: our simulator behind the ABI, standing in for a robot: build a scene, set
//! torques, step, read the joint state and the wrist wrench.

use crate::model::{c_str, free, give};
use crate::status::{ffi_call, FfiError, ImpStatus};
use crate::types::{check_len, deref, deref_mut, slice, slice_mut, ImpPose, ImpWrench, IMP_MAX_NV};
use impedance_sim::runner::check_divergence;
use impedance_sim::scenarios::kinova_wall::{wall_scene, Params, WallScene};
use impedance_sim::{RobotOptions, Scene, SceneConfig};
use std::ffi::c_char;

/// Joint speed beyond which a step reports `IMP_STATUS_DIVERGED` [rad/s] (the runner's).
const MAX_JOINT_VELOCITY: f64 = 100.0;

/// `imp_sim_set_backend`: Rapier's multibody and solver integrate the arm.
pub const IMP_BACKEND_RAPIER: i32 = 0;
/// `imp_sim_set_backend`: the core's own dynamics integrate the arm (penalty contacts only).
pub const IMP_BACKEND_CORE: i32 = 1;

/// A simulated world with one robot (opaque).
pub struct ImpSim {
    scene: Scene,
    surface: Option<usize>,
    scratch: Vec<(Vec<f64>, Vec<f64>)>,
}

impl ImpSim {
    fn new(scene: Scene, surface: Option<usize>) -> Self {
        let scratch = scene
            .robots
            .iter()
            .map(|r| (vec![0.0; r.nv()], vec![0.0; r.nv()]))
            .collect();
        ImpSim {
            scene,
            surface,
            scratch,
        }
    }

    fn nv(&self) -> usize {
        self.scene.robots.first().map_or(0, |r| r.nv())
    }
}

/// Paper S0's `kinova-wall` task as the scenario defines it (default parameters).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ImpWallTask {
    /// The home configuration [rad], `nv` entries.
    pub q_home: [f64; IMP_MAX_NV],
    /// Joints of the Gen3 (7).
    pub nv: usize,
    /// Tip pose at home.
    pub home: ImpPose,
    /// The goal, 5 cm inside the skin.
    pub goal: ImpPose,
    /// The trajectory home → goal starts [s].
    pub t_start: f64,
    /// … and ends [s].
    pub t_end: f64,
    /// Control period [s].
    pub dt: f64,
    /// The scenario's translational stiffness [N/m] (isotropic).
    pub k_t: f64,
    /// Its rotational stiffness [N·m/rad] (isotropic).
    pub k_o: f64,
    /// Its joint damping [N·m·s/rad] (every joint).
    pub joint_damping: f64,
    /// Simulated duration of the scenario [s].
    pub duration: f64,
}

/// Build `kinova-wall`'s scene (the Gen3 at home, the skin 10 cm ahead) into `*out`, and its
/// task into `*task` (if not null).
///
/// # Safety
/// `out` valid, `task` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_sim_new_kinova_wall(
    out: *mut *mut ImpSim,
    task: *mut ImpWallTask,
) -> ImpStatus {
    ffi_call(|| {
        deref(out.cast_const(), "out")?;
        let p = Params::default();
        let WallScene {
            scene,
            surface,
            q_home,
            home,
            goal,
            ..
        } = wall_scene(&p)?;
        // The scenario's own backend, so a C loop reproduces its runs bit for bit.
        let mut scene = scene;
        scene.set_backend(impedance_sim::scenarios::find("kinova-wall")?.backends()[0])?;
        if let Some(t) = task.as_mut() {
            let mut q = [0.0; IMP_MAX_NV];
            q[..q_home.len()].copy_from_slice(&q_home);
            *t = ImpWallTask {
                q_home: q,
                nv: q_home.len(),
                home: ImpPose::from_isometry(&home),
                goal: ImpPose::from_isometry(&goal),
                t_start: p.t_start,
                t_end: p.t_end,
                dt: scene.config.dt,
                k_t: p.k_t,
                k_o: p.k_o,
                joint_damping: p.joint_damping,
                duration: impedance_sim::scenarios::find("kinova-wall")?.duration(),
            };
        }
        give(out, ImpSim::new(scene, Some(surface)))
    })
}

/// A robot from the URDF file at `urdf_path` on a fixed base at `q0` (`nv` numbers), no
/// environment, stepped every `dt` [s] (0: 1 ms).
///
/// # Safety
/// `urdf_path` NUL-terminated, `q0` `nv` numbers, `out` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_sim_new_robot(
    urdf_path: *const c_char,
    q0: *const f64,
    nv: usize,
    dt: f64,
    out: *mut *mut ImpSim,
) -> ImpStatus {
    ffi_call(|| {
        deref(out.cast_const(), "out")?;
        let xml = impedance_core::model::read_urdf_file(c_str(urdf_path, "urdf_path")?.as_ref())?;
        let mut config = SceneConfig::default();
        if dt != 0.0 {
            config.dt = dt;
        }
        // `nv` is checked against the model before `q0` is read (a wrong `nv` must never make
        // us read past the caller's array).
        let model_nv = impedance_core::Model::from_urdf_str(&xml, None)?.nv();
        check_len("q0", nv, model_nv)?;
        let mut scene = Scene::new(config)?;
        let options = RobotOptions {
            q0: slice(q0, nv, "q0")?.to_vec(),
            ..RobotOptions::default()
        };
        scene.add_robot(&xml, &options)?;
        give(out, ImpSim::new(scene, None))
    })
}

/// Integrate the arm with `backend` from now on (`IMP_BACKEND_RAPIER`, the default of
/// `imp_sim_new_robot`, or `IMP_BACKEND_CORE`, `imp_sim_new_kinova_wall`'s), the state carried
/// over. `IMP_STATUS_INVALID_ARGUMENT` for another number or a scene the core backend cannot
/// run (the message says why).
///
/// # Safety
/// `sim` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_sim_set_backend(sim: *mut ImpSim, backend: i32) -> ImpStatus {
    ffi_call(|| {
        let s = deref_mut(sim, "sim")?;
        let b = match backend {
            IMP_BACKEND_RAPIER => impedance_sim::Backend::Rapier,
            IMP_BACKEND_CORE => impedance_sim::Backend::Core,
            other => {
                return Err(FfiError::invalid(format!(
                    "backend {other}: IMP_BACKEND_RAPIER (0) or IMP_BACKEND_CORE (1)"
                )))
            }
        };
        s.scene
            .set_backend(b)
            .map_err(|e| FfiError::invalid(e.to_string()))
    })
}

/// The backend that integrates the arm (`IMP_BACKEND_*`; −1 for null).
///
/// # Safety
/// `sim` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_sim_backend(sim: *const ImpSim) -> i32 {
    sim.as_ref().map_or(-1, |s| match s.scene.backend() {
        impedance_sim::Backend::Core => IMP_BACKEND_CORE,
        _ => IMP_BACKEND_RAPIER,
    })
}

/// Free a simulator (null is a no-op).
///
/// # Safety
/// `sim` null or from `imp_sim_new_*`, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn imp_sim_free(sim: *mut ImpSim) {
    free(sim);
}

/// Joints of the simulated robot (0 for null).
///
/// # Safety
/// `sim` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_sim_nv(sim: *const ImpSim) -> usize {
    sim.as_ref().map_or(0, ImpSim::nv)
}

/// The control period [s] (`NAN` for null).
///
/// # Safety
/// `sim` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_sim_dt(sim: *const ImpSim) -> f64 {
    sim.as_ref().map_or(f64::NAN, |s| s.scene.config.dt)
}

/// Simulated time [s] (`NAN` for null).
///
/// # Safety
/// `sim` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_sim_time(sim: *const ImpSim) -> f64 {
    sim.as_ref().map_or(f64::NAN, |s| s.scene.time())
}

/// The encoders (`q`, `qd`: `nv` numbers each) and the wrist wrench (world axes, at the end
/// effector; may be null), as the robot reports them before a control period. The wrench is
/// the simulator's ideal contact wrench (the contact forces it applied to the end effector,
/// summed), not a sensor model.
///
/// # Safety
/// `sim` valid, `q` and `qd` `nv` writable numbers, `wrench` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_sim_read_state(
    sim: *mut ImpSim,
    q: *mut f64,
    qd: *mut f64,
    nv: usize,
    wrench: *mut ImpWrench,
) -> ImpStatus {
    ffi_call(|| {
        let s = deref_mut(sim, "sim")?;
        check_len("q", nv, s.nv())?;
        let (q, qd) = (slice_mut(q, nv, "q")?, slice_mut(qd, nv, "qd")?);
        s.scene.sense(0, q, qd);
        if let Some(w) = wrench.as_mut() {
            *w = ImpWrench::from_wrench(&s.scene.wrist_wrench(0));
        }
        Ok(())
    })
}

/// The torques (`nv` numbers, finite) the robot applies during the next step.
///
/// # Safety
/// `sim` valid, `tau` `nv` numbers.
#[no_mangle]
pub unsafe extern "C" fn imp_sim_set_torques(
    sim: *mut ImpSim,
    tau: *const f64,
    nv: usize,
) -> ImpStatus {
    ffi_call(|| {
        let s = deref_mut(sim, "sim")?;
        check_len("tau", nv, s.nv())?;
        s.scene.set_torques(0, slice(tau, nv, "tau")?)?;
        Ok(())
    })
}

/// Advance one control period; `IMP_STATUS_DIVERGED` if the state became non-finite or a
/// joint runs away.
///
/// # Safety
/// `sim` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_sim_step(sim: *mut ImpSim) -> ImpStatus {
    ffi_call(|| {
        let s = deref_mut(sim, "sim")?;
        s.scene.step();
        check_divergence(&s.scene, MAX_JOINT_VELOCITY, &mut s.scratch)?;
        Ok(())
    })
}

/// The skin's contact this period: normal force [N] and penetration [m] (scenes with a
/// surface only).
///
/// # Safety
/// `sim`, `normal_force` and `penetration` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_sim_contact(
    sim: *const ImpSim,
    normal_force: *mut f64,
    penetration: *mut f64,
) -> ImpStatus {
    ffi_call(|| {
        let s = deref(sim, "sim")?;
        let surface = s
            .surface
            .ok_or_else(|| FfiError::invalid("this scene has no contact surface"))?;
        let c = s.scene.reading(surface);
        *deref_mut(normal_force, "normal_force")? = c.normal_force;
        *deref_mut(penetration, "penetration")? = c.penetration;
        Ok(())
    })
}
