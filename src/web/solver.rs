//! [`Solver`]: a loaded model, and every way JS asks it to solve (one goal, near a previous
//! pose, a drag, a path, a grid, refinement step by step).

use glam::Vec2;
use js_sys::{ArrayBuffer, Uint8Array};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use super::input::{f32s, pose_of, type_name};
use super::outputs::{Grid, Path, RefineSteps};
use super::solution::Solution;
use super::{js, MAX_ROWS};
use crate::error::Error;
use crate::geometry::Circle;
use crate::geometry::DOF;
use crate::network::MAX_FILE_BYTES;
use crate::solve;
use crate::solve::RefineOptions;
use crate::solve::{Solution as CoreSolution, Solver as CoreSolver};
use crate::task::{encode, INPUT_DIM, MAX_OBSTACLES};
use crate::task::{Problem, TaskId};

/// Values `Solver::solve_into` writes: angles, joint points, error, feasible, head.
const INTO_LEN: usize = 3 * DOF + 3;
/// Values per obstacle on the JS side: x, y, r (metres).
const TRIPLE: usize = 3;
/// Largest heat-map side accepted by [`Solver::error_grid`] (cells per axis).
const MAX_GRID_SIDE: u32 = 512;
/// A core path solver: the waypoints and refinement options to one step per waypoint.
pub(super) type PathSolver =
    fn(&CoreSolver, &[Problem], Option<&RefineOptions>) -> crate::Result<Vec<solve::PathStep>>;

/// A loaded model ready to solve its task.
#[wasm_bindgen]
#[derive(Debug)]
pub struct Solver {
    pub(super) inner: CoreSolver,
}

#[wasm_bindgen]
impl Solver {
    /// Loads a model file (a `Uint8Array` or an `ArrayBuffer`): one of ours (self-describing),
    /// or a paper checkpoint with `task` named (a string; omitted, `undefined` or `null` for
    /// none). Any other type is an `Error`.
    #[wasm_bindgen(js_name = fromBytes)]
    pub fn from_bytes(bytes: &JsValue, task: &JsValue) -> Result<Solver, JsError> {
        let task = if task.is_undefined() || task.is_null() {
            None
        } else {
            let name = task.as_string().ok_or_else(|| {
                JsError::new(&format!(
                    "fromBytes: task must be a task name string such as 'p-jl' (or omitted), \
                     found {}",
                    type_name(task)
                ))
            })?;
            Some(name.parse::<TaskId>().map_err(js)?)
        };
        let bytes = if let Some(b) = bytes.dyn_ref::<Uint8Array>() {
            b.clone()
        } else if let Some(b) = bytes.dyn_ref::<ArrayBuffer>() {
            Uint8Array::new(b)
        } else {
            return Err(JsError::new(&format!(
                "fromBytes: bytes must be a Uint8Array or an ArrayBuffer, found {}",
                type_name(bytes)
            )));
        };
        let len = bytes.length() as usize;
        if len > MAX_FILE_BYTES {
            return Err(js(Error::TooLarge {
                what: "model file bytes",
                limit: MAX_FILE_BYTES,
                found: len,
            }));
        }
        let inner = CoreSolver::from_bytes(&bytes.to_vec(), task).map_err(js)?;
        Ok(Solver { inner })
    }

    /// The raw network on `N` encoded 20-value rows (a `Float32Array` or an array of numbers,
    /// `N ≤ maxRows()`): `N × 3` angles (radians), best head per row.
    pub fn forward(&self, rows: &JsValue) -> Result<Vec<f32>, JsError> {
        let rows = f32s(rows, "forward: rows", MAX_ROWS * INPUT_DIM)?;
        self.inner.forward(&rows).map_err(js)
    }

    /// Whether the model file's content matched its recorded checksum (`verified`) or it
    /// records none (`unchecked`: the paper's checkpoints).
    #[wasm_bindgen(getter)]
    pub fn integrity(&self) -> String {
        self.inner.model().integrity().name().to_owned()
    }

    /// Solves one goal (metres) with the given dynamic obstacles (`x, y, r` triples, metres);
    /// a task's static obstacles are its own and are not passed.
    pub fn solve(&self, goal_x: f32, goal_y: f32, obstacles: &[f32]) -> Result<Solution, JsError> {
        let problem = self.problem(goal_x, goal_y, obstacles)?;
        self.solve_problem(&problem)
    }

