//! Wall time of the Table 1 `K_*` grid (33 radii x 65 `dz`, nodes every 1/32
//! on radii in [0.5, 1.5]) on a thin wedge, default tol:
//! `cargo run --release -p wedgecontact-kernel --example thin_grid -- clamped 0.1 [OUT]`
//! (`OUT`: the values written there as little-endian f64, for comparisons).

use std::time::Instant;
use wedgecontact_kernel::wedge::{Face, Wedge};
use wedgecontact_kernel::Par;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let face: Face = args
        .get(1)
        .map_or("clamped", |s| s.as_str())
        .parse()
        .unwrap();
    let alpha: f64 = args.get(2).map_or(Ok(0.1), |s| s.parse()).unwrap();
    let radii: Vec<f64> = (0..33).map(|i| 0.5 + i as f64 / 32.0).collect();
    let dz: Vec<f64> = (0..65).map(|k| k as f64 / 32.0).collect();
    let t0 = Instant::now();
    let w = Wedge::new(alpha, 0.3, face).unwrap();
    let t1 = t0.elapsed().as_secs_f64();
    let g = w.k_star_grid(&radii, &dz, Par::Rayon).unwrap();
    let t2 = t0.elapsed().as_secs_f64();
    println!(
        "{face} alpha = {alpha}: Wedge::new {t1:.2} s, grid {:.2} s, total {t2:.2} s; K_*(0.5, 0.5, 0) = {}",
        t2 - t1,
        g.get(0, 0, 0)
    );
    if let Some(path) = args.get(3) {
        let bytes: Vec<u8> = g.values.iter().flat_map(|v| v.to_le_bytes()).collect();
        std::fs::write(path, bytes).unwrap();
    }
}
