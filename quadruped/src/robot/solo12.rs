//! The Solo-12 description (figures of example-robot-data's `solo12.urdf`, carried in code so that
//! nothing outside the crate is read at run time).
//!
//! Tree: `base_link` → for each leg `L ∈ {FL, FR, HL, HR}`: `L_HAA` (revolute about x) → `L_SHOULDER`
//! → `L_HFE` (about y) → `L_UPPER_LEG` → `L_KFE` (about y) → `L_LOWER_LEG` → `L_ANKLE` (fixed) →
//! `L_FOOT`. All joint origins have zero rotation. `sx = +1` for front legs, `−1` for hind legs;
//! `sy = +1` for left legs (FL, HL), `−1` for right legs. The `L_FOOT` link is merged into
//! `L_LOWER_LEG`, and `L_FOOT` is a frame at the centre of the foot sphere (radius [`FOOT_RADIUS`]).

use nalgebra::{Matrix3, Vector3};

use super::{JointLimits, JointSpec, JointType, Model, ModelBuilder, Result, Se3, SpatialInertia};

/// Leg names, in the configuration order.
pub const LEG_NAMES: [&str; 4] = ["FL", "FR", "HL", "HR"];
/// Joint names per leg, in the configuration order.
pub const JOINT_SUFFIXES: [&str; 3] = ["HAA", "HFE", "KFE"];
/// Foot frame names, in leg order.
pub const FOOT_FRAMES: [&str; 4] = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];
/// Radius of the foot sphere (m), from the bounding box of `solo_foot.stl`.
pub const FOOT_RADIUS: f64 = 0.016;
/// Torque constant of the Solo-12 motors (N·m/A), `motor_torque_constant` of ODRI's
/// `robot_properties_solo` and `motor_constants` of `odri_control_interface`'s Solo-12 configuration.
pub const MOTOR_TORQUE_CONSTANT: f64 = 0.025;
/// Gear ratio of the Solo-12 actuator modules (ODRI: `motor_gear_ration`, `gear_ratios`).
pub const GEAR_RATIO: f64 = 9.0;
/// Peak motor current (A) behind [`EFFORT_LIMIT`] (`MaxCurrent = 12` in `robot_properties_solo`).
pub const MAX_CURRENT: f64 = 12.0;
/// Actuator torque limit of Solo-12 (N·m): [`MOTOR_TORQUE_CONSTANT`] · [`GEAR_RATIO`] · [`MAX_CURRENT`].
pub const EFFORT_LIMIT: f64 = 2.7;
/// Rotor inertia of one Solo-12 motor (kg·m²), `motor_inertia` of `robot_properties_solo`.
pub const ROTOR_INERTIA: f64 = 4.5e-6;
/// Armature of each joint (kg·m²): the rotor inertia reflected through the gear, [`ROTOR_INERTIA`] ·
/// [`GEAR_RATIO`]² = 3.645e-4. It adds to the joint's diagonal of the mass matrix in a simulator that
/// models it ([`crate::sim::SimConfig::armature`]).
pub const ARMATURE: f64 = ROTOR_INERTIA * GEAR_RATIO * GEAR_RATIO;
/// Joint position limits `[lower, upper]` (rad) of `[HAA, HFE, KFE]`, the same for every leg: the
/// security limits of `odri_control_interface`'s Solo-12 configuration (the URDF lists ±10 rad
/// placeholders).
pub const JOINT_POSITION_LIMITS: [[f64; 2]; 3] = [[-0.9, 0.9], [-1.45, 1.45], [-2.8, 2.8]];
/// Thigh length, HFE → KFE along −z (m).
pub const THIGH_LENGTH: f64 = 0.16;
/// Shank length, KFE → foot along −z (m).
pub const SHANK_LENGTH: f64 = 0.16;
/// HAA origin in the base frame, front-left leg (mirror the signs for the others).
pub const HAA_ORIGIN: [f64; 3] = [0.1946, 0.0875, 0.0];
/// HFE origin in the shoulder frame (left leg).
pub const HFE_ORIGIN: [f64; 3] = [0.0, 0.014, 0.0];
/// KFE origin in the upper-leg frame (left leg).
pub const KFE_ORIGIN: [f64; 3] = [0.0, 0.03745, -0.16];
/// Foot (ANKLE) origin in the lower-leg frame (left leg).
pub const FOOT_ORIGIN: [f64; 3] = [0.0, 0.008, -0.16];
/// Nominal standing joint configuration `[HAA, HFE, KFE]` per leg (front legs HFE +0.8, KFE −1.6;
/// hind legs mirrored), as in the reference simulations.
pub const Q0_JOINTS: [f64; 12] = [0.0, 0.8, -1.6, 0.0, 0.8, -1.6, 0.0, -0.8, 1.6, 0.0, -0.8, 1.6];
/// Base height with the feet on the floor at [`Q0_JOINTS`]: 0.222946 (foot centre) + [`FOOT_RADIUS`].
pub const Q0_BASE_HEIGHT: f64 = 0.222946 + FOOT_RADIUS;

struct LinkInertia {
    mass: f64,
    com: [f64; 3],
    /// ixx, ixy, ixz, iyy, iyz, izz
    i: [f64; 6],
}

const BASE: LinkInertia =
    LinkInertia { mass: 1.16115091, com: [0.0, 0.0, 0.0], i: [0.00578574, 0.0, 0.0, 0.01938108, 0.0, 0.02476124] };
