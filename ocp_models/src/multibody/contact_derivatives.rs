//! Analytic derivatives of rigid contact dynamics (Crocoddyl's
//! `DifferentialActionModelContactFwdDynamics::calcDiff`): `∂v̇/∂q`, `∂v̇/∂v`, `∂v̇/∂τ` and the same
//! for the contact forces `λ`, with `q` along its tangent space.
//!
//! Differentiating the two rows of [`super::contact_dynamics`],
//! `RNEA(q, v, v̇) − Jᵀλ = τ` and `J v̇ + a₀ = 0`, at fixed `(v̇, λ)` gives
//! `[M −Jᵀ; J 0]·[dv̇; dλ] = [dτ − ∂ₓ(RNEA − Jᵀλ); −∂ₓ(J v̇ + a₀)]`, solved with the factors of the
//! forward pass: `z = L⁻¹r₁`, `dλ = S⁻¹(r₂ − Yᵀz)`, `dv̇ = L⁻ᵀ(z + Y dλ)`. The pieces:
//! - `∂ₓRNEA` from [`super::rnea_derivatives`] at the solution `v̇`;
//! - `∂(J_cᵀλ_c)/∂q` for a force `f` held by frame `c` (`of` its world value about the origin):
//!   `oS_lᵀ(oS_k ×* of)` for coordinates `l` of strict ancestors of `k`'s body on the frame's path
//!   (zero otherwise, since `S` and `of` turn together); a world-aligned force also turns in the
//!   frame, adding `J_linᵀ[f_lin]× J_ang (+ J_angᵀ[f_ang]× J_ang)` in local axes;
//! - `∂ₓ(J v̇ + a₀)`: the local frame acceleration derivatives at `v̇` (classical for points,
//!   spatial for frames) plus the Baumgarte terms `k_p(J_lin + [Rᵀ(p − p*)]× J_ang)` (local point),
//!   `k_p J log6` (frame: `k_p Jlog6(M*⁻¹M)·J`), `k_d ∂v_f`; world-aligned rows are `R(∂y − [y]× J_ang)`
//!   of their local counterpart `y` (and `k_p R J_lin` for a point's world position error).

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use super::contact_dynamics::{contact_dynamics, impulse_dynamics, ContactData, ContactKind, ContactSet, RigidContact};
use super::data::Data;
use super::error::{check_vec, MultibodyError, Result};
use super::jacobian::frame_jacobian_into;
use super::kinematics::{forward_pass, frame_classical_acceleration, frame_velocity, ReferenceFrame};
use super::kinematics_derivatives::{
    frame_acceleration, frame_acceleration_derivatives, frame_classical_acceleration_derivatives,
    frame_velocity_derivatives, kinematics_derivatives,
};
use super::model::Model;
use super::motion::{Force, Motion};
use super::rnea_derivatives::{backward_pass, rnea_derivatives};
use super::se3_tangent::jlog6;
use super::world::{world_motion_pass, world_subspaces};

/// Derivatives of the contact accelerations and forces (or, from [`impulse_dynamics_derivatives`],
/// of the post-impact velocities and impulses: then the `a` fields hold `∂v⁺`, `da_dv`/`df_dv`
/// are taken with respect to `v⁻` and the `τ` fields are unused), and their workspace.
#[derive(Clone, Debug)]
pub struct ContactDerivatives {
    /// `∂v̇/∂q` (nv × nv, tangent space).
    pub da_dq: DMatrix<f64>,
    /// `∂v̇/∂v` (nv × nv).
    pub da_dv: DMatrix<f64>,
    /// `∂v̇/∂τ` (nv × nv) `= M⁻¹ − M⁻¹JᵀS⁻¹JM⁻¹`.
    pub da_dtau: DMatrix<f64>,
    /// `∂λ/∂q` (nc × nv).
    pub df_dq: DMatrix<f64>,
    /// `∂λ/∂v` (nc × nv).
    pub df_dv: DMatrix<f64>,
    /// `∂λ/∂τ` (nc × nv).
    pub df_dtau: DMatrix<f64>,
    rx_q: DMatrix<f64>,
    rx_v: DMatrix<f64>,
    c_q: DMatrix<f64>,
    c_v: DMatrix<f64>,
    jac: DMatrix<f64>,
    d: [DMatrix<f64>; 4],
    z: DVector<f64>,
    w: DVector<f64>,
    zero_v: DVector<f64>,
    /// Right-hand sides and solutions of the differentiated KKT system, row-major
    /// (`nv × 3nv` and `nc × 3nv`), so that the substitutions run along contiguous rows.
    rows_a: Vec<f64>,
    rows_f: Vec<f64>,
}

