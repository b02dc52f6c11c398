//! The one generic handle every law of the ABI is: model, workspace, law, reused output and
//! the current reference. Each `imp_<law>_*` function is a thin call into it, so the ABI has
//! one update path (through [`ControlLaw::update_into`], the core's one safety path).

use crate::model::{c_str, give, ImpModel};
use crate::status::{FfiError, FfiResult, ImpStatus};
use crate::types::{check_len, deref, slice_mut, ImpState, ImpTorqueParts};
use impedance_core::control::params::Described;
use impedance_core::control::{ControlLaw, LawOutput};
use impedance_core::{Data, Model};
use impedance_sim::law_params;
use std::ffi::c_char;

/// A single-arm law with everything one step needs.
pub(crate) struct LawHandle<L: ControlLaw<Plant = Model>> {
    pub(crate) model: Model,
    pub(crate) data: Data,
    pub(crate) law: L,
    out: L::Output,
    reference: Option<L::Reference>,
}

impl<L: ControlLaw<Plant = Model>> LawHandle<L> {
    /// `law` on its own copy of `model`.
    pub(crate) fn new(model: &Model, law: L) -> Self {
        LawHandle {
            data: Data::new(model),
            out: law.blank_output(model),
            model: model.clone(),
            law,
            reference: None,
        }
    }

    /// Replace the reference the next updates use.
    pub(crate) fn set_reference(&mut self, reference: L::Reference) {
        self.reference = Some(reference);
    }

    /// One step towards `reference`, or without one towards the reference last given to
    /// [`set_reference`](Self::set_reference): screen, law, safety layer; `tau` ← the
    /// commanded torque (`tau_len == nv`),
    /// `*parts` ← its parts if `parts` is not null. Nothing is allocated on success; on an
    /// error the law's state is as the core leaves it and `tau` is untouched.
    ///
    /// # Safety
    /// `state` valid with `nv`-long arrays, `tau` `tau_len` writable numbers, `parts` null
    /// or valid.
    pub(crate) unsafe fn update(
        &mut self,
        state: *const ImpState,
        reference: Option<&L::Reference>,
        dt: f64,
        tau: *mut f64,
        tau_len: usize,
        parts: *mut ImpTorqueParts,
    ) -> FfiResult {
        let state = deref(state, "state")?.robot_state()?;
        check_len("tau", tau_len, self.model.nv())?;
        let tau = slice_mut(tau, tau_len, "tau")?;
        let current = match reference {
            Some(r) => r,
            None => self.reference.as_ref().ok_or_else(no_reference)?,
        };
        self.law.update_into(
            &self.model,
            &mut self.data,
            &state,
            current,
            dt,
            &mut self.out,
        )?;
        let torque = self
            .out
            .torques()
            .first()
            .ok_or_else(|| FfiError::new(ImpStatus::Internal, "the law returned no torque"))?;
        for (t, x) in tau.iter_mut().zip(torque.tau()) {
            *t = *x;
        }
        if let Some(p) = parts.as_mut() {
            p.write(torque);
        }
        Ok(())
    }

    /// The law's output of the last successful step.
    pub(crate) fn output(&self) -> &L::Output {
        &self.out
    }
}

fn no_reference() -> FfiError {
    FfiError::invalid("no reference: pass one to *_update or set one with *_set_reference first")
}

/// An opaque law type of the ABI: its handle and how its C reference converts. The
/// `imp_<law>_new` / `_params` / `_update` / `_set_reference` / `_set_payload` / `_reset`
/// functions are one line each into the generic bodies below.
pub(crate) trait FfiLaw: Sized {
    /// The core law, built from its description.
    type Law: ControlLaw<Plant = Model> + Described<Plant = Model>;
    /// The reference as C passes it.
    type CReference;
    /// The opaque handle around a law handle.
    fn wrap(handle: LawHandle<Self::Law>) -> Self;
    /// The handle.
    fn handle(&mut self) -> &mut LawHandle<Self::Law>;
    /// The handle, to read.
    fn handle_ref(&self) -> &LawHandle<Self::Law>;
    /// The core's reference from C's.
    fn reference(r: &Self::CReference) -> FfiResult<<Self::Law as ControlLaw>::Reference>;
}

/// The body of every `imp_<law>_new`: the law for `model` (copied) from its description as
/// a JSON object (`params_json`; the keys are the core's description of the law, as
/// `impedance describe <law>` and the header's parameter list show them).
///
/// # Safety
/// `model`, `params_json` (NUL-terminated) and `out` valid.
pub(crate) unsafe fn new<H: FfiLaw>(
    model: *const ImpModel,
    params_json: *const c_char,
    out: *mut *mut H,
) -> ImpStatus {
    crate::status::ffi_call(|| {
        deref(out.cast_const(), "out")?;
        let model = deref(model, "model")?;
        let json = c_str(params_json, "params_json")?;
        let params: <H::Law as Described>::Params =
            law_params::from_json(json).map_err(|e| FfiError::invalid(e.to_string()))?;
        let law = H::Law::from_params(&model.model, &params).map_err(core_error::<H>)?;
        give(out, H::wrap(LawHandle::new(&model.model, law)))
    })
}

/// A core error about a field of `H`'s description, with the field's doc (units).
fn core_error<H: FfiLaw>(e: impedance_core::Error) -> FfiError {
    let fields = law_params::fields::<<H::Law as Described>::Params>();
    let note = law_params::annotate(e.to_string(), e.what(), &fields);
    let mut error = FfiError::from(e);
    error.message = note;
    error
}

