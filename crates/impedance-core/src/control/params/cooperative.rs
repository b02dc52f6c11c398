//! The description of paper S3's cooperative impedance of two arms holding an object
//! ([`CooperativeImpedance`]).

use super::parts::{Gain, Limits, Pose};
use super::{Described, Friction, LimitAvoidance, Supervision};
use crate::control::{
    ArmSetup, ClikGains, CooperativeConfig, CooperativeImpedance, DualArm, ImpedanceParams,
    JointPidGains,
};
use crate::error::Result;
use crate::{JointVector, Vector6};
use nalgebra::Vector3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

fn alpha() -> [f64; 2] {
    [1.5, 1.5]
}

fn clik() -> [f64; 4] {
    let c = ClikGains::paper();
    [c.k_pp, c.k_po, c.k_vp, c.k_vo]
}

fn gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

fn on() -> bool {
    true
}

/// Paper S3's cooperative controller: the external impedance of the held object (eq. 22),
/// the internal impedance of each grasp (eq. 24), second-order CLIK and a joint PID per arm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Cooperative {
    /// Each arm's base in the world, `X_WB` (two poses: 4 × 4 transforms, or position and
    /// quaternion).
    pub bases: [Pose; 2],
    /// Each arm's grasp, its end effector in the object frame `X_OE` (two poses).
    pub grasps: [Pose; 2],
    /// Joint PID `K_P` \[N·m/rad\] of both arms: one number or one per joint.
    pub kp: Gain,
    /// Joint PID `K_I` \[N·m/(rad·s)\] of both arms: one number or one per joint.
    pub ki: Gain,
    /// Joint PID `K_D` \[N·m·s/rad\] of both arms: one number or one per joint.
    pub kd: Gain,
    /// Object mass \[kg\].
    pub object_mass: f64,
    /// Object inertia in its own frame \[kg·m²\]: one number, (3,) or 3 × 3.
    pub object_inertia: Gain,
    /// External impedance damping `D_e` \[N·s/m, N·m·s/rad\]: one number or (6,).
    pub external_damping: Gain,
    /// External impedance stiffness `K_e` \[N/m, N·m/rad\]: one number or (6,).
    pub external_stiffness: Gain,
    /// Internal impedance inertia `M_I` \[kg, kg·m²\]: one number or (6,).
    pub internal_mass: Gain,
    /// Internal impedance damping `D_I` \[N·s/m, N·m·s/rad\]: one number or (6,).
    pub internal_damping: Gain,
    /// Internal impedance stiffness `K_I` \[N/m, N·m/rad\]: one number or (6,).
    pub internal_stiffness: Gain,
    /// Inertia scaling `α_p, α_o` (≥ 1) of the external impedance; default S3's 1.5, 1.5.
    #[serde(default = "alpha")]
    pub alpha: [f64; 2],
    /// Anti-windup bound of both PIDs \[N·m\] per joint; default none.
    #[serde(default)]
    pub integral_limit: Option<Gain>,
    /// CLIK gains `k_Pp, k_Po, k_Vp, k_Vo`; default S3's 150, 50, 192, 13.8.
    #[serde(default = "clik")]
    pub clik: [f64; 4],
    /// Gravity in world axes \[m/s²\]; default (0, 0, −9.81).
    #[serde(default = "gravity")]
    pub gravity: [f64; 3],
    /// External (object) impedance on; default on.
    #[serde(default = "on")]
    pub external: bool,
    /// Internal impedance on; default on.
    #[serde(default = "on")]
    pub internal: bool,
    /// Safety limits of arm 1 and arm 2; default: each model's effort limits.
    #[serde(default)]
    pub limits: Option<[Limits; 2]>,
    /// Joint friction compensation of arm 1 and arm 2 (each an object or `null`); default
    /// none.
    #[serde(default)]
    pub friction: Option<[Option<Friction>; 2]>,
    /// Joint-limit avoidance of arm 1 and arm 2 (each an object or `null`); default none.
    #[serde(default)]
    pub limit_avoidance: Option<[Option<LimitAvoidance>; 2]>,
    /// Supervision of arm 1 and arm 2 (each an object or `null`: observer, reactions,
    /// watchdog, stop); the cell stops as one when either arm's stop starts; default none.
    #[serde(default)]
    pub supervision: Option<[Option<Supervision>; 2]>,
}

