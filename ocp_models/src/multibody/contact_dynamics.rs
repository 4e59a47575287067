//! Rigid contact dynamics and impulse dynamics (Pinocchio's `forwardDynamics` with contact
//! Jacobians and `impulseDynamics`; Crocoddyl's 3D and 6D contact models with Baumgarte gains).
//!
//! With the stacked contact Jacobian `J` (`nc × nv`) and drift `a₀`, the accelerations and contact
//! forces solve the KKT system
//! `[M Jᵀ; J 0]·[v̇; −λ] = [τ − h; −a₀]`, i.e. `M v̇ = τ − h + Jᵀλ` and `J v̇ + a₀ = 0`,
//! by the Schur complement: `M = LLᵀ`, `Y = L⁻¹Jᵀ`, `λ = (YᵀY + μI)⁻¹(−a₀ − J M⁻¹(τ − h))`,
//! `v̇ = M⁻¹(τ − h + Jᵀλ)` (`μ` the optional damping). `λ` is the force the environment exerts on
//! each contact frame, at its origin, in the contact's reference axes, so
//! `RNEA(q, v, v̇) = τ + Jᵀλ`.
//!
//! The drift of each contact, with `v_f`, `a_f` the frame's twist and spatial acceleration at
//! `v̇ = 0` in its own axes and `(R, p)` its world placement:
//! - point contact (3 rows), local axes: `J = J_f,lin`, `a₀ = a_f,lin + ω_f × v_f,lin
//!   + k_p Rᵀ(p − p*) + k_d v_f,lin` (the classical acceleration of the frame origin);
//!   world-aligned axes: `J = R J_f,lin`, `a₀ = R·(a_f,lin + ω_f × v_f,lin) + k_p (p − p*) + k_d R v_f,lin`;
//! - frame contact (6 rows), local axes: `J = J_f`, `a₀ = a_f + k_p log6(M*⁻¹ M_f) + k_d v_f`
//!   (the spatial acceleration, as Crocoddyl's `ContactModel6D`); world-aligned axes: both parts of
//!   `J` and `a₀` rotated by `R`.
//!
//! Impulse dynamics at touchdown, with restitution `e`: `[M Jᵀ; J 0]·[v⁺; −Λ] = [M v⁻; −e J v⁻]`,
//! so `Λ = (YᵀY + μI)⁻¹(−(1 + e) J v⁻)` and `v⁺ = v⁻ + M⁻¹JᵀΛ`.

use nalgebra::{DMatrix, DVector, Vector3};
use ocp_core::cholesky::{factor_in_place, solve_in_place, solve_lower_in_place, solve_upper_in_place};
use ocp_core::simd::Plain;

use super::crba::crba;
use super::data::Data;
use super::error::{check_vec, MultibodyError, Result};
use super::jacobian::frame_jacobian_into;
use super::kinematics::{motion_pass, ReferenceFrame};
use super::model::Model;
use super::motion::Motion;
use super::rnea::nonlinear_effects_same_q;
use super::se3::Se3;
use super::se3_tangent::log6;

/// What a contact constrains.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactKind {
    /// The frame origin's translation (3 rows): a point foot.
    Point,
    /// The whole frame placement (6 rows): a flat foot, a gripper holding a handle.
    Frame,
}

impl ContactKind {
    /// Number of constraint rows.
    pub fn rows(&self) -> usize {
        match self {
            ContactKind::Point => 3,
            ContactKind::Frame => 6,
        }
    }
}

/// One rigid contact on a frame, with Baumgarte stabilisation `k_p`, `k_d` towards `target`.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidContact {
    /// Contact name (unique within a [`ContactSet`]).
    pub name: String,
    /// Index of the contact frame in the model.
    pub frame: usize,
    /// Point or frame contact.
    pub kind: ContactKind,
    /// Axes of the constraint rows and of the force `λ`.
    pub reference: ReferenceFrame,
    /// Baumgarte gains `(k_p, k_d)` (`(0, 0)`: no stabilisation).
    pub gains: (f64, f64),
    /// Reference placement `M*` (only its translation `p*` for a point contact).
    pub target: Se3,
}

/// An ordered set of contacts, validated against a model; rows are stacked in set order.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactSet {
    contacts: Vec<RigidContact>,
    offsets: Vec<usize>,
    nc: usize,
    /// Damping `μ ≥ 0` added to the Schur complement `J M⁻¹ Jᵀ` (zero by default).
    pub damping: f64,
}

