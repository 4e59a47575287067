//! The size sweep of the Riccati layer: one FDDP iteration (derivatives, backward pass, line
//! search with one trial) on seeded random strictly convex LQRs, T = 32, and on the unicycle,
//! T = 100, timed in alternating batches; one JSON line per case.
//!
//! ```text
//! cargo run --release -p ocp_solvers --features sweep --example lqr_sweep -- [--json] [--fixed] [--batches N] [--only CASE]
//! ```
//!
//! `--fixed` registers each LQR case's shape as a `FixedShape` (constant-size kernels) and times
//! both; without it, every case runs the run-time-size kernels. The FMA-peak fraction divides the
//! flops of the recursion (`riccati_flops`, counted in `docs/solvers.md`; the model evaluation
//! and the rollout are not counted, their time is) by the iteration's time and by this CPU's FMA
//! peak, measured here: independent FMAs on 12 accumulators at the widest vectors the kernels use,
//! 8 lanes with AVX-512F, else 4 (`fma_peak_gflops`; e.g. a Zen 1 core splits each 4-lane FMA in
//! two and peaks at 8 flops per cycle, not 16).

use ocp_core::{ActionModel, DVector, ShootingProblem};
use ocp_models::{LqrModel, Unicycle};
use ocp_solvers::riccati::FixedShape;
use ocp_solvers::{DdpSolver, SolveArgs, Solver};
use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;

/// The LQR cases `(nx, nu)`.
const CASES: [(usize, usize); 8] = [(4, 2), (8, 4), (12, 12), (20, 12), (21, 6), (30, 10), (36, 12), (48, 16)];

/// The shape of a case as constant-size kernels (the const generics need literal sizes).
fn fixed_shape(nx: usize, nu: usize) -> Option<FixedShape> {
    match (nx, nu) {
        (4, 2) => FixedShape::new::<4, 2>(),
        (8, 4) => FixedShape::new::<8, 4>(),
        (12, 12) => FixedShape::new::<12, 12>(),
        (20, 12) => FixedShape::new::<20, 12>(),
        (21, 6) => FixedShape::new::<21, 6>(),
        (30, 10) => FixedShape::new::<30, 10>(),
        (36, 12) => FixedShape::new::<36, 12>(),
        (48, 16) => FixedShape::new::<48, 16>(),
        (3, 2) => FixedShape::new::<3, 2>(),
        _ => None,
    }
}

/// Flops of one iteration's recursion on `t` dense nodes of `n` states and `m` controls: per node
/// `W = V'xx[Fx Fu]` (2n²(n+m)), `Qxx` lower (n²(n+1)), `Qxu` (2n²m), `Quu` lower (nm(m+1)),
/// `[Qx; Qu]` (2n(n+m)), `LDLᵀ` (m³/3), `[K k]` (2m²(n+1)), `Vxx` lower (n(n+1)m), `Vx` (2nm),
/// the gap terms (2n² + 4n) and the forward step's control law (2nm + 2m).
fn riccati_flops(n: usize, m: usize, t: usize) -> f64 {
    let (n, m) = (n as f64, m as f64);
    let node = 2.0 * n * n * (n + m)
        + n * n * (n + 1.0)
        + 2.0 * n * n * m
        + n * m * (m + 1.0)
        + 2.0 * n * (n + m)
        + m * m * m / 3.0
        + 2.0 * m * m * (n + 1.0)
        + n * (n + 1.0) * m
        + 2.0 * n * m
        + 2.0 * n * n
        + 4.0 * n
        + 2.0 * n * m
        + 2.0 * m;
    node * t as f64
}

/// One case: a solver, its cold-start guess and the sizes.
struct Case {
    name: String,
    nx: usize,
    nu: usize,
    t: usize,
    solver: DdpSolver,
    xs0: Vec<DVector<f64>>,
    us0: Vec<DVector<f64>>,
}

impl Case {
    fn new(name: String, model: Arc<dyn ActionModel>, x0: DVector<f64>, t: usize, fixed: Option<FixedShape>) -> Self {
        let (nx, nu) = (model.state().nx(), model.nu());
        let pb = ShootingProblem::new(x0, vec![model.clone(); t], model).expect("consistent sizes");
        let mut solver = DdpSolver::fddp(pb);
        solver.add_fixed_shape(fixed);
        let us0 = solver.problem().zero_controls();
        let xs0 = vec![solver.problem().x0().clone(); t + 1];
        // the first solve allocates the buffers
        solver.solve(SolveArgs::from_guess(&xs0, &us0).max_iter(1)).expect("valid guess");
        Self { name, nx, nu, t, solver, xs0, us0 }
    }

    /// µs per iteration over one batch of `n`.
    fn batch(&mut self, n: usize) -> f64 {
        let start = Instant::now();
        for _ in 0..n {
            black_box(self.solver.solve(SolveArgs::from_guess(&self.xs0, &self.us0).max_iter(1)).expect("valid guess"));
        }
        start.elapsed().as_secs_f64() * 1e6 / n as f64
    }
}

