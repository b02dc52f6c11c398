//! The description of S0's admittance from a wrist sensor ([`WristAdmittance`]): the
//! admittance's mass, damping and stiffness per axis, its frame, and the sensor (its place,
//! offset and the tool whose weight it reads).

use super::parts::{Axes, Gain, Pose};
use super::supervision::ForceSource as Source;
use crate::control::{
    ForceSource, SpatialAdmittance, StiffnessFrame, ToolWeight, WristAdmittance, WristSensor,
};
use crate::error::{Error, Result};
use nalgebra::Vector3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

fn zero() -> Gain {
    Gain::Scalar(0.0)
}

fn one() -> Gain {
    Gain::Scalar(1.0)
}

fn sensor() -> Source {
    Source::Sensor
}

/// A named tool.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ToolName {
    /// Nothing beyond the sensor (or its offset holds the tool's weight).
    None,
    /// The model's payload (`set_payload`): a sensor at the flange.
    Payload,
    /// The controlled frame's body (with any payload): a sensor between the last joint and
    /// its link, as our simulator's flange sensor.
    Body,
}

/// The tool beyond the sensor: `"none"`, `"payload"`, `"body"` or a point mass.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum Tool {
    /// A named tool.
    Named(ToolName),
    /// `{"mass": kg, "com": [x, y, z]}`, the centre of mass in the sensor frame \[m\].
    Point {
        /// Mass \[kg\].
        mass: f64,
        /// Centre of mass in the sensor frame \[m\].
        com: [f64; 3],
    },
}

/// A wrist force/torque sensor whose reading (its axes, moment about its origin: what it
/// passes to the tool) is the law's `wrench` input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Sensor {
    /// The sensor frame in the controlled frame, `X_ES`; default: the controlled frame.
    #[serde(default)]
    pub pose: Option<Pose>,
    /// The reading with nothing beyond the sensor \[N, N·m\], its axes, linear first: a number
    /// or six; default 0.
    #[serde(default = "zero")]
    pub offset: Gain,
    /// The tool whose weight the reading holds; default `"none"`.
    #[serde(default)]
    pub tool: Option<Tool>,
}

/// An admittance on SE(3) from the measured wrench (through a wrist `sensor` if given): per
/// axis `m δẍ + d δẋ + k δx = w`, `w` the wrench the environment exerts on the tool, the
/// displaced reference tracked by the law's spring (the inner impedance).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SensorAdmittance {
    /// Virtual mass per axis \[kg, kg·m²\], > 0, linear first: a number or six.
    pub mass: Gain,
    /// Stiffness per axis \[N/m, N·m/rad\], ≥ 0: a number or six; default 0 (no spring back).
    #[serde(default = "zero")]
    pub stiffness: Gain,
    /// Damping ratio per axis, `d = 2 ζ √(k m)`: a number or six; default 1 (needs a stiffness;
    /// an axis without one needs `damping`).
    #[serde(default = "one")]
    pub damping_ratio: Gain,
    /// Damping per axis \[N·s/m, N·m·s/rad\] instead of the ratio: a number or six.
    #[serde(default)]
    pub damping: Option<Gain>,
    /// The axes of mass, damping and stiffness: `"tip"` (the desired frame's, the default),
    /// `"base"` or a user frame (as `stiffness_frame`).
    #[serde(default)]
    pub frame: Option<Axes>,
    /// The wrist sensor; default none (the `wrench` input is then what the tool exerts, world
    /// axes, moment about the controlled frame).
    #[serde(default)]
    pub sensor: Option<Sensor>,
    /// Where the admittance reads the wrench: `"sensor"` (the law's `wrench` input, through
    /// `sensor` if given; the default) or `"observer"` (the supervision's contact observer, its
    /// estimate of the step before — for a robot without a wrist sensor; needs a `supervision`
    /// with an `observer` of the law's frame, and no `sensor`).
    #[serde(default = "sensor")]
    pub force_source: Source,
}

