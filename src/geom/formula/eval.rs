//! Evaluation of formulas: the [`Scalar`] operations shared by f64 (values) and jets (exact
//! derivatives by truncated Taylor arithmetic, [`super::super::jet`]), and the compiled program
//! (constants folded, common subexpressions of x and y shared, one flat instruction list).

use std::collections::HashMap;

use super::super::jet::Taylor;
use super::ast::{BinOp, Expr, Func};

/// What the evaluator computes with: `f64` (values) and [`Jet`] (values and derivatives). The
/// f64 operations are exactly the value parts of the jet operations, so `eval(t)` equals the
/// value of `derivs(t, 6)` to the bit.
pub trait Scalar:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::Neg<Output = Self>
{
    /// A constant.
    fn cst(v: f64) -> Self;
    /// a^n by repeated squaring.
    fn powi(self, n: i32) -> Self;
    /// a^r for a constant real r.
    fn powf(self, r: f64) -> Self;
    /// a^b for a b that depends on t: exp(b ln a), with the value a.powf(b) (t-free exponents use
    /// [`Scalar::powi`] or [`Scalar::powf`] instead).
    fn pow(self, b: Self) -> Self;
    /// An elementary function.
    fn call(self, f: Func) -> Self;
    /// The first of sin/cos (`hyperbolic`: sinh/cosh) of one argument, and a value for
    /// [`Scalar::second`]: jets compute both in one recurrence; f64 computes only the first.
    fn pair(self, hyperbolic: bool) -> (Self, Self);
    /// cos (cosh) of `self`, given what [`Scalar::pair`] returned as its second value.
    fn second(self, hyperbolic: bool, pending: Self) -> Self;
}

/// b as an i32 if it is an integer in range.
pub(super) fn as_int(b: f64) -> Option<i32> {
    if b.fract() == 0.0 && b.abs() <= f64::from(i32::MAX) {
        Some(b as i32)
    } else {
        None
    }
}

/// x^n by repeated squaring, the same sequence of products as [`Jet::powi`]'s value.
fn powi_f64(x: f64, n: i32) -> f64 {
    let mut result = 1.0;
    let mut base = x;
    let mut e = n.unsigned_abs();
    while e > 0 {
        if e & 1 == 1 {
            result *= base;
        }
        e >>= 1;
        if e > 0 {
            base *= base;
        }
    }
    if n < 0 { 1.0 / result } else { result }
}

impl Scalar for f64 {
    #[inline]
    fn cst(v: f64) -> Self {
        v
    }
    #[inline]
    fn powi(self, n: i32) -> Self {
        powi_f64(self, n)
    }
    #[inline]
    fn powf(self, r: f64) -> Self {
        f64::powf(self, r)
    }
    #[inline]
    fn pow(self, b: Self) -> Self {
        f64::powf(self, b)
    }
    #[inline]
    fn call(self, f: Func) -> Self {
        match f {
            Func::Sqrt => self.sqrt(),
            Func::Exp => self.exp(),
            Func::Ln => self.ln(),
            Func::Sin => self.sin(),
            Func::Cos => self.cos(),
            Func::Tan => self.tan(),
            Func::Asin => self.asin(),
            Func::Acos => self.acos(),
            Func::Atan => self.atan(),
            Func::Sinh => self.sinh(),
            Func::Cosh => self.cosh(),
            Func::Tanh => self.tanh(),
            Func::Abs => self.abs(),
        }
    }
    #[inline]
    fn pair(self, hyperbolic: bool) -> (Self, Self) {
        (if hyperbolic { self.sinh() } else { self.sin() }, 0.0)
    }
    #[inline]
    fn second(self, hyperbolic: bool, _pending: Self) -> Self {
        if hyperbolic { self.cosh() } else { self.cos() }
    }
}

impl<const N: usize> Scalar for Taylor<N> {
    #[inline]
    fn cst(v: f64) -> Self {
        Taylor::constant(v)
    }
    #[inline]
    fn powi(self, n: i32) -> Self {
        Taylor::powi(self, n)
    }
    #[inline]
    fn powf(self, r: f64) -> Self {
        Taylor::powf(self, r)
    }
    #[inline]
    fn pow(self, b: Self) -> Self {
        Taylor::pow(self, b)
    }
    #[inline]
    fn call(self, f: Func) -> Self {
        match f {
            Func::Sqrt => self.sqrt(),
            Func::Exp => self.exp(),
            Func::Ln => self.ln(),
            Func::Sin => self.sin(),
            Func::Cos => self.cos(),
            Func::Tan => self.tan(),
            Func::Asin => self.asin(),
            Func::Acos => self.acos(),
            Func::Atan => self.atan(),
            Func::Sinh => self.sinh(),
            Func::Cosh => self.cosh(),
            Func::Tanh => self.tanh(),
            Func::Abs => self.abs(),
        }
    }
    #[inline]
    fn pair(self, hyperbolic: bool) -> (Self, Self) {
        if hyperbolic {
            self.sinh_cosh()
        } else {
            self.sin_cos()
        }
    }
    #[inline]
    fn second(self, _hyperbolic: bool, pending: Self) -> Self {
        pending
    }
}

