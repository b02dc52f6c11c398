//! The one adapter from any core [`ControlLaw`] to the runner: [`LawController`].
//!
//! It owns the plant's models and workspace, the law, and a reference source (a closure of the
//! observation: a trajectory, a set-point, a constant). Each period it builds the law's state
//! from the observation without allocating, calls [`ControlLaw::update`], and copies every
//! arm's torque out. What a law logs on `/controller/<name>` and which pose it logs on
//! `/ee/target` come from [`LoggedLaw`], implemented here once for each law of the core.

use crate::error::{config, Result};
use crate::runner::{Controller, Observation};
use crate::scene::Scene;
use impedance_core::control::{
    AdaptiveForceTracking, AdmittanceControl, CartesianImpedance, ControlLaw, CooperativeImpedance,
    DualArm, HoganImpedance, JointPid, LawOutput, NullspacePosture, OneDofImpedance, Plant,
    RobotState,
};
use impedance_core::spatial::Wrench;
use impedance_core::Model;
use nalgebra::{Isometry3, UnitQuaternion};
use serde_json::{json, Value};

/// Most arms one law drives.
const MAX_ARMS: usize = 2;

/// A plant the simulator can build from a scene's robots.
pub trait ScenePlant: Plant + Sized {
    /// The plant of robots `first..first + ARMS` of `scene`.
    ///
    /// # Errors
    /// Too few robots.
    fn from_scene(scene: &Scene, first: usize) -> Result<Self>;
}

impl ScenePlant for Model {
    fn from_scene(scene: &Scene, first: usize) -> Result<Self> {
        let r = scene
            .robots
            .get(first)
            .ok_or_else(|| config(format!("no robot {first}")))?;
        Ok(r.model.clone())
    }
}

impl ScenePlant for DualArm {
    fn from_scene(scene: &Scene, first: usize) -> Result<Self> {
        let arm = |k: usize| -> Result<Model> { Model::from_scene(scene, first + k) };
        Ok(DualArm {
            arms: [arm(0)?, arm(1)?],
        })
    }
}

/// What the simulator logs of a law.
pub trait LoggedLaw: ControlLaw {
    /// `true` if the law works in its arm's base frame (measured wrenches are rotated into
    /// base axes, targets are base poses); `false` if it works in world axes (S3).
    const BASE_AXES: bool = true;

    /// The fields of `/controller/<name>` for one step.
    fn log_fields(reference: &Self::Reference, output: &Self::Output) -> Value;

    /// The desired end-effector pose of arm `arm` this step, if the law has one.
    fn target(
        _reference: &Self::Reference,
        _output: &Self::Output,
        _arm: usize,
    ) -> Option<Isometry3<f64>> {
        None
    }
}

fn parts(t: &impedance_core::TorqueParts) -> Value {
    json!({
        "tau_stiffness": &t.stiffness.as_slice()[..t.nv],
        "tau_damping": &t.damping.as_slice()[..t.nv],
        "tau_gravity": &t.gravity.as_slice()[..t.nv],
        "saturated": t.flags.saturated,
        "safe_torque": t.flags.safe_torque,
    })
}

fn with(mut base: Value, extra: Value) -> Value {
    if let (Some(b), Value::Object(e)) = (base.as_object_mut(), extra) {
        b.extend(e);
    }
    base
}

impl LoggedLaw for CartesianImpedance {
    fn log_fields(_: &Self::Reference, o: &Self::Output) -> Value {
        with(
            parts(&o.torque),
            json!({
                "pose_error": o.pose_error.as_slice(),
                "spring_energy": o.spring_energy,
                "wrench_world": o.wrench_world.to_vector6().as_slice(),
            }),
        )
    }

    fn target(r: &Self::Reference, _: &Self::Output, _: usize) -> Option<Isometry3<f64>> {
        Some(r.pose)
    }
}

