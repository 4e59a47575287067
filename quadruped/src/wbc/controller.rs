//! The whole-body controller tick: kinematics and dynamics at the measured state, the tasks of the
//! inverse-dynamics QP ([`InverseDynamicsQp`]), then the joint PD + feed-forward ([`JointPd`]).
//!
//! Foot quantities refer to the sole point `p = p_foot − r ẑ` (world axes, `r` =
//! [`WbcSettings::foot_radius`]):
//! - stance foot: the material point at the sole, Jacobian `J_c = J_lin − [d]×J_ang` with `d = −r ẑ`,
//!   velocity `v_c = v_o + ω × d`, drift `J̇_c v = a_o + α × d + ω × (ω × d)` (`a_o`, `α` the classical
//!   drift accelerations of the foot frame); equality `J_c v̇ = −K_p(p − p_td) − K_d v_c − J̇_c v`,
//!   `p_td` the sole point when the foot became a stance foot;
//! - swing foot: `J = J_lin`, `ṗ = v_o`; task `J v̇ = p̈_ref + K_p(p_ref − p) + K_d(ṗ_ref − ṗ) − a_o`.
//!
//! Base (`R` = base orientation, `ω_w = R ω_B`): roll/pitch rows `[R v̇_ω]_{x,y} = [K_p e − K_d ω_w]_{x,y}`
//! with `e = log(R_ref Rᵀ)`, `R_ref = R_z(yaw(R)) R_y(pitch_ref) R_x(roll_ref)`; height row
//! `[R v̇_v]_z = K_p(z_ref − z) − K_d ż − [R(ω_B × v_B)]_z`. Posture: `q̈_j = K_p(q_ref − q_j) − K_d q̇_j`.

use nalgebra::{DMatrix, Rotation3, Vector3};

use super::dense_qp::QpReport;
use super::error::{check_slice, WbcError};
use super::pd::JointPd;
use super::qp::InverseDynamicsQp;
use super::settings::WbcSettings;
use super::swing::SwingSample;
use crate::robot::solo12::FOOT_FRAMES;
use crate::robot::{
    crba, frame_classical_acceleration, frame_jacobian_into, frame_velocity, log3, nonlinear_effects_same_q,
    shifted_point_jacobian, solo12, Data, Model, ReferenceFrame,
};

/// Base references of one tick.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BaseReference {
    /// Roll reference (rad).
    pub roll: f64,
    /// Pitch reference (rad).
    pub pitch: f64,
    /// Base-origin height reference (m); `None` leaves the height free (the original's trunk mask).
    pub height: Option<f64>,
}

/// Inputs of one WBC tick (robot conventions: `q` 19, `v` 18; feet FL, FR, HL, HR).
#[derive(Clone, Copy, Debug)]
pub struct WbcInput<'a> {
    /// Measured configuration.
    pub q: &'a [f64],
    /// Measured velocity.
    pub v: &'a [f64],
    /// Stance flags.
    pub contacts: [bool; 4],
    /// MPC contact forces (world axes, N); used for the stance feet.
    pub forces: [Vector3<f64>; 4],
    /// Sole-point references of the swing feet (e.g. [`super::SwingTrajectory::sample`]); ignored for
    /// stance feet.
    pub swing: [SwingSample; 4],
    /// Base references.
    pub base: BaseReference,
}

/// Kinematic state of a foot's sole point (world axes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootState {
    /// Position (m).
    pub position: Vector3<f64>,
    /// Velocity of the material sole point (m/s).
    pub velocity: Vector3<f64>,
}