    /// [`Solver::solve`], then a few numerical refinement steps from the network's hypotheses
    /// (`ldl_ik::refine` with its default budget): near-exact reach, limits and obstacles kept.
    #[wasm_bindgen(js_name = solveRefined)]
    pub fn solve_refined(
        &self,
        goal_x: f32,
        goal_y: f32,
        obstacles: &[f32],
    ) -> Result<Solution, JsError> {
        let problem = self.problem(goal_x, goal_y, obstacles)?;
        let r = self
            .inner
            .solve_refined(&problem, &RefineOptions::default())
            .map_err(js)?;
        Ok(Solution::new(
            self.inner.refined_solution(&r, &problem),
            self.inner.task(),
            &problem,
        ))
    }

    /// [`Solver::solve_refined`] step by step: every Levenberg–Marquardt iterate of every start
    /// it tried (the network's hypotheses best first, their mirrors, then restarts), in order,
    /// with the joint points and error of each, and the start each belongs to.
    #[wasm_bindgen(js_name = refineSteps)]
    pub fn refine_steps(
        &self,
        goal_x: f32,
        goal_y: f32,
        obstacles: &[f32],
    ) -> Result<RefineSteps, JsError> {
        let problem = self.problem(goal_x, goal_y, obstacles)?;
        let (r, iterates) = self
            .inner
            .refine_iterates(&problem, &RefineOptions::default())
            .map_err(js)?;
        let arm = self.inner.arm();
        Ok(RefineSteps {
            theta: iterates.iter().flat_map(|i| i.theta).collect(),
            points: iterates
                .iter()
                .flat_map(|i| arm.joint_positions(&i.theta))
                .flat_map(|p| [p.x, p.y])
                .collect(),
            errors: iterates.iter().map(|i| i.error_m).collect(),
            starts: iterates.iter().map(|i| i.start.to_string()).collect(),
            success: r.success,
            chosen: r.start.to_string(),
        })
    }

    /// End-effector error (metres) of the network's solution for every goal of an `nx × ny` grid
    /// over `[xmin, xmax] × [ymin, ymax]` (cell centres, row-major from `ymin`), in one batch.
    #[wasm_bindgen(js_name = errorGrid)]
    #[allow(clippy::too_many_arguments)]
    pub fn error_grid(
        &self,
        obstacles: &[f32],
        xmin: f32,
        xmax: f32,
        ymin: f32,
        ymax: f32,
        nx: u32,
        ny: u32,
    ) -> Result<Vec<f32>, JsError> {
        let (_, solutions) = self.grid(obstacles, [xmin, xmax, ymin, ymax], nx, ny)?;
        Ok(solutions.iter().map(|s| s.outcome.error_m).collect())
    }

    /// [`Solver::error_grid`] plus, per cell, whether the solution violates a constraint.
    #[wasm_bindgen(js_name = solveGrid)]
    #[allow(clippy::too_many_arguments)]
    pub fn solve_grid(
        &self,
        obstacles: &[f32],
        xmin: f32,
        xmax: f32,
        ymin: f32,
        ymax: f32,
        nx: u32,
        ny: u32,
    ) -> Result<Grid, JsError> {
        let (problems, solutions) = self.grid(obstacles, [xmin, xmax, ymin, ymax], nx, ny)?;
        let reach = self.inner.arm().reach();
        Ok(Grid {
            reachable: problems
                .iter()
                .map(|p| u8::from(p.goal.length() <= reach))
                .collect(),
            errors: solutions.iter().map(|s| s.outcome.error_m).collect(),
            violated: solutions
                .iter()
                .map(|s| u8::from(!s.outcome.violations.none()))
                .collect(),
        })
    }

    /// [`Solver::solve`] preferring the pose nearest to `previous` (3 angles, radians): among
    /// the feasible hypotheses (refined ones too with `refine`), the nearest in joint space;
    /// the best score only if none is feasible. A drag calls this with the last pose, so the
    /// arm does not flip between solution branches.
    #[wasm_bindgen(js_name = solveNear)]
    pub fn solve_near(
        &self,
        goal_x: f32,
        goal_y: f32,
        obstacles: &[f32],
        previous: &[f32],
        refine: bool,
    ) -> Result<Solution, JsError> {
        self.solved_from((goal_x, goal_y), obstacles, previous, refine, None)
    }

