//! The wasm facade: the only module that names wasm-bindgen.
//!
//! JS sees a `Solver` (load a model file, run the raw network, solve one goal, or a whole grid of
//! goals in one batch for the page's heat map) and a `Solution` with typed-array getters. Inputs
//! are checked here or in the core; every failure is a `JsError` carrying the core's message.

use glam::Vec2;
use js_sys::{Array, ArrayBuffer, Float32Array, Uint8Array};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use crate::error::{finite, Error};
use crate::geometry::Circle;
use crate::geometry::DOF;
use crate::geometry::{segment_clearance, CollisionModel};
use crate::network::MAX_FILE_BYTES;
use crate::solve;
use crate::solve::{RefineOptions, Start};
use crate::solve::{Solution as CoreSolution, Solver as CoreSolver};
use crate::task::Constraints;
use crate::task::{encode, INPUT_DIM, MAX_OBSTACLES};
use crate::task::{Problem, Task, TaskId};

#[cfg(feature = "trainer")]
mod trainer;
#[cfg(feature = "trainer")]
pub use trainer::Trainer;

/// Values `Solver::solve_into` writes: angles, joint points, error, feasible, head.
const INTO_LEN: usize = 3 * DOF + 3;
/// Values per obstacle on the JS side: x, y, r (metres).
const TRIPLE: usize = 3;
/// Largest heat-map side accepted by [`Solver::error_grid`] (cells per axis).
const MAX_GRID_SIDE: u32 = 512;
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

