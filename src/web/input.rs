//! Values from JS, checked before anything is copied: numbers, poses, obstacle triples.

use js_sys::{Array, Float32Array};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use super::js;
use crate::error::{finite, Error};
use crate::geometry::Circle;
use crate::geometry::DOF;

/// Values of a `Float32Array` or an array (elements as JS numbers; non-numbers become NaN and
/// fail later checks), at most `max` of them, checked before anything is copied.
pub(super) fn f32s(value: &JsValue, what: &str, max: usize) -> Result<Vec<f32>, JsError> {
    let array = if let Some(a) = value.dyn_ref::<Float32Array>() {
        a.clone()
    } else if Array::is_array(value) {
        let len = value.unchecked_ref::<Array>().length() as usize;
        if len > max {
            return Err(JsError::new(&format!(
                "{what}: at most {max} values allowed, found {len}"
            )));
        }
        Float32Array::new(value)
    } else {
        return Err(JsError::new(&format!(
            "{what} must be a Float32Array or an array of numbers, found {}",
            type_name(value)
        )));
    };
    let len = array.length() as usize;
    if len > max {
        return Err(JsError::new(&format!(
            "{what}: at most {max} values allowed, found {len}"
        )));
    }
    Ok(array.to_vec())
}

/// A short description of a JS value's type for error messages.
pub(super) fn type_name(value: &JsValue) -> String {
    match value.js_typeof().as_string().as_deref() {
        Some("object") if value.is_null() => "null".to_owned(),
        Some("object") if Array::is_array(value) => "an array".to_owned(),
        Some(t) => t.to_owned(),
        None => "a value of unknown type".to_owned(),
    }
}

pub(super) fn triples(circles: &[Circle]) -> Vec<f32> {
    circles
        .iter()
        .flat_map(|c| [c.center.x, c.center.y, c.radius])
        .collect()
}

/// `DOF` angles from JS (`what` names them in the error), or a length error.
pub(super) fn pose_of(what: &'static str, angles: &[f32]) -> Result<[f32; DOF], JsError> {
    angles.try_into().map_err(|_| {
        js(Error::BadLength {
            what,
            expected: DOF.to_string(),
            found: angles.len(),
        })
    })
}

/// [`pose_of`] of `angles` (`what`: their name), each angle finite (`one`: an angle's name).
pub(super) fn finite_pose(
    what: &'static str,
    one: &'static str,
    angles: &[f32],
) -> Result<[f32; DOF], JsError> {
    let theta = pose_of(what, angles)?;
    for v in theta {
        finite(one, v).map_err(js)?;
    }
    Ok(theta)
}
