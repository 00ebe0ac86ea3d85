//! What the book's lessons (docs/book/src/lessons/) ask the core beyond the demo's needs: a
//! rule's penalty as a function of its violation under a recipe (lesson 4), the violation
//! amounts of a pose (the point the lesson puts on that curve), and a path solved goal by goal,
//! each waypoint alone (lesson 8, beside `solvePath`).

use wasm_bindgen::prelude::*;

use super::input::finite_pose;
use super::outputs::Path;
use super::{js, Solver};
use crate::error::finite;
use crate::solve;
use crate::task::{constraint_values, Constraints, Slopes};
use crate::train::{Penalty, Preset, Settings};

#[wasm_bindgen]
impl Solver {
    /// The penalty that rule `constraint` (an index into `constraintNames`, not 0: the position
    /// term is no rule) adds to the loss per unit of its λ at each violation amount of
    /// `violations` (radians past a joint limit, metres into an obstacle; negative on the safe
    /// side), under `recipe`: `"paper"`, `"ours"` or `"compact"` (that preset's settings for
    /// this model's task) or `"model"` (the settings this model's file records). The paper's
    /// recipe gives its bent line (a reward, negative, on the safe side), ours the hinge
    /// `max(0, v + margin)`.
    #[wasm_bindgen(js_name = penaltyCurve)]
    pub fn penalty_curve(
        &self,
        recipe: &str,
        constraint: usize,
        violations: &[f32],
    ) -> Result<Vec<f32>, JsError> {
        let task = self.inner.task();
        let settings = if recipe == "model" {
            // Only what the penalty depends on is read from the recorded settings.
            let recorded = self.inner.model().meta.training.get("settings");
            let field = |name: &str| recorded.and_then(|s| s.get(name));
            let penalty = field("penalty")
                .and_then(|p| match p.as_str()? {
                    "paper" => Some(Penalty::Paper),
                    "hinge" => Some(Penalty::Hinge),
                    _ => None,
                })
                .ok_or_else(|| {
                    JsError::new("penaltyCurve: this model's file records no penalty")
                })?;
            let margin = |name: &str| field(name).and_then(|m| m.as_f64()).unwrap_or(0.0) as f32;
            Settings {
                penalty,
                margin_joint: margin("margin_joint"),
                margin_obstacle: margin("margin_obstacle"),
                ..Settings::preset(Preset::Ours, task.id)
            }
        } else {
            Settings::preset(Preset::from_name(recipe).map_err(js)?, task.id)
        };
        let constraints = Constraints::of(task);
        let kind = constraints
            .get(constraint)
            .filter(|&c| settings.penalty_at(task, c, 0.0).is_some())
            .ok_or_else(|| {
                JsError::new(&format!(
                    "penaltyCurve: constraint {constraint}; this task's rules are 1 to {}",
                    constraints.len() - 1
                ))
            })?;
        violations
            .iter()
            .map(|&v| {
                finite("violation amount", v).map_err(js)?;
                Ok(settings.penalty_at(task, kind, v).unwrap_or(0.0))
            })
            .collect()
    }

    /// The violation amount `v` of each constraint (`constraintNames`' order) for angles θ0 θ1
    /// θ2 (radians) on a goal and dynamic obstacles: positive where broken, negative by how
    /// much is to spare (radians for a joint limit, metres for an obstacle); the position
    /// term's is `0.5·error²` (m²). A dynamic obstacle slot left empty has no values.
    #[wasm_bindgen(js_name = violationAmounts)]
    pub fn violation_amounts(
        &self,
        goal_x: f32,
        goal_y: f32,
        obstacles: &[f32],
        theta: &[f32],
    ) -> Result<Vec<f32>, JsError> {
        let problem = self.problem(goal_x, goal_y, obstacles)?;
        let theta = finite_pose("pose angles", "pose angle", theta)?;
        let (task, arm) = (self.inner.task(), self.inner.arm());
        Ok(constraint_values(
            task,
            arm,
            &theta,
            &problem,
            Slopes::RAW,
            Slopes::RAW,
        ))
    }

    /// The path of `solvePath` (the same arguments) solved goal by goal instead
    /// (`ldl_ik::solve_each`): each waypoint's own best answer, nothing tying it to the one
    /// before, so it may switch branch between nearby goals. Its `jumps` count those switches
    /// as `solvePath`'s do; `unavoidable` is 0 throughout.
    #[wasm_bindgen(js_name = solveEach)]
    pub fn solve_each(
        &self,
        goals: &[f32],
        obstacles: &[f32],
        refine: bool,
    ) -> Result<Path, JsError> {
        self.path_by(solve::solve_each, goals, obstacles, refine)
    }
}
