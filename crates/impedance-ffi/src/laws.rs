//! The functions every law of the ABI has, defined once for all of them: `imp_<law>_new`
//! (from its parameters by name, JSON), `_params`, `_set_params` (run-time changes by name),
//! `_free`, `_update`, `_set_reference`, `_feed_reference`, `_stop`, `_set_payload` and
//! `_reset`, each a call into the generic body in `handle.rs`. A law's own
//! file holds only what is truly its own: its opaque handle, its C reference and how that
//! converts ([`CReference`]), and its typed run-time setters.
//!
//! cbindgen does not expand macros, so the header's declarations of these functions are
//! written from [`ABI_LAWS`] by [`c_prototypes`] (the header test puts them in and checks them).

use crate::adaptive::{ImpAdaptiveForce, ImpForceReference};
use crate::cartesian::{ImpCartesian, ImpPoseReference};
use crate::handle::{self, LawHandle};
use crate::hogan::{ImpHogan, ImpHoganReference};
use crate::joint::{ImpJointPid, ImpJointReference};
use crate::model::{free, ImpModel};
use crate::runtime::ImpPayload;
use crate::status::{FfiResult, ImpStatus};
use crate::types::{ImpState, ImpTorqueParts};
use impedance_core::control::{
    AdaptiveForceTracking, CartesianImpedance, HoganImpedance, JointPid,
};
use std::ffi::c_char;

/// A law's reference as C passes it, and the core's reference it converts to.
pub(crate) trait CReference {
    /// The core's reference.
    type Core;
    /// The conversion (it checks what the core's screen does not: pointers, lengths).
    ///
    /// # Safety
    /// Any arrays the struct points to valid as documented.
    unsafe fn to_core(&self) -> FfiResult<Self::Core>;
}

/// One law of the ABI, as the header's declarations name it.
#[derive(Debug, Clone, Copy)]
pub struct AbiLaw {
    /// `imp_<prefix>_…`.
    pub prefix: &'static str,
    /// The opaque handle's C type.
    pub handle: &'static str,
    /// The reference's C type.
    pub reference: &'static str,
    /// What it is, for the comments.
    pub what: &'static str,
}

