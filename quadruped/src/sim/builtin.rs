//! The built-in simulator: floating-base rigid-body dynamics with spherical point feet on flat ground.
//!
//! # Time stepping (Moreau–Jean midpoint scheme, velocity level)
//! Each substep of length `h` (control period / substeps, torques held):
//! 1. `q_m = q_k ⊕ (h/2)·v_k` (SE(3) exponential for the base);
//! 2. at `q_m`: `M` by CRBA, foot gaps `φ_c` and contact-point Jacobians `J_c`;
//! 3. implicit joint damping `B = diag(0₆, b)`: `M̃ = M + h·B`; predicted midpoint velocity
//!    `v_m = v_k + (h/2)·M̃⁻¹(τ + τ_ext − h(q_m, v_k) − B v_k) + ½M̃⁻¹Jᵀλ_prev` (previous impulses as
//!    the contact estimate), then the free velocity
//!    `v_free = v_k + h·M̃⁻¹(τ + τ_ext − h(q_m, v_m) − B v_k)` (`h` = nonlinear effects by RNEA; evaluating
//!    them at the midpoint velocity makes the flight phase second-order accurate);
//! 4. contact impulses `λ` from [`super::contact::solve_pgs`] with `G = J M̃⁻¹ Jᵀ`, `w = J v_free` and
//!    allowed normal velocity `b_n = −2φ/h` for `φ ≥ 0` (the gap may close exactly by the end of the
//!    step, so there is no first-order penetration) and `b_n = −2κφ/h` for `φ < 0` (recovery);
//! 5. `v_{k+1} = v_free + M̃⁻¹Jᵀλ`, `q_{k+1} = q_m ⊕ (h/2)·v_{k+1}`.
//!
//! Properties used by the tests: with constant acceleration the position update
//! `(v_k + v_{k+1})·h/2` is exact, so free fall matches `½gt²` to round-off; impacts are perfectly
//! inelastic (restitution 0) and friction dissipative, so contacts remove energy; sticking contacts
//! have exactly zero post-step contact velocity (up to the PGS tolerance), so a standing robot does not
//! creep. The scheme needs no stiffness/damping constants (unlike a spring–damper contact), which is
//! why a single 1 ms step per control period (the default) is stable and 1 s of standing runs in ~15 ms.
//!
//! The contact point of a foot is the lowest material point of its sphere, `p_c = p_foot − r·ẑ`, so a
//! sticking foot rolls without slipping. Only the feet collide with the ground.
//!
//! Armature ([`SimConfig::armature`]) adds to the joints' diagonal of `M̃`. Joint position limits
//! ([`SimConfig::joint_limits`]) are unilateral velocity constraints of the same kind as the contact
//! normals: a joint whose midpoint distance `φ` to a limit, less `h·|q̇_k|`, is below [`LIMIT_MARGIN`]
//! gets a row
//! `±e_k` (Jacobian of `q_k − lower` or `upper − q_k`) with allowed velocity `b = −2φ/h` (or
//! `−2κφ/h` when past the limit), solved together with the contacts by
//! [`super::contact::solve_pgs_with_limits`]; the stop is inelastic, like an impact.
//!
//! No heap allocation happens after [`BuiltinSimulator::new`].

use nalgebra::{DMatrix, Vector3};

use super::config::SimConfig;
use super::contact::solve_pgs_with_limits;
use super::error::SimError;
use super::wrench::WrenchSchedule;
use super::{BaseWrench, ContactState, Simulator, WrenchFrame};
use crate::robot::nonlinear_effects_same_q;
use crate::robot::MultibodyError;
use crate::robot::{
    crba, frame_jacobian_into, integrate, root_placement, shifted_point_jacobian, solo12, Data, Model, ReferenceFrame,
};
use ocp_core::cholesky::{factor_in_place, solve_in_place, solve_lower_in_place, solve_upper_in_place};
use ocp_core::simd::Plain;

/// A joint limit enters the constraint problem when the joint's distance to it, less what the joint
/// covers in one step at its current speed, is below this (rad).
pub const LIMIT_MARGIN: f64 = 0.02;