impl ContactSet {
    /// Validates the frames, names and gains of `contacts` against `model`.
    pub fn new(model: &Model, contacts: Vec<RigidContact>) -> Result<Self> {
        let mut offsets = Vec::with_capacity(contacts.len());
        let mut nc = 0;
        for (k, c) in contacts.iter().enumerate() {
            model.check_frame(c.frame)?;
            if contacts[..k].iter().any(|o| o.name == c.name) {
                return Err(MultibodyError::DuplicateName(c.name.clone()));
            }
            if !(c.gains.0.is_finite() && c.gains.1.is_finite()) {
                return Err(MultibodyError::InvalidParameter(format!("contact {}: gains must be finite", c.name)));
            }
            offsets.push(nc);
            nc += c.kind.rows();
        }
        Ok(Self { contacts, offsets, nc, damping: 0.0 })
    }
    /// The contacts, in row order.
    pub fn contacts(&self) -> &[RigidContact] {
        &self.contacts
    }
    /// First row of contact `k`.
    pub fn offset(&self, k: usize) -> usize {
        self.offsets[k]
    }
    /// Total number of constraint rows `nc`.
    pub fn nc(&self) -> usize {
        self.nc
    }
}

/// Buffers and results of [`contact_dynamics`] and [`impulse_dynamics`] (allocated once).
#[derive(Clone, Debug)]
pub struct ContactData {
    /// Stacked contact Jacobian `J` (`nc × nv`).
    pub jacobian: DMatrix<f64>,
    /// Stacked drift `a₀` (`nc`).
    pub drift: DVector<f64>,
    /// Accelerations `v̇` (contact dynamics) or post-impact velocities `v⁺` (impulse dynamics).
    pub solution: DVector<f64>,
    /// Contact forces `λ` or impulses `Λ` (`nc`), in each contact's reference axes.
    pub force: DVector<f64>,
    /// Cholesky factor of `M` (lower triangle).
    pub mass_factor: DMatrix<f64>,
    /// `Y = L⁻¹Jᵀ` (`nv × nc`).
    pub y: DMatrix<f64>,
    /// Cholesky factor of `J M⁻¹ Jᵀ + μI` (`nc × nc`).
    pub schur_factor: DMatrix<f64>,
    frame_jacobian: DMatrix<f64>,
    scratch: DVector<f64>,
}

impl ContactData {
    /// Allocates the buffers for `model` and `contacts`.
    pub fn new(model: &Model, contacts: &ContactSet) -> Self {
        let (nv, nc) = (model.nv, contacts.nc());
        Self {
            jacobian: DMatrix::zeros(nc, nv),
            drift: DVector::zeros(nc),
            solution: DVector::zeros(nv),
            force: DVector::zeros(nc),
            mass_factor: DMatrix::zeros(nv, nv),
            y: DMatrix::zeros(nv, nc),
            schur_factor: DMatrix::zeros(nc, nc),
            frame_jacobian: DMatrix::zeros(6, nv),
            scratch: DVector::zeros(nv),
        }
    }
}

fn check_sizes(model: &Model, contacts: &ContactSet, cd: &ContactData) -> Result<()> {
    if cd.jacobian.nrows() != contacts.nc() || cd.jacobian.ncols() != model.nv {
        return Err(MultibodyError::WrongSize {
            what: "contact data (built for another model or contact set)",
            expected: contacts.nc() * model.nv,
            got: cd.jacobian.len(),
        });
    }
    Ok(())
}

/// Writes the rows of contact `c` into `J` and, when `drift` is set, `a₀` (module docs); needs the
/// placements, twists and drift accelerations (`v̇ = 0`, no gravity) in `data`.
fn contact_rows(
    model: &Model,
    data: &Data,
    c: &RigidContact,
    row: usize,
    cd: &mut ContactData,
    drift: bool,
) -> Result<()> {
    frame_jacobian_into(model, data, c.frame, ReferenceFrame::Local, &mut cd.frame_jacobian)?;
    let f = &model.frames[c.frame];
    let om = data.o_m_f[c.frame];
    let world = c.reference == ReferenceFrame::LocalWorldAligned;
    let n = c.kind.rows();
    // J rows: local, or rotated by R per 3-row block.
    for col in 0..model.nv {
        for block in 0..n / 3 {
            let x = Vector3::new(
                cd.frame_jacobian[(3 * block, col)],
                cd.frame_jacobian[(3 * block + 1, col)],
                cd.frame_jacobian[(3 * block + 2, col)],
            );
            let x = if world { om.rotation * x } else { x };
            for r in 0..3 {
                cd.jacobian[(row + 3 * block + r, col)] = x[r];
            }
        }
    }
    if !drift {
        return Ok(());
    }
    let v = f.placement.act_inv_motion(&data.v[f.body]);
    let a = f.placement.act_inv_motion(&data.a[f.body]);
    let (kp, kd) = c.gains;
    let a0 = match c.kind {
        ContactKind::Point => {
            let mut a0 = a.linear + v.angular.cross(&v.linear);
            let pos_err = om.translation - c.target.translation;
            if world {
                a0 = om.rotation * (a0 + v.linear * kd) + pos_err * kp;
            } else {
                a0 += om.rotation.tr_mul(&pos_err) * kp + v.linear * kd;
            }
            Motion::new(a0, Vector3::zeros())
        }
        ContactKind::Frame => {
            let err = log6(&c.target.inv_compose(&om));
            let a0 =
                Motion::new(a.linear + err.linear * kp + v.linear * kd, a.angular + err.angular * kp + v.angular * kd);
            if world {
                Motion::new(om.rotation * a0.linear, om.rotation * a0.angular)
            } else {
                a0
            }
        }
    };
    let a0 = a0.to_vector6();
    for r in 0..n {
        cd.drift[row + r] = a0[r];
    }
    Ok(())
}