impl LoggedLaw for HoganImpedance {
    fn log_fields(_: &Self::Reference, o: &Self::Output) -> Value {
        with(
            parts(&o.torque),
            json!({
                "pose_error": o.pose_error.as_slice(),
                "velocity_error": o.velocity_error.as_slice(),
                "task_acceleration": o.task_acceleration.as_slice(),
                "inverse_damping": o.damping,
                "min_singular_value": o.min_singular_value,
            }),
        )
    }

    fn target(r: &Self::Reference, _: &Self::Output, _: usize) -> Option<Isometry3<f64>> {
        Some(r.pose)
    }
}

fn parts_pid(o: &impedance_core::control::PidOutput) -> Value {
    let nv = o.torque.nv;
    with(
        parts(&o.torque),
        json!({
            "joint_error": &o.error.as_slice()[..nv],
            "integral": &o.integral.as_slice()[..nv],
        }),
    )
}

impl LoggedLaw for JointPid {
    fn log_fields(_: &Self::Reference, o: &Self::Output) -> Value {
        parts_pid(o)
    }
}

impl LoggedLaw for AdmittanceControl {
    fn log_fields(_: &Self::Reference, o: &Self::Output) -> Value {
        with(
            parts_pid(&o.pid),
            json!({ "admittance_displacement": o.displacement.as_slice() }),
        )
    }

    fn target(_: &Self::Reference, o: &Self::Output, _: usize) -> Option<Isometry3<f64>> {
        let p = o.commanded;
        Some(Isometry3::translation(p.x, p.y, p.z))
    }
}

impl LoggedLaw for AdaptiveForceTracking {
    fn log_fields(_: &Self::Reference, o: &Self::Output) -> Value {
        let t = &o.terms;
        with(
            parts(o.torque()),
            json!({
                "f_desired": t.f_desired.as_slice(),
                "f_filtered": t.f_filtered.as_slice(),
                "f_measured": t.f_measured.as_slice(),
                "g_pf": t.g_pf.as_slice(),
                "g_h": t.g_h.as_slice(),
                "setpoint_base": t.setpoint.as_slice(),
            }),
        )
    }
}

impl LoggedLaw for CooperativeImpedance {
    const BASE_AXES: bool = false;

    fn log_fields(r: &Self::Reference, o: &Self::Output) -> Value {
        json!({
            "h_external": o.decomposition.external.as_slice(),
            "h_internal": o.decomposition.internal.as_slice(),
            "object_reference": o.object_reference.pose.translation.vector.as_slice(),
            "object_desired": r.pose.translation.vector.as_slice(),
            "object_desired_orientation": r.pose.rotation.coords.as_slice(),
        })
    }

    fn target(_: &Self::Reference, o: &Self::Output, arm: usize) -> Option<Isometry3<f64>> {
        o.arm_references.get(arm).map(|r| r.pose)
    }
}

impl LoggedLaw for NullspacePosture {
    fn log_fields(_: &Self::Reference, o: &Self::Output) -> Value {
        parts(&o.torque)
    }
}

impl LoggedLaw for OneDofImpedance {
    fn log_fields(_: &Self::Reference, o: &Self::Output) -> Value {
        parts(o)
    }
}

type ReferenceFn<'a, L> = Box<dyn FnMut(&Observation) -> Result<<L as ControlLaw>::Reference> + 'a>;
type PeriodFn<'a> = Box<dyn FnMut(&Observation) -> f64 + 'a>;
type WrenchFn<'a> = Box<dyn FnMut(&Observation, usize) -> Wrench + 'a>;
type LogFn<'a, L> =
    Box<dyn Fn(&<L as ControlLaw>::Reference, &<L as ControlLaw>::Output) -> Value + 'a>;

/// Any [`ControlLaw`] driven by the runner, with its reference from a closure.
pub struct LawController<'a, L: ControlLaw>
where
    L::Plant: Sized,
{
    name: String,
    plant: L::Plant,
    data: <L::Plant as Plant>::Data,
    law: L,
    reference: ReferenceFn<'a, L>,
    period: Option<PeriodFn<'a>>,
    wrench: Option<WrenchFn<'a>>,
    log: Option<LogFn<'a, L>>,
    first: usize,
    bases: [Isometry3<f64>; MAX_ARMS],
    last: Option<(L::Reference, L::Output)>,
}

