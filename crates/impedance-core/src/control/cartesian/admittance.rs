//! Admittance from a wrist force/torque sensor: the sensor's reading, its offset and the weight
//! of the tool beyond it removed with the model ([`WristSensor`]), drives a mass–damper–spring
//! on SE(3) ([`SpatialAdmittance`]) that displaces the reference; S0's spring then tracks the
//! displaced (compliant) frame as the inner impedance ([`WristAdmittance`] on
//! [`CartesianImpedance`]).
//!
//! For a position or velocity interface the two parts are used on their own: the compensated
//! wrench from [`WristSensor::contact_wrench`], the compliant frame's pose (for an inverse
//! kinematics, e.g. [`DlsIk`](crate::control::DlsIk)) and twist (for `q̇ = J⁺ V`) from
//! [`SpatialAdmittance::step`].
//!
//! The admittance, per axis `i` of its frame F (as the stiffness frames: the desired frame's
//! axes, the base's or a user frame's), on the compliant frame C's displacement from the
//! reference D, `δx = [p_C − p_D; log(R_C R_Dᵀ)]` in F's axes:
//! `m_i δẍ_i + d_i δẋ_i + k_i δx_i = w_i`, `w` the wrench the environment exerts on the tool
//! (the negative of what the tool exerts on it), `d_i = 2 ζ_i √(k_i m_i)` or given. It is
//! integrated by backward Euler, `(m + d dt + k dt²) δẋ⁺ = m δẋ + dt (w − k δx)`, which is
//! stable and dissipative at every `dt`; the rotation is advanced on SO(3)
//! (`δR⁺ = exp(δω⁺ dt) δR`).

use super::CartesianImpedance;
use crate::algo::frame_pose;
use crate::control::{ForceSource, PoseReference, RobotState, StiffnessFrame};
use crate::error::{Error, Result};
use crate::model::pose::{mul3, mul3v, rotate6, Pose};
use crate::model::{Data, FrameId, Model};
use crate::spatial::{exp_so3, log_so3, quaternion_from_matrix, rotation_matrix, Twist, Wrench};
use crate::Vector6;
use nalgebra::{Isometry3, Matrix3, Translation3, Vector3};

/// What hangs beyond the sensor: its weight is in the reading and is removed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ToolWeight {
    /// Nothing (or the sensor's own offset already holds it).
    #[default]
    None,
    /// The model's payload ([`Model::set_payload`]): a sensor at the flange, the tool beyond.
    Payload,
    /// The controlled frame's body (with any payload merged into it): a sensor between the
    /// last joint and its link, as our simulator's flange sensor.
    Body,
    /// A point mass \[kg\] at `com` \[m\] in the sensor's frame.
    Point {
        /// Mass \[kg\].
        mass: f64,
        /// Centre of mass in the sensor frame \[m\].
        com: Vector3<f64>,
    },
}

/// A wrist force/torque sensor: where it sits, its offset and the tool it carries.
///
/// Its reading is the wrench it passes to what lies beyond it (the tool), in its own axes with
/// the moment about its origin (as our simulator's flange sensor): at rest and free it reads
/// the offset minus the tool's weight; pressed on the environment it adds what the tool exerts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WristSensor {
    /// `X_ES`, the sensor frame in the controlled frame.
    pub pose: Isometry3<f64>,
    /// The reading with nothing beyond the sensor, in its axes \[N, N·m\], linear first.
    pub offset: Vector6,
    /// The tool whose weight the reading holds.
    pub tool: ToolWeight,
}

impl WristSensor {
    /// A sensor at `pose` (`X_ES`) with `offset` (its axes) carrying `tool`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::InvalidParameter`] for a bad pose, offset or point
    /// mass (negative, beyond the model bounds).
    pub fn new(pose: Isometry3<f64>, offset: Vector6, tool: ToolWeight) -> Result<Self> {
        crate::valid::check_pose_shape("sensor pose", &pose)?;
        crate::error::check_finite("sensor offset", offset.as_slice())?;
        crate::valid::check_magnitude("sensor offset", offset.as_slice())?;
        if let ToolWeight::Point { mass, com } = tool {
            crate::valid::check_gains("tool mass", [mass].iter())?;
            crate::error::check_finite("tool com", com.as_slice())?;
            crate::valid::check_magnitude("tool com", com.as_slice())?;
        }
        Ok(WristSensor { pose, offset, tool })
    }