/// Front-left values; mirrored per leg by [`mirror`].
const SHOULDER: LinkInertia = LinkInertia {
    mass: 0.14853845,
    com: [-0.078707, 0.01, 0.0],
    i: [0.00003024, 0.00004671, 0.0, 0.00041193, 0.0, 0.00041107],
};
const UPPER_LEG: LinkInertia = LinkInertia {
    mass: 0.14853845,
    com: [0.00001377, 0.01935853, -0.078707],
    i: [0.00041107, 0.0, 0.0, 0.00041193, 0.00004671, 0.00003024],
};
const LOWER_LEG: LinkInertia = LinkInertia {
    mass: 0.03070001,
    com: [0.0, 0.00787644, -0.08928215],
    i: [0.00012024, 0.0, 0.0, 0.00012029, 0.00000305, 0.00000216],
};
const FOOT: LinkInertia = LinkInertia {
    mass: 0.00693606,
    com: [0.0, 0.0, 0.00035767],
    i: [0.00000057, 0.0, 0.0, 0.00000084, 0.0, 0.00000053],
};

/// Sign pattern of one leg: `(sx, sy)`.
fn leg_signs(leg: usize) -> (f64, f64) {
    let sx = if leg < 2 { 1.0 } else { -1.0 };
    let sy = if leg.is_multiple_of(2) { 1.0 } else { -1.0 };
    (sx, sy)
}

/// Mirrors a left-leg inertia for a right leg (`sy = −1`): `y ↦ −y` flips com_y and the ixy, iyz
/// products. The shoulder additionally flips x for hind legs (`sx_com`), as in the URDF.
fn link(li: &LinkInertia, sx_com: f64, sy: f64) -> Result<SpatialInertia> {
    let [ixx, ixy, ixz, iyy, iyz, izz] = li.i;
    let (ixy, iyz) = (ixy * sy, iyz * sy);
    let com = Vector3::new(li.com[0] * sx_com, li.com[1] * sy, li.com[2]);
    SpatialInertia::new(li.mass, com, Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz))
}

/// Limits of the `k`-th joint of a leg (0 HAA, 1 HFE, 2 KFE).
fn joint_limits(k: usize) -> JointLimits {
    let [lower, upper] = JOINT_POSITION_LIMITS[k];
    JointLimits { lower, upper, effort: EFFORT_LIMIT, ..JointLimits::UNBOUNDED }
}

fn vec_sy(v: [f64; 3], sy: f64) -> Vector3<f64> {
    Vector3::new(v[0], v[1] * sy, v[2])
}

/// Builds the Solo-12 model: 13 bodies (base + 12), 12 revolute joints, frames for every link and foot.
///
/// Joint order: FL, FR, HL, HR × HAA, HFE, KFE, so `nq = 19`, `nv = 18`. Total mass 2.50000279 kg.
pub fn solo12() -> Model {
    // The data are constant and valid; a failure here would be a programming error caught by the tests.
    build().unwrap_or_else(|e| unreachable!("the built-in Solo-12 description is invalid: {e}"))
}

fn build() -> Result<Model> {
    let base = link(&BASE, 1.0, 1.0)?;
    let mut b = ModelBuilder::new("solo12", "base_link", base);
    for (leg, name) in LEG_NAMES.iter().enumerate() {
        let (sx, sy) = leg_signs(leg);
        let haa = Vector3::new(HAA_ORIGIN[0] * sx, HAA_ORIGIN[1] * sy, HAA_ORIGIN[2]);
        let shoulder = format!("{name}_SHOULDER");
        let upper = format!("{name}_UPPER_LEG");
        let lower = format!("{name}_LOWER_LEG");
        // Upper-leg com x (1.377e-5) follows sy in the URDF; the shoulder com x follows −sx.
        let upper_in = link(&UPPER_LEG, sy, sy)?;
        b.add_joint(JointSpec {
            joint_name: &format!("{name}_HAA"),
            body_name: &shoulder,
            parent: "base_link",
            placement: Se3::from_translation(haa),
            joint: JointType::Revolute { axis: Vector3::x() },
            inertia: link(&SHOULDER, sx, sy)?,
            limits: joint_limits(0),
        })?;
        b.add_joint(JointSpec {
            joint_name: &format!("{name}_HFE"),
            body_name: &upper,
            parent: &shoulder,
            placement: Se3::from_translation(vec_sy(HFE_ORIGIN, sy)),
            joint: JointType::Revolute { axis: Vector3::y() },
            inertia: upper_in,
            limits: joint_limits(1),
        })?;
        b.add_joint(JointSpec {
            joint_name: &format!("{name}_KFE"),
            body_name: &lower,
            parent: &upper,
            placement: Se3::from_translation(vec_sy(KFE_ORIGIN, sy)),
            joint: JointType::Revolute { axis: Vector3::y() },
            inertia: link(&LOWER_LEG, 1.0, sy)?,
            limits: joint_limits(2),
        })?;
        b.add_fixed_link(
            FOOT_FRAMES[leg],
            &lower,
            Se3::from_translation(vec_sy(FOOT_ORIGIN, sy)),
            link(&FOOT, 1.0, 1.0)?,
        )?;
    }
    Ok(b.build())
}

/// The nominal standing configuration: base at `(0, 0, Q0_BASE_HEIGHT)`, identity orientation,
/// joints [`Q0_JOINTS`]. Returned as a length-19 array `[p, quat (x,y,z,w), joints]`.
pub fn q0_standing() -> [f64; 19] {
    let mut q = [0.0; 19];
    q[2] = Q0_BASE_HEIGHT;
    q[6] = 1.0;
    q[7..].copy_from_slice(&Q0_JOINTS);
    q
}
