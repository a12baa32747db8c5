//! The bare active-set method from a warm start far from the answer: force
//! control's bracket search starts each inner solve from the pressure of a
//! much smaller indentation, and must cost about what a cold start costs.

use wedgecontact_solver::equilibrium::{solve_grid, Warm};
use wedgecontact_solver::grid::Grid;
use wedgecontact_solver::scene::{Load, Scene};
use wedgecontact_solver::{solve, SolveOptions};

/// Half-space Hertz (`lam = inf`, bare, `a0 = b0 = 0.3`).
fn hertz(load: Load) -> Scene {
    Scene {
        lam: f64::INFINITY,
        eps: 0.5,
        a0: 0.3,
        b0: 0.3,
        compliance: 0.0,
        load,
        ..Scene::table1(wedgecontact_kernel::wedge::Face::Sliding, 0.0)
    }
}

fn at(delta: f64) -> Scene {
    hertz(Load::Displacement { delta, gamma: 0.0 })
}

#[test]
fn a_warm_start_from_a_smaller_indentation_costs_what_a_cold_start_costs() {
    // Before the entering nodes started at -u / ||C||_inf (they started at
    // -u / c_pp), the warm solves took 52 (delta 0.1) and did not converge
    // (delta 0.2) at h = 1/64, against 20-27 cold.
    let grid = Grid::new(0.5, 1.0 / 64.0).unwrap();
    let opts = SolveOptions::default();
    let from = solve_grid(&at(0.05), &grid, &opts, None).unwrap();
    for delta in [0.1, 0.2] {
        let cold = solve_grid(&at(delta), &grid, &opts, None).unwrap();
        let w = Warm {
            grid: &grid,
            q: &from.q,
            delta: 0.05,
            gamma: 0.0,
        };
        let warm = solve_grid(&at(delta), &grid, &opts, Some(w)).unwrap();
        assert!(
            warm.iterations <= cold.iterations + 10,
            "delta {delta}: warm {} against cold {} iterations",
            warm.iterations,
            cold.iterations
        );
        let dp = (warm.force - cold.force).abs() / cold.force;
        assert!(dp < 1e-9, "delta {delta}: warm and cold P differ by {dp:e}");
    }
}

#[test]
fn force_control_of_half_space_hertz_converges_at_h_1_128() {
    // It stagnated here (residual 0.26 after 311 iterations): the bracket
    // search doubled delta from the previous level's answer.
    let p = 4.0 / (3.0 * std::f64::consts::PI) * (1.0f64 / 0.6).sqrt() * 0.05f64.powf(1.5);
    let scene = hertz(Load::Force {
        force: p,
        center: None,
    });
    let opts = SolveOptions {
        h: Some(1.0 / 128.0),
        ..Default::default()
    };
    let sol = solve(&scene, &opts).unwrap();
    assert!(
        (sol.force / p - 1.0).abs() < 1e-6,
        "P = {} for {p}",
        sol.force
    );
    assert!((sol.delta - 0.05).abs() < 1e-3, "delta = {}", sol.delta);
}
