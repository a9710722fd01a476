//! Forward-mode differentiation for the air-gap permeances: [`Dual`], a number carrying its
//! derivatives along `K` directions, [`DVec`], a point of a face chart with dual coordinates,
//! and [`Point2`], a plain chart point (the value of a [`DVec`]).
//!
//! Real parts are computed by the same operations in the same order as plain `f64` code, so a
//! permeance computed in `Dual<0>` is bitwise the plain one. A local type rather than `num-dual`:
//! the permeance's branches (clipping, breakpoint ordering, pruning) compare values, and the
//! derivative arrays are fixed-size and `Copy`, which this module keeps without allocation.

/// A plain point of a face chart (u, v) [m].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Point2 {
    /// u [m].
    pub x: f64,
    /// v [m].
    pub y: f64,
}

impl Point2 {
    /// The point (x, y).
    #[inline]
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }
    /// The point (v, v).
    #[inline]
    pub const fn splat(v: f64) -> Self {
        Self { x: v, y: v }
    }
    /// The smaller of each coordinate (the second on a tie).
    #[inline]
    pub fn min(self, o: Self) -> Self {
        Self {
            x: if self.x < o.x { self.x } else { o.x },
            y: if self.y < o.y { self.y } else { o.y },
        }
    }
    /// The larger of each coordinate (the second on a tie).
    #[inline]
    pub fn max(self, o: Self) -> Self {
        Self {
            x: if self.x > o.x { self.x } else { o.x },
            y: if self.y > o.y { self.y } else { o.y },
        }
    }
    /// x² + y².
    #[inline]
    pub fn length_squared(self) -> f64 {
        (self.x * self.x) + (self.y * self.y)
    }
    /// √(x² + y²).
    #[inline]
    pub fn length(self) -> f64 {
        self.length_squared().sqrt()
    }
}

impl std::ops::Add for Point2 {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y)
    }
}

impl std::ops::Mul<f64> for Point2 {
    type Output = Self;
    #[inline]
    fn mul(self, s: f64) -> Self {
        Self::new(self.x * s, self.y * s)
    }
}

/// A number carrying its derivatives along `K` directions (forward-mode differentiation, the
/// chain rule applied step by step): the air-gap permeance computed in it carries ∂G/∂θm, ∂G/∂θh
/// and ∂G/∂α exactly, the derivatives of the same closed form (module doc) rather than central
/// differences of it. Branches (clipping, breakpoint ordering, pruning) follow the value, so on
/// each smooth piece of G the derivative is that piece's; real parts are computed by the same
/// operations in the same order as plain `f64` code.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const K: usize> {
    /// Value.
    pub v: f64,
    /// Derivatives.
    pub d: [f64; K],
}

impl<const K: usize> Dual<K> {
    /// A constant (zero derivatives).
    #[inline]
    pub fn c(v: f64) -> Self {
        Self { v, d: [0.0; K] }
    }
    #[inline]
    pub(crate) fn ln(self) -> Self {
        let inv = 1.0 / self.v;
        Self {
            v: self.v.ln(),
            d: self.d.map(|x| x * inv),
        }
    }
    #[inline]
    pub(crate) fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        let k = if r > 0.0 { 0.5 / r } else { 0.0 };
        Self {
            v: r,
            d: self.d.map(|x| x * k),
        }
    }
    #[inline]
    pub(crate) fn abs(self) -> Self {
        if self.v < 0.0 {
            -self
        } else {
            self
        }
    }
    /// The larger by value (as `f64::max`).
    #[inline]
    pub(crate) fn max(self, o: Self) -> Self {
        if o.v > self.v {
            o
        } else {
            self
        }
    }
    /// The smaller by value (as `f64::min`).
    #[inline]
    pub(crate) fn min(self, o: Self) -> Self {
        if o.v < self.v {
            o
        } else {
            self
        }
    }
}

macro_rules! dual_ops {
    ($tr:ident, $f:ident, $body:expr, $sbody:expr) => {
        impl<const K: usize> std::ops::$tr for Dual<K> {
            type Output = Self;
            #[inline]
            fn $f(self, o: Self) -> Self {
                $body(self, o)
            }
        }
        impl<const K: usize> std::ops::$tr<f64> for Dual<K> {
            type Output = Self;
            #[inline]
            fn $f(self, o: f64) -> Self {
                $sbody(self, o)
            }
        }
    };
}