/// This core's double-precision FMA throughput in Gflop/s at the widest vectors the kernels use,
/// and that width in lanes: the best of 5 runs of 12 independent FMA chains (enough to cover the
/// FMA latency on two pipes) of 8 lanes on a CPU with AVX-512F (the kernels' `gemm` tiles run 8
/// lanes there), else of 4 lanes; NaN without AVX2 + FMA.
fn fma_peak_gflops() -> (f64, usize) {
    #[cfg(target_arch = "x86_64")]
    if ocp_core::simd::fma_available() {
        use std::arch::x86_64::*;
        #[target_feature(enable = "avx2,fma")]
        unsafe fn chains4(n: usize) -> f64 {
            let (a, b) = (_mm256_set1_pd(0.999_999), _mm256_set1_pd(1e-7));
            let mut acc = [_mm256_set1_pd(1.0); 12];
            for _ in 0..n {
                for r in acc.iter_mut() {
                    *r = _mm256_fmadd_pd(*r, a, b);
                }
            }
            let mut out = [0.0; 4];
            let sum = acc.iter().fold(_mm256_setzero_pd(), |s, r| _mm256_add_pd(s, *r));
            _mm256_storeu_pd(out.as_mut_ptr(), sum);
            out.iter().sum()
        }
        #[target_feature(enable = "avx512f")]
        unsafe fn chains8(n: usize) -> f64 {
            let (a, b) = (_mm512_set1_pd(0.999_999), _mm512_set1_pd(1e-7));
            let mut acc = [_mm512_set1_pd(1.0); 12];
            for _ in 0..n {
                for r in acc.iter_mut() {
                    *r = _mm512_fmadd_pd(*r, a, b);
                }
            }
            _mm512_reduce_add_pd(acc.iter().fold(_mm512_setzero_pd(), |s, r| _mm512_add_pd(s, *r)))
        }
        let lanes = if is_x86_feature_detected!("avx512f") { 8 } else { 4 };
        let n = 20_000_000;
        let best = (0..5)
            .map(|_| {
                let start = Instant::now();
                // SAFETY: AVX2 and FMA are available (checked), and AVX-512F for 8 lanes
                black_box(unsafe {
                    if lanes == 8 {
                        chains8(black_box(n))
                    } else {
                        chains4(black_box(n))
                    }
                });
                start.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min);
        return ((n * 12 * 2 * lanes) as f64 / best / 1e9, lanes);
    }
    (f64::NAN, 0)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let json = args.iter().any(|a| a == "--json");
    let fixed = args.iter().any(|a| a == "--fixed");
    let value = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1));
    let batches: usize = value("--batches").and_then(|v| v.parse().ok()).unwrap_or(30);
    let (peak_gflops, fma_lanes) = fma_peak_gflops();
    let only = value("--only").cloned();

    let mut cases = Vec::new();
    for &(nx, nu) in &CASES {
        let lqr = || -> Arc<dyn ActionModel> { Arc::new(LqrModel::random(nx, nu, 42)) };
        let x0 = DVector::from_fn(nx, |i, _| ((i * 7) % 5) as f64 - 2.0);
        cases.push(Case::new(format!("lqr{nx}x{nu}"), lqr(), x0.clone(), 32, None));
        if fixed {
            cases.push(Case::new(format!("lqr{nx}x{nu}_fixed"), lqr(), x0, 32, fixed_shape(nx, nu)));
        }
    }
    let uni = || -> Arc<dyn ActionModel> { Arc::new(Unicycle::new()) };
    let x0 = DVector::from_vec(vec![-1.0, -1.0, 1.0]);
    cases.push(Case::new("unicycle".into(), uni(), x0.clone(), 100, None));
    if fixed {
        cases.push(Case::new("unicycle_fixed".into(), uni(), x0, 100, fixed_shape(3, 2)));
    }
    if let Some(name) = &only {
        cases.retain(|c| &c.name == name);
    }
    // batches of ~2 ms per case, the cases alternated batch by batch (the host's speed drifts)
    let per_batch: Vec<usize> = cases.iter_mut().map(|c| ((2000.0 / c.batch(20)) as usize).max(5)).collect();
    let mut times = vec![Vec::with_capacity(batches); cases.len()];
    for _ in 0..batches {
        for (c, (case, &n)) in cases.iter_mut().zip(&per_batch).enumerate() {
            times[c].push(case.batch(n));
        }
    }
    if !json {
        println!("FMA peak {peak_gflops:.1} Gflop/s ({fma_lanes}-lane FMAs)");
        println!(
            "{:<18} {:>3} {:>3} {:>4} {:>10} {:>10} {:>8}",
            "case", "nx", "nu", "T", "mean µs", "min µs", "% peak"
        );
    }
    for (case, t) in cases.iter().zip(&times) {
        let mean = t.iter().sum::<f64>() / t.len() as f64;
        let min = t.iter().copied().fold(f64::INFINITY, f64::min);
        let flops = riccati_flops(case.nx, case.nu, case.t);
        let peak = flops / (min * 1e3) / peak_gflops;
        if json {
            println!(
                "{{\"case\":\"{}\",\"nx\":{},\"nu\":{},\"T\":{},\"mean_us\":{:.3},\"min_us\":{:.3},\"riccati_flops\":{:.0},\"peak_gflops\":{:.1},\"fma_lanes\":{},\"fraction_of_fma_peak\":{:.4}}}",
                case.name, case.nx, case.nu, case.t, mean, min, flops, peak_gflops, fma_lanes, peak
            );
        } else {
            println!(
                "{:<18} {:>3} {:>3} {:>4} {:>10.2} {:>10.2} {:>7.1}%",
                case.name,
                case.nx,
                case.nu,
                case.t,
                mean,
                min,
                100.0 * peak
            );
        }
    }
}