impl SensorAdmittance {
    /// An admittance of virtual mass `mass` and stiffness `stiffness`, critically damped.
    #[must_use]
    pub fn new(mass: impl Into<Gain>, stiffness: impl Into<Gain>) -> Self {
        SensorAdmittance {
            mass: mass.into(),
            stiffness: stiffness.into(),
            damping_ratio: one(),
            damping: None,
            frame: None,
            sensor: None,
            force_source: sensor(),
        }
    }

    /// The admittance it describes.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for bad values or an axis without stiffness and without a
    /// given damping; as [`SpatialAdmittance::new`] and [`WristSensor::new`].
    pub fn build(&self) -> Result<WristAdmittance> {
        let m = self.mass.diagonal::<6>("admittance.mass")?;
        let k = self.stiffness.diagonal::<6>("admittance.stiffness")?;
        let d = match &self.damping {
            Some(d) => d.diagonal::<6>("admittance.damping")?,
            None => {
                let zeta = self
                    .damping_ratio
                    .diagonal::<6>("admittance.damping_ratio")?;
                crate::valid::check_gains("admittance.damping_ratio", zeta.iter())?;
                if k.iter()
                    .zip(zeta.iter())
                    .any(|(k, z)| *k == 0.0 && *z > 0.0)
                {
                    return Err(Error::InvalidParameter {
                        what: "admittance.damping",
                        reason: "an axis without stiffness has no damping ratio: give its `damping` [N·s/m, N·m·s/rad]",
                    });
                }
                SpatialAdmittance::critical(&m, &k, &zeta)
            }
        };
        let frame = match &self.frame {
            Some(a) => a.resolve().map_err(|e| e.named("admittance.frame"))?,
            None => StiffnessFrame::Tip,
        };
        let admittance = SpatialAdmittance::new(frame, m, d, k)?;
        let sensor = self.sensor.as_ref().map(Sensor::build).transpose()?;
        let source = match self.force_source {
            Source::Sensor => ForceSource::Sensor,
            Source::Observer => ForceSource::Observer,
        };
        WristAdmittance::new(sensor, admittance).with_source(source)
    }

    /// The description of `a` (its damping given per axis).
    #[must_use]
    pub fn of(a: &WristAdmittance) -> SensorAdmittance {
        let (frame, m, d, k) = a.admittance.gains();
        SensorAdmittance {
            mass: Gain::of_slice(m.as_slice()),
            stiffness: Gain::of_slice(k.as_slice()),
            damping_ratio: one(),
            damping: Some(Gain::of_slice(d.as_slice())),
            frame: Some(Axes::of(frame)),
            sensor: a.sensor.as_ref().map(Sensor::of),
            force_source: match a.source() {
                ForceSource::Sensor => Source::Sensor,
                ForceSource::Observer => Source::Observer,
            },
        }
    }
}

impl Sensor {
    fn build(&self) -> Result<WristSensor> {
        let pose = match &self.pose {
            Some(p) => p.resolve("sensor.pose")?,
            None => nalgebra::Isometry3::identity(),
        };
        let tool = match &self.tool {
            None | Some(Tool::Named(ToolName::None)) => ToolWeight::None,
            Some(Tool::Named(ToolName::Payload)) => ToolWeight::Payload,
            Some(Tool::Named(ToolName::Body)) => ToolWeight::Body,
            Some(Tool::Point { mass, com }) => ToolWeight::Point {
                mass: *mass,
                com: Vector3::from(*com),
            },
        };
        WristSensor::new(pose, self.offset.diagonal::<6>("sensor.offset")?, tool)
    }

    fn of(s: &WristSensor) -> Sensor {
        Sensor {
            pose: Some(Pose::of(&s.pose)),
            offset: Gain::of_slice(s.offset.as_slice()),
            tool: Some(match s.tool {
                ToolWeight::None => Tool::Named(ToolName::None),
                ToolWeight::Payload => Tool::Named(ToolName::Payload),
                ToolWeight::Body => Tool::Named(ToolName::Body),
                ToolWeight::Point { mass, com } => Tool::Point {
                    mass,
                    com: [com.x, com.y, com.z],
                },
            }),
        }
    }
}
