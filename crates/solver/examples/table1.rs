//! Print the paper's Table 1 beside ours (spec section 6).
//!
//! `cargo run --release -p wedgecontact-solver --example table1 [tol] [h]`:
//! with `h`, every row is solved on that fixed grid and its values are also
//! printed to full precision (to compare builds).
use wedgecontact_solver::{table1, SolveOptions};

fn main() {
    let arg = |i: usize| std::env::args().nth(i).and_then(|s| s.parse::<f64>().ok());
    let tol = arg(1).unwrap_or(1e-4);
    let opts = SolveOptions {
        tol,
        h: arg(2),
        ..Default::default()
    };
    let rows = table1::compute(&opts);
    println!("Table 1: q(x, 0) * 1e3 and P * 1e3 (tol {tol:e})");
    print!("{}", table1::format(&rows));
    for (p, r) in &rows {
        if let Ok(r) = r {
            println!(
                "{} A={}: attempts: {}",
                p.face.letter(),
                p.compliance,
                r.solution
                    .attempts
                    .iter()
                    .map(|a| a.to_string())
                    .collect::<Vec<_>>()
                    .join(" | ")
            );
            if opts.h.is_some() {
                let q: Vec<String> = r.q.iter().map(|v| format!("{v:.17e}")).collect();
                println!(
                    "raw {} {} {:.17e} {}",
                    p.face.letter(),
                    p.compliance,
                    r.force,
                    q.join(" ")
                );
            }
        }
    }
}