// ---------------------------------------------------------------------------------------------
// Compiled program

/// One instruction; operands are indices of earlier instructions (registers).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Op {
    Const(f64),
    T,
    Neg(u32),
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    PowI(u32, i32),
    PowF(u32, f64),
    Pow(u32, u32),
    Call(Func, u32),
    /// sin (sinh) of a register; always directly followed by `Second` of the same register.
    Pair(bool, u32),
    /// cos (cosh) of the register of the preceding `Pair` (jets: computed by it).
    Second(bool, u32),
    /// An unused result (a `Second` nobody reads): nothing is computed.
    Dead,
}

/// Hashable identity of an instruction (f64 by bits) for common-subexpression sharing.
#[derive(Hash, PartialEq, Eq)]
struct OpKey(u8, u64, u64);

fn key(op: &Op) -> OpKey {
    let r = |a: &u32| u64::from(*a);
    match op {
        Op::Const(v) => OpKey(0, v.to_bits(), 0),
        Op::T => OpKey(1, 0, 0),
        Op::Neg(a) => OpKey(2, r(a), 0),
        Op::Add(a, b) => OpKey(3, r(a), r(b)),
        Op::Sub(a, b) => OpKey(4, r(a), r(b)),
        Op::Mul(a, b) => OpKey(5, r(a), r(b)),
        Op::Div(a, b) => OpKey(6, r(a), r(b)),
        Op::PowI(a, n) => OpKey(7, r(a), u64::from(n.cast_unsigned())),
        Op::PowF(a, v) => OpKey(8, r(a), v.to_bits()),
        Op::Pow(a, b) => OpKey(9, r(a), r(b)),
        Op::Call(f, a) => OpKey(10 + *f as u8, r(a), 0),
        Op::Pair(h, a) => OpKey(30 + u8::from(*h), r(a), 0),
        Op::Second(h, a) => OpKey(32 + u8::from(*h), r(a), 0),
        Op::Dead => OpKey(40, 0, 0),
    }
}

/// x(t) and y(t) compiled into one flat instruction list.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Program {
    ops: Vec<Op>,
    x: u32,
    y: u32,
}

/// Register file on the stack for programs up to this length.
const STACK_REGS: usize = 32;

struct Compiler {
    ops: Vec<Op>,
    seen: HashMap<OpKey, u32>,
}

/// A compiled subexpression: a constant not yet materialised, or a register.
#[derive(Clone, Copy)]
enum Val {
    Const(f64),
    Reg(u32),
}

impl Compiler {
    /// Append an instruction, or reuse an identical earlier one.
    fn push(&mut self, op: Op) -> u32 {
        let k = key(&op);
        if let Some(&i) = self.seen.get(&k) {
            return i;
        }
        let i = self.ops.len() as u32;
        self.ops.push(op);
        self.seen.insert(k, i);
        i
    }

    /// f(register r). sin and cos (sinh and cosh) of one register are computed together: the
    /// first of them emits `Pair` + `Second`, and the other reuses the `Second` register.
    fn call(&mut self, f: Func, r: u32) -> u32 {
        let (hyperbolic, first) = match f {
            Func::Sin => (false, true),
            Func::Cos => (false, false),
            Func::Sinh => (true, true),
            Func::Cosh => (true, false),
            _ => return self.push(Op::Call(f, r)),
        };
        let pair = Op::Pair(hyperbolic, r);
        let i = match self.seen.get(&key(&pair)) {
            Some(&i) => i,
            None => {
                let i = self.ops.len() as u32;
                self.ops.push(pair);
                self.ops.push(Op::Second(hyperbolic, r));
                self.seen.insert(key(&pair), i);
                i
            }
        };
        if first { i } else { i + 1 }
    }

    /// The register holding `v` (materialising a constant).
    fn reg(&mut self, v: Val) -> u32 {
        match v {
            Val::Reg(r) => r,
            Val::Const(c) => self.push(Op::Const(c)),
        }
    }

