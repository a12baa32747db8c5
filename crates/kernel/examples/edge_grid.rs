//! Wall time of a `K_*` grid near the edge: radii from `gap` (the distance of
//! the contact rectangle from the edge) in steps of 1/16 over a width of 1, and
//! `dz = k/16` up to 2, default tol, Problem B at 90 degrees:
//! `cargo run --release --example edge_grid -- 0.01`.

use std::time::Instant;
use wedgecontact_kernel::wedge::{Face, Wedge};
use wedgecontact_kernel::Par;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let gap: f64 = args.get(1).map_or(Ok(0.01), |s| s.parse()).unwrap();
    let tol: f64 = args.get(2).map_or(Ok(1e-10), |s| s.parse()).unwrap();
    let radii: Vec<f64> = (0..17).map(|i| gap + i as f64 / 16.0).collect();
    let dz: Vec<f64> = (0..33).map(|k| k as f64 / 16.0).collect();
    let opts = wedgecontact_kernel::wedge::WedgeOptions { tol };
    let new = Wedge::with_options(std::f64::consts::FRAC_PI_2, 0.3, Face::Clamped, opts).unwrap();
    // "before": the s = e^t map only (the route before the softplus map).
    for (name, w) in [("before", new.clone().with_log_s_map()), ("after", new)] {
        let t0 = Instant::now();
        let g = w.k_star_grid(&radii, &dz, Par::Rayon).unwrap();
        println!(
            "gap = {gap} {name}: {} s-nodes, grid {:.3} s; K_*(r0, r0, 0) = {}",
            w.s_nodes(&radii, &dz),
            t0.elapsed().as_secs_f64(),
            g.get(0, 0, 0)
        );
    }
}