/// A loaded model ready to solve its task.
#[wasm_bindgen]
#[derive(Debug)]
pub struct Solver {
    inner: CoreSolver,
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
        let problems = goals
            .chunks_exact(2)
            .enumerate()
            .map(|(k, g)| self.problem(g[0], g[1], &obstacles[k * per..(k + 1) * per]))
            .collect::<Result<Vec<_>, _>>()?;
        let options = refine.then(RefineOptions::default);
        let steps = solve::solve_path(&self.inner, &problems, options.as_ref()).map_err(js)?;
        Ok(Path {
            theta: steps.iter().flat_map(|s| s.solution.theta).collect(),
            change: steps.iter().map(|s| s.change).collect(),
            unavoidable: steps.iter().map(|s| u8::from(s.unavoidable)).collect(),
            errors: steps.iter().map(|s| s.solution.outcome.error_m).collect(),
            violated: steps
                .iter()
                .map(|s| u8::from(!s.solution.outcome.violations.none()))
                .collect(),
        })
    }

    /// Scores given angles θ0 θ1 θ2 (radians) on a goal and dynamic obstacles, as `solve` scores
    /// the network's: that pose's joint points, error and violations, no network run. The page
    /// draws a solved path's waypoint with it.
    pub fn pose(
        &self,
        goal_x: f32,
        goal_y: f32,
        obstacles: &[f32],
        theta: &[f32],
    ) -> Result<Solution, JsError> {
        let problem = self.problem(goal_x, goal_y, obstacles)?;
        let theta = pose_of("pose angles", theta)?;
        for v in theta {
            finite("pose angle", v).map_err(js)?;
        }
        Ok(Solution::new(
            self.inner.solution(theta, &problem, 0),
            self.inner.task(),
            &problem,
        ))
    }

    /// The exact poses that reach the goal with joint `joint` (0-based) at `angle` (radians):
    /// the other two joints by the closed-form two-link solution, one pose per bend of that
    /// two-link arm, as `2 × 3` angles (each pose θ0 θ1 θ2, wrapped into [-π, π]); empty where
    /// the goal is out of that two-link arm's reach. Turning joint 0 through its range walks
    /// the family of poses that keep the hand on the goal (the self-motion of a redundant arm).
    /// A goal outside the page's bounds, a non-finite angle or a joint the arm does not have is
    /// an `Error`.
    #[wasm_bindgen(js_name = withJointAt)]
    pub fn with_joint_at(
        &self,
        joint: usize,
        angle: f32,
        goal_x: f32,
        goal_y: f32,
    ) -> Result<Vec<f32>, JsError> {
        let problem = self.problem(goal_x, goal_y, &[])?;
        finite("joint angle", angle).map_err(js)?;
        if joint >= DOF {
            return Err(JsError::new(&format!(
                "withJointAt: joint {joint}; the arm has joints 0 to {}",
                DOF - 1
            )));
        }
        Ok(self
            .inner
            .arm()
            .with_joint_at(joint, angle, problem.goal)
            .map_or_else(Vec::new, |poses| poses.concat()))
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

    /// The task's short name (`p-jl-4d`).
    #[wasm_bindgen(getter)]
    pub fn task(&self) -> String {
        self.inner.task().id.name().to_owned()
    }

    /// The task's label as in the paper (`P + JL + 4D`).
    #[wasm_bindgen(getter, js_name = taskLabel)]
    pub fn task_label(&self) -> String {
        self.inner.task().id.label().to_owned()
    }

    /// Hypotheses the network proposes per goal.
    #[wasm_bindgen(getter)]
    pub fn heads(&self) -> usize {
        self.inner.model().meta.architecture.heads
    }

    /// Hidden layers of the network.
    #[wasm_bindgen(getter)]
    pub fn depth(&self) -> usize {
        self.inner.model().meta.architecture.depth
    }

    /// Units per hidden layer.
    #[wasm_bindgen(getter)]
    pub fn width(&self) -> usize {
        self.inner.model().meta.architecture.width
    }

    /// The frame of the network's base angle: `"absolute"` (the paper's), `"goal"` (relative
    /// to the goal's direction) or `"mixed"` (the odd heads relative, the even absolute).
    #[wasm_bindgen(getter, js_name = baseAngle)]
    pub fn base_angle(&self) -> String {
        self.inner
            .model()
            .meta
            .architecture
            .base_angle
            .name()
            .to_owned()
    }

    /// How many of the hypotheses have their base angle relative to the goal's direction: 0 in
    /// the paper's frame, every head in the goal frame, the odd heads in the mixed one (counted
    /// by the core's rule, so the page need not know it).
    #[wasm_bindgen(getter, js_name = goalRelativeHeads)]
    pub fn goal_relative_heads(&self) -> usize {
        let arch = &self.inner.model().meta.architecture;
        (0..arch.heads)
            .filter(|&head| arch.base_angle.goal_relative(head))
            .count()
    }

    /// Trainable parameters of the network.
    #[wasm_bindgen(getter)]
    pub fn parameters(&self) -> usize {
        self.inner.model().meta.architecture.parameters()
    }

    /// The final Lagrange multipliers, one per entry of `constraintNames`, in that order.
    /// Empty if the file has none.
    #[wasm_bindgen(getter)]
    pub fn multipliers(&self) -> Vec<f32> {
        self.inner.model().meta.multipliers.clone()
    }

    /// The task's constraints in multiplier order (`position`, `joint 1 limit`, …,
    /// `p1 in obstacle 1`, …, `hand in obstacle 4`), for labelling `multipliers`.
    #[wasm_bindgen(getter, js_name = constraintNames)]
    pub fn constraint_names(&self) -> Vec<String> {
        Constraints::of(self.inner.task()).names()
    }

    /// The task's static obstacles as `x, y, r` triples (metres).
    #[wasm_bindgen(getter, js_name = staticObstacles)]
    pub fn static_obstacles(&self) -> Vec<f32> {
        triples(&self.inner.task().static_obstacles)
    }

    /// The task's fixed scene outside the encoding as `x, y, r` triples (metres): the circles
    /// the non-convex shelf of `p-jl-shelf-arm` is made of (their union is the obstacle);
    /// empty for other tasks. Checked after the static and dynamic obstacles.
    #[wasm_bindgen(getter)]
    pub fn scene(&self) -> Vec<f32> {
        triples(&self.inner.task().scene)
    }

    /// What the model was trained to keep out of the obstacles: `"joints"` (the paper's
    /// check of p1, p2 and the end effector) or `"arm"` (every link).
    #[wasm_bindgen(getter, js_name = collisionModel)]
    pub fn collision_model(&self) -> String {
        self.inner.task().collision.name().to_owned()
    }

    /// Capsule radius of the links (metres) used by the whole-arm check.
    #[wasm_bindgen(getter, js_name = linkRadius)]
    pub fn link_radius(&self) -> f32 {
        self.inner.task().link_radius
    }

    /// How many dynamic obstacles `solve` accepts (4 for `p-jl-4d`, 0 otherwise).
    #[wasm_bindgen(getter, js_name = maxDynamicObstacles)]
    pub fn max_dynamic_obstacles(&self) -> usize {
        self.inner.task().dynamic.map_or(0, |d| d.count)
    }

    /// The radius (metres) of the task's dynamic obstacles in training, if it has any.
    #[wasm_bindgen(getter, js_name = trainingRadius)]
    pub fn training_radius(&self) -> Option<f32> {
        self.inner.task().dynamic.map(|d| d.radius)
    }

    /// θmax (radians) if the task limits the joints to `|θj| ≤ θmax`, else `undefined`.
    #[wasm_bindgen(getter, js_name = jointLimit)]
    pub fn joint_limit(&self) -> Option<f32> {
        self.inner.task().joint_limit()
    }

    /// How far the arm reaches (metres): the sum of its link lengths.
    #[wasm_bindgen(getter)]
    pub fn reach(&self) -> f32 {
        self.inner.arm().reach()
    }

    /// Link lengths (metres), base to tip.
    #[wasm_bindgen(getter, js_name = linkLengths)]
    pub fn link_lengths(&self) -> Vec<f32> {
        self.inner.arm().lengths.to_vec()
    }

    /// Where the model came from: `ours`, `paper-recipe` or `paper-checkpoint`.
    #[wasm_bindgen(getter)]
    pub fn origin(&self) -> String {
        self.inner.model().meta.origin.clone()
    }

    /// The training settings the model file records (its recipe: penalty, multiplier rule,
    /// position loss, margins, …, under the trainer's names), as JSON text; `undefined` where
    /// the file records none (a paper checkpoint).
    #[wasm_bindgen(getter, js_name = trainingSettings)]
    pub fn training_settings(&self) -> Option<String> {
        let settings = self.inner.model().meta.training.get("settings")?;
        settings.is_object().then(|| settings.to_string())
    }
}

