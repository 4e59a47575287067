//! Table I as a criterion benchmark: one DDP iteration of each OCP on the paper's setup, from
//! an MPC-cycle warm start. `cargo bench -p quadruped --bench ocp -- --noplot`

use criterion::{criterion_group, criterion_main, Criterion};
use ocp_solvers::{SolveArgs, Solver};
use quadruped::mpc::{Mpc, MpcSettings, OcpKind, Scenario};
use quadruped::planning::BaseVelocity;
use std::hint::black_box;

fn table_one(c: &mut Criterion) {
    let sc = Scenario::table_one(0.3).expect("valid scenario");
    for kind in OcpKind::ALL {
        let mut mpc = Mpc::new(MpcSettings::new(kind)).expect("valid settings");
        mpc.solve(&sc.input()).expect("solves");
        let mut gait = sc.gait.clone();
        gait.roll();
        let next = Scenario::new(gait, 16, 0.02, [0.3, 0.0], BaseVelocity::new(0.3, 0.0, 0.0)).expect("valid");
        mpc.prepare(&next.input()).expect("prepares");
        let (solver, xs, us) = mpc.prepared().expect("prepared");
        c.bench_function(&format!("ddp_iteration/{}", kind.name()), |b| {
            b.iter(|| black_box(solver.solve(SolveArgs::from_guess(xs, us).max_iter(1)).expect("solves")))
        });
    }
}

criterion_group! {
    name = ocp;
    config = Criterion::default().sample_size(50).measurement_time(std::time::Duration::from_secs(2));
    targets = table_one
}
criterion_main!(ocp);
