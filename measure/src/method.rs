//! The ways of solving that the comparison table sets side by side.

use ldl_ik::solve::HOME_POSE;
use ldl_ik::{refine, Outcome, Problem, RefineOptions, Result, Solver};

/// The ways of solving that `trainer compare` sets side by side, in its table's order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// The network alone ([`Solver::solve`]).
    Network,
    /// The network, then refinement ([`Solver::solve_refined`], [`RefineOptions::NETWORK`]).
    NetworkRefined,
    /// A compact network (`www/models/compact`), then the same refinement: the fast path.
    CompactRefined,
    /// The numerical method alone from [`HOME_POSE`], no restarts ([`RefineOptions::NUMERICAL`]).
    FixedPose,
    /// The numerical method from [`HOME_POSE`], then random restarts ([`RefineOptions::NUMERICAL`]).
    Restarts,
}

impl Method {
    /// All five, in table order.
    pub const ALL: [Method; 5] = [
        Method::Network,
        Method::NetworkRefined,
        Method::CompactRefined,
        Method::FixedPose,
        Method::Restarts,
    ];

    /// A short stable name (`network+refine`), used as a key in timing files.
    pub fn name(self) -> &'static str {
        match self {
            Method::Network => "network",
            Method::NetworkRefined => "network+refine",
            Method::CompactRefined => "compact+refine",
            Method::FixedPose => "numerical-fixed",
            Method::Restarts => "numerical-restarts",
        }
    }

    /// The model this method runs: the compact one for [`Method::CompactRefined`], else the
    /// main one (the numerical methods use only its task and arm).
    pub fn solver<'a>(self, main: &'a Solver, compact: &'a Solver) -> &'a Solver {
        if self == Method::CompactRefined {
            compact
        } else {
            main
        }
    }

    /// Solves `problem` this way with `solver` (see [`Method::solver`]).
    pub fn solve(self, solver: &Solver, problem: &Problem) -> Result<Outcome> {
        let (task, arm) = (solver.task(), solver.arm());
        Ok(match self {
            Method::Network => solver.solve(problem)?.outcome,
            Method::NetworkRefined | Method::CompactRefined => {
                solver
                    .solve_refined(problem, &RefineOptions::NETWORK)?
                    .outcome
            }
            Method::FixedPose => {
                let options = RefineOptions::NUMERICAL.without_restarts();
                refine(task, arm, problem, &[HOME_POSE], &options)?.outcome
            }
            Method::Restarts => {
                refine(task, arm, problem, &[HOME_POSE], &RefineOptions::NUMERICAL)?.outcome
            }
        })
    }
}
