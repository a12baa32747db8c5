//! Print the predicted bytes of the bare clamped Table 1 scene at `h = 1/k`.
use wedgecontact_solver::{domain::grid_bytes, Domain, Face, Scene, SolveOptions};
fn main() {
    let k: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(128);
    let opts = SolveOptions {
        domain: Domain::Fixed,
        ..Default::default()
    };
    let b = grid_bytes(&Scene::table1(Face::Clamped, 0.0), &opts, 1.0 / k as f64).unwrap();
    println!("{:.1} MiB", b as f64 / 1048576.0);
}