/// Factors `M` (from `data.mass_matrix`), forms `Y = L⁻¹Jᵀ` and factors `YᵀY + μI`.
fn factor_kkt(model: &Model, contacts: &ContactSet, data: &Data, cd: &mut ContactData) -> Result<()> {
    let (nv, nc) = (model.nv, contacts.nc());
    cd.mass_factor.copy_from(&data.mass_matrix);
    factor_in_place::<Plain>(cd.mass_factor.as_mut_slice(), nv)?;
    for k in 0..nc {
        for i in 0..nv {
            cd.y[(i, k)] = cd.jacobian[(k, i)];
        }
        solve_lower_in_place(cd.mass_factor.as_slice(), nv, &mut cd.y.as_mut_slice()[k * nv..(k + 1) * nv]);
    }
    for i in 0..nc {
        for j in 0..=i {
            let s = cd.y.column(i).dot(&cd.y.column(j));
            cd.schur_factor[(i, j)] = s;
            cd.schur_factor[(j, i)] = s;
        }
        cd.schur_factor[(i, i)] += contacts.damping;
    }
    factor_in_place::<Plain>(cd.schur_factor.as_mut_slice(), nc).map_err(|e| {
        MultibodyError::InvalidParameter(format!(
            "the contact constraints are redundant or singular (J M⁻¹ Jᵀ pivot {} at row {}); set ContactSet::damping",
            e.pivot, e.row
        ))
    })
}

/// `λ = S⁻¹(−a₀ − J·x)` into `cd.force` (`a₀` the drift slot), then `x ← x + M⁻¹Jᵀλ`, with `x`
/// given in `cd.solution`; `M⁻¹Jᵀλ = L⁻ᵀ(Y λ)`.
fn correct(model: &Model, contacts: &ContactSet, cd: &mut ContactData) {
    let (nv, nc) = (model.nv, contacts.nc());
    cd.force.copy_from(&cd.drift);
    cd.force.gemv(-1.0, &cd.jacobian, &cd.solution, -1.0);
    solve_in_place(cd.schur_factor.as_slice(), nc, cd.force.as_mut_slice());
    cd.scratch.gemv(1.0, &cd.y, &cd.force, 0.0);
    solve_upper_in_place(cd.mass_factor.as_slice(), nv, cd.scratch.as_mut_slice());
    cd.solution += &cd.scratch;
}

/// Contact forward dynamics (module docs): `v̇` into `cd.solution`, `λ` into `cd.force`, `J` and
/// `a₀` into `cd.jacobian`, `cd.drift`; leaves `M` and `h` in `data`.
pub fn contact_dynamics(
    model: &Model,
    data: &mut Data,
    contacts: &ContactSet,
    cd: &mut ContactData,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<()> {
    check_sizes(model, contacts, cd)?;
    check_vec("v", v, model.nv)?;
    check_vec("tau", tau, model.nv)?;
    crba(model, data, q)?;
    nonlinear_effects_same_q(model, data, v);
    motion_pass(model, data, v, None, Motion::zero());
    for (k, c) in contacts.contacts().iter().enumerate() {
        contact_rows(model, data, c, contacts.offset(k), cd, true)?;
    }
    factor_kkt(model, contacts, data, cd)?;
    for i in 0..model.nv {
        cd.solution[i] = tau[i] - data.nle[i];
    }
    solve_in_place(cd.mass_factor.as_slice(), model.nv, cd.solution.as_mut_slice());
    correct(model, contacts, cd);
    Ok(())
}

/// Impulse dynamics at an impact with restitution `e ∈ [0, 1]` (module docs): `v⁺` into
/// `cd.solution`, the impulses `Λ` into `cd.force`, `J` into `cd.jacobian`.
pub fn impulse_dynamics(
    model: &Model,
    data: &mut Data,
    contacts: &ContactSet,
    cd: &mut ContactData,
    q: &[f64],
    v_minus: &[f64],
    restitution: f64,
) -> Result<()> {
    check_sizes(model, contacts, cd)?;
    check_vec("v_minus", v_minus, model.nv)?;
    if !(0.0..=1.0).contains(&restitution) {
        return Err(MultibodyError::InvalidParameter(format!("restitution {restitution} is not in [0, 1]")));
    }
    crba(model, data, q)?;
    for (k, c) in contacts.contacts().iter().enumerate() {
        contact_rows(model, data, c, contacts.offset(k), cd, false)?;
    }
    factor_kkt(model, contacts, data, cd)?;
    cd.solution.copy_from_slice(v_minus);
    // The drift slot holds e·J v⁻, so that Λ = S⁻¹(−e J v⁻ − J v⁻).
    cd.drift.gemv(restitution, &cd.jacobian, &cd.solution, 0.0);
    correct(model, contacts, cd);
    Ok(())
}
