//! A user's own solver on kinetik-core alone: projected gradient descent with Armijo
//! backtracking, written against the public `Solver` trait, `Problem` and `SolveReport`, the way
//! an embedder with its own optimiser would. It is deliberately simple; the point is that the
//! core needs nothing else.

use std::time::Instant;

use kinetik_core::{Problem, Result, SolveReport, Solver, SolverOptions, StopRule, Termination, initial_point};

/// Projected steepest descent on f = ‖r‖² with backtracking.
#[derive(Debug, Default)]
pub struct GradientDescent {
    /// Shared options.
    pub options: SolverOptions,
}

impl Solver for GradientDescent {
    fn name(&self) -> &'static str {
        "gradient-descent"
    }

    fn solve_into(&mut self, problem: &Problem, q0: &[f64], report: &mut SolveReport) -> Result<()> {
        let started = Instant::now();
        self.options.validate()?;
        report.reset(self.name());
        let mut q = Vec::new();
        initial_point(problem, q0, &mut q)?;
        let mut ws = problem.workspace();
        let n = problem.dof();
        let mut g = vec![0.0; n];
        let mut trial = vec![0.0; n];
        let mut f = problem.gradient(&q, &mut ws, &mut g)?;
        report.initial_cost = f;
        let stop = StopRule::new(&self.options, started);
        let mut step = 1.0;
        let mut it = 0;
        report.termination = loop {
            it += 1;
            let mut accepted = None;
            for _ in 0..60 {
                for i in 0..n {
                    trial[i] = q[i] - step * g[i];
                }
                problem.bounds().project(&mut trial);
                let ft = problem.cost(&trial, &mut ws)?;
                let dec: f64 = g.iter().zip(&trial).zip(&q).map(|((gi, t), x)| gi * (x - t)).sum();
                if ft <= f - 1e-4 * dec && ft < f {
                    accepted = Some(ft);
                    break;
                }
                step *= 0.5;
            }
            let Some(ft) = accepted else { break Termination::Stalled };
            let moved = q.iter().zip(&trial).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
            q.copy_from_slice(&trial);
            let before = f;
            f = problem.gradient(&q, &mut ws, &mut g)?;
            step *= 2.0;
            let qn = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            if let Some(t) = stop.after_step(before, ft, moved, qn, f64::INFINITY) {
                break t;
            }
            if let Some(t) = stop.budget(it) {
                break t;
            }
        };
        report.iterations = it;
        report.finish(problem, &q, &mut ws, started);
        Ok(())
    }
}

/// kinetik-core's crate-level example (`crates/kinetik-core/src/example.md`), run here as a
/// doctest of a crate that depends on kinetik-core alone, with no nalgebra of its own: the
/// example compiles as a user of the core writes it (issue 15: it said `use nalgebra::…`).
#[doc = include_str!("../../../crates/kinetik-core/src/example.md")]
pub struct CoreExample;
