//! The batched answers: a heat-map [`Grid`], a solved [`Path`], and [`RefineSteps`].

use wasm_bindgen::prelude::*;

use crate::solve;

/// A heat-map grid: per cell the end-effector error and whether a constraint is violated.
#[wasm_bindgen]
#[derive(Clone, Debug)]
pub struct Grid {
    pub(super) errors: Vec<f32>,
    pub(super) violated: Vec<u8>,
    pub(super) reachable: Vec<u8>,
}

#[wasm_bindgen]
impl Grid {
    /// End-effector error per cell (metres), row-major from `ymin`.
    #[wasm_bindgen(getter)]
    pub fn errors(&self) -> Vec<f32> {
        self.errors.clone()
    }

    /// 1 where the cell's solution violates a joint limit or collides, else 0.
    #[wasm_bindgen(getter)]
    pub fn violated(&self) -> Vec<u8> {
        self.violated.clone()
    }

    /// 1 where the cell's goal is within the arm's reach (the sum of its link lengths), else 0.
    #[wasm_bindgen(getter)]
    pub fn reachable(&self) -> Vec<u8> {
        self.reachable.clone()
    }
}

/// A solved path: per waypoint the angles, the joint change from the previous waypoint, whether
/// a jump there was unavoidable, the end-effector error and whether a constraint is violated.
#[wasm_bindgen]
#[derive(Clone, Debug)]
pub struct Path {
    pub(super) theta: Vec<f32>,
    pub(super) change: Vec<f32>,
    pub(super) unavoidable: Vec<u8>,
    pub(super) errors: Vec<f32>,
    pub(super) violated: Vec<u8>,
}

#[wasm_bindgen]
impl Path {
    /// `T × 3` relative joint angles (radians).
    #[wasm_bindgen(getter)]
    pub fn theta(&self) -> Vec<f32> {
        self.theta.clone()
    }

    /// Per waypoint, the largest joint change from the previous one (radians; 0 at the first).
    #[wasm_bindgen(getter)]
    pub fn change(&self) -> Vec<f32> {
        self.change.clone()
    }

    /// Per waypoint, 1 where a jump (above `ldl_ik::JUMP_RAD`) could not be avoided.
    #[wasm_bindgen(getter)]
    pub fn unavoidable(&self) -> Vec<u8> {
        self.unavoidable.clone()
    }

    /// Per waypoint, the end-effector error (metres).
    #[wasm_bindgen(getter)]
    pub fn errors(&self) -> Vec<f32> {
        self.errors.clone()
    }

    /// Per waypoint, 1 where a constraint is violated.
    #[wasm_bindgen(getter)]
    pub fn violated(&self) -> Vec<u8> {
        self.violated.clone()
    }

    /// How many waypoints the arm reaches with a jump: a joint change above [`Self::jump_rad`].
    #[wasm_bindgen(getter)]
    pub fn jumps(&self) -> usize {
        self.change.iter().filter(|&&c| c > solve::JUMP_RAD).count()
    }

    /// The joint change (radians) above which a step counts as a jump (`ldl_ik::JUMP_RAD`).
    #[wasm_bindgen(getter, js_name = jumpRad)]
    pub fn jump_rad(&self) -> f32 {
        solve::JUMP_RAD
    }
}

/// A refinement step by step ([`Solver::refine_steps`]): per iterate the angles, joint points,
/// end-effector error and the start it belongs to.
#[wasm_bindgen]
#[derive(Clone, Debug)]
pub struct RefineSteps {
    pub(super) theta: Vec<f32>,
    pub(super) points: Vec<f32>,
    pub(super) errors: Vec<f32>,
    pub(super) starts: Vec<String>,
    pub(super) success: bool,
    pub(super) chosen: String,
}

#[wasm_bindgen]
impl RefineSteps {
    /// How many iterates (each start's projected pose, then every accepted step).
    #[wasm_bindgen(getter)]
    pub fn length(&self) -> usize {
        self.errors.len()
    }

    /// `n × 3` relative joint angles (radians).
    #[wasm_bindgen(getter)]
    pub fn theta(&self) -> Vec<f32> {
        self.theta.clone()
    }

    /// `n × 6`: p1, p2 and the end effector of each iterate as `x, y` pairs (metres).
    #[wasm_bindgen(getter)]
    pub fn points(&self) -> Vec<f32> {
        self.points.clone()
    }

    /// Per iterate, the end-effector error (metres).
    #[wasm_bindgen(getter)]
    pub fn errors(&self) -> Vec<f32> {
        self.errors.clone()
    }

    /// Per iterate, the start it refines, readable (`hypothesis 2`, `mirror of hypothesis 2`,
    /// `restart 3`).
    #[wasm_bindgen(getter)]
    pub fn starts(&self) -> Vec<String> {
        self.starts.clone()
    }

    /// Whether the refinement succeeded (within its tolerance, nothing violated).
    #[wasm_bindgen(getter)]
    pub fn success(&self) -> bool {
        self.success
    }

    /// The start of the returned answer (the last one tried, or the best when none succeeded).
    #[wasm_bindgen(getter)]
    pub fn chosen(&self) -> String {
        self.chosen.clone()
    }
}

impl Path {
    /// A solved path's values for JS.
    pub(super) fn from_steps(steps: &[solve::PathStep]) -> Self {
        Path {
            theta: steps.iter().flat_map(|s| s.solution.theta).collect(),
            change: steps.iter().map(|s| s.change).collect(),
            unavoidable: steps.iter().map(|s| u8::from(s.unavoidable)).collect(),
            errors: steps.iter().map(|s| s.solution.outcome.error_m).collect(),
            violated: steps
                .iter()
                .map(|s| u8::from(!s.solution.outcome.violations.none()))
                .collect(),
        }
    }
}
