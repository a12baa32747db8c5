//! The influence operator: one matvec `C q` and the assembly of `C`
//! (`C_R` and its 2-D spectrum; the half-space, so no `K_*` table is timed),
//! on the Table 1 rectangle `|x| <= 0.5, |y| <= 1` at `h = 1/32 ... 1/256`;
//! and the matvec of the bare clamped Table 1 scene (with its `K_*` part:
//! dense blocks at `h = 1/32`, the factored Chebyshev form from `h = 1/64`).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use wedgecontact_solver::grid::Grid;
use wedgecontact_solver::operator::Operator;
use wedgecontact_solver::{Face, Par, Scene};

fn half_space() -> Scene {
    let mut s = Scene::table1(Face::Sliding, 0.0);
    s.lam = f64::INFINITY;
    s
}

fn matvec(c: &mut Criterion) {
    apply_group(c, "operator_apply", half_space(), &[32, 64, 128, 256]);
    apply_group(
        c,
        "operator_apply_clamped",
        Scene::table1(Face::Clamped, 0.0),
        &[32, 64, 128, 256],
    );
}

fn apply_group(c: &mut Criterion, name: &str, scene: Scene, ks: &[usize]) {
    let mut g = c.benchmark_group(name);
    g.sample_size(20);
    for &k in ks {
        let grid = Grid::new(0.5, 1.0 / k as f64).unwrap();
        let op = Operator::new(&scene, &grid, Par::Seq).unwrap();
        let q: Vec<f64> = (0..grid.len()).map(|p| (p % 7) as f64 / 7.0).collect();
        let mut out = vec![0.0; q.len()];
        for (name, par) in [("seq", Par::Seq), ("rayon", Par::Rayon)] {
            g.bench_with_input(BenchmarkId::new(name, k), &k, |b, _| {
                b.iter(|| op.apply(&q, &mut out, par))
            });
        }
    }
    g.finish();
}

fn assembly(c: &mut Criterion) {
    let scene = half_space();
    let mut g = c.benchmark_group("operator_new");
    g.sample_size(10);
    for k in [32, 64, 128] {
        let grid = Grid::new(0.5, 1.0 / k as f64).unwrap();
        g.bench_with_input(BenchmarkId::new("seq", k), &k, |b, _| {
            b.iter(|| Operator::new(&scene, &grid, Par::Seq).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, matvec, assembly);
criterion_main!(benches);