    /// The tool's mass \[kg\] and centre of mass (world) at the present kinematics.
    fn tool_mass(
        &self,
        model: &Model,
        data: &Data,
        frame: FrameId,
        x_ws: &Pose,
    ) -> (f64, Vector3<f64>) {
        match self.tool {
            ToolWeight::None => (0.0, Vector3::zeros()),
            ToolWeight::Point { mass, com } => (mass, x_ws.transform_point(&com)),
            ToolWeight::Payload => match model.payload() {
                Some((f, p, _)) => match model.frame(f) {
                    Ok(fr) => (p.mass, frame_pose(data, fr).transform_point(&p.com)),
                    Err(_) => (0.0, Vector3::zeros()),
                },
                None => (0.0, Vector3::zeros()),
            },
            ToolWeight::Body => match model.frame(frame).ok().and_then(|f| f.parent) {
                Some(b) => {
                    let i = model.joints()[b].inertia();
                    (i.mass, data.body[b].transform_point(&i.com))
                }
                None => (0.0, Vector3::zeros()),
            },
        }
    }

    /// The wrench the tool exerts on the environment (world axes, moment about the controlled
    /// frame's origin) from the sensor's `reading` (its axes, moment about its origin): the
    /// reading less the offset plus the tool's weight. The tool's inertial forces stay in it.
    /// Needs the kinematics of the present `q` in `data` (as after any law's step).
    ///
    /// # Errors
    /// [`Error::InvalidIndex`] for an unknown frame.
    pub fn contact_wrench(
        &self,
        model: &Model,
        data: &Data,
        frame: FrameId,
        reading: &Wrench,
    ) -> Result<Wrench> {
        let x_we = frame_pose(data, model.frame(frame)?);
        let x_ws = x_we.compose(&Pose::from_isometry(&self.pose));
        let (mass, com) = self.tool_mass(model, data, frame, &x_ws);
        let weight = model.gravity() * mass;
        let o = &self.offset;
        let f_s = reading.force - Vector3::new(o[0], o[1], o[2]);
        let m_s = reading.torque - Vector3::new(o[3], o[4], o[5]);
        // In world axes, about the sensor's origin; the weight's moment about it; then about E.
        let f = mul3v(&x_ws.r, &f_s) + weight;
        let m_about_s = mul3v(&x_ws.r, &m_s) + (com - x_ws.p).cross(&weight);
        Ok(Wrench {
            force: f,
            torque: m_about_s + (x_ws.p - x_we.p).cross(&f),
        })
    }
}

/// A mass–damper–spring on SE(3) per axis of a frame, displacing a reference (see the
/// module's documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialAdmittance {
    frame: StiffnessFrame,
    mass: Vector6,
    damping: Vector6,
    stiffness: Vector6,
    p: Vector3<f64>,
    r: Matrix3<f64>,
    v: Vector6,
}

impl SpatialAdmittance {
    /// Per axis of `frame` (linear first): mass `m > 0` \[kg, kg·m²\], damping `d ≥ 0` \[N·s/m,
    /// N·m·s/rad\], stiffness `k ≥ 0` \[N/m, N·m/rad\]; at rest on the reference.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-positive mass or a negative or non-finite gain.
    pub fn new(
        frame: StiffnessFrame,
        mass: Vector6,
        damping: Vector6,
        stiffness: Vector6,
    ) -> Result<Self> {
        crate::valid::check_divisors("admittance mass", mass.iter())?;
        crate::valid::check_gains("admittance damping", damping.iter())?;
        crate::valid::check_gains("admittance stiffness", stiffness.iter())?;
        Ok(SpatialAdmittance {
            frame,
            mass,
            damping,
            stiffness,
            p: Vector3::zeros(),
            r: Matrix3::identity(),
            v: Vector6::zeros(),
        })
    }

