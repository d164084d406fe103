//! The shared solver interface: [`Solver`], and the [`Attempt`] a restarting solve runs.
//!
//! Every solver crate implements [`Solver`], so solvers can be swapped and compared on the same
//! problems. A solve that does not reach its tolerances is still `Ok`: the report's
//! [`Termination`](crate::Termination) says why it stopped. `Err` is only for setup mistakes
//! (wrong θ length, NaN).

use std::time::Instant;

use crate::error::Result;
use crate::problem::Problem;
use crate::report::SolveReport;
use crate::restarts::StagnationRule;

/// An IK solver. Holds its options and scratch; the problem is passed in.
pub trait Solver {
    /// A short, stable name (`"lm"`, `"ccd"`, ...).
    fn name(&self) -> &'static str;

    /// Solves `problem` from `q0` (brought into the bounds first), writing into `report`.
    ///
    /// Reusing `report` (and the solver) across calls avoids all allocation once their buffers
    /// have grown. `Err` only for setup mistakes: wrong `q0` length, non-finite `q0`, an empty
    /// problem, invalid options.
    fn solve_into(&mut self, problem: &Problem, q0: &[f64], report: &mut SolveReport) -> Result<()>;

    /// One attempt of a restarting solve ([`Restarting`](crate::Restarting)): as
    /// [`solve_into`](Self::solve_into), but timed from `attempt.started` (the time budget and
    /// the report's `elapsed` cover the whole solve) and, while restarts remain, free to give up
    /// early on an attempt that stagnates (`attempt.abandon`). The default runs `solve_into`: a
    /// solver that cannot give up early (an external backend) still restarts correctly.
    fn solve_attempt(
        &mut self,
        problem: &Problem,
        q0: &[f64],
        report: &mut SolveReport,
        attempt: &Attempt,
    ) -> Result<()> {
        let _ = attempt;
        self.solve_into(problem, q0, report)
    }

    /// Solves `problem` from the guesses first, in order, and then from `q0`: guesses that may
    /// be good (the solutions of nearby targets) without giving up the caller's own start.
    /// [`Restarting`](crate::Restarting) runs the first guess as its first attempt and the
    /// other guesses and `q0` as its first restarts, then samples the rest around `q0` as
    /// usual, all within `max_restarts`; it uses only as many guesses as leave `q0` a restart
    /// before the kept-back ones, so `q0` is always tried. A solver without restarts (the
    /// default) has one attempt, from `q0`: the guesses are checked, not used. `Err` as for
    /// [`solve_into`](Self::solve_into), for `q0` or any guess.
    fn solve_with_guesses(
        &mut self,
        problem: &Problem,
        guesses: &[&[f64]],
        q0: &[f64],
        report: &mut SolveReport,
    ) -> Result<()> {
        for g in guesses {
            crate::kinematics::check_q(problem.rig(), g)?;
        }
        self.solve_into(problem, q0, report)
    }

    /// Like [`solve_into`](Self::solve_into), returning a fresh report.
    fn solve(&mut self, problem: &Problem, q0: &[f64]) -> Result<SolveReport> {
        let mut r = SolveReport::default();
        self.solve_into(problem, q0, &mut r)?;
        Ok(r)
    }
}

/// Brings a copy of `q0` into the problem's bounds ([`Bounds::project`](crate::Bounds::project)) after checking it, into `q` (reused).
pub fn initial_point(problem: &Problem, q0: &[f64], q: &mut Vec<f64>) -> Result<()> {
    crate::kinematics::check_q(problem.rig(), q0)?;
    q.clear();
    q.extend_from_slice(q0);
    problem.bounds().project(q);
    Ok(())
}

impl<S: Solver + ?Sized> Solver for Box<S> {
    fn name(&self) -> &'static str {
        (**self).name()
    }

    fn solve_into(&mut self, problem: &Problem, q0: &[f64], report: &mut SolveReport) -> Result<()> {
        (**self).solve_into(problem, q0, report)
    }

    fn solve_attempt(
        &mut self,
        problem: &Problem,
        q0: &[f64],
        report: &mut SolveReport,
        attempt: &Attempt,
    ) -> Result<()> {
        (**self).solve_attempt(problem, q0, report, attempt)
    }

    fn solve_with_guesses(
        &mut self,
        problem: &Problem,
        guesses: &[&[f64]],
        q0: &[f64],
        report: &mut SolveReport,
    ) -> Result<()> {
        (**self).solve_with_guesses(problem, guesses, q0, report)
    }
}

/// How one attempt of a solve runs: when the whole solve started, and whether it may give up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attempt {
    /// When the whole solve (all attempts) started.
    pub started: Instant,
    /// `Some` while restarts remain: the attempt may be abandoned when it stagnates.
    pub abandon: Option<Abandon>,
    /// A later attempt of the same solve: the same problem and options as the attempt before,
    /// on the same solver, so the option and shape checks that attempt made are not repeated
    /// (θ₀ is still checked). With [required](crate::Term::required) terms, such an attempt's
    /// report leaves `initial_cost` NaN (the restart path reports the first attempt's).
    pub repeat: bool,
    /// The attempt resumes an abandoned one from the point where it stopped (the restart path's
    /// kept-back restarts): it runs the whole problem from there, without the goals-only stage
    /// of a problem with [required](crate::Term::required) terms, which that attempt already
    /// ran.
    pub resume: bool,
}

impl Attempt {
    /// A single attempt starting now, run to the end.
    pub fn single() -> Self {
        Attempt { started: Instant::now(), abandon: None, repeat: false, resume: false }
    }
}

/// When an attempt may be abandoned (see [`StagnationRule`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Abandon {
    /// The rule; `None` takes the solver's own.
    pub rule: Option<StagnationRule>,
    /// Costs at or below this never count as stagnating (the square of the position tolerance).
    pub floor: f64,
}