/// Built-in simulator for a floating-base [`Model`] with spherical feet (see the module docs).
#[derive(Clone, Debug)]
pub struct BuiltinSimulator {
    model: Model,
    data: Data,
    config: SimConfig,
    feet: Vec<usize>,
    q: Vec<f64>,
    v: Vec<f64>,
    q_mid: Vec<f64>,
    v_mid: Vec<f64>,
    q_save: Vec<f64>,
    v_save: Vec<f64>,
    tau_applied: Vec<f64>,
    gen_force: Vec<f64>,
    m_tilde: DMatrix<f64>,
    jac6: DMatrix<f64>,
    jpoint: DMatrix<f64>,
    /// Rows `3c..3c+3`: contact-point Jacobian of the c-th active contact.
    jc: DMatrix<f64>,
    /// Columns `3c..3c+3`: `Z = L⁻¹ J_cᵀ` with `M̃ = L Lᵀ` (so `G = ZᵀZ`).
    y: DMatrix<f64>,
    g: DMatrix<f64>,
    col: Vec<f64>,
    tmp: Vec<f64>,
    w: Vec<f64>,
    u: Vec<f64>,
    lambda: Vec<f64>,
    bias: Vec<f64>,
    active: Vec<usize>,
    warm: Vec<[f64; 3]>,
    /// Joint index of each active joint-limit row.
    limit_rows: Vec<usize>,
    warm_limits: Vec<f64>,
    impulse_sum: Vec<Vector3<f64>>,
    contacts: Vec<ContactState>,
    wrenches: WrenchSchedule,
    time: f64,
    steps: u64,
    fallen: bool,
    last_pgs_iterations: usize,
}

impl BuiltinSimulator {
    /// Builds a simulator for `model` whose feet are the frames named in `feet`, validating `config`.
    /// The initial state is the model's neutral configuration at rest.
    pub fn new(model: Model, feet: &[&str], config: SimConfig) -> Result<Self, SimError> {
        let max_effort = model.effort_limits().fold(f64::INFINITY, f64::min);
        config.validate(max_effort)?;
        let feet: Vec<usize> = feet.iter().map(|f| model.frame_id(f)).collect::<Result<_, _>>()?;
        let (nq, nv, nj, nc) = (model.nq, model.nv, model.n_joints(), feet.len());
        // Constraint rows: three per foot, at most one limit per joint.
        let nr = 3 * nc + nj;
        let data = Data::new(&model);
        let mut q = vec![0.0; nq];
        q[6] = 1.0;
        let contacts = feet
            .iter()
            .map(|&frame| ContactState {
                frame,
                position: Vector3::zeros(),
                force: Vector3::zeros(),
                active: false,
                gap: f64::INFINITY,
                contact_velocity: Vector3::zeros(),
            })
            .collect();
        let mut sim = Self {
            data,
            config,
            q_mid: q.clone(),
            q_save: q.clone(),
            q,
            v: vec![0.0; nv],
            v_mid: vec![0.0; nv],
            v_save: vec![0.0; nv],
            tau_applied: vec![0.0; nj],
            gen_force: vec![0.0; nv],
            m_tilde: DMatrix::zeros(nv, nv),
            jac6: DMatrix::zeros(6, nv),
            jpoint: DMatrix::zeros(3, nv),
            jc: DMatrix::zeros(nr, nv),
            y: DMatrix::zeros(nv, nr),
            g: DMatrix::zeros(nr, nr),
            col: vec![0.0; nv],
            tmp: vec![0.0; nv],
            w: vec![0.0; nr],
            u: vec![0.0; nr],
            lambda: vec![0.0; nr],
            bias: vec![0.0; nc + nj],
            active: Vec::with_capacity(nc),
            warm: vec![[0.0; 3]; nc],
            limit_rows: Vec::with_capacity(nj),
            warm_limits: vec![0.0; nj],
            impulse_sum: vec![Vector3::zeros(); nc],
            contacts,
            wrenches: WrenchSchedule::default(),
            time: 0.0,
            steps: 0,
            fallen: false,
            last_pgs_iterations: 0,
            feet,
            model,
        };
        let (q0, v0) = (sim.q.clone(), sim.v.clone());
        sim.reset(&q0, &v0)?;
        Ok(sim)
    }

    /// Solo-12 with its four feet (`FL_FOOT`, `FR_FOOT`, `HL_FOOT`, `HR_FOOT`).
    pub fn solo12(config: SimConfig) -> Result<Self, SimError> {
        Self::new(solo12(), &crate::robot::solo12::FOOT_FRAMES, config)
    }

    /// The model being simulated.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The configuration in use.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// PGS sweeps used in the last substep that had contacts (diagnostics).
    pub fn last_pgs_iterations(&self) -> usize {
        self.last_pgs_iterations
    }