    /// The damping `d = 2 ζ √(k m)` per axis for damping ratios `zeta`.
    #[must_use]
    pub fn critical(mass: &Vector6, stiffness: &Vector6, zeta: &Vector6) -> Vector6 {
        Vector6::from_fn(|i, _| 2.0 * zeta[i] * crate::math::sqrt(stiffness[i] * mass[i]))
    }

    /// The frame, mass, damping and stiffness.
    #[must_use]
    pub fn gains(&self) -> (StiffnessFrame, &Vector6, &Vector6, &Vector6) {
        (self.frame, &self.mass, &self.damping, &self.stiffness)
    }

    /// The displacement now: `p_C − p_D` \[m\] and `R_C R_Dᵀ` (world axes), and its twist.
    #[must_use]
    pub fn displacement(&self) -> (Vector3<f64>, Matrix3<f64>, Vector6) {
        (self.p, self.r, self.v)
    }

    /// Back at rest on the reference.
    pub fn reset(&mut self) {
        self.p = Vector3::zeros();
        self.r = Matrix3::identity();
        self.v = Vector6::zeros();
    }

    /// Advance by `dt` \[s\] under the wrench `w` the environment exerts on the tool (world
    /// axes) and give the compliant frame's reference: the displaced pose, its twist and
    /// acceleration (the reference's plus the displacement's).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a bad `dt`; [`Error::NonFinite`] for a wrench or a
    /// result that is not finite (the state is then unchanged).
    pub fn step(
        &mut self,
        reference: &PoseReference,
        w: &Wrench,
        dt: f64,
    ) -> Result<PoseReference> {
        crate::valid::check_dt(dt)?;
        let r_wd = rotation_matrix(&reference.pose);
        let r_wf = self.frame.axes(&r_wd);
        let r_fw = r_wf.transpose();
        let e = log_so3(&self.r);
        let x = rotate6(
            &r_fw,
            &Vector6::new(self.p.x, self.p.y, self.p.z, e.x, e.y, e.z),
        );
        let v = rotate6(&r_fw, &self.v);
        let f = rotate6(&r_fw, &w.to_vector6());
        let v_new = Vector6::from_fn(|i, _| {
            let (m, d, k) = (self.mass[i], self.damping[i], self.stiffness[i]);
            (m * v[i] + dt * (f[i] - k * x[i])) / (m + d * dt + k * dt * dt)
        });
        let v_w = rotate6(&r_wf, &v_new);
        let a_w = (v_w - self.v) / dt;
        let omega = Vector3::new(v_w[3], v_w[4], v_w[5]);
        let p = self.p + Vector3::new(v_w[0], v_w[1], v_w[2]) * dt;
        let r = mul3(&exp_so3(&(omega * dt)), &self.r);
        if !crate::error::all_finite(v_w.as_slice()) || !crate::error::all_finite(p.as_slice()) {
            return Err(Error::NonFinite {
                what: "admittance state",
            });
        }
        (self.p, self.r, self.v) = (p, r, v_w);
        let r_c = mul3(&r, &r_wd);
        let pose = Isometry3::from_parts(
            Translation3::from(reference.pose.translation.vector + p),
            quaternion_from_matrix(&r_c),
        );
        let twist = Twist {
            linear: reference.twist.linear + Vector3::new(v_w[0], v_w[1], v_w[2]),
            angular: omega + mul3v(&r, &reference.twist.angular),
        };
        let acceleration = Twist {
            linear: reference.acceleration.linear + Vector3::new(a_w[0], a_w[1], a_w[2]),
            angular: reference.acceleration.angular + Vector3::new(a_w[3], a_w[4], a_w[5]),
        };
        Ok(PoseReference::new(pose, twist, acceleration))
    }
}

/// S0's admittance: an optional wrist sensor model and the SE(3) admittance it drives, and
/// what the last step gave (the compliant frame and the contact wrench).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WristAdmittance {
    /// The sensor, whose reading is then the law's `wrench` input; `None`: the input is
    /// already the wrench the tool exerts (world axes, about the controlled frame).
    pub sensor: Option<WristSensor>,
    /// The admittance.
    pub admittance: SpatialAdmittance,
    source: ForceSource,
    compliant: Option<PoseReference>,
    contact: Wrench,
}