    /// `solveNear` for a drag, where the arm moves continuously (the core's `solve_drag`):
    /// where `solveNear`'s answer is a jump away, the arm swings toward it instead, no joint
    /// more than `swingRad` a call (`pick` `swing`, `swing` the change still to go; the other
    /// labels name the answer it swings to). A drag calls this with the last frame's pose, frame
    /// after frame, with `swinging` `true` while the last answer swung (it keeps that pace to the
    /// end), until `swing` is `undefined`.
    #[wasm_bindgen(js_name = solveDrag)]
    pub fn solve_drag(
        &self,
        goal_x: f32,
        goal_y: f32,
        obstacles: &[f32],
        previous: &[f32],
        refine: bool,
        swinging: Option<bool>,
    ) -> Result<Solution, JsError> {
        let swinging = swinging.unwrap_or(false);
        self.solved_from(
            (goal_x, goal_y),
            obstacles,
            previous,
            refine,
            Some(swinging),
        )
    }

    /// The per-goal path without allocation: solves like `solve` (or `solveRefined` with
    /// `refine`, or `solveNear` when `previous` holds 3 angles; empty for none) and writes into
    /// the caller's `out` (at least `Solver.intoLength` values, reused from call to call):
    /// θ0 θ1 θ2, p1 p2 end-effector x y pairs, error (m), feasible (1/0), head.
    #[wasm_bindgen(js_name = solveInto)]
    pub fn solve_into(
        &self,
        goal_x: f32,
        goal_y: f32,
        obstacles: &[f32],
        previous: &[f32],
        refine: bool,
        out: &mut [f32],
    ) -> Result<(), JsError> {
        if out.len() < INTO_LEN {
            return Err(js(Error::BadLength {
                what: "solveInto output",
                expected: format!("at least {INTO_LEN}"),
                found: out.len(),
            }));
        }
        let problem = self.problem(goal_x, goal_y, obstacles)?;
        let options = refine.then(RefineOptions::default);
        let s = match previous.len() {
            0 => match &options {
                None => self.inner.solve(&problem).map_err(js)?,
                Some(o) => {
                    let r = self.inner.solve_refined(&problem, o).map_err(js)?;
                    self.inner.refined_solution(&r, &problem)
                }
            },
            DOF => {
                let prev = [previous[0], previous[1], previous[2]];
                solve::solve_near(&self.inner, &problem, &prev, options.as_ref()).map_err(js)?
            }
            n => {
                return Err(js(Error::BadLength {
                    what: "previous pose",
                    expected: format!("0 or {DOF}"),
                    found: n,
                }))
            }
        };
        out[..DOF].copy_from_slice(&s.theta);
        for (k, p) in s.points.iter().enumerate() {
            out[DOF + 2 * k] = p.x;
            out[DOF + 2 * k + 1] = p.y;
        }
        out[3 * DOF] = s.outcome.error_m;
        out[3 * DOF + 1] = f32::from(u8::from(s.outcome.violations.none()));
        out[3 * DOF + 2] = s.head as f32;
        Ok(())
    }

    /// How many values `solveInto` writes.
    #[wasm_bindgen(getter, js_name = intoLength)]
    pub fn into_length(&self) -> usize {
        INTO_LEN
    }

    /// Solves a path of `T` waypoints in one batch (`ldl_ik::solve_path`): `goals` holds `T`
    /// x, y pairs (metres); `obstacles` holds the same number `K` of dynamic obstacles for
    /// every waypoint, `T × K` x, y, r triples (empty for none); with `refine`, refinement
    /// warm-started along the path. At most `ldl_ik::solve::MAX_WAYPOINTS` waypoints.
    #[wasm_bindgen(js_name = solvePath)]
    pub fn solve_path(
        &self,
        goals: &[f32],
        obstacles: &[f32],
        refine: bool,
    ) -> Result<Path, JsError> {
        self.path_by(solve::solve_path, goals, obstacles, refine)
    }

