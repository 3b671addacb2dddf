//! The scalar and vector abstraction that lets every formula be written once
//! and used in `f32` ([`glam::Vec3`]) and `f64` ([`glam::DVec3`]).

use core::fmt::{Debug, Display};
use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

/// A floating-point scalar: `f32` or `f64`.
pub trait Real:
    Copy
    + Debug
    + Display
    + PartialOrd
    + Default
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + Send
    + Sync
    + 'static
{
    /// `0`.
    const ZERO: Self;
    /// `1`.
    const ONE: Self;
    /// `2`.
    const TWO: Self;
    /// The largest finite value.
    const MAX: Self;
    /// Largest squared length for which the direct `sqrt(v·v)` is exact enough.
    const SAFE_MAX_SQUARED: Self;
    /// Smallest squared length for which the direct `sqrt(v·v)` is exact enough.
    const SAFE_MIN_SQUARED: Self;
    /// Converts from `f64` (rounding for `f32`).
    fn from_f64(value: f64) -> Self;
    /// Converts to `f64` (exact).
    fn to_f64(self) -> f64;
    /// Square root.
    #[must_use]
    fn sqrt(self) -> Self;
    /// `self` raised to `exponent`.
    #[must_use]
    fn powf(self, exponent: Self) -> Self;
    /// Cosine of an angle in radians.
    #[must_use]
    fn cos(self) -> Self;
    /// Absolute value.
    #[must_use]
    fn abs(self) -> Self;
    /// Whether the value is neither NaN nor infinite.
    fn is_finite(self) -> bool;
    /// Whether the value is NaN.
    fn is_nan(self) -> bool;
    /// Floor.
    #[must_use]
    fn floor(self) -> Self;
    /// The larger of two values (the non-NaN one if one is NaN).
    #[must_use]
    fn max(self, other: Self) -> Self;
    /// The smaller of two values (the non-NaN one if one is NaN).
    #[must_use]
    fn min(self, other: Self) -> Self;
    /// Clamps into `[low, high]`; NaN becomes `low`.
    #[must_use]
    fn clamp_to(self, low: Self, high: Self) -> Self {
        if self.is_nan() {
            low
        } else {
            self.max(low).min(high)
        }
    }
}

macro_rules! impl_real {
    ($t:ident, $sqrt:ident, $pow:ident, $cos:ident, $floor:ident, $max2:expr, $min2:expr) => {
        impl Real for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const TWO: Self = 2.0;
            const MAX: Self = <$t>::MAX;
            const SAFE_MAX_SQUARED: Self = $max2;
            const SAFE_MIN_SQUARED: Self = $min2;
            #[inline]
            fn from_f64(value: f64) -> Self {
                value as $t
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn sqrt(self) -> Self {
                #[cfg(feature = "std")]
                {
                    <$t>::sqrt(self)
                }
                #[cfg(not(feature = "std"))]
                {
                    libm::$sqrt(self)
                }
            }
            #[inline]
            fn powf(self, exponent: Self) -> Self {
                #[cfg(feature = "std")]
                {
                    <$t>::powf(self, exponent)
                }
                #[cfg(not(feature = "std"))]
                {
                    libm::$pow(self, exponent)
                }
            }
            #[inline]
            fn cos(self) -> Self {
                #[cfg(feature = "std")]
                {
                    <$t>::cos(self)
                }
                #[cfg(not(feature = "std"))]
                {
                    libm::$cos(self)
                }
            }
            #[inline]
            fn abs(self) -> Self {
                <$t>::abs(self)
            }
            #[inline]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
            #[inline]
            fn is_nan(self) -> bool {
                <$t>::is_nan(self)
            }
            #[inline]
            fn floor(self) -> Self {
                #[cfg(feature = "std")]
                {
                    <$t>::floor(self)
                }
                #[cfg(not(feature = "std"))]
                {
                    libm::$floor(self)
                }
            }
            #[inline]
            fn max(self, other: Self) -> Self {
                <$t>::max(self, other)
            }
            #[inline]
            fn min(self, other: Self) -> Self {
                <$t>::min(self, other)
            }
        }
    };
}