/// One value per joint of `nv`: the entries of `v` if they all agree across both arms as one
/// number, else `v` itself.
fn gain_of(a: &JointVector, na: usize, b: &JointVector, nb: usize) -> Gain {
    let (a, b) = (&a.as_slice()[..na], &b.as_slice()[..nb]);
    match a.first() {
        Some(x) if a.iter().chain(b).all(|y| y.to_bits() == x.to_bits()) => Gain::Scalar(*x),
        _ => Gain::of_slice(a),
    }
}

impl Described for CooperativeImpedance {
    type Plant = DualArm;
    type Params = Cooperative;
    const KIND: &'static str = "cooperative";

    fn from_params(plant: &DualArm, p: &Cooperative) -> Result<Self> {
        use crate::valid::{check_divisors, check_gains};
        check_divisors("object_mass", [p.object_mass].iter())?;
        for (what, g) in [
            ("internal_mass", &p.internal_mass),
            ("internal_damping", &p.internal_damping),
            ("internal_stiffness", &p.internal_stiffness),
            ("external_damping", &p.external_damping),
            ("external_stiffness", &p.external_stiffness),
        ] {
            let v = g.diagonal::<6>(what)?;
            if what == "internal_mass" {
                check_divisors(what, v.iter())?;
            } else {
                check_gains(what, v.iter())?;
            }
        }
        let internal = ImpedanceParams {
            mass: p.internal_mass.diagonal::<6>("internal_mass")?,
            damping: p.internal_damping.diagonal::<6>("internal_damping")?,
            stiffness: p.internal_stiffness.diagonal::<6>("internal_stiffness")?,
        };
        let [k_pp, k_po, k_vp, k_vo] = p.clik;
        let clik = ClikGains {
            k_pp,
            k_po,
            k_vp,
            k_vo,
            ..ClikGains::paper()
        };
        let setup = |k: usize| -> Result<ArmSetup> {
            let (what_base, what_grasp) = [("bases[0]", "grasps[0]"), ("bases[1]", "grasps[1]")][k];
            let model = &plant.arms[k];
            let nv = model.nv();
            let v = |g: &Gain, what| g.per_joint(what, nv);
            let (kp, ki, kd) = (v(&p.kp, "kp")?, v(&p.ki, "ki")?, v(&p.kd, "kd")?);
            for (what, g) in [("kp", &kp), ("ki", &ki), ("kd", &kd)] {
                check_gains(what, g.as_slice()[..nv].iter())?;
            }
            let mut pid = JointPidGains::new(
                &kp.as_slice()[..nv],
                &ki.as_slice()[..nv],
                &kd.as_slice()[..nv],
            )?;
            if let Some(l) = &p.integral_limit {
                pid = pid.with_integral_limits(&v(l, "integral_limit")?.as_slice()[..nv])?;
            }
            Ok(ArmSetup {
                base: p.bases[k].resolve(what_base)?,
                frame: model.ee_frame(),
                grasp: p.grasps[k].resolve(what_grasp)?,
                pid,
                clik,
                internal,
            })
        };
        let config = CooperativeConfig {
            object_mass: p.object_mass,
            object_inertia: p.object_inertia.square::<3>("object_inertia")?,
            alpha: p.alpha,
            external: ImpedanceParams {
                mass: Vector6::zeros(),
                damping: p.external_damping.diagonal::<6>("external_damping")?,
                stiffness: p.external_stiffness.diagonal::<6>("external_stiffness")?,
            },
            gravity: Vector3::from(p.gravity),
            external_on: p.external,
            internal_on: p.internal,
        };
        crate::error::check_finite("gravity", &p.gravity)?;
        let [a, b] = &plant.arms;
        let mut law = CooperativeImpedance::new([a, b], [setup(0)?, setup(1)?], config)?;
        if let Some([la, lb]) = &p.limits {
            law = law.with_limits([la.build(a)?, lb.build(b)?]);
        }
        if let Some([fa, fb]) = &p.friction {
            let build = |f: &Option<Friction>, m| f.as_ref().map(|f| f.build(m)).transpose();
            law.set_friction([build(fa, a)?, build(fb, b)?]);
        }
        if let Some([la, lb]) = &p.limit_avoidance {
            let build = |l: &Option<LimitAvoidance>, m| l.as_ref().map(|l| l.build(m)).transpose();
            law.set_limit_avoidance([build(la, a)?, build(lb, b)?]);
        }
        if let Some([sa, sb]) = &p.supervision {
            let build = |s: &Option<Supervision>, m| s.as_ref().map(|s| s.build(m)).transpose();
            law.set_supervision([build(sa, a)?, build(sb, b)?]);
        }
        Ok(law)
    }

