//! A path solved goal by goal ([`solve_each`]): the baseline that [`super::solve_path`]'s
//! continuity is measured against.

use crate::error::Result;
use crate::geometry::{joint_change, DOF};
use crate::solve::{RefineOptions, Solver};
use crate::task::Problem;

use super::step::{check_waypoints, PathStep};

/// Each waypoint solved alone, as if it were the only one: the network's best-scored answer
/// ([`Solver::solve_batch`]), or with `refine` its refined answer ([`Solver::solve_refined`]),
/// each with its [`joint_change`] from the answer before. Nothing ties one waypoint's choice to
/// the next, so the answer can switch branch between nearby goals: the jumps [`super::solve_path`]
/// avoids, counted the same way (a change above [`super::JUMP_RAD`]). No jump is judged unavoidable
/// here (`unavoidable` is false): that is a judgement only the path's search makes.
pub fn solve_each(
    solver: &Solver,
    waypoints: &[Problem],
    refine_with: Option<&RefineOptions>,
) -> Result<Vec<PathStep>> {
    check_waypoints(waypoints)?;
    let solutions = match refine_with {
        None => solver.solve_batch(waypoints)?,
        Some(o) => waypoints
            .iter()
            .map(|p| Ok(solver.refined_solution(&solver.solve_refined(p, o)?, p)))
            .collect::<Result<Vec<_>>>()?,
    };
    let mut previous: Option<[f32; DOF]> = None;
    Ok(solutions
        .into_iter()
        .map(|solution| {
            let change = previous.map_or(0.0, |p| joint_change(&p, &solution.theta));
            previous = Some(solution.theta);
            PathStep {
                solution,
                change,
                unavoidable: false,
            }
        })
        .collect())
}