dual_ops!(
    Add,
    add,
    |a: Dual<K>, b: Dual<K>| {
        let mut d = a.d;
        for (x, y) in d.iter_mut().zip(&b.d) {
            *x += y;
        }
        Dual { v: a.v + b.v, d }
    },
    |a: Dual<K>, b: f64| Dual { v: a.v + b, d: a.d }
);
dual_ops!(
    Sub,
    sub,
    |a: Dual<K>, b: Dual<K>| {
        let mut d = a.d;
        for (x, y) in d.iter_mut().zip(&b.d) {
            *x -= y;
        }
        Dual { v: a.v - b.v, d }
    },
    |a: Dual<K>, b: f64| Dual { v: a.v - b, d: a.d }
);
dual_ops!(
    Mul,
    mul,
    |a: Dual<K>, b: Dual<K>| {
        let d = std::array::from_fn(|i| a.d[i] * b.v + a.v * b.d[i]);
        Dual { v: a.v * b.v, d }
    },
    |a: Dual<K>, b: f64| Dual {
        v: a.v * b,
        d: a.d.map(|x| x * b)
    }
);
dual_ops!(
    Div,
    div,
    |a: Dual<K>, b: Dual<K>| {
        let q = a.v / b.v;
        let inv = 1.0 / b.v;
        let d = std::array::from_fn(|i| (a.d[i] - q * b.d[i]) * inv);
        Dual { v: q, d }
    },
    |a: Dual<K>, b: f64| Dual {
        v: a.v / b,
        d: a.d.map(|x| x / b)
    }
);

impl<const K: usize> std::ops::Neg for Dual<K> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Dual {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}
impl<const K: usize> std::ops::Mul<Dual<K>> for f64 {
    type Output = Dual<K>;
    #[inline]
    fn mul(self, o: Dual<K>) -> Dual<K> {
        o * self
    }
}
impl<const K: usize> std::ops::Sub<Dual<K>> for f64 {
    type Output = Dual<K>;
    #[inline]
    fn sub(self, o: Dual<K>) -> Dual<K> {
        Dual {
            v: self - o.v,
            d: o.d.map(|x| -x),
        }
    }
}
impl<const K: usize> std::ops::Add<Dual<K>> for f64 {
    type Output = Dual<K>;
    #[inline]
    fn add(self, o: Dual<K>) -> Dual<K> {
        o + self
    }
}

/// A point of a chart with [`Dual`] coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DVec<const K: usize> {
    /// u [m].
    pub x: Dual<K>,
    /// v [m].
    pub y: Dual<K>,
}

impl<const K: usize> DVec<K> {
    pub(crate) const ZERO: Self = Self {
        x: Dual {
            v: 0.0,
            d: [0.0; K],
        },
        y: Dual {
            v: 0.0,
            d: [0.0; K],
        },
    };
    #[inline]
    pub(crate) fn new(x: Dual<K>, y: Dual<K>) -> Self {
        Self { x, y }
    }
    /// A constant point.
    #[inline]
    pub fn c(p: Point2) -> Self {
        Self::new(Dual::c(p.x), Dual::c(p.y))
    }
    /// The value.
    #[inline]
    pub fn value(&self) -> Point2 {
        Point2::new(self.x.v, self.y.v)
    }
    #[inline]
    pub(crate) fn dot(self, o: Self) -> Dual<K> {
        self.x * o.x + self.y * o.y
    }
    #[inline]
    pub(crate) fn length(self) -> Dual<K> {
        self.dot(self).sqrt()
    }
}
impl<const K: usize> std::ops::Add for DVec<K> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.x + o.x, self.y + o.y)
    }
}
impl<const K: usize> std::ops::Sub for DVec<K> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::new(self.x - o.x, self.y - o.y)
    }
}
impl<const K: usize> std::ops::Mul<Dual<K>> for DVec<K> {
    type Output = Self;
    #[inline]
    fn mul(self, s: Dual<K>) -> Self {
        Self::new(self.x * s, self.y * s)
    }
}
impl<const K: usize> std::ops::Mul<f64> for DVec<K> {
    type Output = Self;
    #[inline]
    fn mul(self, s: f64) -> Self {
        Self::new(self.x * s, self.y * s)
    }
}
impl<const K: usize> std::ops::Div<Dual<K>> for DVec<K> {
    type Output = Self;
    #[inline]
    fn div(self, s: Dual<K>) -> Self {
        Self::new(self.x / s, self.y / s)
    }
}
