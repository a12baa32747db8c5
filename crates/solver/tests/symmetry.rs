//! The `y -> -y` symmetry of a centred punch (issue 22 item 3): its products
//! take the mirror path (half the transforms along x and of the `K_*`
//! products), the solution says so and is even bit for bit, and it agrees
//! with the same punch moved off the axis by a hair, which takes the general path.

use wedgecontact_kernel::wedge::Face;
use wedgecontact_solver::punch::Profile;
use wedgecontact_solver::scene::Scene;
use wedgecontact_solver::{solve, SolveOptions};

fn run(face: Face, compliance: f64, y0: f64) -> wedgecontact_solver::Solution {
    let scene = Scene {
        punch: Some(Profile::Paraboloid {
            a0: 0.3,
            b0: 0.05,
            x0: 0.0,
            y0,
        }),
        ..Scene::table1(face, compliance)
    };
    let opts = SolveOptions {
        h: Some(1.0 / 32.0),
        ..Default::default()
    };
    solve(&scene, &opts).unwrap()
}

#[test]
fn a_centred_punch_uses_the_mirror_and_agrees_with_an_uncentred_one() {
    for (face, a) in [(Face::Clamped, 0.0), (Face::Free, 0.3)] {
        let even = run(face, a, 0.0);
        let (nx, ny) = (even.x.len(), even.y.len());
        let p = &even.pressure;
        for j in 0..ny / 2 {
            assert_eq!(p[j * nx..(j + 1) * nx], p[(ny - 1 - j) * nx..(ny - j) * nx]);
        }
        let prod = even.products;
        assert!(
            prod.total > 5 && prod.mirror == prod.total,
            "{face:?}: {prod:?}"
        );
        // 1e-9 off the axis: the gap is not even, the products are general
        // (but for an even start, e.g. zero pressure), the answer the same
        // to the tolerance.
        let off = run(face, a, 1e-9);
        let o = off.products;
        assert!(o.total > 5 && 5 * o.mirror < o.total, "{face:?}: {o:?}");
        let rel = (even.force / off.force - 1.0).abs();
        assert!(
            rel < 1e-11,
            "{face:?}: P {} vs {} ({rel:e})",
            even.force,
            off.force
        );
        eprintln!("{face:?}: {prod:?} {o:?} rel {rel:e}");
    }
}

/// The exact zero of `K_*`'s contribution beyond the contact's reach: on the
/// paper's `S` (`|x| <= 0.5`) Table 1's contact (`|x| <= 0.41`) leaves whole
/// columns of zero pressure, which the `K_*` sums skip and the solution
/// counts; the half-space has no `K_*` and skips nothing. The sums with and
/// without the skip are the same (exact zeros), which the operator's own
/// tests check against its dense matrix.
#[test]
fn columns_beyond_the_contact_are_skipped_and_counted() {
    use wedgecontact_solver::Domain;
    let opts = SolveOptions {
        h: Some(1.0 / 64.0),
        domain: Domain::Fixed,
        ..Default::default()
    };
    let sol = solve(&Scene::table1(Face::Clamped, 0.0), &opts).unwrap();
    let nx = sol.x.len();
    let zero: usize = (0..nx)
        .filter(|&k| (0..sol.y.len()).all(|j| sol.pressure[j * nx + k] == 0.0))
        .count();
    let p = sol.products;
    assert!(zero >= 8, "{zero} zero columns");
    // The final products see (about) the final contact; the first ones a
    // smaller or larger one: on average some, and never more than all zero columns.
    assert!(
        p.skipped_columns > 0 && p.skipped_columns <= p.total * nx,
        "{p:?}"
    );
    let half = Scene {
        lam: f64::INFINITY,
        ..Scene::table1(Face::Clamped, 0.0)
    };
    assert_eq!(solve(&half, &opts).unwrap().products.skipped_columns, 0);
}