impl<'a, L> LawController<'a, L>
where
    L: LoggedLaw,
    L::Plant: ScenePlant,
    L::Reference: Clone,
    L::Output: Clone,
{
    /// Drive robots `0..ARMS` of `scene` with `law`, towards `reference(obs)` each period.
    ///
    /// # Errors
    /// The scene has too few robots for the law's plant.
    pub fn new(
        scene: &Scene,
        law: L,
        reference: impl FnMut(&Observation) -> Result<L::Reference> + 'a,
    ) -> Result<Self> {
        Self::for_robots(scene, 0, law, reference)
    }

    /// As [`new`](Self::new), for robots `first..first + ARMS`.
    ///
    /// # Errors
    /// The scene has too few robots for the law's plant.
    pub fn for_robots(
        scene: &Scene,
        first: usize,
        law: L,
        reference: impl FnMut(&Observation) -> Result<L::Reference> + 'a,
    ) -> Result<Self> {
        let plant = L::Plant::from_scene(scene, first)?;
        let mut bases = [Isometry3::identity(); MAX_ARMS];
        for (k, b) in bases.iter_mut().enumerate().take(L::Plant::ARMS) {
            *b = *scene.robots[first + k].base_pose();
        }
        Ok(LawController {
            name: L::NAME.to_string(),
            data: plant.new_data(),
            plant,
            law,
            reference: Box::new(reference),
            period: None,
            wrench: None,
            log: None,
            first,
            bases,
            last: None,
        })
    }

    /// Give the law another plant than the scene's (a model the controller believes, e.g. with
    /// other masses than the simulated robot); it must have the same joints.
    ///
    /// # Errors
    /// A plant with other joint counts than the robots it drives.
    pub fn with_plant(mut self, plant: L::Plant) -> Result<Self> {
        for k in 0..<L::Plant as Plant>::ARMS {
            if plant.arm_nv(k) != self.plant.arm_nv(k) {
                return Err(config(format!(
                    "arm {k}: the law's model has {} joints, the robot {}",
                    plant.arm_nv(k),
                    self.plant.arm_nv(k)
                )));
            }
        }
        self.data = plant.new_data();
        self.plant = plant;
        Ok(self)
    }

    /// Log on `/controller/<name>` instead of the law's own name.
    #[must_use]
    pub fn named(mut self, name: &str) -> Self {
        self.name = name.to_string();
        self
    }

    /// The `dt` the law is given each period (default: the control period), e.g. an outer law
    /// that integrates over several periods.
    #[must_use]
    pub fn with_period(mut self, period: impl FnMut(&Observation) -> f64 + 'a) -> Self {
        self.period = Some(Box::new(period));
        self
    }

    /// The `wrench` each arm's law reads, `wrench(obs, arm)`, instead of the wrist wrench (e.g.
    /// a sensor model on the flange reading: its axes, offset and noise).
    #[must_use]
    pub fn with_wrench(mut self, wrench: impl FnMut(&Observation, usize) -> Wrench + 'a) -> Self {
        self.wrench = Some(Box::new(wrench));
        self
    }

    /// Log these fields instead of the law's own.
    #[must_use]
    pub fn with_log(mut self, log: impl Fn(&L::Reference, &L::Output) -> Value + 'a) -> Self {
        self.log = Some(Box::new(log));
        self
    }

    /// The law (its state after a run).
    #[must_use]
    pub fn law(&self) -> &L {
        &self.law
    }

    /// The law, taken back.
    #[must_use]
    pub fn into_law(self) -> L {
        self.law
    }

    /// The last reference and output.
    #[must_use]
    pub fn last(&self) -> Option<&(L::Reference, L::Output)> {
        self.last.as_ref()
    }
}

