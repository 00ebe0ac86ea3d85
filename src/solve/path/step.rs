//! What a path solver returns a waypoint at a time, and when a change counts as a jump.

use crate::error::{Error, Result};
use crate::geometry::joint_change;
use crate::solve::{Pick, Solution};
use crate::task::Problem;

/// A change of any joint above this (radians) between two waypoints counts as a jump.
pub const JUMP_RAD: f32 = 0.5;

/// The most any joint turns in one frame of a drag's swing to another branch ([`super::solve_drag`]),
/// radians: a 2 rad change of branch takes 20 frames, a third of a second at 60 frames a second.
pub const SWING_RAD: f32 = 0.1;

/// The most waypoints one [`super::solve_path`] call takes (about 10 MB of work buffers with 8 heads,
/// and up to 40 MB more where the folds' programme covers the whole path, as it does once on a
/// path that still jumps: every candidate, its two folds, and each of those mended).
pub const MAX_WAYPOINTS: usize = 20_000;

/// One waypoint of a solved path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathStep {
    /// The angles chosen and how they score.
    pub solution: Solution,
    /// [`joint_change`] from the previous waypoint's angles (0 at the first).
    pub change: f32,
    /// A jump ([`JUMP_RAD`]) the solver could not avoid: no continuous feasible branch reaches
    /// this waypoint from the previous one among the network's candidates and their folds
    /// (nor, refining, by tracking one).
    pub unavoidable: bool,
}

/// Appends `solution` to a path as a step picked along it, with its change from the last step.
pub(super) fn push_step(steps: &mut Vec<PathStep>, solution: Solution) {
    let change = steps
        .last()
        .map_or(0.0, |s| joint_change(&s.solution.theta, &solution.theta));
    steps.push(PathStep {
        solution: Solution {
            pick: Pick::Path,
            ..solution
        },
        change,
        unavoidable: false,
    });
}

/// A path's waypoints are 1 to [`MAX_WAYPOINTS`].
pub(super) fn check_waypoints(waypoints: &[Problem]) -> Result<()> {
    if waypoints.is_empty() || waypoints.len() > MAX_WAYPOINTS {
        return Err(Error::BadLength {
            what: "path waypoints",
            expected: format!("1 to {MAX_WAYPOINTS}"),
            found: waypoints.len(),
        });
    }
    Ok(())
}
