//! Sixteen `f64` lanes with element-wise arithmetic, for the coordinate kernels.
//!
//! Every operation is one loop over a fixed-size array with no branch and no bounds check, which
//! LLVM compiles to two AVX-512 or four AVX2 instructions inside a `multiversion` function (all
//! methods are `#[inline(always)]` so that they inherit its target features). Comparisons give
//! all-ones / all-zeros bit masks rather than `bool`s, which would stop the vectoriser.

use std::ops::{Add, BitAnd, BitOr, BitXor, Div, Mul, Neg, Not, Sub};

/// Two AVX-512 registers: the independent halves hide the latency of the long dependency
/// chains (square root, division, polynomial), and per-step overhead is shared by more points.
pub const LANES: usize = 16;

/// Whether this CPU has fused multiply-add instructions, which the kernels depend on: without
/// them, [`F64s::mul_add`] is a library call per lane and the scalar paths are faster.
pub fn fused_multiply_add_is_fast() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        cfg!(any(target_arch = "aarch64", target_feature = "fma"))
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub struct F64s(pub [f64; LANES]);

/// Per lane all bits set (true) or clear (false).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C, align(64))]
pub struct Mask([u64; LANES]);

/// Builds a `[T; LANES]` from an expression in the lane index `l`, as a plain loop (a closure
/// passed to `array::from_fn` may be left out of line, without the caller's target features).
macro_rules! per_lane {
    ($zero:expr, |$l:ident| $value:expr) => {{
        let mut lanes = [$zero; LANES];
        for $l in 0..LANES {
            lanes[$l] = $value;
        }
        lanes
    }};
}

impl F64s {
    pub const ZERO: Self = Self([0.0; LANES]);

    #[inline(always)]
    pub fn splat(value: f64) -> Self {
        Self([value; LANES])
    }

    /// `self * b + c` rounded once: one instruction where the kernel was compiled with FMA, a
    /// slow library call elsewhere (see [`fused_multiply_add_is_fast`]).
    #[inline(always)]
    pub fn mul_add(self, b: Self, c: Self) -> Self {
        Self(per_lane!(0.0, |l| self.0[l].mul_add(b.0[l], c.0[l])))
    }

    #[inline(always)]
    pub fn sqrt(self) -> Self {
        Self(per_lane!(0.0, |l| self.0[l].sqrt()))
    }

    #[inline(always)]
    pub fn abs(self) -> Self {
        Self(per_lane!(0.0, |l| self.0[l].abs()))
    }

    /// The smaller per lane (`other` where either is NaN: unlike `f64::min`, one instruction).
    #[inline(always)]
    pub fn min(self, other: Self) -> Self {
        Self(per_lane!(0.0, |l| if self.0[l] < other.0[l] {
            self.0[l]
        } else {
            other.0[l]
        }))
    }

    #[inline(always)]
    pub fn max(self, other: Self) -> Self {
        Self(per_lane!(0.0, |l| if self.0[l] > other.0[l] {
            self.0[l]
        } else {
            other.0[l]
        }))
    }

    /// `(1 / a, 1 / b)` with one division; non-finite in both where either is 0.
    #[inline(always)]
    pub fn reciprocal_pair(a: Self, b: Self) -> (Self, Self) {
        let reciprocal = Self::splat(1.0) / (a * b);
        (reciprocal * b, reciprocal * a)
    }

    /// Replaces every value by its reciprocal, two per division (see [`F64s::reciprocal_pair`]).
    #[inline(always)]
    pub fn invert_all(values: &mut [Self]) {
        let mut pairs = values.chunks_exact_mut(2);
        for pair in &mut pairs {
            (pair[0], pair[1]) = Self::reciprocal_pair(pair[0], pair[1]);
        }
        for last in pairs.into_remainder() {
            *last = Self::splat(1.0) / *last;
        }
    }

    #[inline(always)]
    pub fn is_finite(self) -> Mask {
        Mask(per_lane!(0, |l| if self.0[l].is_finite() {
            u64::MAX
        } else {
            0
        }))
    }

    /// The sign of `self` flipped where `mask` holds.
    #[inline(always)]
    pub fn flip_sign(self, mask: Mask) -> Self {
        Self(per_lane!(0.0, |l| f64::from_bits(
            self.0[l].to_bits() ^ (mask.0[l] & (1 << 63))
        )))
    }
}

macro_rules! lane_comparison {
    ($name:ident, $op:tt) => {
        impl F64s {
            #[inline(always)]
            pub fn $name(self, other: Self) -> Mask {
                Mask(per_lane!(0, |l| if self.0[l] $op other.0[l] { u64::MAX } else { 0 }))
            }
        }
    };
}

lane_comparison!(lt, <);
lane_comparison!(le, <=);
lane_comparison!(gt, >);

impl Mask {
    /// `yes` where the mask holds, `no` elsewhere.
    #[inline(always)]
    pub fn select(self, yes: F64s, no: F64s) -> F64s {
        F64s(per_lane!(0.0, |l| f64::from_bits(
            (yes.0[l].to_bits() & self.0[l]) | (no.0[l].to_bits() & !self.0[l])
        )))
    }

    #[inline(always)]
    pub fn test(self, lane: usize) -> bool {
        self.0[lane] != 0
    }
}

macro_rules! lane_operator {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F64s {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                Self(per_lane!(0.0, |l| self.0[l] $op other.0[l]))
            }
        }
        impl $trait<f64> for F64s {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: f64) -> Self {
                Self(per_lane!(0.0, |l| self.0[l] $op other))
            }
        }
    };
}

lane_operator!(Add, add, +);
lane_operator!(Sub, sub, -);
lane_operator!(Mul, mul, *);
lane_operator!(Div, div, /);

impl Neg for F64s {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self(per_lane!(0.0, |l| -self.0[l]))
    }
}

impl BitOr for Mask {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, other: Self) -> Self {
        Self(per_lane!(0, |l| self.0[l] | other.0[l]))
    }
}

impl BitAnd for Mask {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, other: Self) -> Self {
        Self(per_lane!(0, |l| self.0[l] & other.0[l]))
    }
}

impl BitXor for Mask {
    type Output = Self;
    #[inline(always)]
    fn bitxor(self, other: Self) -> Self {
        Self(per_lane!(0, |l| self.0[l] ^ other.0[l]))
    }
}

impl Not for Mask {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        Self(per_lane!(0, |l| !self.0[l]))
    }
}
