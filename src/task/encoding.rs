//! The original implementation's 20-value input row (not the paper's 16).

use glam::Vec2;

use crate::error::{Error, Result};
use crate::geometry::{Circle, Obstacle};
use crate::task::{Problem, Task};

/// Obstacle slots in a row.
pub const MAX_OBSTACLES: usize = 4;
/// Values per obstacle slot: x, y, r, pad.
pub const OBSTACLE_WIDTH: usize = 4;
/// Values per row: `[gx, gy, θmin, θmax, (x, y, r, pad) × 4]`.
pub const INPUT_DIM: usize = 4 + MAX_OBSTACLES * OBSTACLE_WIDTH;

/// Pad value of a static obstacle's slot (a dynamic one has 0, an unused slot is all zeros).
pub const STATIC_PAD: f32 = -1.0;

/// Encodes `problem` for `task` into one input row.
///
/// ```
/// use ldl_ik::{encode, TaskId};
/// let task = TaskId::PJl1s.task();
/// let problem = task.problem(glam::Vec2::new(1.0, 2.0), &[]).unwrap();
/// let row = encode(&task, &problem).unwrap();
/// assert_eq!(&row[..8], &[1.0, 2.0, -2.094395, 2.094395, 0.6, 0.6, 0.4, -1.0]);
/// ```
pub fn encode(task: &Task, problem: &Problem) -> Result<[f32; INPUT_DIM]> {
    if problem.obstacles.len() > MAX_OBSTACLES {
        return Err(Error::TooManyObstacles {
            max: MAX_OBSTACLES,
            found: problem.obstacles.len(),
        });
    }
    let mut row = [0f32; INPUT_DIM];
    row[0] = problem.goal.x;
    row[1] = problem.goal.y;
    row[2] = -task.limit_input;
    row[3] = task.limit_input;
    for (slot, o) in row[4..]
        .chunks_exact_mut(OBSTACLE_WIDTH)
        .zip(&problem.obstacles)
    {
        let pad = if o.dynamic { 0.0 } else { STATIC_PAD };
        slot.copy_from_slice(&[o.circle.center.x, o.circle.center.y, o.circle.radius, pad]);
    }
    Ok(row)
}

/// Encodes many problems into one flat row-major buffer of `problems.len() × INPUT_DIM` values.
pub fn encode_batch<'a>(
    task: &Task,
    problems: impl IntoIterator<Item = &'a Problem>,
) -> Result<Vec<f32>> {
    let problems = problems.into_iter();
    let mut out = Vec::with_capacity(problems.size_hint().0 * INPUT_DIM);
    for p in problems {
        out.extend_from_slice(&encode(task, p)?);
    }
    Ok(out)
}

/// Reads a row back into a problem: goal, and every slot with a positive radius as an obstacle
/// (pad −1 static, anything else dynamic). The limit inputs are the task's and are not returned.
pub fn decode(row: &[f32]) -> Result<Problem> {
    if row.len() != INPUT_DIM {
        return Err(Error::BadLength {
            what: "encoded row",
            expected: format!("{INPUT_DIM}"),
            found: row.len(),
        });
    }
    for &v in row {
        crate::error::finite("encoded row value", v)?;
    }
    let obstacles = row[4..]
        .chunks_exact(OBSTACLE_WIDTH)
        .filter(|s| s[2] > 0.0)
        .map(|s| Obstacle {
            circle: Circle {
                center: Vec2::new(s[0], s[1]),
                radius: s[2],
            },
            dynamic: s[3] != STATIC_PAD,
        })
        .collect();
    Ok(Problem {
        goal: Vec2::new(row[0], row[1]),
        obstacles,
    })
}
