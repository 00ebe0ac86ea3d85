//! Given poses, no network run: a pose scored on a goal (`pose`), and the goal's family of
//! exact poses (`withJointAt`, `project`: `ldl_ik::geometry::Family`), which the page draws for
//! a solved path's waypoints and its self-motion control.

use wasm_bindgen::prelude::*;

use super::input::finite_pose;
use super::solution::Solution;
use super::{js, Solver};
use crate::error::finite;
use crate::geometry::DOF;
use crate::task::Problem;

#[wasm_bindgen]
impl Solver {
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
        let theta = finite_pose("pose angles", "pose angle", theta)?;
        Ok(self.scored(theta, &problem))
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

    /// `theta` (3 angles, radians) projected onto the family of poses that reach the goal: its
    /// first joint kept, the last two re-closed on the goal by the closed-form two-link solution,
    /// the bend nearer `theta` (`ldl_ik::geometry::Family::project`), scored as `pose` scores it
    /// (joint points, error, violations); `undefined` where the last two links cannot reach the
    /// goal from there. Turning `theta[0]` through its range moves the arm through every pose
    /// that keeps the hand on the goal (the page's self-motion control), each pose checked.
    /// A goal outside the page's bounds, bad obstacles or non-finite angles are an `Error`.
    pub fn project(
        &self,
        goal_x: f32,
        goal_y: f32,
        obstacles: &[f32],
        theta: &[f32],
    ) -> Result<Option<Solution>, JsError> {
        let problem = self.problem(goal_x, goal_y, obstacles)?;
        let theta = finite_pose("projected angles", "projected angle", theta)?;
        let arm = self.inner.arm();
        let Some(pose) = arm
            .family()
            .project(&theta, [DOF - 2, DOF - 1], problem.goal)
        else {
            return Ok(None);
        };
        Ok(Some(self.scored(pose, &problem)))
    }
}

impl Solver {
    /// `theta` scored on `problem` as `solve` scores the network's answer (head 0).
    fn scored(&self, theta: [f32; DOF], problem: &Problem) -> Solution {
        Solution::new(
            self.inner.solution(theta, problem, 0),
            self.inner.task(),
            problem,
        )
    }
}
