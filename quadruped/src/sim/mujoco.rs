//! MuJoCo as a [`Simulator`] (feature `mujoco`): the robot of a [`Model`], written as MJCF by
//! [`super::mjcf()`], stepped by MuJoCo 3.17.0 through the `mujoco-rs` crate.
//!
//! Semantics are those of [`super::BuiltinSimulator`]: one [`Simulator::step`] holds the clipped
//! torques for `control_period`, in `substeps` MuJoCo steps of `control_period / substeps`; external
//! wrenches are evaluated at each substep's midpoint time; contact forces are averaged over the control
//! period; the fall criteria are the same; a non-finite state or a MuJoCo bad-state warning (after
//! which MuJoCo resets itself) rolls the state back to the step's start and is
//! [`SimError::Diverged`].
//!
//! Conventions converted at the boundary:
//! - quaternion: ours `(x, y, z, w)`, MuJoCo's `qpos[3..7]` `(w, x, y, z)`;
//! - base velocity: ours `[v_B, ω_B]` both in the base frame; MuJoCo's free joint has the linear
//!   velocity in the **world** frame and the angular one in the body frame, so `qvel[0..3] = R v_B`;
//! - base wrench: the free joint's generalised force is a world-frame force at the body origin and a
//!   body-frame torque, which is what [`super::BaseWrench`] gives once rotated;
//! - joints are matched by name (MuJoCo's `jnt_qposadr`, `jnt_dofadr`), actuators are in the model's
//!   joint order.
//!
//! Foot positions, gaps and contact-point velocities come from the crate's own kinematics at the
//! current state (the same functions as the built-in simulator's); the contact forces are MuJoCo's
//! (`mj_contactForce`, rotated out of each contact frame).

use std::sync::Once;

use mujoco_rs::prelude::{MjData, MjModel, MjtObjBase};
use mujoco_rs::wrappers::mj_data::MjtWarning;
use nalgebra::{DMatrix, UnitQuaternion, Vector3};

use super::config::SimConfig;
use super::error::SimError;
use super::mjcf::{mjcf, MujocoParams, ROOT_JOINT};
use super::wrench::WrenchSchedule;
use super::{BaseWrench, ContactState, Simulator, WrenchFrame};
use crate::robot::{frame_jacobian_into, root_placement, shifted_point_jacobian, solo12, Data, Model, ReferenceFrame};

/// MuJoCo's warnings after which it resets the simulation (bad position, velocity, acceleration).
const RESET_WARNINGS: [MjtWarning; 3] =
    [MjtWarning::mjWARN_BADQPOS, MjtWarning::mjWARN_BADQVEL, MjtWarning::mjWARN_BADQACC];

static LOG_HOOK: Once = Once::new();

/// MuJoCo-backed simulator of a floating-base [`Model`] with spherical feet (see the module docs).
#[derive(Debug)]
pub struct MujocoSimulator {
    model: Model,
    data: Data,
    config: SimConfig,
    params: MujocoParams,
    xml: String,
    mj: MjData<Box<MjModel>>,
    feet: Vec<usize>,
    /// MuJoCo geom id of each foot.
    foot_geoms: Vec<usize>,
    /// MuJoCo `qpos` / `qvel` address of each joint, in the model's joint order.
    joint_qpos: Vec<usize>,
    joint_dof: Vec<usize>,
    root_qpos: usize,
    root_dof: usize,
    q: Vec<f64>,
    v: Vec<f64>,
    q_save: Vec<f64>,
    v_save: Vec<f64>,
    tau_applied: Vec<f64>,
    impulse_sum: Vec<Vector3<f64>>,
    contacts: Vec<ContactState>,
    jac6: DMatrix<f64>,
    jpoint: DMatrix<f64>,
    wrenches: WrenchSchedule,
    time: f64,
    steps: u64,
    fallen: bool,
}

fn mj_error(what: &str, e: impl std::fmt::Display) -> SimError {
    SimError::InvalidParameter(format!("MuJoCo {what}: {e}"))
}

