//! Issue 19 item 1: a contact near the wedge's edge is refused, naming
//! `lam - eps`, before anything that grows with `1 / (lam - eps)` is
//! allocated (it used to abort the process on a 58 GB allocation).

use wedgecontact_solver::cache::KernelCache;
use wedgecontact_solver::grid::Grid;
use wedgecontact_solver::memory::MEMORY_BUDGET;
use wedgecontact_solver::operator::Operator;
use wedgecontact_solver::{solve, Domain, Face, Scene, SolveOptions, SolverError};

fn near(face: Face, gap: f64) -> Scene {
    let mut s = Scene::table1(face, 0.0);
    s.lam = s.eps + gap;
    s
}

#[test]
fn near_edge_scene_is_refused_naming_lam_minus_eps() {
    // (Problem A at 90 degrees is the mirror image, no Psi line: it solves.)
    for face in [Face::Clamped, Face::Free] {
        // The paper's rectangle S reaches to 1e-9 from the edge (the automatic
        // one would snap to the contact, 1/16 from it).
        let opts = SolveOptions {
            h: Some(1.0 / 16.0),
            domain: Domain::Fixed,
            ..Default::default()
        };
        let e = solve(&near(face, 1e-9), &opts).unwrap_err();
        let text = e.to_string();
        let SolverError::NearEdge {
            gap,
            bytes,
            budget,
            fits,
            ..
        } = e
        else {
            panic!("{face:?}: {text}");
        };
        assert!((gap - 1e-9).abs() < 1e-15, "{gap:e}");
        assert!(bytes > budget && budget == MEMORY_BUDGET, "{text}");
        assert!(text.contains("lam - eps = 1.000e-9"), "{text}");
        // What the message calls the smallest gap that fits does fit, and
        // a gap a little below it does not.
        assert!(fits > 1e-7 && fits < 1e-2, "{face:?}: {fits:e}");
        let grid = Grid::new(0.5, 1.0 / 16.0).unwrap();
        let (cache, tol) = (KernelCache::new(), opts.kernel_tol());
        let need = |g: f64| Operator::bytes_for(&near(face, g), &grid, tol, &cache).unwrap();
        assert!(need(fits * 1.001) <= MEMORY_BUDGET, "{face:?}");
        assert!(need(fits * 0.9) > MEMORY_BUDGET, "{face:?}");
        assert!(Operator::check_fits(&near(face, fits * 1.001), &grid, tol, &cache).is_ok());
    }
}

#[test]
fn far_from_the_edge_the_need_is_the_operator_bound() {
    // Table 1's scene (lam - eps = 0.5): the K_* transient (Bessel rows,
    // 4.8 MB at h = 1/16) is counted on top of the operator bound, and small.
    let grid = Grid::new(0.5, 1.0 / 16.0).unwrap();
    let scene = Scene::table1(Face::Clamped, 0.0);
    let need = Operator::bytes_for(&scene, &grid, 1e-10, &KernelCache::new()).unwrap();
    assert!(
        need >= Operator::bytes_needed(&grid) && need < 8 << 20,
        "{need}"
    );
}