impl ContactDerivatives {
    /// Allocates for `model` and `contacts`.
    pub fn new(model: &Model, contacts: &ContactSet) -> Self {
        let (nv, nc) = (model.nv, contacts.nc());
        let m = |r| DMatrix::zeros(r, nv);
        Self {
            da_dq: m(nv),
            da_dv: m(nv),
            da_dtau: m(nv),
            df_dq: m(nc),
            df_dv: m(nc),
            df_dtau: m(nc),
            rx_q: m(nv),
            rx_v: m(nv),
            c_q: m(nc),
            c_v: m(nc),
            jac: m(6),
            d: [m(6), m(6), m(6), m(6)],
            z: DVector::zeros(nv),
            w: DVector::zeros(nv),
            zero_v: DVector::zeros(nv),
            rows_a: vec![0.0; nv * 3 * nv],
            rows_f: vec![0.0; nc * 3 * nv],
        }
    }
}

/// The force held by contact `c` as a local spatial force of its frame.
fn local_force(c: &RigidContact, lambda: &[f64], rotation: &Matrix3<f64>) -> Force {
    let part = |k: usize| {
        let f = Vector3::new(lambda[3 * k], lambda[3 * k + 1], lambda[3 * k + 2]);
        if c.reference == ReferenceFrame::LocalWorldAligned {
            rotation.tr_mul(&f)
        } else {
            f
        }
    };
    match c.kind {
        ContactKind::Point => Force::new(part(0), Vector3::zeros()),
        ContactKind::Frame => Force::new(part(0), part(1)),
    }
}

/// `rx_q −= ∂(J_cᵀλ_c)/∂q` for one contact (module docs); needs `data.o_s` and the placements.
fn subtract_force_derivative(model: &Model, data: &Data, c: &RigidContact, f: &Force, dd: &mut ContactDerivatives) {
    let of = data.o_m_f[c.frame].act_force(f);
    let mut b = Some(model.frames[c.frame].body);
    while let Some(i) = b {
        let body = &model.bodies[i];
        for k in body.idx_v..body.idx_v + body.joint.nv() {
            let w = data.o_s[k].cross_force(&of);
            let mut a = body.parent;
            while let Some(j) = a {
                let anc = &model.bodies[j];
                for l in anc.idx_v..anc.idx_v + anc.joint.nv() {
                    dd.rx_q[(l, k)] -= data.o_s[l].dot(&w);
                }
                a = anc.parent;
            }
        }
        b = body.parent;
    }
    if c.reference == ReferenceFrame::LocalWorldAligned {
        // τ_ext = J_localᵀ f_local(q), ∂f_local = [f]× J_ang per 3-block.
        let blocks = c.kind.rows() / 3;
        for k in 0..model.nv {
            let w = Vector3::new(dd.jac[(3, k)], dd.jac[(4, k)], dd.jac[(5, k)]);
            let df = [f.linear.cross(&w), f.angular.cross(&w)];
            for l in 0..model.nv {
                let mut s = 0.0;
                for (blk, dfb) in df.iter().enumerate().take(blocks) {
                    s += (0..3).map(|r| dd.jac[(3 * blk + r, l)] * dfb[r]).sum::<f64>();
                }
                dd.rx_q[(l, k)] -= s;
            }
        }
    }
}