impl<L> Controller for LawController<'_, L>
where
    L: LoggedLaw,
    L::Plant: ScenePlant,
    L::Reference: Clone,
    L::Output: Clone,
{
    fn name(&self) -> &str {
        &self.name
    }

    fn control(&mut self, obs: &Observation, tau: &mut [Vec<f64>]) -> Result<()> {
        let arms = <L::Plant as Plant>::ARMS;
        if obs.robots.len() < self.first + arms || arms > MAX_ARMS {
            return Err(config(format!(
                "{} needs {arms} robots from robot {}",
                self.name, self.first
            )));
        }
        let robots = &obs.robots[self.first..self.first + arms];
        let empty: &[f64] = &[];
        let wrenches: [Wrench; MAX_ARMS] = core::array::from_fn(|k| match robots.get(k) {
            Some(r) => {
                let w = match &mut self.wrench {
                    Some(f) => f(obs, k),
                    None => r.wrist,
                };
                if L::BASE_AXES {
                    to_base(&self.bases[k].rotation, &w)
                } else {
                    w
                }
            }
            None => Wrench::default(),
        });
        let states: [RobotState<'_>; MAX_ARMS] = core::array::from_fn(|k| match robots.get(k) {
            Some(r) => RobotState::new(&r.q, &r.qd).with_wrench(wrenches[k]),
            None => RobotState::new(empty, empty),
        });
        let state = <L::Plant as Plant>::state(&states[..arms])?;
        let reference = (self.reference)(obs)?;
        // The reference closure is the simulated policy: it delivers every period, so the
        // watchdog of a supervised law is fed every period (a custom loop feeds its own).
        self.law.feed_reference();
        let dt = match &mut self.period {
            Some(p) => p(obs),
            None => obs.dt,
        };
        // The output lives in `last` and is rewritten in place every period (`update_into`).
        let (law, plant) = (&self.law, &self.plant);
        let last = self
            .last
            .get_or_insert_with(|| (reference.clone(), law.blank_output(plant)));
        self.law.update_into(
            &self.plant,
            &mut self.data,
            &state,
            &reference,
            dt,
            &mut last.1,
        )?;
        last.0.clone_from(&reference);
        let out = &last.1;
        for (k, parts) in out.torques().iter().enumerate() {
            let t = tau
                .get_mut(self.first + k)
                .ok_or_else(|| config("missing torque slot"))?;
            if t.len() != parts.tau().len() {
                return Err(config(format!(
                    "robot {} has {} joints, the law {}",
                    self.first + k,
                    t.len(),
                    parts.tau().len()
                )));
            }
            t.copy_from_slice(parts.tau());
        }
        Ok(())
    }

    fn log_fields(&self) -> Option<Value> {
        let (r, o) = self.last.as_ref()?;
        Some(match &self.log {
            Some(f) => f(r, o),
            None => L::log_fields(r, o),
        })
    }

    fn safe_torque(&self) -> bool {
        self.last
            .as_ref()
            .is_some_and(|(_, o)| o.torques().iter().any(|t| t.flags.safe_torque))
    }

    fn target(&self, k: usize) -> Option<Isometry3<f64>> {
        let (r, o) = self.last.as_ref()?;
        let arm = k.checked_sub(self.first)?;
        let x = L::target(r, o, arm)?;
        Some(if L::BASE_AXES { self.bases[arm] * x } else { x })
    }
}

/// A world-axes wrench in the axes of a base whose rotation in the world is `r_wb`.
fn to_base(r_wb: &UnitQuaternion<f64>, w: &Wrench) -> Wrench {
    if *r_wb == UnitQuaternion::identity() {
        return *w;
    }
    let r_bw = r_wb.inverse();
    Wrench {
        force: r_bw * w.force,
        torque: r_bw * w.torque,
    }
}

/// A constant reference, for laws held at one set-point.
pub fn constant<R: Clone>(reference: R) -> impl FnMut(&Observation) -> Result<R> {
    move |_| Ok(reference.clone())
}