impl Solver {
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
    fn problem(&self, goal_x: f32, goal_y: f32, obstacles: &[f32]) -> Result<Problem, JsError> {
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

/// A solved goal: angles, joint points, error and violated constraints.
#[wasm_bindgen]
#[derive(Clone, Debug)]
pub struct Solution {
    inner: CoreSolution,
    /// Bit `k` set where a checked point is inside obstacle `k` of the problem (static first).
    hits: u8,
    /// Obstacles of the problem (at most `MAX_OBSTACLES`).
    obstacles: u8,
    /// Bit `DOF·k + j` set where link `j` overlaps circle `k` of the problem's obstacles and
    /// then the task's scene (the whole-arm check, whatever the model).
    crossings: u128,
    /// Circles checked: the problem's obstacles and the task's scene.
    circles: u8,
    /// After `solveNear` or `solveDrag`, the [`joint_change`](crate::joint_change) from the
    /// previous pose.
    change: Option<f32>,
    /// After a `solveNear` that jumped (or a `solveDrag` that swings), the [`solve::nearest_pose`]
    /// witness: `Some(None)` where no
    /// pose of the arm is feasible at the goal, else the nearest one's change.
    witness: Option<Option<f32>>,
    /// How far the goal the network was asked ([`CoreSolution::aim`]) is from the problem's.
    aim_offset: Option<f32>,
    /// After a `solveDrag` that swings, the change still to go to the answer it swings to.
    swing: Option<f32>,
}

impl Solution {
    /// A core solution with, per obstacle of `problem`, whether a checked point is inside it,
    /// and per circle (obstacles, then `task`'s scene) which links overlap it.
    fn new(inner: CoreSolution, task: &Task, problem: &Problem) -> Self {
        let hits = problem
            .obstacles
            .iter()
            .enumerate()
            .filter(|(_, o)| inner.points.iter().any(|&p| o.circle.contains(p)))
            .fold(0u8, |bits, (k, _)| bits | (1 << k));
        let mut crossings = 0u128;
        let mut circles = 0u8;
        for (k, circle) in task.circles(problem).enumerate() {
            let links = CollisionModel::Arm.clearances(&inner.points, task.link_radius, circle);
            for (j, c) in links.into_iter().enumerate() {
                if c < 0.0 {
                    crossings |= 1 << (DOF * k + j);
                }
            }
            circles += 1;
        }
        Self {
            inner,
            hits,
            obstacles: problem.obstacles.len() as u8,
            crossings,
            circles,
            change: None,
            witness: None,
            swing: None,
            aim_offset: inner.aim.map(|aim| (aim - problem.goal).length()),
        }
    }
}

#[wasm_bindgen]
impl Solution {
    /// Relative joint angles θ0, θ1, θ2 (radians).
    #[wasm_bindgen(getter)]
    pub fn theta(&self) -> Vec<f32> {
        self.inner.theta.to_vec()
    }

    /// p1, p2 and the end effector as `x, y` pairs (metres).
    #[wasm_bindgen(getter)]
    pub fn points(&self) -> Vec<f32> {
        self.inner.points.iter().flat_map(|p| [p.x, p.y]).collect()
    }

    /// Euclidean end-effector error (metres).
    #[wasm_bindgen(getter)]
    pub fn error(&self) -> f32 {
        self.inner.outcome.error_m
    }

    /// 1 where joint `j` is past its limit, else 0.
    #[wasm_bindgen(getter, js_name = jointLimit)]
    pub fn joint_limit(&self) -> Vec<u8> {
        self.inner
            .outcome
            .violations
            .joint_limit
            .map(u8::from)
            .to_vec()
    }

    /// 1 where part `j` checked by the task's collision model (point p1, p2, end effector
    /// under `"joints"`; link j + 1 under `"arm"`) overlaps an obstacle, else 0.
    #[wasm_bindgen(getter)]
    pub fn collision(&self) -> Vec<u8> {
        self.inner
            .outcome
            .violations
            .collision
            .map(u8::from)
            .to_vec()
    }

    /// 1 where checked point `j` (p1, p2, end effector) is inside an obstacle, else 0 (the
    /// paper's check, whatever the model).
    #[wasm_bindgen(getter, js_name = pointCollision)]
    pub fn point_collision(&self) -> Vec<u8> {
        self.inner
            .outcome
            .violations
            .point_collision
            .map(u8::from)
            .to_vec()
    }

    /// 1 where link `j` (0: base→p1, 1: p1→p2, 2: p2→end effector) overlaps an obstacle,
    /// else 0 (the whole-arm check, whatever the model).
    #[wasm_bindgen(getter, js_name = linkCollision)]
    pub fn link_collision(&self) -> Vec<u8> {
        self.inner
            .outcome
            .violations
            .link_collision
            .map(u8::from)
            .to_vec()
    }

    /// Which link crosses which obstacle: `circles × 3` flags, row `k` for circle `k` in the
    /// order static obstacles, dynamic obstacles (as passed), then the task's `scene`; column
    /// `j` for link `j`. 1 where the link (with the task's link radius) overlaps the circle.
    #[wasm_bindgen(getter)]
    pub fn crossings(&self) -> Vec<u8> {
        (0..DOF * usize::from(self.circles))
            .map(|b| ((self.crossings >> b) & 1) as u8)
            .collect()
    }

    /// Per obstacle of the problem (static ones first, then the dynamic ones as passed): 1 where
    /// a checked point (p1, p2, end effector) is inside it, else 0.
    #[wasm_bindgen(getter, js_name = obstacleHits)]
    pub fn obstacle_hits(&self) -> Vec<u8> {
        (0..self.obstacles).map(|k| (self.hits >> k) & 1).collect()
    }

    /// Whether no constraint of the task's own model is violated (limits, and collisions as
    /// its model checks them: a joints-only model can be "feasible" with a link through an
    /// obstacle, see `wholeArmFree`) and the error is finite (never true otherwise).
    #[wasm_bindgen(getter)]
    pub fn feasible(&self) -> bool {
        self.inner.outcome.violations.none() && self.inner.outcome.error_m.is_finite()
    }

    /// Whether no link overlaps any obstacle.
    #[wasm_bindgen(getter, js_name = wholeArmFree)]
    pub fn whole_arm_free(&self) -> bool {
        !self.inner.outcome.violations.any_link_collision()
    }

    /// Which of the network's hypotheses it chose (0-based, below `hypotheses`); after
    /// `solveRefined` too, where `start` says what the refinement started from.
    #[wasm_bindgen(getter)]
    pub fn head(&self) -> usize {
        self.inner.head
    }

    /// How many hypotheses the network proposes per goal.
    #[wasm_bindgen(getter)]
    pub fn hypotheses(&self) -> usize {
        self.inner.hypotheses
    }

    /// How the answer was picked: `best` (the lowest error + violation score: `solve`,
    /// `solveRefined`, and `solveNear` when nothing is feasible), `nearest` (`solveNear`: the
    /// feasible candidate nearest the previous pose), `swing` (`solveDrag` on its way to
    /// another branch), `path` or `given` (`pose`).
    #[wasm_bindgen(getter)]
    pub fn pick(&self) -> String {
        self.inner.pick.name().to_owned()
    }

    /// After `solveNear` or `solveDrag`, how far the answer moved from the previous pose: the
    /// largest change of any joint (radians, each the short way round); above `jumpRad` the arm
    /// jumped, because no feasible candidate was nearer (with `pick` `best`, none was feasible).
    /// `undefined` after the other solves.
    #[wasm_bindgen(getter)]
    pub fn change(&self) -> Option<f32> {
        self.change
    }

    /// After `solveDrag`, while the arm swings to another branch (`pick` `swing`), the change
    /// (radians, like `change`) still to go to the answer it swings to; `undefined` otherwise.
    #[wasm_bindgen(getter)]
    pub fn swing(&self) -> Option<f32> {
        self.swing
    }

    /// After `solveNear` or `solveDrag`, whether `change` is above `jumpRad` (the arm jumped);
    /// `false` after the other solves.
    #[wasm_bindgen(getter)]
    pub fn jumped(&self) -> bool {
        self.change.is_some_and(|c| c > solve::JUMP_RAD)
    }

    /// After a `solveNear` that jumped or a `solveDrag` that swings, how far (radians, like
    /// `change`) the feasible pose of the arm nearest the previous one is, among all that put
    /// the hand exactly on the goal (the core's `nearest_pose`, a scan of the goal's whole
    /// solution family, not the network's); `undefined` where the arm did not jump or swing, or
    /// where no pose is feasible at all.
    #[wasm_bindgen(getter, js_name = nearestPoseChange)]
    pub fn nearest_pose_change(&self) -> Option<f32> {
        self.witness.flatten()
    }

    /// After a `solveNear` that jumped or a `solveDrag` that swings, whether the jump was the
    /// goal's, not the network's: no feasible pose of the arm is within `jumpRad` of the previous
    /// one (the branch it was on ends here, at a joint limit or an obstacle), so any choice made
    /// frame by frame jumps. `false` where some pose was within it (the network had no
    /// hypothesis there), `undefined` where the arm did not jump or swing.
    #[wasm_bindgen(getter, js_name = branchEnded)]
    pub fn branch_ended(&self) -> Option<bool> {
        self.witness.map(|w| w.is_none_or(|d| d > solve::JUMP_RAD))
    }

    /// Whether the network alone's answer is hypothesis `head`'s mirrored pose (the arm
    /// reflected across the base–goal line), not the hypothesis itself; a refined answer says
    /// where it started in `start`.
    #[wasm_bindgen(getter)]
    pub fn mirror(&self) -> bool {
        self.inner.mirror
    }

    /// Whether the network alone's answer is that pose (hypothesis `head`'s, mirrored when
    /// `mirror`) with two links folded the other way across the line between their ends, the
    /// end effector where it was: `inner` (links 1 and 2) or `outer` (links 2 and 3);
    /// `undefined` for the pose itself. `solveNear` tries these only where no other candidate
    /// is within a jump of the last pose.
    #[wasm_bindgen(getter)]
    pub fn fold(&self) -> Option<String> {
        self.inner.fold.map(|f| f.name().to_owned())
    }

    /// How far from the goal the network was asked for this answer's hypothesis (metres): the
    /// goal moved against the head's miss, a second pass `solveNear` and `solvePath` make
    /// without refinement where the heads they follow miss; `undefined` when the network was
    /// asked for the goal itself.
    #[wasm_bindgen(getter, js_name = aimOffset)]
    pub fn aim_offset(&self) -> Option<f32> {
        self.aim_offset
    }

    /// Whether the network alone's answer is that pose (hypothesis `head`'s, mirrored, folded,
    /// asked again) with its joints within 0.04 rad of a joint limit put at it, and where that
    /// is one joint the other two re-closed on the goal: the network keeps its joints a margin
    /// inside their limits, so at the edge of the workspace they leave it misses by a few cm.
    /// `solveNear` and `solvePath` try these without refinement where the other candidates miss
    /// or jump.
    #[wasm_bindgen(getter, js_name = atLimit)]
    pub fn at_limit(&self) -> bool {
        self.inner.at_limit.is_some()
    }

    /// Whether the network alone's answer is that pose (hypothesis `head`'s, mirrored, folded,
    /// asked again) with its base turned until its first joint is out of the obstacle it was
    /// in, and the other two joints re-closed on the goal. `solveNear` and `solvePath` try
    /// these without refinement where the other candidates miss or jump.
    #[wasm_bindgen(getter)]
    pub fn cleared(&self) -> bool {
        self.inner.cleared
    }

    /// After `solveRefined`, the start refinement succeeded from, readable and 1-based
    /// (`hypothesis 2`, `mirror of hypothesis 2`, `restart 3`); `undefined` after `solve`.
    #[wasm_bindgen(getter)]
    pub fn start(&self) -> Option<String> {
        self.inner.start.map(|s| s.to_string())
    }

    /// The kind of `start`: `hypothesis`, `mirror` or `restart`; `undefined` after `solve`.
    #[wasm_bindgen(getter, js_name = startKind)]
    pub fn start_kind(&self) -> Option<String> {
        self.inner.start.map(|s| s.kind().to_owned())
    }

    /// The 0-based index of `start` within its kind (a hypothesis, or a restart's number).
    #[wasm_bindgen(getter, js_name = startIndex)]
    pub fn start_index(&self) -> Option<usize> {
        self.inner.start.map(Start::index)
    }
}

/// A heat-map grid: per cell the end-effector error and whether a constraint is violated.
#[wasm_bindgen]
#[derive(Clone, Debug)]
pub struct Grid {
    errors: Vec<f32>,
    violated: Vec<u8>,
    reachable: Vec<u8>,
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

/// Values of a `Float32Array` or an array (elements as JS numbers; non-numbers become NaN and
/// fail later checks), at most `max` of them, checked before anything is copied.
fn f32s(value: &JsValue, what: &str, max: usize) -> Result<Vec<f32>, JsError> {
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
fn type_name(value: &JsValue) -> String {
    match value.js_typeof().as_string().as_deref() {
        Some("object") if value.is_null() => "null".to_owned(),
        Some("object") if Array::is_array(value) => "an array".to_owned(),
        Some(t) => t.to_owned(),
        None => "a value of unknown type".to_owned(),
    }
}

fn triples(circles: &[Circle]) -> Vec<f32> {
    circles
        .iter()
        .flat_map(|c| [c.center.x, c.center.y, c.radius])
        .collect()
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

/// `DOF` angles from JS (`what` names them in the error), or a length error.
fn pose_of(what: &'static str, angles: &[f32]) -> Result<[f32; DOF], JsError> {
    angles.try_into().map_err(|_| {
        js(Error::BadLength {
            what,
            expected: DOF.to_string(),
            found: angles.len(),
        })
    })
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

/// A solved path: per waypoint the angles, the joint change from the previous waypoint, whether
/// a jump there was unavoidable, the end-effector error and whether a constraint is violated.
#[wasm_bindgen]
#[derive(Clone, Debug)]
pub struct Path {
    theta: Vec<f32>,
    change: Vec<f32>,
    unavoidable: Vec<u8>,
    errors: Vec<f32>,
    violated: Vec<u8>,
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
    theta: Vec<f32>,
    points: Vec<f32>,
    errors: Vec<f32>,
    starts: Vec<String>,
    success: bool,
    chosen: String,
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
