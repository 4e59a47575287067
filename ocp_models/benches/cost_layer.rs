//! The cost layer's price: the cost-composed `Unicycle` (state and control residuals, weighted
//! quadratic activations, a cost sum) against a hand-written unicycle with the same cost
//! `ℓ = 50‖x‖² + ½‖u‖²` and the same dynamics, as Crocoddyl's `ActionModelUnicycle` is written:
//! one node's `calc` + `calc_diff`, and a horizon of 100 nodes. Before timing, the two models'
//! values and derivatives are asserted equal at the benchmark's points.
//!
//! `cargo bench -p ocp_models --bench cost_layer -- --noplot`

use criterion::{criterion_group, criterion_main, Criterion};
use ocp_core::{ActionData, ActionModel, StateManifold, VectorState};
use ocp_models::Unicycle;
use std::hint::black_box;
use std::sync::Arc;

/// Crocoddyl's unicycle written by hand: `x⁺ = x + dt·(v cosθ, v sinθ, ω)`,
/// `ℓ = ½·10²‖x‖² + ½‖u‖²`.
struct HandWritten {
    state: Arc<dyn StateManifold>,
    dt: f64,
}

impl ActionModel for HandWritten {
    fn state(&self) -> &Arc<dyn StateManifold> {
        &self.state
    }
    fn nu(&self) -> usize {
        2
    }
    fn create_data(&self) -> ActionData {
        let mut d = ActionData::for_model(self);
        d.fx.fill_with_identity();
        d.fu[(2, 1)] = self.dt;
        for i in 0..3 {
            d.l.lxx[(i, i)] = 100.0;
        }
        d.l.luu.fill_with_identity();
        d
    }
    fn calc(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        let (s, c) = x[2].sin_cos();
        d.xnext[0] = x[0] + c * u[0] * self.dt;
        d.xnext[1] = x[1] + s * u[0] * self.dt;
        d.xnext[2] = x[2] + u[1] * self.dt;
        d.cost = 50.0 * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) + 0.5 * (u[0] * u[0] + u[1] * u[1]);
    }
    fn calc_diff(&self, d: &mut ActionData, x: &[f64], u: &[f64]) {
        let (s, c) = x[2].sin_cos();
        d.fx[(0, 2)] = -s * u[0] * self.dt;
        d.fx[(1, 2)] = c * u[0] * self.dt;
        d.fu[(0, 0)] = c * self.dt;
        d.fu[(1, 0)] = s * self.dt;
        for i in 0..3 {
            d.l.lx[i] = 100.0 * x[i];
        }
        d.l.lu[0] = u[0];
        d.l.lu[1] = u[1];
    }
    fn calc_terminal(&self, d: &mut ActionData, x: &[f64]) {
        d.xnext.as_mut_slice().copy_from_slice(x);
        d.cost = 50.0 * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    }
    fn calc_diff_terminal(&self, d: &mut ActionData, x: &[f64]) {
        for i in 0..3 {
            d.l.lx[i] = 100.0 * x[i];
        }
    }
}

/// 100 nodes' points.
fn points() -> Vec<([f64; 3], [f64; 2])> {
    (0..100)
        .map(|k| {
            let t = k as f64 * 0.1;
            ([t.sin(), (0.7 * t).cos(), 0.3 * t], [(1.3 * t).cos(), 0.5 * t.sin()])
        })
        .collect()
}

fn horizon(m: &dyn ActionModel, datas: &mut [ActionData], pts: &[([f64; 3], [f64; 2])]) {
    for (d, (x, u)) in datas.iter_mut().zip(pts) {
        m.calc(d, x, u);
        m.calc_diff(d, x, u);
    }
}

fn benches(c: &mut Criterion) {
    let composed = Unicycle::new();
    let hand = HandWritten { state: Arc::new(VectorState::new(3)), dt: 0.1 };
    let pts = points();
    let mut dc: Vec<ActionData> = pts.iter().map(|_| composed.create_data()).collect();
    let mut dh: Vec<ActionData> = pts.iter().map(|_| hand.create_data()).collect();
    horizon(&composed, &mut dc, &pts);
    horizon(&hand, &mut dh, &pts);
    for (a, b) in dc.iter().zip(&dh) {
        assert!((a.cost - b.cost).abs() <= 1e-12 * (1.0 + b.cost.abs()), "cost");
        for (x, y) in [(&a.l.lx, &b.l.lx), (&a.l.lu, &b.l.lu), (&a.xnext, &b.xnext)] {
            assert!((x - y).amax() <= 1e-12, "gradients or xnext differ");
        }
        for (x, y) in [(&a.l.lxx, &b.l.lxx), (&a.l.lxu, &b.l.lxu), (&a.l.luu, &b.l.luu), (&a.fx, &b.fx), (&a.fu, &b.fu)]
        {
            assert!((x - y).amax() <= 1e-12, "Hessians or Jacobians differ");
        }
    }
    c.bench_function("unicycle_100_nodes/composed", |b| b.iter(|| horizon(&composed, black_box(&mut dc), &pts)));
    c.bench_function("unicycle_100_nodes/hand_written", |b| b.iter(|| horizon(&hand, black_box(&mut dh), &pts)));
}

criterion_group! {
    name = cost_layer;
    config = Criterion::default().sample_size(40).warm_up_time(std::time::Duration::from_millis(300)).measurement_time(std::time::Duration::from_secs(1));
    targets = benches
}
criterion_main!(cost_layer);