/// `rx_q −= Σ_c ∂(J_cᵀλ_c)/∂q` over the contacts, with the forces of `cd`.
fn subtract_force_derivatives(
    model: &Model,
    data: &Data,
    contacts: &ContactSet,
    cd: &ContactData,
    dd: &mut ContactDerivatives,
) -> Result<()> {
    for (k, c) in contacts.contacts().iter().enumerate() {
        frame_jacobian_into(model, data, c.frame, ReferenceFrame::Local, &mut dd.jac)?;
        let off = contacts.offset(k);
        let f = local_force(c, &cd.force.as_slice()[off..off + c.kind.rows()], &data.o_m_f[c.frame].rotation);
        subtract_force_derivative(model, data, c, &f, dd);
    }
    Ok(())
}

/// Rows of `∂ₓ(J v̇ + a₀)` for one contact into `c_q`, `c_v` (module docs); needs
/// [`kinematics_derivatives`] at the solution and the local Jacobian in `dd.jac`.
fn constraint_rows(
    model: &Model,
    data: &Data,
    c: &RigidContact,
    row: usize,
    dd: &mut ContactDerivatives,
) -> Result<()> {
    let (kp, kd) = c.gains;
    let om = data.o_m_f[c.frame];
    let v = frame_velocity(model, data, c.frame, ReferenceFrame::Local)?;
    let [vq, aq, av, aa] = &mut dd.d;
    let (y, err_q): (Motion, Option<nalgebra::Matrix6<f64>>) = match c.kind {
        ContactKind::Point => {
            frame_classical_acceleration_derivatives(model, data, c.frame, ReferenceFrame::Local, aq, av, aa)?;
            frame_velocity_derivatives(model, data, c.frame, ReferenceFrame::Local, vq, aa)?;
            let a = frame_classical_acceleration(model, data, c.frame, ReferenceFrame::Local)?;
            (Motion::new(a.linear + v.linear * kd, Vector3::zeros()), None)
        }
        ContactKind::Frame => {
            frame_acceleration_derivatives(model, data, c.frame, ReferenceFrame::Local, vq, aq, av, aa)?;
            let a = frame_acceleration(model, data, c.frame, ReferenceFrame::Local)?;
            let err = super::se3_tangent::log6(&c.target.inv_compose(&om));
            (a + v * kd + err * kp, Some(jlog6(&c.target.inv_compose(&om))))
        }
    };
    let n = c.kind.rows();
    let world = c.reference == ReferenceFrame::LocalWorldAligned;
    let pos_err = om.rotation.tr_mul(&(om.translation - c.target.translation));
    let yv = y.to_vector6();
    for k in 0..model.nv {
        let jk = nalgebra::Vector6::from_fn(|r, _| dd.jac[(r, k)]);
        let mut dq = nalgebra::Vector6::from_fn(|r, _| aq[(r, k)] + kd * vq[(r, k)]);
        let mut dv = nalgebra::Vector6::from_fn(|r, _| av[(r, k)] + kd * jk[r]);
        let w = Vector3::new(jk[3], jk[4], jk[5]);
        match (c.kind, err_q.as_ref()) {
            (ContactKind::Frame, Some(jl)) => dq += jl * jk * kp,
            _ if !world => {
                let lin = Vector3::new(jk[0], jk[1], jk[2]) + pos_err.cross(&w);
                dq.fixed_rows_mut::<3>(0).axpy(kp, &lin, 1.0);
            }
            _ => {}
        }
        if world {
            for blk in 0..n / 3 {
                let yb = Vector3::new(yv[3 * blk], yv[3 * blk + 1], yv[3 * blk + 2]);
                let turned = om.rotation * (dq.fixed_rows::<3>(3 * blk) - yb.cross(&w));
                dq.fixed_rows_mut::<3>(3 * blk).copy_from(&turned);
                let dvb = om.rotation * dv.fixed_rows::<3>(3 * blk);
                dv.fixed_rows_mut::<3>(3 * blk).copy_from(&dvb);
            }
            if c.kind == ContactKind::Point {
                let lin = om.rotation * Vector3::new(jk[0], jk[1], jk[2]);
                dq.fixed_rows_mut::<3>(0).axpy(kp, &lin, 1.0);
            }
        }
        for r in 0..n {
            dd.c_q[(row + r, k)] = dq[r];
            dd.c_v[(row + r, k)] = dv[r];
        }
    }
    Ok(())
}

