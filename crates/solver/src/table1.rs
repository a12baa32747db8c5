//! The paper's Table 1 (spec section 6) and ours beside it.
//!
//! ```no_run
//! use wedgecontact_solver::{table1, SolveOptions};
//! let rows = table1::compute(&SolveOptions::default());
//! println!("{}", table1::format(&rows));
//! ```

use wedgecontact_kernel::{wedge::Face, Par};

use crate::base::error::Result;
use crate::model::scene::Scene;
use crate::report::solution::Solution;
use crate::{solve, SolveOptions};

/// The abscissae of the table, `x = -0.375 ... 0.375` at `y = 0`.
pub const XS: [f64; 7] = [-0.375, -0.25, -0.125, 0.0, 0.125, 0.25, 0.375];

/// One row of the paper's table: `q(x, 0) * 1e3` (None = a dash, outside
/// the contact area) and `P * 1e3`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperRow {
    /// Problem A, B or C.
    pub face: Face,
    /// Coating compliance `A`.
    pub compliance: f64,
    /// `q(x, 0) * 1e3` at [`XS`].
    pub q: [Option<f64>; 7],
    /// `P * 1e3`.
    pub force: f64,
}

const fn row(face: Face, compliance: f64, q: [Option<f64>; 7], force: f64) -> PaperRow {
    PaperRow {
        face,
        compliance,
        q,
        force,
    }
}

/// Table 1 of Aleksandrov & Pozharskii (2008), as printed.
pub const PAPER: [PaperRow; 9] = {
    use Face::{Clamped as B, Free as C, Sliding as A};
    const N: Option<f64> = None;
    const fn s(v: f64) -> Option<f64> {
        Some(v)
    }
    [
        row(
            A,
            0.0,
            [N, s(1.12), s(20.7), s(24.5), s(21.1), s(2.58), N],
            8.98,
        ),
        row(
            A,
            0.3,
            [
                s(0.00225),
                s(1.64),
                s(4.53),
                s(5.80),
                s(4.56),
                s(1.68),
                s(0.00378),
            ],
            2.12,
        ),
        row(
            A,
            0.5,
            [
                s(0.0110),
                s(0.727),
                s(1.90),
                s(2.44),
                s(1.91),
                s(0.734),
                s(0.0119),
            ],
            0.891,
        ),
        row(
            B,
            0.0,
            [N, s(8.82), s(24.3), s(27.2), s(23.7), s(6.61), N],
            12.6,
        ),
        row(
            B,
            0.3,
            [
                s(0.0196),
                s(1.97),
                s(5.00),
                s(6.27),
                s(4.95),
                s(1.92),
                s(0.0140),
            ],
            2.40,
        ),
        row(
            B,
            0.5,
            [
                s(0.0177),
                s(0.790),
                s(2.00),
                s(2.54),
                s(1.99),
                s(0.782),
                s(0.0163),
            ],
            0.947,
        ),
        row(C, 0.0, [N, N, s(19.2), s(23.6), s(20.4), s(1.48), N], 8.15),
        row(
            C,
            0.3,
            [
                s(0.000478),
                s(1.53),
                s(4.36),
                s(5.63),
                s(4.42),
                s(1.60),
                s(0.00193),
            ],
            2.03,
        ),
        row(
            C,
            0.5,
            [
                s(0.00918),
                s(0.706),
                s(1.87),
                s(2.40),
                s(1.88),
                s(0.718),
                s(0.0106),
            ],
            0.873,
        ),
    ]
};

/// Our values for one row of the table beside the paper's.
#[derive(Debug, Clone)]
pub struct Row {
    /// The paper's row.
    pub paper: PaperRow,
    /// Our `q(x, 0) * 1e3` at [`XS`].
    pub q: [f64; 7],
    /// Our `P * 1e3`.
    pub force: f64,
    /// `ours / paper - 1` at [`XS`] (None where the paper has a dash).
    pub q_rel: [Option<f64>; 7],
    /// `ours / paper - 1` for `P`.
    pub force_rel: f64,
    /// The full solution.
    pub solution: Solution,
}