/// Results of one tick.
#[derive(Clone, Debug, PartialEq)]
pub struct WbcOutput {
    /// Torques to apply: PD + feed-forward, saturated (N·m).
    pub tau: [f64; 12],
    /// Feed-forward torques of the QP `τ_ff`.
    pub tau_ff: [f64; 12],
    /// Desired joint positions `q + v·dt`.
    pub q_des: [f64; 12],
    /// Desired joint velocities `v + a·dt`.
    pub v_des: [f64; 12],
    /// QP accelerations `v̇`.
    pub accelerations: [f64; 18],
    /// QP contact forces (world, zero for swing feet).
    pub forces: [Vector3<f64>; 4],
    /// Sole points at the measured state.
    pub feet: [FootState; 4],
    /// Solver report.
    pub report: QpReport,
    /// Whether a joint torque hit the saturation.
    pub saturated: bool,
}

/// Whole-body controller for a quadruped with four 3-joint legs (module docs for the tasks).
///
/// All buffers are allocated in [`Self::new`]; [`Self::step`] does not allocate.
#[derive(Clone, Debug)]
pub struct WholeBodyController {
    model: Model,
    data: Data,
    settings: WbcSettings,
    qp: InverseDynamicsQp,
    feet: [usize; 4],
    jac6: DMatrix<f64>,
    jfoot: [DMatrix<f64>; 4],
    coeffs: Vec<f64>,
    anchors: [Option<Vector3<f64>>; 4],
    out: WbcOutput,
}

impl WholeBodyController {
    /// Controller for `model` (floating base, 12 joints) with the given foot frames.
    pub fn new(model: Model, feet: [&str; 4], settings: WbcSettings) -> Result<Self, WbcError> {
        settings.validate()?;
        if model.nv != 18 || model.nq != 19 {
            return Err(WbcError::WrongSize { what: "model nv (4 legs x 3 joints + 6)", expected: 18, got: model.nv });
        }
        let mut ids = [0; 4];
        for (k, name) in feet.iter().enumerate() {
            ids[k] = model.frame_id(name)?;
        }
        let mut qp = InverseDynamicsQp::new(model.nv)?;
        qp.regularization = settings.regularization;
        let nv = model.nv;
        let zero = FootState { position: Vector3::zeros(), velocity: Vector3::zeros() };
        Ok(Self {
            data: Data::new(&model),
            qp,
            feet: ids,
            jac6: DMatrix::zeros(6, nv),
            jfoot: std::array::from_fn(|_| DMatrix::zeros(3, nv)),
            coeffs: vec![0.0; nv],
            anchors: [None; 4],
            out: WbcOutput {
                tau: [0.0; 12],
                tau_ff: [0.0; 12],
                q_des: [0.0; 12],
                v_des: [0.0; 12],
                accelerations: [0.0; 18],
                forces: [Vector3::zeros(); 4],
                feet: [zero; 4],
                report: QpReport { iterations: 0, active: 0, objective: 0.0 },
                saturated: false,
            },
            model,
            settings,
        })
    }

    /// Controller for the built-in Solo-12 model and its foot frames.
    pub fn solo12(settings: WbcSettings) -> Result<Self, WbcError> {
        Self::new(solo12(), FOOT_FRAMES, settings)
    }

    /// The settings.
    pub fn settings(&self) -> &WbcSettings {
        &self.settings
    }