/// Rows of `∂(J w)/∂q` at fixed `w` for one contact into `c_q` (local twist derivatives at the
/// velocity `w` given to [`kinematics_derivatives`]; world-aligned rows `R(∂y − [y]× J_ang)`).
fn velocity_rows(model: &Model, data: &Data, c: &RigidContact, row: usize, dd: &mut ContactDerivatives) -> Result<()> {
    let [vq, vv, ..] = &mut dd.d;
    frame_velocity_derivatives(model, data, c.frame, ReferenceFrame::Local, vq, vv)?;
    let y = frame_velocity(model, data, c.frame, ReferenceFrame::Local)?.to_vector6();
    let r = data.o_m_f[c.frame].rotation;
    let n = c.kind.rows();
    for k in 0..model.nv {
        let w = Vector3::new(dd.jac[(3, k)], dd.jac[(4, k)], dd.jac[(5, k)]);
        for blk in 0..n / 3 {
            let mut d = Vector3::new(vq[(3 * blk, k)], vq[(3 * blk + 1, k)], vq[(3 * blk + 2, k)]);
            if c.reference == ReferenceFrame::LocalWorldAligned {
                let yb = Vector3::new(y[3 * blk], y[3 * blk + 1], y[3 * blk + 2]);
                d = r * (d - yb.cross(&w));
            }
            for i in 0..3 {
                dd.c_q[(row + 3 * blk + i, k)] = d[i];
            }
        }
    }
    Ok(())
}

/// `row_i −= s·row_k` for rows `i ≠ k` of a row-major buffer with rows of length `m`.
#[inline(always)]
fn axpy_rows(buf: &mut [f64], m: usize, i: usize, k: usize, s: f64) {
    let (dst, src) = if i > k {
        let (lo, hi) = buf.split_at_mut(i * m);
        (&mut hi[..m], &lo[k * m..(k + 1) * m])
    } else {
        let (lo, hi) = buf.split_at_mut(k * m);
        (&mut lo[i * m..(i + 1) * m], &hi[..m])
    };
    for (d, x) in dst.iter_mut().zip(src) {
        *d -= s * x;
    }
}

/// `L·X = B` in place on the `n` rows (length `m`) of `b` (`L` column-major lower, `n × n`).
#[inline(always)]
fn solve_lower_rows(l: &[f64], n: usize, b: &mut [f64], m: usize) {
    for k in 0..n {
        let inv = 1.0 / l[k * n + k];
        b[k * m..(k + 1) * m].iter_mut().for_each(|x| *x *= inv);
        for i in k + 1..n {
            axpy_rows(b, m, i, k, l[k * n + i]);
        }
    }
}

/// `Lᵀ·X = B` in place on the `n` rows (length `m`) of `b`.
#[inline(always)]
fn solve_upper_rows(l: &[f64], n: usize, b: &mut [f64], m: usize) {
    for i in (0..n).rev() {
        for k in i + 1..n {
            axpy_rows(b, m, i, k, l[i * n + k]);
        }
        let inv = 1.0 / l[i * n + i];
        b[i * m..(i + 1) * m].iter_mut().for_each(|x| *x *= inv);
    }
}

/// Solves the differentiated KKT system for the first `blocks` derivative blocks at once
/// (module docs): `rhs₁` is `−rx_q`, `−rx_v` (or `I` for `τ`), `rhs₂` is `−c_q`, `−c_v` (or
/// `0`), one column per coordinate. The `blocks·nv` right-hand sides are stored as rows of length
/// `m = blocks·nv`, so every substitution step is a contiguous (vectorised) row update:
/// `z = L⁻¹rhs₁`, `dλ = S⁻¹(rhs₂ − Yᵀz)`, `dv̇ = L⁻ᵀ(z + Y dλ)`. Compiled for AVX when the CPU
/// has it (separate multiplies and adds: the same bits as the baseline build).
fn solve_blocks(model: &Model, cd: &ContactData, dd: &mut ContactDerivatives, blocks: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: AVX is available (checked just above).
            unsafe { solve_blocks_avx(model, cd, dd, blocks) };
            return;
        }
    }
    solve_blocks_kernel(model, cd, dd, blocks);
}