/// Solve the Table 1 scene of `paper` and compare.
pub fn compute_row(paper: &PaperRow, opts: &SolveOptions) -> Result<Row> {
    let solution = solve(&Scene::table1(paper.face, paper.compliance), opts)?;
    let q = XS.map(|x| solution.pressure_at(x, 0.0) * 1e3);
    let mut q_rel = [None; 7];
    for k in 0..7 {
        q_rel[k] = paper.q[k].map(|p| q[k] / p - 1.0);
    }
    let force = solution.force * 1e3;
    Ok(Row {
        paper: *paper,
        q,
        force,
        q_rel,
        force_rel: force / paper.force - 1.0,
        solution,
    })
}

/// All nine rows (A, B, C x compliance 0, 0.3, 0.5); a row whose kernel is
/// not available yet is an `Err`.
///
/// With `opts.par = Par::Rayon` the three faces run concurrently, each
/// face's rows in order: the coated rows then find the bare row's `K_*`
/// parts in `opts.cache` (faces have different wedges, so no entry is built
/// twice), and the serial parts of one solve (the iteration's own steps)
/// overlap another face's work. Every row is a pure function of its scene
/// and `opts`, so the numbers are those of `Par::Seq`.
pub fn compute(opts: &SolveOptions) -> Vec<(PaperRow, Result<Row>)> {
    let face = |rows: &[PaperRow]| -> Vec<(PaperRow, Result<Row>)> {
        rows.iter().map(|p| (*p, compute_row(p, opts))).collect()
    };
    match opts.par {
        Par::Seq => face(&PAPER),
        Par::Rayon => {
            // The bare clamped and free rows cost the most: start them first.
            let (c, (b, a)) = rayon::join(
                || face(&PAPER[6..9]),
                || rayon::join(|| face(&PAPER[3..6]), || face(&PAPER[0..3])),
            );
            a.into_iter().chain(b).chain(c).collect()
        }
    }
}

/// A plain-text table: for each row, the paper's line, ours, and the relative
/// differences in percent.
pub fn format(rows: &[(PaperRow, Result<Row>)]) -> String {
    let mut s = String::new();
    s.push_str("problem   A   |");
    for x in XS {
        s.push_str(&format!(" {x:>9}"));
    }
    s.push_str(" |       P   |     h    err.est  method  kernel/assembly/iteration s\n");
    for (paper, row) in rows {
        let head = format!("{}       {:.1} |", paper.face.letter(), paper.compliance);
        s.push_str(&head);
        for v in paper.q {
            match v {
                Some(v) => s.push_str(&format!(" {v:>9.4}")),
                None => s.push_str(&format!(" {:>9}", "-")),
            }
        }
        s.push_str(&format!(" | {:>9.4} | paper\n", paper.force));
        match row {
            Ok(r) => {
                s.push_str("          ours |");
                for v in r.q {
                    s.push_str(&format!(" {v:>9.4}"));
                }
                let sol = &r.solution;
                s.push_str(&format!(
                    " | {:>9.4} | {:>8.5} {:>9.1e} {:>7} {:.2}/{:.2}/{:.2}\n",
                    r.force,
                    sol.h,
                    sol.error_estimate,
                    sol.method,
                    sol.timings.kernel,
                    sol.timings.assembly,
                    sol.timings.iteration
                ));
                s.push_str("        diff % |");
                for v in r.q_rel {
                    match v {
                        Some(v) => s.push_str(&format!(" {:>9.2}", 100.0 * v)),
                        None => s.push_str(&format!(" {:>9}", "")),
                    }
                }
                s.push_str(&format!(" | {:>9.2} |\n", 100.0 * r.force_rel));
            }
            Err(e) => s.push_str(&format!("          ours: not available ({e})\n")),
        }
    }
    s
}