    /// Every hypothesis the network proposes for one goal, in head order: `heads × 6` values,
    /// each one's p1, p2 and end effector as x, y pairs (metres). The page draws them faintly,
    /// so the solution branches the network sees are visible.
    #[wasm_bindgen(js_name = hypothesisPoints)]
    pub fn hypothesis_points(
        &self,
        goal_x: f32,
        goal_y: f32,
        obstacles: &[f32],
    ) -> Result<Vec<f32>, JsError> {
        let problem = self.problem(goal_x, goal_y, obstacles)?;
        let row = encode(self.inner.task(), &problem).map_err(js)?;
        let raw = self.inner.forward_raw(&row).map_err(js)?;
        let arm = self.inner.arm();
        Ok(raw
            .chunks_exact(DOF)
            .flat_map(|h| arm.joint_positions(&[h[0], h[1], h[2]]))
            .flat_map(|p| [p.x, p.y])
            .collect())
    }
}

impl Solver {
    /// `solvePath`'s arguments checked ([`Solver::waypoints`]), solved by `how`
    /// ([`solve::solve_path`] or [`solve::solve_each`]), as JS values.
    pub(super) fn path_by(
        &self,
        how: PathSolver,
        goals: &[f32],
        obstacles: &[f32],
        refine: bool,
    ) -> Result<Path, JsError> {
        let problems = self.waypoints(goals, obstacles)?;
        let options = refine.then(RefineOptions::default);
        let steps = how(&self.inner, &problems, options.as_ref()).map_err(js)?;
        Ok(Path::from_steps(&steps))
    }

    /// The checked problems of a path (`solvePath`'s arguments): `goals` 1 to
    /// [`solve::MAX_WAYPOINTS`] x, y pairs, `obstacles` the same number of x, y, r triples for
    /// every waypoint; checked before anything is allocated.
    pub(super) fn waypoints(
        &self,
        goals: &[f32],
        obstacles: &[f32],
    ) -> Result<Vec<Problem>, JsError> {
        if goals.is_empty()
            || !goals.len().is_multiple_of(2)
            || goals.len() / 2 > solve::MAX_WAYPOINTS
        {
            return Err(js(Error::BadLength {
                what: "path goals (x, y pairs)",
                expected: format!("2 to {} values, an even count", 2 * solve::MAX_WAYPOINTS),
                found: goals.len(),
            }));
        }
        let t = goals.len() / 2;
        if !obstacles.len().is_multiple_of(t * TRIPLE) {
            return Err(js(Error::BadLength {
                what: "path obstacles (the same number of x, y, r triples per waypoint)",
                expected: format!("a multiple of {}", t * TRIPLE),
                found: obstacles.len(),
            }));
        }
        let per = obstacles.len() / t;
        goals
            .chunks_exact(2)
            .enumerate()
            .map(|(k, g)| self.problem(g[0], g[1], &obstacles[k * per..(k + 1) * per]))
            .collect()
    }

    /// `solveNear`, or `solveDrag` with `drag` (`Some(swinging)`), from `previous` (3 angles):
    /// the answer with its change from it and, where the answer (or the one it swings to) was a
    /// jump, the [`solve::nearest_pose`] witness.
    fn solved_from(
        &self,
        (goal_x, goal_y): (f32, f32),
        obstacles: &[f32],
        previous: &[f32],
        refine: bool,
        drag: Option<bool>,
    ) -> Result<Solution, JsError> {
        let problem = self.problem(goal_x, goal_y, obstacles)?;
        let previous = pose_of("previous pose", previous)?;
        let options = refine.then(RefineOptions::default);
        let (s, to_go) = if let Some(swinging) = drag {
            let o = options.as_ref();
            solve::solve_drag(&self.inner, &problem, &previous, swinging, o).map_err(js)?
        } else {
            let s = solve::solve_near(&self.inner, &problem, &previous, options.as_ref());
            (s.map_err(js)?, None)
        };
        let change = crate::geometry::joint_change(&previous, &s.theta);
        // Only a jump pays for the witness's scan.
        let witness = (change > solve::JUMP_RAD || to_go.is_some()).then(|| {
            let (task, arm) = (self.inner.task(), self.inner.arm());
            solve::nearest_pose(task, arm, &problem, &previous).map(|(d, _)| d)
        });
        Ok(Solution {
            change: Some(change),
            witness,
            swing: to_go,
            ..Solution::new(s, self.inner.task(), &problem)
        })
    }