/// [`solve_blocks_kernel`] compiled with AVX.
///
/// # Safety
/// The CPU must support AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn solve_blocks_avx(model: &Model, cd: &ContactData, dd: &mut ContactDerivatives, blocks: usize) {
    solve_blocks_kernel(model, cd, dd, blocks);
}

/// The body of [`solve_blocks`].
#[inline(always)]
fn solve_blocks_kernel(model: &Model, cd: &ContactData, dd: &mut ContactDerivatives, blocks: usize) {
    let (nv, nc) = (model.nv, cd.force.len());
    let m = blocks * nv;
    let (za, zf) = (&mut dd.rows_a[..nv * m], &mut dd.rows_f[..nc * m]);
    for b in 0..blocks {
        for col in 0..nv {
            let c = b * nv + col;
            for i in 0..nv {
                za[i * m + c] = match b {
                    0 => -dd.rx_q[(i, col)],
                    1 => -dd.rx_v[(i, col)],
                    _ => f64::from(u8::from(i == col)),
                };
            }
            for r in 0..nc {
                zf[r * m + c] = match b {
                    0 => -dd.c_q[(r, col)],
                    1 => -dd.c_v[(r, col)],
                    _ => 0.0,
                };
            }
        }
    }
    let (l, y) = (cd.mass_factor.as_slice(), cd.y.as_slice());
    solve_lower_rows(l, nv, za, m);
    for r in 0..nc {
        let dst = &mut zf[r * m..(r + 1) * m];
        for i in 0..nv {
            let s = y[r * nv + i];
            for (d, x) in dst.iter_mut().zip(&za[i * m..(i + 1) * m]) {
                *d -= s * x;
            }
        }
    }
    let sf = cd.schur_factor.as_slice();
    solve_lower_rows(sf, nc, zf, m);
    solve_upper_rows(sf, nc, zf, m);
    for i in 0..nv {
        let dst = &mut za[i * m..(i + 1) * m];
        for r in 0..nc {
            let s = y[r * nv + i];
            for (d, x) in dst.iter_mut().zip(&zf[r * m..(r + 1) * m]) {
                *d += s * x;
            }
        }
    }
    solve_upper_rows(l, nv, za, m);
    for b in 0..blocks {
        let (da, df) = match b {
            0 => (&mut dd.da_dq, &mut dd.df_dq),
            1 => (&mut dd.da_dv, &mut dd.df_dv),
            _ => (&mut dd.da_dtau, &mut dd.df_dtau),
        };
        for col in 0..nv {
            let c = b * nv + col;
            for i in 0..nv {
                da[(i, col)] = za[i * m + c];
            }
            for r in 0..nc {
                df[(r, col)] = zf[r * m + c];
            }
        }
    }
}