impl_real!(f32, sqrtf, powf, cosf, floorf, 1.0e30, 1.0e-30);
impl_real!(f64, sqrt, pow, cos, floor, 1.0e300, 1.0e-300);

/// A three-component vector over a [`Real`]: [`glam::Vec3`] or [`glam::DVec3`].
///
/// `*` between two vectors multiplies component by component (the lesson's `⊙`).
pub trait Vector3:
    Copy
    + Debug
    + PartialEq
    + Default
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Mul<<Self as Vector3>::Scalar, Output = Self>
    + Div<<Self as Vector3>::Scalar, Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + Send
    + Sync
    + 'static
{
    /// The scalar type of the components.
    type Scalar: Real;
    /// The zero vector.
    const ZERO: Self;
    /// The vector `(1, 1, 1)`.
    const ONE: Self;
    /// Builds a vector from its components.
    fn new(x: Self::Scalar, y: Self::Scalar, z: Self::Scalar) -> Self;
    /// The components as an array.
    fn to_array(self) -> [Self::Scalar; 3];
    /// Dot product.
    fn dot(self, other: Self) -> Self::Scalar;
    /// Cross product.
    #[must_use]
    fn cross(self, other: Self) -> Self;
    /// Whether every component is finite.
    fn is_finite(self) -> bool;
    /// Builds a vector with all components equal.
    fn splat(value: Self::Scalar) -> Self {
        Self::new(value, value, value)
    }
    /// The largest absolute component.
    fn max_abs_component(self) -> Self::Scalar {
        let [x, y, z] = self.to_array();
        x.abs().max(y.abs()).max(z.abs())
    }
    /// The smallest component.
    fn min_component(self) -> Self::Scalar {
        let [x, y, z] = self.to_array();
        x.min(y).min(z)
    }
    /// Component-wise maximum with a scalar.
    #[must_use]
    fn max_scalar(self, low: Self::Scalar) -> Self {
        let [x, y, z] = self.to_array();
        Self::new(x.max(low), y.max(low), z.max(low))
    }
    /// Each component at most the largest finite value: a sum or product of finite
    /// non-negative terms that overflowed comes back finite, so `0 · it` stays `0`.
    #[must_use]
    fn saturate(self) -> Self {
        let [x, y, z] = self.to_array();
        let m = Self::Scalar::MAX;
        Self::new(x.min(m), y.min(m), z.min(m))
    }
}

macro_rules! impl_vector3 {
    ($v:ty, $s:ty) => {
        impl Vector3 for $v {
            type Scalar = $s;
            const ZERO: Self = <$v>::ZERO;
            const ONE: Self = <$v>::ONE;
            #[inline]
            fn new(x: $s, y: $s, z: $s) -> Self {
                <$v>::new(x, y, z)
            }
            #[inline]
            fn to_array(self) -> [$s; 3] {
                <$v>::to_array(&self)
            }
            #[inline]
            fn dot(self, other: Self) -> $s {
                <$v>::dot(self, other)
            }
            #[inline]
            fn cross(self, other: Self) -> Self {
                <$v>::cross(self, other)
            }
            #[inline]
            fn is_finite(self) -> bool {
                <$v>::is_finite(self)
            }
            #[inline]
            fn saturate(self) -> Self {
                self.min(<$v>::splat(<$s>::MAX))
            }
        }
    };
}

impl_vector3!(glam::Vec3, f32);
impl_vector3!(glam::DVec3, f64);

/// Converts a vector between precisions (e.g. `Vec3` to `DVec3`).
#[inline]
#[must_use]
pub fn convert<A: Vector3, B: Vector3>(v: A) -> B {
    let [x, y, z] = v.to_array();
    B::new(B::Scalar::from_f64(x.to_f64()), B::Scalar::from_f64(y.to_f64()), B::Scalar::from_f64(z.to_f64()))
}
