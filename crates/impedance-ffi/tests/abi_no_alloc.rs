//! A counting allocator proves that a control period through the ABI allocates nothing:
//! every law's `imp_*_update`, and the run-time setters a loop calls between updates (the
//! laws are built from their JSON parameters before the counting starts).

use impedance_ffi::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Count this thread's allocations only: the test harness's own thread allocates now and
    /// then while a test runs.
    static ARMED: Cell<bool> = const { Cell::new(false) };
}

// SAFETY: forwards to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if ARMED.try_with(Cell::get).unwrap_or(false) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn ok(s: ImpStatus) {
    assert_eq!(s, ImpStatus::Ok, "{:?}", unsafe {
        std::ffi::CStr::from_ptr(imp_last_error_message())
    });
}

#[test]
fn updates_and_setters_through_the_abi_do_not_allocate() {
    let path = std::ffi::CString::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../urdf/kinova_gen3.urdf"
    ))
    .unwrap();
    let q = [0.0, 0.26, 3.1, -2.27, 0.0, 0.96, 1.5];
    let qd = [0.1, -0.2, 0.3, 0.0, 0.1, -0.1, 0.2];
    let damping = [1.0; 7];
    let (mut tau, mut parts) = (
        [0.0; 7],
        Box::new(unsafe { std::mem::zeroed::<ImpTorqueParts>() }),
    );
    unsafe {
        let mut model = std::ptr::null_mut();
        ok(imp_model_from_urdf_file(
            path.as_ptr(),
            std::ptr::null(),
            &mut model,
        ));
        let mut x = std::mem::zeroed::<ImpPose>();
        ok(imp_model_frame_pose(
            model,
            q.as_ptr(),
            7,
            IMP_EE_FRAME,
            &mut x,
        ));
        let reference = ImpPoseReference {
            pose: x,
            twist: ImpTwist::default(),
            acceleration: ImpTwist::default(),
        };
        // S0 with tank and posture (built from JSON before the counting starts).
        let json = |s: &str| std::ffi::CString::new(s).unwrap();
        let s0_params = json(&format!(
            r#"{{"k_t": 300, "k_o": 20, "joint_damping": 1, "tank": {{"initial": 1, "floor": 0.1, "max": 5, "fade": 0.2}},
                "posture": {q:?}, "posture_stiffness": 1, "posture_damping": 1}}"#
        ));
        let mut s0 = std::ptr::null_mut();
        ok(imp_cartesian_new(model, s0_params.as_ptr(), &mut s0));
        let s1_params = json(r#"{"mass": 1, "stiffness": 200, "damping": 20}"#);
        let mut s1 = std::ptr::null_mut();
        ok(imp_hogan_new(model, s1_params.as_ptr(), &mut s1));
        let gains = ImpJointPidGains {
            kp: damping.as_ptr(),
            ki: damping.as_ptr(),
            kd: damping.as_ptr(),
            nv: 7,
            integral_limit: f64::INFINITY,
            derivative_on_measurement: false,
            gravity_compensation: true,
        };
        let pid_params = json(r#"{"kp": 1, "ki": 1, "kd": 1}"#);
        let mut pid = std::ptr::null_mut();
        ok(imp_joint_pid_new(model, pid_params.as_ptr(), &mut pid));
        let s4_params = json(
            r#"{"alpha": 1e-4, "h0": 0.25, "omega_f": 6, "stiffness": 2000, "mass": 5,
                "damping_ratio": 0.5, "rotational_stiffness": 50, "rotational_damping": 2,
                "force_axes": [true, false, false], "min_force": 0.1, "joint_damping": 0.1}"#,
        );
        let mut s4 = std::ptr::null_mut();
        ok(imp_adaptive_force_new(model, s4_params.as_ptr(), &mut s4));
        let state = ImpState {
            q: q.as_ptr(),
            qd: qd.as_ptr(),
            nv: 7,
            wrench: ImpWrench {
                force: [1.0, 0.0, -2.0],
                torque: [0.0; 3],
            },
        };
        let hogan_ref = ImpHoganReference {
            pose: x,
            twist: ImpTwist::default(),
            acceleration: ImpTwist::default(),
            force: ImpWrench::default(),
        };
        let joint_ref = ImpJointReference {
            q: q.as_ptr(),
            qd: std::ptr::null(),
            nv: 7,
        };
        let force_ref = ImpForceReference {
            force: [-5.0, 0.0, 0.0],
            hold: false,
        };
        let payload = ImpPayload {
            frame: IMP_EE_FRAME,
            mass: 0.5,
            com: [0.0, 0.0, 0.05],
            inertia: [0.0; 9],
            firmware_compensates_gravity: false,
        };
        let diagonal = |k: f64| [k, 0.0, 0.0, 0.0, k, 0.0, 0.0, 0.0, k];
        let stiffer = {
            let mut k = ImpStiffness {
                translational: diagonal(300.0),
                rotational: diagonal(20.0),
                coupling: [0.0; 9],
            };
            k.translational[0] = 400.0;
            k
        };
        let base = ImpStiffnessFrame {
            kind: IMP_STIFFNESS_FRAME_BASE,
            quaternion: [0.0, 0.0, 0.0, 1.0],
        };
        // Warm up once (nothing is lazily made later, but be fair to first calls).
        ok(imp_cartesian_update(
            s0,
            &state,
            &reference,
            1e-3,
            tau.as_mut_ptr(),
            7,
            &mut *parts,
        ));
        ARMED.with(|a| a.set(true));
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        for k in 0..20 {
            ok(imp_cartesian_set_payload(s0, &payload));
            ok(imp_cartesian_set_stiffness(s0, &stiffer));
            if k == 5 {
                ok(imp_cartesian_set_stiffness_frame(s0, &base, 0.005));
            }
            ok(imp_cartesian_set_posture(s0, q.as_ptr(), 7));
            ok(imp_cartesian_set_reference(s0, &reference));
            ok(imp_cartesian_update(
                s0,
                &state,
                std::ptr::null(),
                1e-3,
                tau.as_mut_ptr(),
                7,
                &mut *parts,
            ));
            ok(imp_hogan_set_stiffness(s1, [250.0; 6].as_ptr()));
            ok(imp_hogan_update(
                s1,
                &state,
                &hogan_ref,
                1e-3,
                tau.as_mut_ptr(),
                7,
                &mut *parts,
            ));
            ok(imp_joint_pid_set_gains(pid, &gains));
            ok(imp_joint_pid_update(
                pid,
                &state,
                &joint_ref,
                1e-3,
                tau.as_mut_ptr(),
                7,
                std::ptr::null_mut(),
            ));
            ok(imp_adaptive_force_update(
                s4,
                &state,
                &force_ref,
                1e-3,
                tau.as_mut_ptr(),
                7,
                &mut *parts,
            ));
        }
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        ARMED.with(|a| a.set(false));
        assert_eq!(
            after - before,
            0,
            "{} allocations in 20 periods",
            after - before
        );
        assert!(tau.iter().all(|t| t.is_finite()));
        imp_cartesian_free(s0);
        imp_hogan_free(s1);
        imp_joint_pid_free(pid);
        imp_adaptive_force_free(s4);
        imp_model_free(model);
    }
}
