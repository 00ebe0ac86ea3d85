//! What a loaded [`Solver`] knows of its model and task, for the page to show (it computes
//! none of it itself).

use wasm_bindgen::prelude::*;

use super::input::triples;
use super::Solver;
use crate::task::Constraints;

#[wasm_bindgen]
impl Solver {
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