/// Runs [`contact_dynamics`] at `(q, v, τ)` (results in `cd`) and writes the derivatives of `v̇` and
/// `λ` into `dd` (module docs). `data` is left with the frame-derivative quantities at the solution.
#[allow(clippy::too_many_arguments)]
pub fn contact_dynamics_derivatives(
    model: &Model,
    data: &mut Data,
    contacts: &ContactSet,
    cd: &mut ContactData,
    dd: &mut ContactDerivatives,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<()> {
    contact_dynamics(model, data, contacts, cd, q, v, tau)?;
    contact_derivatives_at_solution(model, data, contacts, cd, dd, q, v)
}

/// The derivatives of [`contact_dynamics_derivatives`] when `cd` already holds the result of
/// [`contact_dynamics`] at `(q, v, τ)` (an action model's `calc_diff` after its `calc`): the
/// factorisation and the solution are reused, not recomputed.
pub fn contact_derivatives_at_solution(
    model: &Model,
    data: &mut Data,
    contacts: &ContactSet,
    cd: &ContactData,
    dd: &mut ContactDerivatives,
    q: &[f64],
    v: &[f64],
) -> Result<()> {
    check_vec("v", v, model.nv)?;
    if cd.solution.len() != model.nv || cd.force.len() != contacts.nc() {
        return Err(MultibodyError::WrongSize {
            what: "contact data (built for another model or contact set)",
            expected: contacts.nc(),
            got: cd.force.len(),
        });
    }
    let a = cd.solution.as_slice();
    rnea_derivatives(model, data, q, v, a)?;
    dd.rx_q.copy_from(&data.dtau_dq);
    dd.rx_v.copy_from(&data.dtau_dv);
    subtract_force_derivatives(model, data, contacts, cd, dd)?;
    kinematics_derivatives(model, data, q, v, a)?;
    for (k, c) in contacts.contacts().iter().enumerate() {
        frame_jacobian_into(model, data, c.frame, ReferenceFrame::Local, &mut dd.jac)?;
        constraint_rows(model, data, c, contacts.offset(k), dd)?;
    }
    solve_blocks(model, cd, dd, 3);
    Ok(())
}

/// Runs [`impulse_dynamics`] at `(q, v⁻)` with restitution `e` (results in `cd`) and writes the
/// derivatives of `v⁺` and `Λ` with respect to `q` (tangent) and `v⁻` into `dd` (`da_dq`, `da_dv`,
/// `df_dq`, `df_dv`). From `M(v⁺ − v⁻) − JᵀΛ = 0` and `J(v⁺ + e v⁻) = 0`:
/// `r₁ = −∂_q(M Δv) + ∂_q(JᵀΛ)`, `r₂ = −∂_q(J w)` with `Δv = v⁺ − v⁻`, `w = v⁺ + e v⁻`
/// (`∂_q(M Δv)` is the gravity-free RNEA derivative at zero velocity and acceleration `Δv`), and
/// `r₁ = M`, `r₂ = −e J` for `v⁻`.
pub fn impulse_dynamics_derivatives(
    model: &Model,
    data: &mut Data,
    contacts: &ContactSet,
    cd: &mut ContactData,
    dd: &mut ContactDerivatives,
    q: &[f64],
    v_minus: &[f64],
    restitution: f64,
) -> Result<()> {
    impulse_dynamics(model, data, contacts, cd, q, v_minus, restitution)?;
    let cd: &ContactData = cd;
    let nv = model.nv;
    for i in 0..nv {
        dd.z[i] = cd.solution[i] - v_minus[i];
        dd.w[i] = cd.solution[i] + restitution * v_minus[i];
    }
    dd.zero_v.fill(0.0);
    forward_pass(model, data, q, None, None, Motion::zero())?;
    world_subspaces(model, data);
    world_motion_pass(model, data, dd.zero_v.as_slice(), Some(dd.z.as_slice()), false);
    backward_pass(model, data, true);
    dd.rx_q.copy_from(&data.dtau_dq);
    subtract_force_derivatives(model, data, contacts, cd, dd)?;
    // ∂v̇ rows for v⁻: r₁ = M, r₂ = −eJ, stored negated.
    dd.rx_v.copy_from(&data.mass_matrix);
    dd.rx_v.neg_mut();
    dd.c_v.copy_from(&cd.jacobian);
    dd.c_v *= restitution;
    kinematics_derivatives(model, data, q, dd.w.as_slice(), dd.zero_v.as_slice())?;
    for (k, c) in contacts.contacts().iter().enumerate() {
        frame_jacobian_into(model, data, c.frame, ReferenceFrame::Local, &mut dd.jac)?;
        velocity_rows(model, data, c, contacts.offset(k), dd)?;
    }
    solve_blocks(model, cd, dd, 2);
    Ok(())
}
