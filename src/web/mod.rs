//! The wasm facade: the only module that names wasm-bindgen.
//!
//! JS sees a `Solver` (load a model file, run the raw network, solve one goal, or a whole grid of
//! goals in one batch for the page's heat map) and a `Solution` with typed-array getters. Inputs
//! are checked here or in the core; every failure is a `JsError` carrying the core's message.
//!
//! One job a file: `solver` (loading and every way of solving), `facts` (what the model and
//! task are, for the page to show), `solution` (one answer's getters), `outputs` (grids, paths,
//! refinement steps), `input` (checking values from JS) and, with the `trainer` feature,
//! `trainer` (the page's training run).

use glam::Vec2;
use wasm_bindgen::prelude::*;

use crate::error::{finite, Error};
use crate::geometry::segment_clearance;
use crate::geometry::Circle;
use crate::geometry::DOF;
use crate::solve;
use crate::task::INPUT_DIM;

mod facts;
mod input;
mod outputs;
mod poses;
mod solution;
mod solver;
mod teach;
#[cfg(feature = "trainer")]
mod trainer;

pub use outputs::{Grid, Path, RefineSteps};
pub use solution::Solution;
pub use solver::Solver;
#[cfg(feature = "trainer")]
pub use trainer::Trainer;

/// Most rows one call takes: `forward`'s encoded rows, or the cells of `errorGrid` and
/// `solveGrid` (`nx × ny`). 262,144 = 512², 21 MB of input rows; checked before anything is
/// copied or allocated.
pub const MAX_ROWS: usize = 1 << 18;

#[wasm_bindgen(start)]
fn start() {
    console_error_panic_hook::set_once();
}

fn js(e: Error) -> JsError {
    JsError::new(&e.to_string())
}

/// Most rows one call of `forward`, `errorGrid` or `solveGrid` takes ([`MAX_ROWS`]).
#[wasm_bindgen(js_name = maxRows)]
pub fn max_rows() -> usize {
    MAX_ROWS
}

/// Values per encoded row, for JS code that builds rows for `forward`.
#[wasm_bindgen(js_name = inputDim)]
pub fn input_dim() -> usize {
    INPUT_DIM
}

/// Joints of the arm.
#[wasm_bindgen]
pub fn dof() -> usize {
    DOF
}

/// A joint change above this (radians) between two poses is a jump ([`solve::JUMP_RAD`]).
#[wasm_bindgen(js_name = jumpRad)]
pub fn jump_rad() -> f32 {
    solve::JUMP_RAD
}

/// The most any joint turns in one `solveDrag` call that swings ([`solve::SWING_RAD`]).
#[wasm_bindgen(js_name = swingRad)]
pub fn swing_rad() -> f32 {
    solve::SWING_RAD
}

/// Signed clearance (metres) between the capsule of radius `link_radius` around the segment
/// `(ax, ay)`–`(bx, by)` and the circle at `(cx, cy)` of radius `r`: negative where they
/// overlap, zero where they touch (the core's whole-arm check, for drawing and tests).
#[wasm_bindgen(js_name = segmentClearance)]
#[allow(clippy::too_many_arguments)]
pub fn segment_clearance_js(
    ax: f32,
    ay: f32,
    bx: f32,
    by: f32,
    link_radius: f32,
    cx: f32,
    cy: f32,
    r: f32,
) -> Result<f32, JsError> {
    for (what, v) in [("ax", ax), ("ay", ay), ("bx", bx), ("by", by)] {
        finite(what, v).map_err(js)?;
    }
    let link_radius = crate::task::check_link_radius(link_radius).map_err(js)?;
    let circle = Circle::try_new(Vec2::new(cx, cy), r).map_err(js)?;
    Ok(segment_clearance(
        Vec2::new(ax, ay),
        Vec2::new(bx, by),
        link_radius,
        &circle,
    ))
}