    /// The inverse-dynamics QP of the last tick (e.g. [`InverseDynamicsQp::reduced`]).
    pub fn qp(&self) -> &InverseDynamicsQp {
        &self.qp
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Forgets the stance anchors (the next tick anchors every stance foot where it is).
    pub fn reset(&mut self) {
        self.anchors = [None; 4];
    }

    /// Sets the stance anchor `p_td` of foot `foot` (0..4, sole point, world), e.g. the planned foothold
    /// at touchdown; `None` re-anchors at the next stance tick. Only matters with `contact.kp > 0`.
    pub fn set_anchor(&mut self, foot: usize, anchor: Option<Vector3<f64>>) -> Result<(), WbcError> {
        if foot >= 4 {
            return Err(WbcError::WrongSize { what: "foot index", expected: 4, got: foot });
        }
        if let Some(a) = anchor {
            check_slice("anchor", a.as_slice(), 3)?;
        }
        self.anchors[foot] = anchor;
        Ok(())
    }

    /// The output of the last successful [`Self::step`].
    pub fn output(&self) -> &WbcOutput {
        &self.out
    }

    /// One tick: builds and solves the QP at `(q, v)`, then the joint PD + feed-forward.
    ///
    /// Errors: wrong sizes or non-finite inputs, a bad quaternion, rank-deficient stance Jacobians,
    /// QP failure, non-finite torques. On error the previous output is kept.
    pub fn step(&mut self, input: &WbcInput<'_>) -> Result<&WbcOutput, WbcError> {
        let (nq, nv) = (self.model.nq, self.model.nv);
        check_slice("q", input.q, nq)?;
        check_slice("v", input.v, nv)?;
        for k in 0..4 {
            check_slice("forces", input.forces[k].as_slice(), 3)?;
            let s = &input.swing[k];
            for x in [s.position, s.velocity, s.acceleration] {
                check_slice("swing reference", x.as_slice(), 3)?;
            }
        }
        let b = input.base;
        if !(b.roll.is_finite() && b.pitch.is_finite() && b.height.is_none_or(f64::is_finite)) {
            return Err(WbcError::NonFinite { what: "base reference", index: 0 });
        }
        let (q, v) = (input.q, input.v);
        crba(&self.model, &mut self.data, q)?;
        nonlinear_effects_same_q(&self.model, &mut self.data, v);
        crate::robot::forward_kinematics_vel(&self.model, &mut self.data, q, v)?;
        let nc = input.contacts.iter().filter(|&&c| c).count();
        self.qp.begin(&self.data.mass_matrix, &self.data.nle, nc)?;
        self.foot_tasks(input)?;
        self.base_tasks(input)?;
        self.posture_task(q, v)?;
        let report = self.qp.solve()?;
        self.finish(input, report)
    }

    fn foot_tasks(&mut self, input: &WbcInput<'_>) -> Result<(), WbcError> {
        let s = &self.settings;
        let d = Vector3::new(0.0, 0.0, -s.foot_radius);
        let mut slot = 0;
        for k in 0..4 {
            let frame = self.feet[k];
            frame_jacobian_into(&self.model, &self.data, frame, ReferenceFrame::LocalWorldAligned, &mut self.jac6)?;
            let vel = frame_velocity(&self.model, &self.data, frame, ReferenceFrame::LocalWorldAligned)?;
            let acc = frame_classical_acceleration(&self.model, &self.data, frame, ReferenceFrame::LocalWorldAligned)?;
            let p = self.data.o_m_f[frame].translation + d;
            let w = vel.angular;
            if input.contacts[k] {
                shifted_point_jacobian(&self.jac6, &d, &mut self.jfoot[k])?;
                let vc = vel.linear + w.cross(&d);
                let drift = acc.linear + acc.angular.cross(&d) + w.cross(&w.cross(&d));
                let anchor = *self.anchors[k].get_or_insert(p);
                let a_star = -s.contact.kp * (p - anchor) - s.contact.kd * vc;
                self.out.feet[k] = FootState { position: p, velocity: vc };
                self.qp.set_contact(
                    slot,
                    &self.jfoot[k],
                    a_star - drift,
                    input.forces[k],
                    s.force_weight,
                    s.force_limits,
                )?;
                slot += 1;
            } else {
                self.anchors[k] = None;
                for r in 0..3 {
                    for c in 0..self.model.nv {
                        self.jfoot[k][(r, c)] = self.jac6[(r, c)];
                    }
                }
                let r = &input.swing[k];
                let a_star = r.acceleration + s.swing.kp * (r.position - p) + s.swing.kd * (r.velocity - vel.linear);
                self.out.feet[k] = FootState { position: p, velocity: vel.linear };
                if s.swing.weight > 0.0 {
                    let rhs = a_star - acc.linear;
                    self.qp.add_acceleration_task(s.swing.weight, &self.jfoot[k], rhs.as_slice())?;
                }
            }
        }
        Ok(())
    }

    fn base_tasks(&mut self, input: &WbcInput<'_>) -> Result<(), WbcError> {
        let (v, s) = (input.v, &self.settings);
        let rot = self.data.o_m_i[0].rotation;
        let pos = self.data.o_m_i[0].translation;
        let v_b = Vector3::new(v[0], v[1], v[2]);
        let w_b = Vector3::new(v[3], v[4], v[5]);
        let w_w = rot * w_b;
        let bo = s.base_orientation;
        if bo.weight > 0.0 {
            let yaw = rot[(1, 0)].atan2(rot[(0, 0)]);
            let r_ref = Rotation3::from_euler_angles(input.base.roll, input.base.pitch, yaw).into_inner();
            let e = log3(&(r_ref * rot.transpose()));
            let alpha = bo.kp * e - bo.kd * w_w;
            for i in 0..2 {
                self.coeffs.fill(0.0);
                for c in 0..3 {
                    self.coeffs[3 + c] = rot[(i, c)];
                }
                self.qp.add_acceleration_row(bo.weight, &self.coeffs, alpha[i])?;
            }
        }
        let bh = s.base_height;
        if let (Some(z_ref), true) = (input.base.height, bh.weight > 0.0) {
            let zdot = (rot * v_b).z;
            let drift = (rot * w_b.cross(&v_b)).z;
            self.coeffs.fill(0.0);
            for c in 0..3 {
                self.coeffs[c] = rot[(2, c)];
            }
            let rhs = bh.kp * (z_ref - pos.z) - bh.kd * zdot - drift;
            self.qp.add_acceleration_row(bh.weight, &self.coeffs, rhs)?;
        }
        Ok(())
    }

    fn posture_task(&mut self, q: &[f64], v: &[f64]) -> Result<(), WbcError> {
        let p = self.settings.posture;
        if p.weight <= 0.0 {
            return Ok(());
        }
        for j in 0..12 {
            self.coeffs.fill(0.0);
            self.coeffs[6 + j] = 1.0;
            let rhs = p.kp * (self.settings.posture_ref[j] - q[7 + j]) - p.kd * v[6 + j];
            self.qp.add_acceleration_row(p.weight, &self.coeffs, rhs)?;
        }
        Ok(())
    }

    fn finish(&mut self, input: &WbcInput<'_>, report: QpReport) -> Result<&WbcOutput, WbcError> {
        let tau_ff: [f64; 12] = std::array::from_fn(|j| self.qp.torques()[j]);
        if tau_ff.iter().any(|t| !t.is_finite()) {
            return Err(WbcError::NonFiniteResult("feed-forward torques"));
        }
        let acc = self.qp.accelerations();
        let qj: [f64; 12] = std::array::from_fn(|j| input.q[7 + j]);
        let vj: [f64; 12] = std::array::from_fn(|j| input.v[6 + j]);
        let aj: [f64; 12] = std::array::from_fn(|j| acc[6 + j]);
        let (q_des, v_des) = JointPd::desired(&qj, &vj, &aj, self.settings.dt);
        let mut tau = [0.0; 12];
        let saturated = self.settings.pd.torques(&tau_ff, &q_des, &v_des, &qj, &vj, &mut tau);
        let out = &mut self.out;
        out.accelerations.copy_from_slice(acc);
        let mut slot = 0;
        for k in 0..4 {
            out.forces[k] = if input.contacts[k] {
                slot += 1;
                self.qp.force(slot - 1)
            } else {
                Vector3::zeros()
            };
        }
        out.tau = tau;
        out.tau_ff = tau_ff;
        out.q_des = q_des;
        out.v_des = v_des;
        out.report = report;
        out.saturated = saturated;
        Ok(&self.out)
    }
}
