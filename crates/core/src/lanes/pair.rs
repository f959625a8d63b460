//! [`Pair`]: two registers of any lane type used as one.

use super::Lanes;
use std::ops::{Add, BitAnd, BitOr, BitXor, Mul, Neg, Not, Sub};

/// Two registers used as one: twice the independent work per instruction stream, which hides
/// the latency of the kernel's long dependency chains (square root, division, polynomial).
#[derive(Clone, Copy, Debug)]
pub struct Pair<V>(V, V);

macro_rules! pair_binary {
    ($trait:ident, $method:ident, $($bound:tt)*) => {
        impl<V: $($bound)*> $trait for Pair<V> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                Self(self.0.$method(other.0), self.1.$method(other.1))
            }
        }
    };
}
pair_binary!(Add, add, Lanes);
pair_binary!(Sub, sub, Lanes);
pair_binary!(Mul, mul, Lanes);
pair_binary!(BitAnd, bitand, Copy + BitAnd<Output = V>);
pair_binary!(BitOr, bitor, Copy + BitOr<Output = V>);
pair_binary!(BitXor, bitxor, Copy + BitXor<Output = V>);

impl<V: Lanes> Neg for Pair<V> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self(-self.0, -self.1)
    }
}

impl<M: Not<Output = M>> Not for Pair<M> {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        Self(!self.0, !self.1)
    }
}

impl<V: Lanes> Lanes for Pair<V> {
    type Element = V::Element;
    type Mask = Pair<V::Mask>;
    type Token = V::Token;
    const COUNT: usize = 2 * V::COUNT;
    const EPSILON: f64 = V::EPSILON;

    #[inline(always)]
    fn token(self) -> V::Token {
        self.0.token()
    }

    #[inline(always)]
    fn splat(token: V::Token, value: f64) -> Self {
        Self(V::splat(token, value), V::splat(token, value))
    }

    #[inline(always)]
    fn load(token: V::Token, values: &[V::Element]) -> Self {
        Self(V::load(token, values), V::load(token, &values[V::COUNT..]))
    }

    #[inline(always)]
    fn store(self, values: &mut [V::Element]) {
        self.0.store(values);
        self.1.store(&mut values[V::COUNT..]);
    }

    #[inline(always)]
    fn difference(token: V::Token, minuend: f64, subtrahends: &[f64]) -> Self {
        Self(
            V::difference(token, minuend, subtrahends),
            V::difference(token, minuend, &subtrahends[V::COUNT..]),
        )
    }

    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        Self(self.0.mul_add(b.0, c.0), self.1.mul_add(b.1, c.1))
    }

    #[inline(always)]
    fn neg_mul_add(self, b: Self, c: Self) -> Self {
        Self(self.0.neg_mul_add(b.0, c.0), self.1.neg_mul_add(b.1, c.1))
    }

    #[inline(always)]
    fn reciprocal(self) -> Self {
        Self(self.0.reciprocal(), self.1.reciprocal())
    }

    #[inline(always)]
    fn inverse_sqrt(self) -> Self {
        Self(self.0.inverse_sqrt(), self.1.inverse_sqrt())
    }

    #[inline(always)]
    fn times_power_of_two(self, k: Self) -> Self {
        Self(
            self.0.times_power_of_two(k.0),
            self.1.times_power_of_two(k.1),
        )
    }

    #[inline(always)]
    fn abs(self) -> Self {
        Self(self.0.abs(), self.1.abs())
    }

    #[inline(always)]
    fn min(self, other: Self) -> Self {
        Self(self.0.min(other.0), self.1.min(other.1))
    }

    #[inline(always)]
    fn max(self, other: Self) -> Self {
        Self(self.0.max(other.0), self.1.max(other.1))
    }

    #[inline(always)]
    fn lt(self, other: Self) -> Self::Mask {
        Pair(self.0.lt(other.0), self.1.lt(other.1))
    }

    #[inline(always)]
    fn gt(self, other: Self) -> Self::Mask {
        Pair(self.0.gt(other.0), self.1.gt(other.1))
    }

    #[inline(always)]
    fn le(self, other: Self) -> Self::Mask {
        Pair(self.0.le(other.0), self.1.le(other.1))
    }

    #[inline(always)]
    fn is_finite(self) -> Self::Mask {
        Pair(self.0.is_finite(), self.1.is_finite())
    }

    #[inline(always)]
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self {
        Self(
            V::select(mask.0, yes.0, no.0),
            V::select(mask.1, yes.1, no.1),
        )
    }

    #[inline(always)]
    fn flip_sign(self, mask: Self::Mask) -> Self {
        Self(self.0.flip_sign(mask.0), self.1.flip_sign(mask.1))
    }

    #[inline(always)]
    fn bits(mask: Self::Mask) -> u32 {
        V::bits(mask.0) | V::bits(mask.1) << V::COUNT
    }
}