impl MujocoSimulator {
    /// Builds a MuJoCo simulator for `model` whose feet are the frames named in `feet`.
    pub fn new(model: Model, feet: &[&str], config: SimConfig, params: MujocoParams) -> Result<Self, SimError> {
        let xml = mjcf(&model, feet, &config, &params)?;
        // MuJoCo's warnings go to the `log` crate instead of stdout (where they would mix with the
        // CLI's JSON). Installed once, before this process's first use of MuJoCo.
        // SAFETY: every use of MuJoCo in this crate goes through `new`, which runs this first; `Once`
        // makes the other threads wait until it is done.
        LOG_HOOK.call_once(|| unsafe { mujoco_rs::prelude::install_logging_hook() });
        let mj_model = MjModel::from_xml_string(&xml).map_err(|e| mj_error("could not load the generated model", e))?;
        let id = |kind: MjtObjBase, name: &str| {
            mj_model
                .name_to_id(kind, name)
                .ok_or_else(|| SimError::InvalidParameter(format!("MuJoCo model has no {kind:?} named {name}")))
        };
        let root = id(MjtObjBase::mjOBJ_JOINT, ROOT_JOINT)?;
        let (root_qpos, root_dof) = (mj_model.jnt_qposadr()[root] as usize, mj_model.jnt_dofadr()[root] as usize);
        let mut joint_qpos = Vec::new();
        let mut joint_dof = Vec::new();
        for body in model.bodies.iter().skip(1) {
            let j = id(MjtObjBase::mjOBJ_JOINT, &body.joint_name)?;
            joint_qpos.push(mj_model.jnt_qposadr()[j] as usize);
            joint_dof.push(mj_model.jnt_dofadr()[j] as usize);
        }
        let foot_geoms = feet.iter().map(|f| id(MjtObjBase::mjOBJ_GEOM, f)).collect::<Result<Vec<_>, _>>()?;
        if mj_model.ffi().nu as usize != model.n_joints() {
            return Err(SimError::InvalidParameter("MuJoCo model: one actuator per joint expected".into()));
        }
        let feet: Vec<usize> = feet.iter().map(|f| model.frame_id(f)).collect::<Result<_, _>>()?;
        let mj = MjData::try_new(Box::new(mj_model)).map_err(|e| mj_error("could not allocate its data", e))?;
        let (nq, nv, nj) = (model.nq, model.nv, model.n_joints());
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
        let mut q = vec![0.0; nq];
        q[6] = 1.0;
        let mut sim = Self {
            data: Data::new(&model),
            config,
            params,
            xml,
            mj,
            impulse_sum: vec![Vector3::zeros(); feet.len()],
            feet,
            foot_geoms,
            joint_qpos,
            joint_dof,
            root_qpos,
            root_dof,
            q_save: q.clone(),
            q,
            v: vec![0.0; nv],
            v_save: vec![0.0; nv],
            tau_applied: vec![0.0; nj],
            contacts,
            jac6: DMatrix::zeros(6, nv),
            jpoint: DMatrix::zeros(3, nv),
            wrenches: WrenchSchedule::default(),
            time: 0.0,
            steps: 0,
            fallen: false,
            model,
        };
        let (q0, v0) = (sim.q.clone(), sim.v.clone());
        sim.reset(&q0, &v0)?;
        Ok(sim)
    }

    /// Solo-12 with its four feet (`FL_FOOT`, `FR_FOOT`, `HL_FOOT`, `HR_FOOT`).
    pub fn solo12(config: SimConfig, params: MujocoParams) -> Result<Self, SimError> {
        Self::new(solo12(), &crate::robot::solo12::FOOT_FRAMES, config, params)
    }

    /// The model being simulated.
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// The simulator settings in use.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }
    /// The MuJoCo settings in use.
    pub fn params(&self) -> &MujocoParams {
        &self.params
    }
    /// The generated MJCF that MuJoCo loaded.
    pub fn mjcf(&self) -> &str {
        &self.xml
    }
    /// The MuJoCo model (read-only: masses, inertias, options).
    pub fn mj_model(&self) -> &MjModel {
        self.mj.model()
    }

