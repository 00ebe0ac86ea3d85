//! Instances drawn for a spatial chain, as independent checks draw them: joint angles uniform
//! within the limits, the goal their tip position, and spheres placed clear of that pose.

use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::chain::SpatialChain;
use super::shape::Sphere;
use crate::error::{Error, Result};

/// Where obstacle spheres may be drawn: `count` spheres of `radius` (m) with centres uniform in
/// the box `x`, `y`, `z` (m, base frame), at least `min_axis_distance` (m) from the base's z
/// axis, and clear of the instance's pose (every collision primitive at a positive clearance).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SphereRule {
    pub count: usize,
    pub radius: f64,
    pub x: [f64; 2],
    pub y: [f64; 2],
    pub z: [f64; 2],
    pub min_axis_distance: f64,
}

/// The Panda task's obstacles (issue 38's `panda-jl-4d-arm`): 4 spheres of radius 0.1 m,
/// centres in x, y in [-0.8, 0.8], z in [0, 1.2], at least 0.25 m from the base's z axis.
pub const PANDA_SPHERES: SphereRule = SphereRule {
    count: 4,
    radius: 0.1,
    x: [-0.8, 0.8],
    y: [-0.8, 0.8],
    z: [0.0, 1.2],
    min_axis_distance: 0.25,
};

/// How many centres are tried per sphere for one pose before the pose is drawn again.
const TRIES_PER_POSE: usize = 1000;

/// How many poses are drawn for one instance before the rule is refused as unplaceable.
pub const MAX_POSES: usize = 100;

/// One drawn instance: a feasible pose, its goal, and the obstacles it is clear of.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpatialInstance {
    /// Joint angles (rad), within the limits.
    pub theta: Vec<f64>,
    /// The tip origin's position at `theta` (m, base frame).
    pub goal: DVec3,
    /// Spheres, each at a positive clearance from every collision primitive at `theta`.
    pub obstacles: Vec<Sphere>,
}

impl SphereRule {
    /// Checks that the rule can be drawn from: finite numbers, ordered ranges, a positive
    /// radius.
    pub fn check(&self) -> Result<()> {
        let ranges = [self.x, self.y, self.z];
        let ok = ranges
            .iter()
            .all(|[lo, hi]| lo.is_finite() && hi.is_finite() && lo <= hi)
            && self.radius.is_finite()
            && self.radius > 0.0
            && self.min_axis_distance.is_finite();
        if ok {
            Ok(())
        } else {
            Err(Error::BadSetting {
                setting: "sphere rule",
                expected: "finite ranges with lower <= upper and a finite positive radius",
                found: format!("{self:?}"),
            })
        }
    }
}

impl SpatialChain {
    /// `count` instances drawn from `seed` (the same seed, the same instances, on every
    /// target), with obstacles by `spheres` or none.
    pub fn sample_many(
        &self,
        count: usize,
        spheres: Option<&SphereRule>,
        seed: u64,
    ) -> Result<Vec<SpatialInstance>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..count).map(|_| self.sample(spheres, &mut rng)).collect()
    }

    /// One instance: a pose uniform within the limits, and obstacles placed clear of it by
    /// rejection (a pose whose surroundings do not admit them within a bounded number of tries
    /// is drawn again). Errors on a rule that [`SphereRule::check`] refuses, or that admits no
    /// placement in [`MAX_POSES`] poses.
    pub fn sample(
        &self,
        spheres: Option<&SphereRule>,
        rng: &mut impl Rng,
    ) -> Result<SpatialInstance> {
        if let Some(rule) = spheres {
            rule.check()?;
        }
        for _ in 0..MAX_POSES {
            let theta: Vec<f64> = self
                .joints()
                .iter()
                .map(|j| rng.random_range(j.lower..=j.upper))
                .collect();
            let goal = self.tip_position(&theta)?;
            let obstacles = match spheres {
                None => Vec::new(),
                Some(rule) => match self.place(&theta, rule, rng)? {
                    Some(obstacles) => obstacles,
                    None => continue,
                },
            };
            return Ok(SpatialInstance {
                theta,
                goal,
                obstacles,
            });
        }
        Err(Error::BadSetting {
            setting: "sphere rule",
            expected: "a rule that admits spheres clear of the arm",
            found: format!("none placed around {MAX_POSES} poses: {spheres:?}"),
        })
    }

    fn place(
        &self,
        theta: &[f64],
        rule: &SphereRule,
        rng: &mut impl Rng,
    ) -> Result<Option<Vec<Sphere>>> {
        let placed = self.collision_shapes(theta)?;
        let mut obstacles = Vec::with_capacity(rule.count);
        for _ in 0..TRIES_PER_POSE * rule.count {
            if obstacles.len() == rule.count {
                break;
            }
            let center = DVec3::new(
                rng.random_range(rule.x[0]..=rule.x[1]),
                rng.random_range(rule.y[0]..=rule.y[1]),
                rng.random_range(rule.z[0]..=rule.z[1]),
            );
            let sphere = Sphere::new(center, rule.radius);
            let clear = center.truncate().length() >= rule.min_axis_distance
                && placed.iter().all(|s| s.clearance_to(&sphere) > 0.0);
            if clear {
                obstacles.push(sphere);
            }
        }
        Ok((obstacles.len() == rule.count).then_some(obstacles))
    }
}