    fn external_wrench(&mut self, t: f64) {
        self.gen_force[..6].iter_mut().for_each(|x| *x = 0.0);
        let rot = self.data.o_m_i[0].rotation;
        for w in self.wrenches.active(t) {
            let (f, n) = match w.frame {
                WrenchFrame::Base => (w.force, w.torque),
                WrenchFrame::World => (rot.tr_mul(&w.force), rot.tr_mul(&w.torque)),
            };
            for k in 0..3 {
                self.gen_force[k] += f[k];
                self.gen_force[3 + k] += n[k];
            }
        }
    }

    /// `col ← M̃⁻¹(τ + τ_ext − h − B v_k)` with the factor in `m_tilde` and `h` in `data.nle`.
    fn free_acceleration(&mut self, b: f64) {
        for k in 0..self.model.nv {
            let (tau, damp) = if k >= 6 { (self.tau_applied[k - 6], b * self.v[k]) } else { (0.0, 0.0) };
            self.col[k] = tau + self.gen_force[k] - self.data.nle[k] - damp;
        }
        solve_in_place(self.m_tilde.as_slice(), self.model.nv, &mut self.col);
    }

    /// `tmp ← M̃⁻¹Jᵀλ = L⁻ᵀ(Z λ)` for the first `n` impulse components, with `Z = L⁻¹Jᵀ` in `y`.
    fn impulse_velocity(&mut self, n: usize) {
        let nv = self.model.nv;
        self.tmp.iter_mut().for_each(|x| *x = 0.0);
        let z = self.y.as_slice();
        for j in 0..n {
            let l = self.lambda[j];
            if l != 0.0 {
                for (t, zk) in self.tmp.iter_mut().zip(&z[j * nv..(j + 1) * nv]) {
                    *t += zk * l;
                }
            }
        }
        solve_upper_in_place(self.m_tilde.as_slice(), nv, &mut self.tmp);
    }

    fn substep(&mut self, h: f64) -> Result<(), SimError> {
        let nv = self.model.nv;
        let r = self.config.contact.foot_radius;
        integrate(&self.model, &self.q, &self.v, 0.5 * h, &mut self.q_mid)?;
        crba(&self.model, &mut self.data, &self.q_mid)?;
        self.external_wrench(self.time + 0.5 * h);
        // M̃ = M + h B and its Cholesky factor.
        self.m_tilde.copy_from(&self.data.mass_matrix);
        let b = self.config.joint_damping;
        let armature = self.config.armature;
        for k in 6..nv {
            self.m_tilde[(k, k)] += h * b + armature;
        }
        factor_in_place::<Plain>(self.m_tilde.as_mut_slice(), nv).map_err(MultibodyError::from)?;
        // Contacts.
        self.active.clear();
        let margin = self.config.contact.activation_margin;
        let kappa = self.config.contact.penetration_recovery;
        for (c, &frame) in self.feet.iter().enumerate() {
            let p = self.data.o_m_f[frame].translation;
            let gap = p.z - r;
            self.contacts[c].gap = gap;
            self.contacts[c].active = false;
            self.contacts[c].contact_velocity = Vector3::zeros();
            if gap >= margin {
                self.warm[c] = [0.0; 3];
                continue;
            }
            let a = self.active.len();
            frame_jacobian_into(&self.model, &self.data, frame, ReferenceFrame::LocalWorldAligned, &mut self.jac6)?;
            shifted_point_jacobian(&self.jac6, &Vector3::new(0.0, 0.0, -r), &mut self.jpoint)?;
            for row in 0..3 {
                for k in 0..nv {
                    self.jc[(3 * a + row, k)] = self.jpoint[(row, k)];
                }
                self.lambda[3 * a + row] = self.warm[c][row];
            }
            self.bias[a] = if gap >= 0.0 { -2.0 * gap / h } else { -2.0 * kappa * gap / h };
            self.active.push(c);
        }
        let na = self.active.len();
        let nl = self.limit_constraints(na, h);
        let n = 3 * na + nl;
        if n > 0 {
            for j in 0..n {
                for k in 0..nv {
                    self.col[k] = self.jc[(j, k)];
                }
                solve_lower_in_place(self.m_tilde.as_slice(), nv, &mut self.col);
                self.y.column_mut(j).copy_from_slice(&self.col);
            }
        }
        // Predictor: midpoint velocity v_m = v_k + (h/2)·M̃⁻¹(τ − h(q_m, v_k) − B v_k) + ½·M̃⁻¹Jᵀλ_prev
        // (the previous substep's impulses as the contact estimate).
        nonlinear_effects_same_q(&self.model, &mut self.data, &self.v);
        self.free_acceleration(b);
        for k in 0..nv {
            self.v_mid[k] = self.v[k] + 0.5 * h * self.col[k];
        }
        if n > 0 {
            self.impulse_velocity(n);
            for k in 0..nv {
                self.v_mid[k] += 0.5 * self.tmp[k];
            }
        }
        // Corrector: free velocity with the velocity-dependent terms at (q_m, v_m) (midpoint rule).
        nonlinear_effects_same_q(&self.model, &mut self.data, &self.v_mid);
        self.free_acceleration(b);
        for k in 0..nv {
            self.v[k] += h * self.col[k];
        }
        if n > 0 {
            let z = self.y.as_slice();
            for i in 0..n {
                let mut s = 0.0;
                for k in 0..nv {
                    s += self.jc[(i, k)] * self.v[k];
                }
                self.w[i] = s;
                let zi = &z[i * nv..(i + 1) * nv];
                for j in i..n {
                    let zj = &z[j * nv..(j + 1) * nv];
                    let s: f64 = zi.iter().zip(zj).map(|(a, b)| a * b).sum();
                    self.g[(i, j)] = s;
                    self.g[(j, i)] = s;
                }
            }
            let rep = solve_pgs_with_limits(
                na,
                nl,
                &self.g,
                &self.w,
                &self.bias,
                self.config.contact.friction,
                &mut self.lambda,
                &mut self.u,
                self.config.contact.max_iterations,
                self.config.contact.tolerance,
            );
            self.last_pgs_iterations = rep.iterations;
            self.impulse_velocity(n);
            for k in 0..nv {
                self.v[k] += self.tmp[k];
            }
            for (a, &c) in self.active.iter().enumerate() {
                let l = [self.lambda[3 * a], self.lambda[3 * a + 1], self.lambda[3 * a + 2]];
                self.warm[c] = l;
                self.impulse_sum[c] += Vector3::new(l[0], l[1], l[2]);
                self.contacts[c].active = l[2] > 0.0;
                self.contacts[c].contact_velocity = Vector3::new(self.u[3 * a], self.u[3 * a + 1], self.u[3 * a + 2]);
            }
            for (l, &joint) in self.limit_rows.iter().enumerate() {
                self.warm_limits[joint] = self.lambda[3 * na + l];
            }
        }
        integrate(&self.model, &self.q_mid, &self.v, 0.5 * h, &mut self.q)?;
        self.time += h;
        Ok(())
    }