    /// Writes `(q, v)` (our conventions, quaternion normalised) into MuJoCo's `qpos`, `qvel`.
    fn write_state(&mut self, q: &[f64], v: &[f64]) {
        let (rq, rd) = (self.root_qpos, self.root_dof);
        let uq = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[6], q[3], q[4], q[5]));
        let vw = uq * Vector3::new(v[0], v[1], v[2]);
        let qpos = self.mj.qpos_mut();
        qpos[rq..rq + 3].copy_from_slice(&q[..3]);
        qpos[rq + 3..rq + 7].copy_from_slice(&[uq.w, uq.i, uq.j, uq.k]);
        for (j, &a) in self.joint_qpos.iter().enumerate() {
            qpos[a] = q[7 + j];
        }
        let qvel = self.mj.qvel_mut();
        qvel[rd..rd + 3].copy_from_slice(vw.as_slice());
        qvel[rd + 3..rd + 6].copy_from_slice(&v[3..6]);
        for (j, &a) in self.joint_dof.iter().enumerate() {
            qvel[a] = v[6 + j];
        }
    }

    /// Reads MuJoCo's `qpos`, `qvel` into `self.q`, `self.v` (our conventions).
    fn read_state(&mut self) {
        let (rq, rd) = (self.root_qpos, self.root_dof);
        let qpos = self.mj.qpos();
        let quat = nalgebra::Quaternion::new(qpos[rq + 3], qpos[rq + 4], qpos[rq + 5], qpos[rq + 6]);
        let uq = UnitQuaternion::from_quaternion(quat);
        self.q[..3].copy_from_slice(&qpos[rq..rq + 3]);
        self.q[3..7].copy_from_slice(&[uq.i, uq.j, uq.k, uq.w]);
        for (j, &a) in self.joint_qpos.iter().enumerate() {
            self.q[7 + j] = qpos[a];
        }
        let qvel = self.mj.qvel();
        let vb = uq.inverse() * Vector3::new(qvel[rd], qvel[rd + 1], qvel[rd + 2]);
        self.v[..3].copy_from_slice(vb.as_slice());
        self.v[3..6].copy_from_slice(&qvel[rd + 3..rd + 6]);
        for (j, &a) in self.joint_dof.iter().enumerate() {
            self.v[6 + j] = qvel[a];
        }
    }

    /// The base's generalised force at time `t`: world force at the base origin, base-frame torque.
    fn apply_wrenches(&mut self, t: f64) {
        let rq = self.root_qpos;
        let qpos = self.mj.qpos();
        let uq = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            qpos[rq + 3],
            qpos[rq + 4],
            qpos[rq + 5],
            qpos[rq + 6],
        ));
        let (mut f_world, mut n_base) = (Vector3::zeros(), Vector3::zeros());
        for w in self.wrenches.active(t) {
            match w.frame {
                WrenchFrame::Base => {
                    f_world += uq * w.force;
                    n_base += w.torque;
                }
                WrenchFrame::World => {
                    f_world += w.force;
                    n_base += uq.inverse() * w.torque;
                }
            }
        }
        let rd = self.root_dof;
        let qfrc = self.mj.qfrc_applied_mut();
        qfrc[rd..rd + 3].copy_from_slice(f_world.as_slice());
        qfrc[rd + 3..rd + 6].copy_from_slice(n_base.as_slice());
    }

    /// Adds `h ×` this MuJoCo step's contact forces on the feet to `impulse_sum`; flags the feet pushed.
    fn collect_contacts(&mut self, h: f64) {
        self.contacts.iter_mut().for_each(|c| c.active = false);
        let ncon = self.mj.ncon().max(0) as usize;
        for i in 0..ncon {
            let (g1, g2, frame) = {
                let c = &self.mj.contact()[i];
                (c.geom1 as usize, c.geom2 as usize, c.frame)
            };
            let Some((foot, sign)) = self.foot_geoms.iter().enumerate().find_map(|(k, &g)| {
                if g == g2 {
                    Some((k, 1.0))
                } else if g == g1 {
                    Some((k, -1.0))
                } else {
                    None
                }
            }) else {
                continue;
            };
            let Ok(f) = self.mj.try_contact_force(i) else { continue };
            let n = Vector3::new(frame[0], frame[1], frame[2]);
            let t1 = Vector3::new(frame[3], frame[4], frame[5]);
            let t2 = Vector3::new(frame[6], frame[7], frame[8]);
            let world = (n * f[0] + t1 * f[1] + t2 * f[2]) * sign;
            self.impulse_sum[foot] += world * h;
            if f[0] > 0.0 {
                self.contacts[foot].active = true;
            }
        }
    }

    /// Foot positions, gaps and (for feet in contact) contact-point velocities at the current state.
    fn update_feet(&mut self, forces: bool) -> Result<(), SimError> {
        crate::robot::forward_kinematics(&self.model, &mut self.data, &self.q)?;
        let r = self.config.contact.foot_radius;
        let dt = self.config.control_period;
        for (c, &frame) in self.feet.iter().enumerate() {
            let p = self.data.o_m_f[frame].translation;
            self.contacts[c].position = p;
            self.contacts[c].gap = p.z - r;
            self.contacts[c].force = if forces { self.impulse_sum[c] / dt } else { Vector3::zeros() };
            self.contacts[c].contact_velocity = Vector3::zeros();
            if forces && self.contacts[c].active {
                frame_jacobian_into(&self.model, &self.data, frame, ReferenceFrame::LocalWorldAligned, &mut self.jac6)?;
                shifted_point_jacobian(&self.jac6, &Vector3::new(0.0, 0.0, -r), &mut self.jpoint)?;
                let mut u = Vector3::zeros();
                for row in 0..3 {
                    u[row] = (0..self.model.nv).map(|k| self.jpoint[(row, k)] * self.v[k]).sum();
                }
                self.contacts[c].contact_velocity = u;
            }
        }
        Ok(())
    }

    fn check_fall(&mut self) -> Result<(), SimError> {
        let m = root_placement(&self.model, &self.q)?;
        if self.config.fall.fallen(&m) {
            self.fallen = true;
        }
        Ok(())
    }

    /// How many times MuJoCo found a bad state and reset itself.
    fn reset_warning_count(&self) -> i64 {
        RESET_WARNINGS.iter().map(|&w| i64::from(self.mj.warning()[w as usize].number)).sum()
    }
}