    /// Constant subexpressions fold with the f64 semantics of evaluation (so folding never
    /// changes a value); only t-dependent ones become instructions.
    pub(super) fn compile(&mut self, e: &Expr) -> Val {
        match e {
            Expr::Num(v) => Val::Const(*v),
            Expr::Const(k) => Val::Const(k.value()),
            Expr::T => Val::Reg(self.push(Op::T)),
            Expr::Neg(a) => match self.compile(a) {
                Val::Const(c) => Val::Const(-c),
                Val::Reg(r) => Val::Reg(self.push(Op::Neg(r))),
            },
            Expr::Call(f, a) => match self.compile(a) {
                Val::Const(c) => Val::Const(c.call(*f)),
                Val::Reg(r) => Val::Reg(self.call(*f, r)),
            },
            Expr::Bin(op, a, b) => {
                let va = self.compile(a);
                let vb = self.compile(b);
                if let (Val::Const(x), Val::Const(y)) = (va, vb) {
                    return Val::Const(match op {
                        BinOp::Add => x + y,
                        BinOp::Sub => x - y,
                        BinOp::Mul => x * y,
                        BinOp::Div => x / y,
                        BinOp::Pow => match as_int(y) {
                            Some(n) => powi_f64(x, n),
                            None => x.powf(y),
                        },
                    });
                }
                if let (BinOp::Pow, Val::Const(y)) = (op, vb) {
                    let ra = self.reg(va);
                    return Val::Reg(self.push(match as_int(y) {
                        Some(n) => Op::PowI(ra, n),
                        None => Op::PowF(ra, y),
                    }));
                }
                let ra = self.reg(va);
                let rb = self.reg(vb);
                Val::Reg(self.push(match op {
                    BinOp::Add => Op::Add(ra, rb),
                    BinOp::Sub => Op::Sub(ra, rb),
                    BinOp::Mul => Op::Mul(ra, rb),
                    BinOp::Div => Op::Div(ra, rb),
                    BinOp::Pow => Op::Pow(ra, rb),
                }))
            }
        }
    }
}

impl Program {
    /// Number of instructions.
    pub(super) fn len(&self) -> usize {
        self.ops.len()
    }

    pub(super) fn compile(x: &Expr, y: &Expr) -> Program {
        let mut c = Compiler {
            ops: Vec::new(),
            seen: HashMap::new(),
        };
        let xv = c.compile(x);
        let yv = c.compile(y);
        let xi = c.reg(xv);
        let yi = c.reg(yv);
        // Liveness: a `Second` that nothing reads becomes `Dead` (saves a cos in f64 mode).
        let mut ops = c.ops;
        let mut used = vec![false; ops.len()];
        used[xi as usize] = true;
        used[yi as usize] = true;
        for i in (0..ops.len()).rev() {
            if !used[i] {
                continue;
            }
            match ops[i] {
                Op::Const(_) | Op::T | Op::Dead => {}
                Op::Neg(a)
                | Op::PowI(a, _)
                | Op::PowF(a, _)
                | Op::Call(_, a)
                | Op::Pair(_, a)
                | Op::Second(_, a) => used[a as usize] = true,
                Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) | Op::Pow(a, b) => {
                    used[a as usize] = true;
                    used[b as usize] = true;
                }
            }
        }
        for (op, &u) in ops.iter_mut().zip(&used) {
            // A `Pair` stays even when only its `Second` is read: it computes the pair for jets.
            if !u && matches!(op, Op::Second(..)) {
                *op = Op::Dead;
            }
        }
        Program { ops, x: xi, y: yi }
    }

    #[inline]
    pub(super) fn run<S: Scalar>(&self, t: S) -> (S, S) {
        let n = self.ops.len();
        if n <= 8 {
            // Small programs (the common case) initialise a small register file.
            let mut regs = [S::cst(0.0); 8];
            self.exec(&mut regs[..n], t)
        } else if n <= STACK_REGS {
            let mut regs = [S::cst(0.0); STACK_REGS];
            self.exec(&mut regs[..n], t)
        } else {
            let mut regs = vec![S::cst(0.0); n];
            self.exec(&mut regs, t)
        }
    }

    #[inline]
    fn exec<S: Scalar>(&self, regs: &mut [S], t: S) -> (S, S) {
        let mut pending = S::cst(0.0);
        for (i, op) in self.ops.iter().enumerate() {
            let r = |j: &u32| regs[*j as usize];
            let v = match op {
                Op::Const(v) => S::cst(*v),
                Op::T => t,
                Op::Neg(a) => -r(a),
                Op::Add(a, b) => r(a) + r(b),
                Op::Sub(a, b) => r(a) - r(b),
                Op::Mul(a, b) => r(a) * r(b),
                Op::Div(a, b) => r(a) / r(b),
                Op::PowI(a, n) => r(a).powi(*n),
                Op::PowF(a, v) => r(a).powf(*v),
                Op::Pow(a, b) => r(a).pow(r(b)),
                Op::Call(f, a) => r(a).call(*f),
                Op::Pair(h, a) => {
                    let (first, second) = r(a).pair(*h);
                    pending = second;
                    first
                }
                Op::Second(h, a) => r(a).second(*h, pending),
                Op::Dead => continue,
            };
            regs[i] = v;
        }
        (regs[self.x as usize], regs[self.y as usize])
    }
}
