//! What every single-arm law's guard holds, as its description writes it — the safety limits,
//! the friction compensation, the joint-limit avoidance and the supervision — once for all the
//! laws: the four fields ([`guard_fields!`]), building them into the law's guard, describing
//! them, and taking them at run time.

use super::{Friction, LimitAvoidance, Limits, Supervision};
use crate::control::law::Guarded;
use crate::control::Guard;
use crate::error::Result;
use crate::model::Model;

/// A description struct with the guard's four fields appended: `limits`, `friction`,
/// `limit_avoidance`, `supervision` (each optional; the doc of each is here, once), and its
/// [`GuardParams`].
macro_rules! guard_fields {
    ($(#[$meta:meta])* pub struct $name:ident { $($body:tt)* }) => {
        $(#[$meta])*
        pub struct $name {
            $($body)*
            /// Safety limits; default: the model's effort limits.
            #[serde(default)]
            pub limits: Option<super::Limits>,
            /// Joint friction compensation (an object; `{}`: the URDF's friction); default none.
            #[serde(default)]
            pub friction: Option<super::Friction>,
            /// Joint-limit avoidance (an object; `{}`: the defaults); default none.
            #[serde(default)]
            pub limit_avoidance: Option<super::LimitAvoidance>,
            /// Supervision: contact observer, reactions, watchdog, stop (an object); default
            /// none.
            #[serde(default)]
            pub supervision: Option<super::Supervision>,
        }

        impl super::guarding::GuardParams for $name {
            fn guard_params(&self) -> super::guarding::GuardFields<'_> {
                super::guarding::GuardFields {
                    limits: &self.limits,
                    friction: &self.friction,
                    limit_avoidance: &self.limit_avoidance,
                    supervision: &self.supervision,
                }
            }
        }
    };
}

/// The guard's four fields of a description.
pub(crate) struct GuardFields<'a> {
    pub limits: &'a Option<Limits>,
    pub friction: &'a Option<Friction>,
    pub limit_avoidance: &'a Option<LimitAvoidance>,
    pub supervision: &'a Option<Supervision>,
}

/// A description made by [`guard_fields!`].
pub(crate) trait GuardParams {
    /// Its guard's four fields.
    fn guard_params(&self) -> GuardFields<'_>;
}
pub(crate) use guard_fields;

/// Build the described `limits`, `friction`, `limit_avoidance` and `supervision` of `p` into
/// `law`'s guard (the ones not given keep the law's defaults).
///
/// # Errors
/// As each piece's `build`.
pub(crate) fn build<L: Guarded>(law: &mut L, model: &Model, p: &impl GuardParams) -> Result<()> {
    let p = p.guard_params();
    let guard = law.guard().0;
    if let Some(l) = p.limits {
        guard.set_limits(l.build(model)?);
    }
    if let Some(f) = p.friction {
        guard.set_friction(Some(f.build(model)?));
    }
    if let Some(a) = p.limit_avoidance {
        guard.set_limit_avoidance(Some(a.build(model)?));
    }
    if let Some(s) = p.supervision {
        guard.set_supervision(Some(s.build(model)?));
    }
    Ok(())
}

/// The description of `law`'s guard's four pieces (the limits always given).
pub(crate) type Described = (
    Option<Limits>,
    Option<Friction>,
    Option<LimitAvoidance>,
    Option<Supervision>,
);

/// The description of `law`'s guard's four pieces (the limits always given).
pub(crate) fn describe<L: Guarded>(law: &L) -> Described {
    let guard: &Guard = law.guard_ref();
    (
        Some(Limits::of(guard.limits())),
        guard.friction().map(Friction::of),
        guard.limit_avoidance().map(LimitAvoidance::of),
        guard.supervision().map(Supervision::of),
    )
}

/// At run time: `law`'s guard takes `next`'s four pieces (checked when `next` was built; the
/// rate-limit history is kept, and a supervision of the same setup keeps its state).
pub(crate) fn take<L: Guarded>(law: &mut L, next: &L) {
    let from = next.guard_ref();
    let (limits, friction, avoidance, supervision) = (
        *from.limits(),
        from.friction().copied(),
        from.limit_avoidance().copied(),
        from.supervision().copied(),
    );
    let guard = law.guard().0;
    guard.set_limits(limits);
    guard.set_friction(friction);
    guard.set_limit_avoidance(avoidance);
    guard.set_supervision(supervision);
}