impl Simulator for MujocoSimulator {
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
        self.mj.reset();
        self.write_state(q, v);
        self.mj.forward();
        self.read_state();
        // Keep the caller's velocity exactly (the round trip through R and Rᵀ costs round-off).
        self.v.copy_from_slice(v);
        self.time = 0.0;
        self.steps = 0;
        self.fallen = false;
        self.wrenches.clear();
        self.tau_applied.iter_mut().for_each(|x| *x = 0.0);
        self.impulse_sum.iter_mut().for_each(|s| *s = Vector3::zeros());
        self.contacts.iter_mut().for_each(|c| c.active = false);
        self.update_feet(false)?;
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
        self.mj.ctrl_mut().copy_from_slice(&self.tau_applied);
        self.q_save.copy_from_slice(&self.q);
        self.v_save.copy_from_slice(&self.v);
        self.impulse_sum.iter_mut().for_each(|s| *s = Vector3::zeros());
        let warnings = self.reset_warning_count();
        let ns = self.config.substeps;
        let h = self.config.control_period / ns as f64;
        for s in 0..ns {
            self.apply_wrenches(self.time + (s as f64 + 0.5) * h);
            self.mj.step();
            self.collect_contacts(h);
        }
        self.read_state();
        let finite = self.q.iter().chain(&self.v).all(|x| x.is_finite());
        if !finite || self.reset_warning_count() != warnings {
            let (q, v) = (self.q_save.clone(), self.v_save.clone());
            self.write_state(&q, &v);
            self.mj.forward();
            self.q.copy_from_slice(&q);
            self.v.copy_from_slice(&v);
            self.fallen = true;
            return Err(SimError::Diverged { time: self.time });
        }
        self.steps += 1;
        self.time = self.steps as f64 * self.config.control_period;
        self.update_feet(true)?;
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
