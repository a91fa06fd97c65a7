//! The expression tree of the formula language (see the grammar in [`super`]) and its evaluation
//! with any [`Scalar`] (f64 values or jets).

use std::fmt;

use super::eval::{Scalar, as_int};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Func {
    /// √x
    Sqrt,
    /// eˣ
    Exp,
    /// natural logarithm
    Ln,
    /// sine
    Sin,
    /// cosine
    Cos,
    /// tangent
    Tan,
    /// arcsine
    Asin,
    /// arccosine
    Acos,
    /// arctangent
    Atan,
    /// hyperbolic sine
    Sinh,
    /// hyperbolic cosine
    Cosh,
    /// hyperbolic tangent
    Tanh,
    /// absolute value
    Abs,
}

impl Func {
    /// All functions, in the order the error messages list them.
    pub const ALL: [Func; 13] = [
        Func::Sqrt,
        Func::Exp,
        Func::Ln,
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Asin,
        Func::Acos,
        Func::Atan,
        Func::Sinh,
        Func::Cosh,
        Func::Tanh,
        Func::Abs,
    ];

    /// The name in formulas.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sqrt => "sqrt",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Sinh => "sinh",
            Func::Cosh => "cosh",
            Func::Tanh => "tanh",
            Func::Abs => "abs",
        }
    }

    /// The function of a name.
    pub fn from_name(name: &str) -> Option<Func> {
        Func::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// Named constants.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Constant {
    /// π
    Pi,
    /// Euler's number e
    E,
}

impl Constant {
    /// The value.
    pub fn value(self) -> f64 {
        match self {
            Constant::Pi => std::f64::consts::PI,
            Constant::E => std::f64::consts::E,
        }
    }
}

/// Binary operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BinOp {
    /// a + b
    Add,
    /// a − b
    Sub,
    /// a · b
    Mul,
    /// a / b
    Div,
    /// a ^ b
    Pow,
}

/// A parsed expression in t.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// A literal number (always ≥ 0 and finite from the parser).
    Num(f64),
    /// `pi` or `e`.
    Const(Constant),
    /// The variable t.
    T,
    /// −a
    Neg(Box<Expr>),
    /// a op b
    Bin(BinOp, Box<Expr>, Box<Expr>),
    /// f(a)
    Call(Func, Box<Expr>),
}

/// Prints fully parenthesised, so that parsing the output gives the same tree (negative literals
/// come back as the negation of a positive one, with the same value).
impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Expr::Num(v) => {
                if v.is_sign_negative() {
                    write!(f, "(-{:?})", -v)
                } else {
                    write!(f, "{v:?}")
                }
            }
            Expr::Const(Constant::Pi) => write!(f, "pi"),
            Expr::Const(Constant::E) => write!(f, "e"),
            Expr::T => write!(f, "t"),
            Expr::Neg(a) => write!(f, "(-{a})"),
            Expr::Bin(op, a, b) => {
                let s = match op {
                    BinOp::Add => "+",
                    BinOp::Sub => "-",
                    BinOp::Mul => "*",
                    BinOp::Div => "/",
                    BinOp::Pow => "^",
                };
                write!(f, "({a} {s} {b})")
            }
            Expr::Call(func, a) => write!(f, "{}({a})", func.name()),
        }
    }
}

impl Expr {
    /// Whether t occurs.
    pub fn depends_on_t(&self) -> bool {
        match self {
            Expr::Num(_) | Expr::Const(_) => false,
            Expr::T => true,
            Expr::Neg(a) | Expr::Call(_, a) => a.depends_on_t(),
            Expr::Bin(_, a, b) => a.depends_on_t() || b.depends_on_t(),
        }
    }

    /// Evaluate by walking the tree (the reference for the compiled form; same semantics).
    pub fn eval<S: Scalar>(&self, t: S) -> S {
        match self {
            Expr::Num(v) => S::cst(*v),
            Expr::Const(c) => S::cst(c.value()),
            Expr::T => t,
            Expr::Neg(a) => -a.eval(t),
            Expr::Bin(BinOp::Pow, a, b) if !b.depends_on_t() => {
                // A t-free exponent is a constant: integer powers by squaring (the compiled
                // program folds it and makes the same choice).
                let e: f64 = b.eval(0.0);
                match as_int(e) {
                    Some(n) => a.eval(t).powi(n),
                    None => a.eval(t).powf(e),
                }
            }
            Expr::Bin(op, a, b) => {
                let (a, b) = (a.eval(t), b.eval(t));
                match op {
                    BinOp::Add => a + b,
                    BinOp::Sub => a - b,
                    BinOp::Mul => a * b,
                    BinOp::Div => a / b,
                    BinOp::Pow => a.pow(b),
                }
            }
            Expr::Call(func, a) => a.eval(t).call(*func),
        }
    }
}