impl WristAdmittance {
    /// The admittance `admittance`, driven through `sensor` if given.
    #[must_use]
    pub fn new(sensor: Option<WristSensor>, admittance: SpatialAdmittance) -> Self {
        WristAdmittance {
            sensor,
            admittance,
            source: ForceSource::Sensor,
            compliant: None,
            contact: Wrench::default(),
        }
    }

    /// Driven by `source`: the law's `wrench` input (through the sensor if any; the default)
    /// or the supervision's contact observer (its estimate of the step before, what the tip
    /// exerts: for a robot without a wrist sensor, as a Franka's own estimate would be).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for the observer with a sensor model: the observer's
    /// estimate holds no sensor reading to compensate.
    pub fn with_source(mut self, source: ForceSource) -> Result<Self> {
        if source == ForceSource::Observer && self.sensor.is_some() {
            return Err(Error::InvalidParameter {
                what: "admittance.force_source",
                reason: "the observer's estimate is no sensor reading: give no `sensor` with \"observer\"",
            });
        }
        self.source = source;
        Ok(self)
    }

    /// Where the admittance reads the wrench.
    #[must_use]
    pub fn source(&self) -> ForceSource {
        self.source
    }

    /// The compliant frame's reference of the last step (`None` before the first).
    #[must_use]
    pub fn compliant(&self) -> Option<&PoseReference> {
        self.compliant.as_ref()
    }

    /// The wrench the tool exerted on the environment at the last step (world axes, about the
    /// controlled frame) \[N, N·m\].
    #[must_use]
    pub fn contact_wrench(&self) -> &Wrench {
        &self.contact
    }

    /// The state with the compensated wrench and the compliant reference, for one step.
    // Out of line: inlined, its code made S0's step too large for the inliner to keep
    // `log_so3` and `to_isometry` in it (+50 instructions per step with the feature off).
    #[inline(never)]
    pub(super) fn step<'s>(
        &mut self,
        model: &Model,
        data: &Data,
        (frame, observer): (FrameId, Option<Wrench>),
        state: &RobotState<'s>,
        reference: &PoseReference,
        dt: f64,
    ) -> Result<(RobotState<'s>, PoseReference)> {
        let contact = match (self.source, &self.sensor) {
            (ForceSource::Observer, _) => observer.ok_or(Error::InvalidParameter {
                what: "admittance.force_source",
                reason: "\"observer\" needs the supervision's contact observer",
            })?,
            (ForceSource::Sensor, Some(s)) => {
                s.contact_wrench(model, data, frame, &state.wrench)?
            }
            (ForceSource::Sensor, None) => state.wrench,
        };
        let on_tool = Wrench {
            force: -contact.force,
            torque: -contact.torque,
        };
        let compliant = self.admittance.step(reference, &on_tool, dt)?;
        self.compliant = Some(compliant);
        self.contact = contact;
        Ok((state.with_wrench(contact), compliant))
    }

    /// Back at rest on the reference.
    pub fn reset(&mut self) {
        self.admittance.reset();
        self.compliant = None;
    }
}

impl CartesianImpedance {
    /// Add an admittance from a wrist sensor (see [`WristAdmittance`]): the reference is
    /// displaced by it, and S0's spring tracks the displaced frame; `None` (the default): none.
    #[must_use]
    pub fn with_admittance(mut self, admittance: Option<WristAdmittance>) -> Self {
        self.admittance = admittance;
        self
    }

    /// The admittance, if any (its compliant frame and contact wrench of the last step).
    #[must_use]
    pub fn admittance(&self) -> Option<&WristAdmittance> {
        self.admittance.as_ref()
    }

    /// Change the admittance at run time (its displacement and motion are kept when one stays).
    pub fn set_admittance(&mut self, admittance: Option<WristAdmittance>) {
        match (&mut self.admittance, admittance) {
            (Some(now), Some(next)) => {
                let (p, r, v) = (now.admittance.p, now.admittance.r, now.admittance.v);
                *now = next;
                (now.admittance.p, now.admittance.r, now.admittance.v) = (p, r, v);
            }
            (now, next) => *now = next,
        }
    }
}