    /// The checked problem for a goal and JS obstacle triples.
    pub(super) fn problem(
        &self,
        goal_x: f32,
        goal_y: f32,
        obstacles: &[f32],
    ) -> Result<Problem, JsError> {
        let dynamic = self.dynamic(obstacles)?;
        self.inner
            .task()
            .problem(Vec2::new(goal_x, goal_y), &dynamic)
            .map_err(js)
    }

    /// Solves a checked problem with the network alone.
    fn solve_problem(&self, problem: &Problem) -> Result<Solution, JsError> {
        Ok(Solution::new(
            self.inner.solve(problem).map_err(js)?,
            self.inner.task(),
            problem,
        ))
    }

    /// Solutions for the goals at the cell centres of a grid over `[xmin, xmax, ymin, ymax]`.
    fn grid(
        &self,
        obstacles: &[f32],
        bounds: [f32; 4],
        nx: u32,
        ny: u32,
    ) -> Result<(Vec<Problem>, Vec<CoreSolution>), JsError> {
        for (what, v) in ["xmin", "xmax", "ymin", "ymax"].into_iter().zip(bounds) {
            if !v.is_finite() {
                return Err(js(Error::NonFinite { what, value: v }));
            }
        }
        let [xmin, xmax, ymin, ymax] = bounds;
        if xmin >= xmax || ymin >= ymax {
            return Err(JsError::new(&format!(
                "grid: need xmin < xmax and ymin < ymax, found x {xmin}..{xmax}, y {ymin}..{ymax}"
            )));
        }
        for (what, n) in [("nx", nx), ("ny", ny)] {
            if n == 0 || n > MAX_GRID_SIDE {
                return Err(JsError::new(&format!(
                    "grid: {what} must lie in 1..={MAX_GRID_SIDE}, found {n}"
                )));
            }
        }
        let cells = nx as usize * ny as usize;
        if cells > MAX_ROWS {
            return Err(js(Error::TooLarge {
                what: "grid: cells (nx × ny)",
                limit: MAX_ROWS,
                found: cells,
            }));
        }
        let dynamic = self.dynamic(obstacles)?;
        let (dx, dy) = ((xmax - xmin) / nx as f32, (ymax - ymin) / ny as f32);
        let task = self.inner.task();
        let mut problems = Vec::with_capacity((nx * ny) as usize);
        for j in 0..ny {
            for i in 0..nx {
                let goal = Vec2::new(xmin + (i as f32 + 0.5) * dx, ymin + (j as f32 + 0.5) * dy);
                problems.push(task.problem(goal, &dynamic).map_err(js)?);
            }
        }
        let solutions = self.inner.solve_batch(&problems).map_err(js)?;
        Ok((problems, solutions))
    }

    /// Parses `x, y, r` triples into circles, with messages that name the obstacle.
    fn dynamic(&self, obstacles: &[f32]) -> Result<Vec<Circle>, JsError> {
        if !obstacles.len().is_multiple_of(TRIPLE) {
            return Err(js(Error::BadLength {
                what: "obstacles (x, y, r triples)",
                expected: format!("a multiple of {TRIPLE}"),
                found: obstacles.len(),
            }));
        }
        let n = obstacles.len() / TRIPLE;
        let max = self.max_dynamic_obstacles();
        if n > max {
            return Err(JsError::new(&format!(
                "task {} takes at most {max} dynamic obstacles (the encoding has {MAX_OBSTACLES} \
                 slots, static ones included), found {n}",
                self.task()
            )));
        }
        obstacles
            .chunks_exact(TRIPLE)
            .enumerate()
            .map(|(k, o)| {
                if let Some(&v) = o.iter().find(|v| !v.is_finite()) {
                    return Err(JsError::new(&format!(
                        "obstacle {k}: x, y and r must be finite, found {v}"
                    )));
                }
                if o[2] <= 0.0 {
                    return Err(JsError::new(&format!(
                        "obstacle {k}: radius must be positive, found {}",
                        o[2]
                    )));
                }
                Circle::try_new(Vec2::new(o[0], o[1]), o[2]).map_err(js)
            })
            .collect()
    }
}
