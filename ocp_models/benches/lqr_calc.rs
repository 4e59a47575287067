//! LQR node evaluation at the solver-benchmark size (nx = nu = 12): the model's `calc` (column
//! axpys on the stacked `[A B]`, `[[Q N]; [Nᵀ R]]`) against the same arithmetic with six
//! nalgebra `gemv`s, with separate plain loops, and stacked `gemv`s; plus `calc_diff` and a
//! whole horizon of 16 nodes.
//!
//! `cargo bench -p ocp_models --bench lqr_calc`

use criterion::{criterion_group, criterion_main, Criterion};
use ocp_core::ActionModel;
use ocp_models::LqrModel;
use std::hint::black_box;

/// `y = M x + y` for a column-major `rows × cols` matrix (axpy over columns).
fn gemv_loops(m: &[f64], rows: usize, x: &[f64], y: &mut [f64]) {
    for (j, &xj) in x.iter().enumerate() {
        let col = &m[j * rows..(j + 1) * rows];
        for (yi, &mij) in y.iter_mut().zip(col) {
            *yi += mij * xj;
        }
    }
}

/// `y = Mᵀ x + y` (dot products with columns).
fn gemv_tr_loops(m: &[f64], rows: usize, x: &[f64], y: &mut [f64]) {
    for (j, yj) in y.iter_mut().enumerate() {
        let col = &m[j * rows..(j + 1) * rows];
        *yj += col.iter().zip(x).map(|(a, b)| a * b).sum::<f64>();
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn bench(c: &mut Criterion) {
    let (nx, nu) = (12, 12);
    let m = LqrModel::random(nx, nu, 1);
    let x: Vec<f64> = (0..nx).map(|i| (i as f64 * 0.37).sin()).collect();
    let u: Vec<f64> = (0..nu).map(|i| (i as f64 * 0.71).cos()).collect();
    let mut d = m.create_data();

    c.bench_function("lqr12/model calc", |b| {
        b.iter(|| {
            m.calc(&mut d, black_box(&x), black_box(&u));
            black_box(d.cost)
        })
    });
    c.bench_function("lqr12/model calc+calc_diff", |b| {
        b.iter(|| {
            m.calc(&mut d, black_box(&x), black_box(&u));
            m.calc_diff(&mut d, black_box(&x), black_box(&u));
            black_box(d.cost)
        })
    });

    let (mut xg, mut lxg, mut lug) =
        (nalgebra::DVector::zeros(nx), nalgebra::DVector::zeros(nx), nalgebra::DVector::zeros(nu));
    c.bench_function("lqr12/calc (six nalgebra gemv)", |b| {
        b.iter(|| {
            let (xv, uv) = (ocp_core::linalg::vview(black_box(&x)), ocp_core::linalg::vview(black_box(&u)));
            xg.copy_from(m.f());
            xg.gemv(1.0, m.a(), &xv, 1.0);
            xg.gemv(1.0, m.b(), &uv, 1.0);
            lxg.copy_from(m.q_vec());
            lxg.gemv(1.0, m.q(), &xv, 1.0);
            lxg.gemv(1.0, m.n(), &uv, 1.0);
            lug.copy_from(m.r_vec());
            lug.gemv(1.0, m.r(), &uv, 1.0);
            lug.gemv_tr(1.0, m.n(), &xv, 1.0);
            black_box(0.5 * (lxg.dot(&xv) + m.q_vec().dot(&xv) + lug.dot(&uv) + m.r_vec().dot(&uv)))
        })
    });

    let (a, bm, q, r, n) = (m.a().as_slice(), m.b().as_slice(), m.q().as_slice(), m.r().as_slice(), m.n().as_slice());
    let (f, qv, rv) = (m.f().as_slice(), m.q_vec().as_slice(), m.r_vec().as_slice());
    let (mut xn, mut lx, mut lu) = (vec![0.0; nx], vec![0.0; nx], vec![0.0; nu]);
    c.bench_function("lqr12/calc (separate nalgebra-free loops)", |b| {
        b.iter(|| {
            let (x, u) = (black_box(&x[..]), black_box(&u[..]));
            xn.copy_from_slice(f);
            gemv_loops(a, nx, x, &mut xn);
            gemv_loops(bm, nx, u, &mut xn);
            lx.copy_from_slice(qv);
            gemv_loops(q, nx, x, &mut lx);
            gemv_loops(n, nx, u, &mut lx);
            lu.copy_from_slice(rv);
            gemv_loops(r, nu, u, &mut lu);
            gemv_tr_loops(n, nx, x, &mut lu);
            black_box(0.5 * (dot(&lx, x) + dot(qv, x) + dot(&lu, u) + dot(rv, u)))
        })
    });

    // Stacked variant: z = (x, u), x⁺ = f + [A B] z, g = (q, r) + [[Q N]; [Nᵀ R]] z.
    let nz = nx + nu;
    let mut ab = nalgebra::DMatrix::zeros(nx, nz);
    ab.view_mut((0, 0), (nx, nx)).copy_from(m.a());
    ab.view_mut((0, nx), (nx, nu)).copy_from(m.b());
    let mut h = nalgebra::DMatrix::zeros(nz, nz);
    h.view_mut((0, 0), (nx, nx)).copy_from(m.q());
    h.view_mut((0, nx), (nx, nu)).copy_from(m.n());
    h.view_mut((nx, 0), (nu, nx)).copy_from(&m.n().transpose());
    h.view_mut((nx, nx), (nu, nu)).copy_from(m.r());
    let g0 = nalgebra::DVector::from_iterator(nz, qv.iter().chain(rv).copied());
    let fv = m.f().clone();
    let (mut z, mut g, mut xn2) =
        (nalgebra::DVector::zeros(nz), nalgebra::DVector::zeros(nz), nalgebra::DVector::zeros(nx));
    c.bench_function("lqr12/calc (stacked gemv)", |b| {
        b.iter(|| {
            let (x, u) = (black_box(&x[..]), black_box(&u[..]));
            z.as_mut_slice()[..nx].copy_from_slice(x);
            z.as_mut_slice()[nx..].copy_from_slice(u);
            xn2.copy_from(&fv);
            xn2.gemv(1.0, &ab, &z, 1.0);
            g.copy_from(&g0);
            g.gemv(1.0, &h, &z, 1.0);
            black_box(0.5 * (g.dot(&z) + g0.dot(&z)))
        })
    });
    c.bench_function("lqr12/calc (stacked loops)", |b| {
        b.iter(|| {
            let (x, u) = (black_box(&x[..]), black_box(&u[..]));
            let zs = z.as_mut_slice();
            zs[..nx].copy_from_slice(x);
            zs[nx..].copy_from_slice(u);
            let xs = xn2.as_mut_slice();
            xs.copy_from_slice(fv.as_slice());
            gemv_loops(ab.as_slice(), nx, zs, xs);
            let gs = g.as_mut_slice();
            gs.copy_from_slice(g0.as_slice());
            gemv_loops(h.as_slice(), nz, zs, gs);
            black_box(0.5 * (dot(gs, zs) + dot(g0.as_slice(), zs)))
        })
    });

    let mut datas: Vec<_> = (0..16).map(|_| m.create_data()).collect();
    c.bench_function("lqr12/horizon 16 calc+calc_diff", |b| {
        b.iter(|| {
            for d in datas.iter_mut() {
                m.calc(d, black_box(&x), black_box(&u));
                m.calc_diff(d, &x, &u);
            }
            black_box(datas[15].cost)
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