    /// Appends the rows of the joint limits within [`LIMIT_MARGIN`] of `q_mid` after the `na` contact
    /// rows (Jacobian, warm start, allowed velocity); returns their number.
    fn limit_constraints(&mut self, na: usize, h: f64) -> usize {
        self.limit_rows.clear();
        if !self.config.joint_limits {
            return 0;
        }
        let kappa = self.config.contact.penetration_recovery;
        for (joint, body) in self.model.bodies.iter().skip(1).enumerate() {
            let qk = self.q_mid[body.idx_q];
            let (lo, up) = (qk - body.limits.lower, body.limits.upper - qk);
            let (gap, sign) = if lo <= up { (lo, 1.0) } else { (up, -1.0) };
            // Within reach of this step at the current speed, or within the margin.
            let reach = gap - h * self.v[body.idx_v].abs();
            if reach.is_nan() || reach >= LIMIT_MARGIN {
                self.warm_limits[joint] = 0.0;
                continue;
            }
            let row = 3 * na + self.limit_rows.len();
            for k in 0..self.model.nv {
                self.jc[(row, k)] = 0.0;
            }
            self.jc[(row, body.idx_v)] = sign;
            self.lambda[row] = self.warm_limits[joint];
            self.bias[na + self.limit_rows.len()] = if gap >= 0.0 { -2.0 * gap / h } else { -2.0 * kappa * gap / h };
            self.limit_rows.push(joint);
        }
        self.limit_rows.len()
    }

    fn check_fall(&mut self) -> Result<(), SimError> {
        let m = root_placement(&self.model, &self.q)?;
        if self.config.fall.fallen(&m) {
            self.fallen = true;
        }
        Ok(())
    }
}

impl Simulator for BuiltinSimulator {
    fn nq(&self) -> usize {
        self.model.nq
    }
    fn nv(&self) -> usize {
        self.model.nv
    }
    fn nu(&self) -> usize {
        self.model.n_joints()
    }
    fn control_period(&self) -> f64 {
        self.config.control_period
    }