macro_rules! law_abi {
    ($($prefix:ident: $handle:ident($law:ty), $reference:ty, $what:literal;)*) => {
        $(
            impl handle::FfiLaw for $handle {
                type Law = $law;
                type CReference = $reference;
                fn wrap(handle: LawHandle<$law>) -> Self {
                    $handle(handle)
                }
                fn handle(&mut self) -> &mut LawHandle<$law> {
                    &mut self.0
                }
                fn handle_ref(&self) -> &LawHandle<$law> {
                    &self.0
                }
                fn reference(
                    r: &$reference,
                ) -> FfiResult<<$law as impedance_core::control::ControlLaw>::Reference> {
                    // SAFETY: the caller of the exported function passes a valid reference.
                    unsafe { r.to_core() }
                }
            }
            paste::paste! {
                #[doc = concat!("Build ", $what, " from its parameters as JSON (see the header).")]
                #[no_mangle]
                pub unsafe extern "C" fn [<imp_ $prefix _new>](
                    model: *const ImpModel,
                    params_json: *const c_char,
                    out: *mut *mut $handle,
                ) -> ImpStatus {
                    handle::new(model, params_json, out)
                }
                #[doc = concat!("The parameters of ", $what, " as JSON (see the header).")]
                #[no_mangle]
                pub unsafe extern "C" fn [<imp_ $prefix _params>](
                    law: *const $handle,
                    buf: *mut c_char,
                    cap: usize,
                    len: *mut usize,
                ) -> ImpStatus {
                    handle::params(law, buf, cap, len)
                }
                #[doc = concat!("Change the running ", $what, " by name, JSON (see the header).")]
                #[no_mangle]
                pub unsafe extern "C" fn [<imp_ $prefix _set_params>](
                    law: *mut $handle,
                    changes_json: *const c_char,
                ) -> ImpStatus {
                    handle::set_params(law, changes_json)
                }
                #[doc = concat!("Free ", $what, " (see the header).")]
                #[no_mangle]
                pub unsafe extern "C" fn [<imp_ $prefix _free>](law: *mut $handle) {
                    free(law);
                }
                #[doc = concat!("One control period of ", $what, " (see the header).")]
                #[no_mangle]
                pub unsafe extern "C" fn [<imp_ $prefix _update>](
                    law: *mut $handle,
                    state: *const ImpState,
                    reference: *const $reference,
                    dt: f64,
                    tau: *mut f64,
                    tau_len: usize,
                    parts: *mut ImpTorqueParts,
                ) -> ImpStatus {
                    handle::update(law, state, reference, dt, tau, tau_len, parts)
                }
                #[doc = concat!("Set the reference of ", $what, " (see the header).")]
                #[no_mangle]
                pub unsafe extern "C" fn [<imp_ $prefix _set_reference>](
                    law: *mut $handle,
                    reference: *const $reference,
                ) -> ImpStatus {
                    handle::set_reference(law, reference)
                }
                #[doc = concat!("Attach a payload to ", $what, " (see the header).")]
                #[no_mangle]
                pub unsafe extern "C" fn [<imp_ $prefix _set_payload>](
                    law: *mut $handle,
                    payload: *const ImpPayload,
                ) -> ImpStatus {
                    handle::set_payload(law, payload)
                }
                #[doc = concat!("A new reference for ", $what, "'s watchdog (see the header).")]
                #[no_mangle]
                pub unsafe extern "C" fn [<imp_ $prefix _feed_reference>](law: *mut $handle) -> ImpStatus {
                    handle::feed_reference(law)
                }
                #[doc = concat!("Begin the supervised stop of ", $what, " (see the header).")]
                #[no_mangle]
                pub unsafe extern "C" fn [<imp_ $prefix _stop>](law: *mut $handle) -> ImpStatus {
                    handle::stop(law)
                }
                #[doc = concat!("Reset ", $what, " (see the header).")]
                #[no_mangle]
                pub unsafe extern "C" fn [<imp_ $prefix _reset>](law: *mut $handle) -> ImpStatus {
                    handle::reset(law)
                }
            }
        )*
        /// The laws of the ABI (what [`c_prototypes`] declares).
        pub const ABI_LAWS: &[AbiLaw] = &[$(AbiLaw {
            prefix: stringify!($prefix),
            handle: stringify!($handle),
            reference: stringify!($reference),
            what: $what,
        }),*];
    };
}

law_abi! {
    cartesian: ImpCartesian(CartesianImpedance), ImpPoseReference, "an S0 law";
    hogan: ImpHogan(HoganImpedance), ImpHoganReference, "an S1 law";
    joint_pid: ImpJointPid(JointPid), ImpJointReference, "a joint PID";
    adaptive_force: ImpAdaptiveForce(AdaptiveForceTracking), ImpForceReference, "an S4 law";
}

