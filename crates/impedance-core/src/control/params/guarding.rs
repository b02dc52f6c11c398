//! What every single-arm law's guard holds, as its description writes it — the safety limits,
//! the friction compensation and the joint-limit avoidance — once for all the laws: the three
//! fields ([`guard_fields!`]), building them into the law's guard, describing them, and taking
//! them at run time.

use super::{Friction, LimitAvoidance, Limits};
use crate::control::law::Guarded;
use crate::control::Guard;
use crate::error::Result;
use crate::model::Model;

/// A description struct with the guard's three fields appended: `limits`, `friction`,
/// `limit_avoidance` (each optional; the doc of each is here, once).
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
        }
    };
}
pub(crate) use guard_fields;

/// Build the described `limits`, `friction` and `limit_avoidance` into `law`'s guard (the
/// ones not given keep the law's defaults).
///
/// # Errors
/// As each piece's `build`.
pub(crate) fn build<L: Guarded>(
    law: &mut L,
    model: &Model,
    limits: &Option<Limits>,
    friction: &Option<Friction>,
    avoidance: &Option<LimitAvoidance>,
) -> Result<()> {
    let guard = law.guard().0;
    if let Some(l) = limits {
        guard.set_limits(l.build(model)?);
    }
    if let Some(f) = friction {
        guard.set_friction(Some(f.build(model)?));
    }
    if let Some(a) = avoidance {
        guard.set_limit_avoidance(Some(a.build(model)?));
    }
    Ok(())
}

/// The description of `law`'s guard's three pieces (the limits always given).
pub(crate) fn describe<L: Guarded>(
    law: &L,
) -> (Option<Limits>, Option<Friction>, Option<LimitAvoidance>) {
    let guard: &Guard = law.guard_ref();
    (
        Some(Limits::of(guard.limits())),
        guard.friction().map(Friction::of),
        guard.limit_avoidance().map(LimitAvoidance::of),
    )
}

/// At run time: `law`'s guard takes `next`'s three pieces (checked when `next` was built; the
/// rate-limit history is kept).
pub(crate) fn take<L: Guarded>(law: &mut L, next: &L) {
    let from = next.guard_ref();
    let (limits, friction, avoidance) = (
        *from.limits(),
        from.friction().copied(),
        from.limit_avoidance().copied(),
    );
    let guard = law.guard().0;
    guard.set_limits(limits);
    guard.set_friction(friction);
    guard.set_limit_avoidance(avoidance);
}