    fn reset(&mut self, q: &[f64], v: &[f64]) -> Result<(), SimError> {
        if q.len() != self.model.nq {
            return Err(SimError::WrongSize { what: "q", expected: self.model.nq, got: q.len() });
        }
        if v.len() != self.model.nv {
            return Err(SimError::WrongSize { what: "v", expected: self.model.nv, got: v.len() });
        }
        if !q.iter().chain(v).all(|x| x.is_finite()) {
            return Err(SimError::NonFinite { what: "state" });
        }
        root_placement(&self.model, q)?;
        self.q.copy_from_slice(q);
        let n = nalgebra::Vector4::new(q[3], q[4], q[5], q[6]).norm();
        for k in 3..7 {
            self.q[k] /= n;
        }
        self.v.copy_from_slice(v);
        self.time = 0.0;
        self.steps = 0;
        self.fallen = false;
        self.wrenches.clear();
        self.tau_applied.iter_mut().for_each(|x| *x = 0.0);
        self.warm.iter_mut().for_each(|w| *w = [0.0; 3]);
        self.warm_limits.iter_mut().for_each(|w| *w = 0.0);
        crate::robot::forward_kinematics(&self.model, &mut self.data, &self.q)?;
        for (c, &frame) in self.feet.iter().enumerate() {
            let p = self.data.o_m_f[frame].translation;
            self.contacts[c].position = p;
            self.contacts[c].gap = p.z - self.config.contact.foot_radius;
            self.contacts[c].force = Vector3::zeros();
            self.contacts[c].active = false;
            self.contacts[c].contact_velocity = Vector3::zeros();
        }
        self.check_fall()
    }

    fn step(&mut self, tau: &[f64]) -> Result<(), SimError> {
        let nj = self.model.n_joints();
        if tau.len() != nj {
            return Err(SimError::WrongSize { what: "tau", expected: nj, got: tau.len() });
        }
        if !tau.iter().all(|x| x.is_finite()) {
            return Err(SimError::NonFinite { what: "tau" });
        }
        let lim = self.config.torque_limit;
        for (a, &t) in self.tau_applied.iter_mut().zip(tau) {
            *a = t.clamp(-lim, lim);
        }
        self.q_save.copy_from_slice(&self.q);
        self.v_save.copy_from_slice(&self.v);
        let t0 = self.time;
        self.impulse_sum.iter_mut().for_each(|s| *s = Vector3::zeros());
        let ns = self.config.substeps;
        let h = self.config.control_period / ns as f64;
        let mut result = Ok(());
        for _ in 0..ns {
            result = self.substep(h);
            if result.is_err() {
                break;
            }
        }
        let finite = self.q.iter().chain(&self.v).all(|x| x.is_finite());
        if result.is_err() || !finite {
            self.q.copy_from_slice(&self.q_save);
            self.v.copy_from_slice(&self.v_save);
            self.time = t0;
            self.fallen = true;
            return match result {
                Err(e) => Err(e),
                Ok(()) => Err(SimError::Diverged { time: t0 }),
            };
        }
        self.steps += 1;
        // Re-anchor time on the step counter to avoid drift of repeated additions.
        self.time = self.steps as f64 * self.config.control_period;
        crate::robot::forward_kinematics(&self.model, &mut self.data, &self.q)?;
        let dt = self.config.control_period;
        for (c, &frame) in self.feet.iter().enumerate() {
            let p = self.data.o_m_f[frame].translation;
            self.contacts[c].position = p;
            self.contacts[c].gap = p.z - self.config.contact.foot_radius;
            self.contacts[c].force = self.impulse_sum[c] / dt;
        }
        let end = self.time;
        self.wrenches.expire(end);
        self.check_fall()
    }

    fn apply_base_wrench(&mut self, wrench: BaseWrench) -> Result<(), SimError> {
        self.wrenches.add(wrench)
    }

    fn clear_wrenches(&mut self) {
        self.wrenches.clear();
    }
    fn time(&self) -> f64 {
        self.time
    }
    fn q(&self) -> &[f64] {
        &self.q
    }
    fn v(&self) -> &[f64] {
        &self.v
    }
    fn applied_torques(&self) -> &[f64] {
        &self.tau_applied
    }
    fn contacts(&self) -> &[ContactState] {
        &self.contacts
    }
    fn has_fallen(&self) -> bool {
        self.fallen
    }
}
