//! Spatial motion and force vectors (Featherstone's M⁶ and F⁶), linear part first.
//!
//! A [`Motion`] `m = (v, ω)` is a twist: `v` is the linear velocity of the point at the frame origin and
//! `ω` the angular velocity, both in the frame's axes. A [`Force`] `f = (f, n)` is a wrench: the force and
//! the moment about the frame origin. The pairing `m·f = v·f + ω·n` is power.

use std::ops::{Add, AddAssign, Mul, Neg, Sub};

use nalgebra::{Vector3, Vector6};

/// Spatial motion vector (twist or spatial acceleration), `[linear; angular]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Linear part `v` (velocity of the point at the frame origin).
    pub linear: Vector3<f64>,
    /// Angular part `ω`.
    pub angular: Vector3<f64>,
}

/// Spatial force vector (wrench or momentum), `[linear; angular]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Linear part `f`.
    pub linear: Vector3<f64>,
    /// Angular part `n` (moment about the frame origin).
    pub angular: Vector3<f64>,
}

impl Motion {
    /// Builds from linear and angular parts.
    pub fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
        Self { linear, angular }
    }
    /// The zero motion.
    pub fn zero() -> Self {
        Self::default()
    }
    /// Stacked `[v; ω]`.
    pub fn to_vector6(&self) -> Vector6<f64> {
        Vector6::new(self.linear.x, self.linear.y, self.linear.z, self.angular.x, self.angular.y, self.angular.z)
    }
    /// From a stacked `[v; ω]`.
    pub fn from_vector6(x: &Vector6<f64>) -> Self {
        Self { linear: Vector3::new(x[0], x[1], x[2]), angular: Vector3::new(x[3], x[4], x[5]) }
    }
    /// Spatial cross product for motions, `m₁ × m₂ = (ω₁ × v₂ + v₁ × ω₂, ω₁ × ω₂)` (Featherstone `crm`).
    #[inline]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            angular: self.angular.cross(&m.angular),
        }
    }
    /// Dual cross product, `m ×* f = (ω × f, ω × n + v × f)` (Featherstone `crf`).
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            linear: self.angular.cross(&f.linear),
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        }
    }
    /// Power pairing `v·f + ω·n`.
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.linear.dot(&f.linear) + self.angular.dot(&f.angular)
    }
}

impl Force {
    /// Builds from linear and angular parts.
    pub fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
        Self { linear, angular }
    }
    /// The zero force.
    pub fn zero() -> Self {
        Self::default()
    }
    /// Stacked `[f; n]`.
    pub fn to_vector6(&self) -> Vector6<f64> {
        Vector6::new(self.linear.x, self.linear.y, self.linear.z, self.angular.x, self.angular.y, self.angular.z)
    }
    /// From a stacked `[f; n]`.
    pub fn from_vector6(x: &Vector6<f64>) -> Self {
        Self { linear: Vector3::new(x[0], x[1], x[2]), angular: Vector3::new(x[3], x[4], x[5]) }
    }
}

macro_rules! spatial_ops {
    ($t:ident) => {
        impl Add for $t {
            type Output = $t;
            #[inline]
            fn add(self, o: $t) -> $t {
                $t { linear: self.linear + o.linear, angular: self.angular + o.angular }
            }
        }
        impl Sub for $t {
            type Output = $t;
            #[inline]
            fn sub(self, o: $t) -> $t {
                $t { linear: self.linear - o.linear, angular: self.angular - o.angular }
            }
        }
        impl AddAssign for $t {
            #[inline]
            fn add_assign(&mut self, o: $t) {
                self.linear += o.linear;
                self.angular += o.angular;
            }
        }
        impl Neg for $t {
            type Output = $t;
            #[inline]
            fn neg(self) -> $t {
                $t { linear: -self.linear, angular: -self.angular }
            }
        }
        impl Mul<f64> for $t {
            type Output = $t;
            #[inline]
            fn mul(self, s: f64) -> $t {
                $t { linear: self.linear * s, angular: self.angular * s }
            }
        }
    };
}
spatial_ops!(Motion);
spatial_ops!(Force);