/// The common functions, as `(comment, declaration)` templates: `{p}` the prefix, `{H}` the
/// handle, `{R}` the reference, `{w}` what the law is.
const TEMPLATES: [(&str, &str); 10] = [
    (
        "Build {w} for `model` (copied) from its parameters, a JSON object (UTF-8,\n\
         NUL-terminated): the keys, units and defaults are in the parameter list below and\n\
         `impedance describe <law>`; an unknown or missing key or a bad value is\n\
         IMP_STATUS_INVALID_ARGUMENT naming it. `*out` is freed with imp_{p}_free. Parsing\n\
         allocates: build before the control loop.",
        "ImpStatus imp_{p}_new(const struct ImpModel *model, const char *params_json, struct {H} **out);",
    ),
    (
        "The law's parameters now (with its run-time changes) as the JSON object imp_{p}_new\n\
         takes back, NUL-terminated, into `buf` (`cap` bytes); `*len` <- its length without\n\
         the NUL, whatever `cap` is (pass `buf` NULL and `cap` 0 to ask for it).",
        "ImpStatus imp_{p}_params(const struct {H} *law, char *buf, size_t cap, size_t *len);",
    ),
    (
        "Change the running law by name: `changes_json` is a JSON object of some of its\n\
         parameters (the keys marked run-time in the parameter list below), each replacing its\n\
         value in imp_{p}_params; each change goes through the law's own run-time change (a\n\
         stiffness paid by the tank, a posture moved, the limits replaced) and the law keeps its\n\
         state. A key only construction sets, an unknown key or a bad value is\n\
         IMP_STATUS_INVALID_ARGUMENT naming it, and nothing changes. Parsing allocates: call it\n\
         between control periods (the typed setters, imp_cartesian_set_stiffness and the like,\n\
         do not allocate).",
        "ImpStatus imp_{p}_set_params(struct {H} *law, const char *changes_json);",
    ),
    (
        "Free the law (NULL is a no-op); not used afterwards.",
        "void imp_{p}_free(struct {H} *law);",
    ),
    (
        "One control period: `tau` (`tau_len` = nv) <- the commanded torque towards `reference`\n\
         (NULL: the one set by imp_{p}_set_reference), `*parts` <- its parts (if `parts` is\n\
         not NULL). Allocation-free.",
        "ImpStatus imp_{p}_update(struct {H} *law, const struct ImpState *state, const struct {R} *reference, double dt, double *tau, size_t tau_len, struct ImpTorqueParts *parts);",
    ),
    (
        "Set the reference of the updates that are given none (a reference given to an update\n\
         is used for that update only); it also feeds the supervision's watchdog, as\n\
         imp_{p}_feed_reference does.",
        "ImpStatus imp_{p}_set_reference(struct {H} *law, const struct {R} *reference);",
    ),
    (
        "A new reference has arrived (for a caller that passes each period's reference to\n\
         imp_{p}_update): the watchdog of the law's `supervision` starts its clock again;\n\
         nothing without a supervision. Allocation-free.",
        "ImpStatus imp_{p}_feed_reference(struct {H} *law);",
    ),
    (
        "Begin the damping-only stop of the law's `supervision` now (the updates' flags then\n\
         say `stopping`, and `stopped` once the arm is at rest); IMP_STATUS_INVALID_ARGUMENT\n\
         if the law has no supervision. imp_{p}_reset ends the stop.",
        "ImpStatus imp_{p}_stop(struct {H} *law);",
    ),
    (
        "Attach a payload to the law's model (NULL: remove it); in gravity compensation unless\n\
         `firmware_compensates_gravity`.",
        "ImpStatus imp_{p}_set_payload(struct {H} *law, const struct ImpPayload *payload);",
    ),
    (
        "Forget the law's memory (filters, tank level, integrals, rate-limit history).",
        "ImpStatus imp_{p}_reset(struct {H} *law);",
    ),
];

/// The C declarations of every law's common functions, for the header (inside its own
/// include guard and `extern "C"`).
#[must_use]
pub fn c_prototypes() -> String {
    let mut out = String::from(
        "\n/* The functions every law has (one macro makes them for every law in\n \
         * crates/impedance-ffi/src/laws.rs; the header test writes these declarations). */\n\
         #ifndef IMPEDANCE_LAWS_H\n#define IMPEDANCE_LAWS_H\n#ifdef __cplusplus\nextern \"C\" {\n#endif\n",
    );
    for law in ABI_LAWS {
        out.push_str(&format!("\n/* {} ({}) */\n", law.handle, law.what));
        for (comment, declaration) in TEMPLATES {
            let fill = |t: &str| {
                t.replace("{p}", law.prefix)
                    .replace("{H}", law.handle)
                    .replace("{R}", law.reference)
                    .replace("{w}", law.what)
            };
            for line in fill(comment).lines() {
                out.push_str("// ");
                out.push_str(line.trim_start());
                out.push('\n');
            }
            out.push_str(&fill(declaration));
            out.push_str("\n\n");
        }
    }
    out.push_str(
        "#ifdef __cplusplus\n}  // extern \"C\"\n#endif\n#endif  /* IMPEDANCE_LAWS_H */\n",
    );
    out
}
