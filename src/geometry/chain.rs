//! The arm as data: a planar serial chain of links, each joint with its limits.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::geometry::{Arm, DOF};

/// A planar serial chain: links base to tip, joint `j` turning link `j` relative to link
/// `j − 1` (the base joint relative to the x axis), each within `[lower[j], upper[j]]`.
///
/// A task owns its chain; a model file records the chain it was trained on (a file without one
/// is the paper's arm, [`Chain::paper`]). Every chain is checked when made, also when it is
/// read from a file: 1 to [`Chain::MAX_JOINTS`] joints, links finite and positive, limits
/// finite with `lower ≤ upper`, each within `[-π, π]` (a limit past a half turn is no limit).
///
/// ```
/// use ldl_ik::geometry::Chain;
/// let chain = Chain::paper(2.0 * std::f32::consts::PI / 3.0);
/// assert_eq!(chain.joints(), 3);
/// assert_eq!(chain.reach(), 3.0);
/// assert!(Chain::planar(vec![1.0, 1.0], vec![-1.0, 0.5], vec![1.0, 0.2]).is_err()); // lower > upper
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Links", into = "Links")]
pub struct Chain {
    links: Vec<f32>,
    lower: Vec<f32>,
    upper: Vec<f32>,
}

/// A chain as it is written (`{"links": […], "lower": […], "upper": […]}`), before its check.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Links {
    links: Vec<f32>,
    lower: Vec<f32>,
    upper: Vec<f32>,
}

impl TryFrom<Links> for Chain {
    type Error = Error;
    fn try_from(l: Links) -> Result<Self> {
        Chain::planar(l.links, l.lower, l.upper)
    }
}

impl From<Chain> for Links {
    fn from(c: Chain) -> Self {
        Links {
            links: c.links,
            lower: c.lower,
            upper: c.upper,
        }
    }
}

impl Chain {
    /// The most joints a chain may have (the solver's poses have room for this many).
    pub const MAX_JOINTS: usize = 8;

    /// A chain with links `links` (metres) and joint limits `lower`, `upper` (radians), checked
    /// as the type's documentation says; [`Error::BadChain`] names the first thing wrong.
    pub fn planar(links: Vec<f32>, lower: Vec<f32>, upper: Vec<f32>) -> Result<Self> {
        let bad = |reason: String| Err(Error::BadChain { reason });
        let n = links.len();
        if !(1..=Self::MAX_JOINTS).contains(&n) {
            return bad(format!(
                "{n} links; a chain has 1 to {} joints",
                Self::MAX_JOINTS
            ));
        }
        if lower.len() != n || upper.len() != n {
            return bad(format!(
                "{n} links but {} lower and {} upper limits",
                lower.len(),
                upper.len()
            ));
        }
        if let Some((j, l)) = links
            .iter()
            .enumerate()
            .find(|(_, l)| !(l.is_finite() && **l > 0.0))
        {
            return bad(format!("link {j} is {l} m; links are finite and positive"));
        }
        let half_turn = std::f32::consts::PI;
        for j in 0..n {
            let (lo, hi) = (lower[j], upper[j]);
            if !(lo.is_finite()
                && hi.is_finite()
                && -half_turn <= lo
                && lo <= hi
                && hi <= half_turn)
            {
                return bad(format!(
                    "joint {j} limits [{lo}, {hi}]; limits are finite, lower ≤ upper, within [-π, π]"
                ));
            }
        }
        Ok(Self {
            links,
            lower,
            upper,
        })
    }

    /// `joints` links of `length` metres, every joint within `±limit` radians.
    pub fn uniform(joints: usize, length: f32, limit: f32) -> Result<Self> {
        Self::planar(
            vec![length; joints],
            vec![-limit; joints],
            vec![limit; joints],
        )
    }

    /// The paper's arm: three links of 1.0 m, every joint within `±limit` (radians, in
    /// `[0, π]`; clamped there, a non-finite limit is read as π).
    pub fn paper(limit: f32) -> Self {
        let limit = if limit.is_finite() {
            limit.clamp(0.0, std::f32::consts::PI)
        } else {
            std::f32::consts::PI
        };
        let arm = Arm::default();
        Self {
            links: arm.lengths.to_vec(),
            lower: vec![-limit; DOF],
            upper: vec![limit; DOF],
        }
    }

    /// Number of joints (and links).
    pub fn joints(&self) -> usize {
        self.links.len()
    }

    /// Link lengths in metres, base to tip.
    pub fn links(&self) -> &[f32] {
        &self.links
    }

    /// Each joint's lower limit (radians).
    pub fn lower(&self) -> &[f32] {
        &self.lower
    }

    /// Each joint's upper limit (radians).
    pub fn upper(&self) -> &[f32] {
        &self.upper
    }

    /// Total reach in metres: the sum of the link lengths.
    pub fn reach(&self) -> f32 {
        self.links.iter().sum()
    }

    /// The limit θmax where every joint is within the same `±θmax`; `None` where the limits
    /// are asymmetric or differ between joints.
    pub fn symmetric_limit(&self) -> Option<f32> {
        let limit = self.upper[0];
        (self.lower.iter().all(|&l| l == -limit) && self.upper.iter().all(|&u| u == limit))
            .then_some(limit)
    }

    /// The fixed-size three-joint [`Arm`] that forward kinematics, the constraints and the
    /// solvers compute with today; [`Error::BadChain`] for a chain of another length.
    pub fn arm(&self) -> Result<Arm> {
        let lengths: [f32; DOF] =
            self.links
                .as_slice()
                .try_into()
                .map_err(|_| Error::BadChain {
                    reason: format!(
                        "{} joints; the solvers take chains of {DOF} joints",
                        self.joints()
                    ),
                })?;
        Ok(Arm::new(lengths))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chain_is_checked_when_made_and_when_read() {
        let pi = std::f32::consts::PI;
        assert!(Chain::uniform(7, 3.0 / 7.0, 2.0 * pi / 3.0).is_ok());
        let cases: [(Vec<f32>, Vec<f32>, Vec<f32>); 6] = [
            (vec![], vec![], vec![]),
            (vec![1.0; 9], vec![-1.0; 9], vec![1.0; 9]),
            (vec![1.0, f32::NAN], vec![-1.0; 2], vec![1.0; 2]),
            (vec![1.0, 0.0], vec![-1.0; 2], vec![1.0; 2]),
            (vec![1.0; 2], vec![-1.0], vec![1.0; 2]),
            (vec![1.0; 2], vec![-1.0, -4.0], vec![1.0; 2]),
        ];
        for (links, lower, upper) in cases {
            let made = Chain::planar(links.clone(), lower.clone(), upper.clone());
            assert!(matches!(made, Err(Error::BadChain { .. })), "{made:?}");
            let text = serde_json::json!({"links": links, "lower": lower, "upper": upper});
            assert!(serde_json::from_value::<Chain>(text).is_err());
        }
        let asymmetric = Chain::planar(vec![0.5, 0.5], vec![-1.0, -0.2], vec![1.0, 2.0]).unwrap();
        let text = serde_json::to_string(&asymmetric).unwrap();
        assert_eq!(serde_json::from_str::<Chain>(&text).unwrap(), asymmetric);
        assert_eq!(asymmetric.symmetric_limit(), None);
        assert!(asymmetric.arm().is_err());
        assert_eq!(Chain::paper(1.0).symmetric_limit(), Some(1.0));
        assert_eq!(Chain::paper(1.0).arm().unwrap(), Arm::default());
        assert_eq!(Chain::paper(f32::NAN).symmetric_limit(), Some(pi));
    }
}