/// The body of every `imp_<law>_set_params`: the keys of the JSON object `changes_json`
/// replace theirs in the law's description, which the core's `set_params` takes (a changed
/// construction-only key refused by name; nothing changes on an error).
///
/// # Safety
/// `law` and `changes_json` (NUL-terminated) valid.
pub(crate) unsafe fn set_params<H: FfiLaw>(law: *mut H, changes_json: *const c_char) -> ImpStatus {
    crate::status::ffi_call(|| {
        let handle = crate::types::deref_mut(law, "law")?.handle();
        let json = c_str(changes_json, "changes_json")?;
        let params = law_params::with_changes(&handle.law.params(), json)
            .map_err(|e| FfiError::invalid(e.to_string()))?;
        handle
            .law
            .set_params(&handle.model, &params)
            .map_err(core_error::<H>)
    })
}

/// The body of every `imp_<law>_params`: the law's description now (with its run-time
/// changes) as JSON (`+∞` as `null`), NUL-terminated, into `buf` of `cap` bytes; `*len` ←
/// its length without the NUL whatever `cap` is (`buf` null and `cap` 0 to ask).
///
/// # Safety
/// `law` and `len` valid, `buf` null or `cap` writable bytes.
pub(crate) unsafe fn params<H: FfiLaw>(
    law: *const H,
    buf: *mut c_char,
    cap: usize,
    len: *mut usize,
) -> ImpStatus {
    crate::status::ffi_call(|| {
        let handle = deref(law, "law")?.handle_ref();
        let json = serde_json::to_string(&handle.law.params())
            .map_err(|e| FfiError::new(ImpStatus::Internal, e.to_string()))?;
        *crate::types::deref_mut(len, "len")? = json.len();
        if buf.is_null() && cap == 0 {
            return Ok(());
        }
        if cap <= json.len() {
            return Err(FfiError::invalid(format!(
                "`buf` holds {cap} bytes; the parameters need {} (with the NUL)",
                json.len() + 1
            )));
        }
        if buf.is_null() {
            return Err(FfiError::null("buf"));
        }
        // SAFETY: `buf` is not null and the caller gives `cap` > `json.len()` writable bytes.
        let out = std::slice::from_raw_parts_mut(buf.cast::<u8>(), cap);
        out[..json.len()].copy_from_slice(json.as_bytes());
        out[json.len()] = 0;
        Ok(())
    })
}

/// The body of every `imp_<law>_update`.
///
/// # Safety
/// As the exported functions document.
pub(crate) unsafe fn update<H: FfiLaw>(
    law: *mut H,
    state: *const ImpState,
    reference: *const H::CReference,
    dt: f64,
    tau: *mut f64,
    tau_len: usize,
    parts: *mut ImpTorqueParts,
) -> ImpStatus {
    crate::status::ffi_call(|| {
        let handle = crate::types::deref_mut(law, "law")?.handle();
        match reference.as_ref() {
            Some(r) => {
                let r = H::reference(r)?;
                handle.update(state, Some(&r), dt, tau, tau_len, parts)
            }
            None => handle.update(state, None, dt, tau, tau_len, parts),
        }
    })
}

/// The body of every `imp_<law>_set_reference`.
///
/// # Safety
/// `law` and `reference` null or valid.
pub(crate) unsafe fn set_reference<H: FfiLaw>(
    law: *mut H,
    reference: *const H::CReference,
) -> ImpStatus {
    crate::status::ffi_call(|| {
        let r = H::reference(deref(reference, "reference")?)?;
        let handle = crate::types::deref_mut(law, "law")?.handle();
        handle.set_reference(r);
        handle.law.feed_reference();
        Ok(())
    })
}

/// The body of every `imp_<law>_feed_reference`: the supervision's watchdog clock restarts.
///
/// # Safety
/// `law` null or valid.
pub(crate) unsafe fn feed_reference<H: FfiLaw>(law: *mut H) -> ImpStatus {
    crate::status::ffi_call(|| {
        crate::types::deref_mut(law, "law")?
            .handle()
            .law
            .feed_reference();
        Ok(())
    })
}

/// The body of every `imp_<law>_stop`: the supervision's damping-only stop begins; a law
/// without a supervision is an invalid argument (it has no stop to begin).
///
/// # Safety
/// `law` null or valid.
pub(crate) unsafe fn stop<H: FfiLaw>(law: *mut H) -> ImpStatus {
    crate::status::ffi_call(|| {
        if crate::types::deref_mut(law, "law")?.handle().law.stop() {
            Ok(())
        } else {
            Err(FfiError::invalid(
                "stop: the law has no supervision (set `supervision` in its parameters)",
            ))
        }
    })
}

/// The body of every `imp_<law>_set_payload`.
///
/// # Safety
/// `law` and `payload` null or valid.
pub(crate) unsafe fn set_payload<H: FfiLaw>(
    law: *mut H,
    payload: *const crate::runtime::ImpPayload,
) -> ImpStatus {
    crate::status::ffi_call(|| {
        let handle = crate::types::deref_mut(law, "law")?.handle();
        crate::runtime::set_payload(&mut handle.model, payload.as_ref())
    })
}

/// The body of every `imp_<law>_reset`.
///
/// # Safety
/// `law` null or valid.
pub(crate) unsafe fn reset<H: FfiLaw>(law: *mut H) -> ImpStatus {
    crate::status::ffi_call(|| {
        crate::types::deref_mut(law, "law")?.handle().law.reset();
        Ok(())
    })
}