    fn params(&self) -> Cooperative {
        let c = self.config();
        let [a, b] = self.setups();
        let (na, nb) = (a.pid.nv(), b.pid.nv());
        let limit = &a.pid.integral_limit.as_slice()[..na];
        let limits = match (self.limits(0), self.limits(1)) {
            (Some(x), Some(y)) => Some([Limits::of(x), Limits::of(y)]),
            _ => None,
        };
        let v6 = |x: &Vector6| Gain::of_slice(x.as_slice());
        Cooperative {
            bases: [Pose::of(&a.base), Pose::of(&b.base)],
            grasps: [Pose::of(&a.grasp), Pose::of(&b.grasp)],
            kp: gain_of(&a.pid.kp, na, &b.pid.kp, nb),
            ki: gain_of(&a.pid.ki, na, &b.pid.ki, nb),
            kd: gain_of(&a.pid.kd, na, &b.pid.kd, nb),
            object_mass: c.object_mass,
            object_inertia: Gain::of_matrix(&c.object_inertia),
            external_damping: v6(&c.external.damping),
            external_stiffness: v6(&c.external.stiffness),
            internal_mass: v6(&a.internal.mass),
            internal_damping: v6(&a.internal.damping),
            internal_stiffness: v6(&a.internal.stiffness),
            alpha: c.alpha,
            integral_limit: limit
                .iter()
                .any(|x| x.is_finite())
                .then(|| gain_of(&a.pid.integral_limit, na, &b.pid.integral_limit, nb)),
            clik: [a.clik.k_pp, a.clik.k_po, a.clik.k_vp, a.clik.k_vo],
            gravity: [c.gravity.x, c.gravity.y, c.gravity.z],
            external: c.external_on,
            internal: c.internal_on,
            limits,
            friction: (self.friction(0).is_some() || self.friction(1).is_some()).then(|| {
                [
                    self.friction(0).map(Friction::of),
                    self.friction(1).map(Friction::of),
                ]
            }),
            limit_avoidance: (self.limit_avoidance(0).is_some()
                || self.limit_avoidance(1).is_some())
            .then(|| {
                [
                    self.limit_avoidance(0).map(LimitAvoidance::of),
                    self.limit_avoidance(1).map(LimitAvoidance::of),
                ]
            }),
            supervision: (self.supervision(0).is_some() || self.supervision(1).is_some()).then(
                || {
                    [
                        self.supervision(0).map(Supervision::of),
                        self.supervision(1).map(Supervision::of),
                    ]
                },
            ),
        }
    }

    super::run_time_fields! {
        Cooperative;
        fixed: bases, grasps, kp, ki, kd, object_mass, object_inertia, external_damping,
            external_stiffness, internal_mass, internal_damping, internal_stiffness, alpha,
            integral_limit, clik, gravity;
        run_time: external, internal, limits, friction, limit_avoidance, supervision;
    }

    fn take_changes(&mut self, next: Self, now: &Cooperative, new: &Cooperative) -> Result<()> {
        if (now.external, now.internal) != (new.external, new.internal) {
            self.set_impedances(new.external, new.internal);
        }
        if now.limit_avoidance != new.limit_avoidance {
            let a = [
                next.limit_avoidance(0).copied(),
                next.limit_avoidance(1).copied(),
            ];
            self.set_limit_avoidance(a);
        }
        if now.friction != new.friction {
            self.set_friction([next.friction(0).copied(), next.friction(1).copied()]);
        }
        if now.supervision != new.supervision {
            let s = [next.supervision(0).copied(), next.supervision(1).copied()];
            self.set_supervision(s);
        }
        if let (true, Some(a), Some(b)) = (now.limits != new.limits, next.limits(0), next.limits(1))
        {
            self.set_limits([*a, *b]);
        }
        Ok(())
    }
}
