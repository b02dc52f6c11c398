//! `ImpModel`: a robot model from URDF, with its own workspace for queries.

use crate::status::{ffi_call, FfiError, FfiResult, ImpStatus};
use crate::types::{check_len, deref, deref_mut, slice, slice_mut, ImpPose, IMP_EE_FRAME};
use impedance_core::{frame_placement, gravity, Data, FrameId, Model};
use std::ffi::{c_char, CStr};

/// A robot model (opaque). Laws copy the model they are built from, so a model may be freed
/// once its laws exist.
pub struct ImpModel {
    pub(crate) model: Model,
    pub(crate) data: Data,
}

impl ImpModel {
    pub(crate) fn new(model: Model) -> Self {
        ImpModel {
            data: Data::new(&model),
            model,
        }
    }

    /// Frame `frame` of the model (`IMP_EE_FRAME`: its end effector).
    pub(crate) fn frame(model: &Model, frame: usize) -> FfiResult<FrameId> {
        let id = if frame == IMP_EE_FRAME {
            model.ee_frame()
        } else {
            FrameId(frame)
        };
        model.frame(id)?;
        Ok(id)
    }
}

/// A UTF-8 string from C (null → error naming `what`).
///
/// # Safety
/// `s` null or NUL-terminated.
pub(crate) unsafe fn c_str<'a>(s: *const c_char, what: &str) -> FfiResult<&'a str> {
    if s.is_null() {
        return Err(FfiError::null(what));
    }
    CStr::from_ptr(s)
        .to_str()
        .map_err(|_| FfiError::invalid(format!("`{what}` is not valid UTF-8")))
}

/// An optional UTF-8 string from C (null → `None`).
unsafe fn c_str_opt<'a>(s: *const c_char, what: &str) -> FfiResult<Option<&'a str>> {
    if s.is_null() {
        Ok(None)
    } else {
        c_str(s, what).map(Some)
    }
}

/// Write a new handle into `out` (which must not be null).
pub(crate) unsafe fn give<T>(out: *mut *mut T, value: T) -> FfiResult {
    let slot = deref_mut(out, "out")?;
    *slot = Box::into_raw(Box::new(value));
    Ok(())
}

/// Free a handle made by [`give`] (null is a no-op); a panic while dropping it stays here.
pub(crate) unsafe fn free<T>(handle: *mut T) {
    if !handle.is_null() {
        let boxed = std::panic::AssertUnwindSafe(Box::from_raw(handle));
        let _ = std::panic::catch_unwind(move || drop(boxed));
    }
}

/// Load a model from the URDF file at `path` (at most 16 MiB, a regular file).
/// `ee_frame` names the end-effector link (null: the last link of the chain).
/// On success `*out` is a new model to free with `imp_model_free`.
///
/// # Safety
/// `path` and `ee_frame` (if not null) NUL-terminated; `out` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_model_from_urdf_file(
    path: *const c_char,
    ee_frame: *const c_char,
    out: *mut *mut ImpModel,
) -> ImpStatus {
    ffi_call(|| {
        deref(out.cast_const(), "out")?;
        let path = c_str(path, "path")?;
        let model = Model::from_urdf_file(path, c_str_opt(ee_frame, "ee_frame")?)?;
        give(out, ImpModel::new(model))
    })
}

/// Build a model from `len` bytes of URDF text at `xml` (UTF-8, need not be NUL-terminated).
///
/// # Safety
/// `xml` points to `len` bytes; `ee_frame` null or NUL-terminated; `out` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_model_from_urdf_string(
    xml: *const c_char,
    len: usize,
    ee_frame: *const c_char,
    out: *mut *mut ImpModel,
) -> ImpStatus {
    ffi_call(|| {
        deref(out.cast_const(), "out")?;
        if xml.is_null() {
            return Err(FfiError::null("xml"));
        }
        if len > impedance_core::model::MAX_URDF_BYTES {
            return Err(FfiError::new(
                ImpStatus::Model,
                format!(
                    "the URDF text has {len} bytes, more than the {} allowed",
                    impedance_core::model::MAX_URDF_BYTES
                ),
            ));
        }
        let bytes = std::slice::from_raw_parts(xml.cast::<u8>(), len);
        let text = std::str::from_utf8(bytes)
            .map_err(|_| FfiError::new(ImpStatus::Model, "the URDF text is not valid UTF-8"))?;
        let model = Model::from_urdf_str(text, c_str_opt(ee_frame, "ee_frame")?)?;
        give(out, ImpModel::new(model))
    })
}

/// Free a model (null is a no-op).
///
/// # Safety
/// `model` null or from `imp_model_from_urdf_*`, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn imp_model_free(model: *mut ImpModel) {
    free(model);
}

/// Number of joints of `model` (0 for null).
///
/// # Safety
/// `model` null or valid.
#[no_mangle]
pub unsafe extern "C" fn imp_model_nv(model: *const ImpModel) -> usize {
    model.as_ref().map_or(0, |m| m.model.nv())
}

/// The index of the frame (link) called `name` into `*frame`.
///
/// # Safety
/// `model` valid, `name` NUL-terminated, `frame` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_model_frame(
    model: *const ImpModel,
    name: *const c_char,
    frame: *mut usize,
) -> ImpStatus {
    ffi_call(|| {
        let m = deref(model, "model")?;
        let id = m.model.frame_id(c_str(name, "name")?)?;
        *deref_mut(frame, "frame")? = id.0;
        Ok(())
    })
}

/// The pose `X_WF` of frame `frame` (`IMP_EE_FRAME`: the end effector) at `q` (`nv` numbers).
///
/// # Safety
/// `model` valid, `q` `nv` numbers, `pose` valid.
#[no_mangle]
pub unsafe extern "C" fn imp_model_frame_pose(
    model: *mut ImpModel,
    q: *const f64,
    nv: usize,
    frame: usize,
    pose: *mut ImpPose,
) -> ImpStatus {
    ffi_call(|| {
        let m = deref_mut(model, "model")?;
        let q = slice(q, nv, "q")?;
        let id = ImpModel::frame(&m.model, frame)?;
        let x = frame_placement(&m.model, &mut m.data, q, id)?;
        *deref_mut(pose, "pose")? = ImpPose::from_isometry(&x);
        Ok(())
    })
}

/// The gravity torque `g(q)` into `tau` (`nv` numbers each).
///
/// # Safety
/// `model` valid, `q` and `tau` `nv` numbers.
#[no_mangle]
pub unsafe extern "C" fn imp_model_gravity(
    model: *mut ImpModel,
    q: *const f64,
    tau: *mut f64,
    nv: usize,
) -> ImpStatus {
    ffi_call(|| {
        let m = deref_mut(model, "model")?;
        let q = slice(q, nv, "q")?;
        let out = slice_mut(tau, nv, "tau")?;
        check_len("tau", nv, m.model.nv())?;
        out.copy_from_slice(gravity(&m.model, &mut m.data, q)?);
        Ok(())
    })
}
