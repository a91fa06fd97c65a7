//! Formula curves `x(t); y(t)` on a range `[a, b]`, with exact derivatives up to order 6 by jets
//! (forward-mode truncated Taylor arithmetic, see [`super::jet`]).
//!
//! # Grammar
//!
//! ```text
//! formula  := expr ';' expr                 (x(t) and y(t))
//! range    := expr ',' expr                 (constant expressions: no t)
//! expr     := term (('+' | '-') term)*
//! term     := unary (('*' | '/') unary)*
//! unary    := ('-' | '+') unary | power
//! power    := atom ('^' unary)?             (right-associative: 2^3^2 = 2^(3^2))
//! atom     := number | 't' | 'pi' | 'e' | func '(' expr ')' | '(' expr ')'
//! func     := sqrt exp ln sin cos tan asin acos atan sinh cosh tanh abs
//! number   := digits ['.' digits*] [exp] | '.' digits [exp];  exp := ('e'|'E') ['+'|'-'] digits
//! ```
//!
//! `^` binds tighter than unary minus (`-t^2 = -(t^2)`) and its exponent may carry a sign
//! (`2^-t`). Whitespace is ignored. There is no implicit multiplication (`2t` is an error).
//!
//! Errors are [`ParseError`]s with the 0-based character column in the text that was parsed and
//! what was expected there, e.g. `expected ')' at column 7, found ';'` for `t*cos(t; t`.
//!
//! # Semantics of `^`
//!
//! `a^b` with a t-free exponent b that is an integer is a^b by repeated squaring (any sign of a;
//! b < 0 divides). A t-free non-integer b needs a > 0 (NaN below, and non-finite derivatives at
//! a = 0 unless b is large enough). A b that depends on t is exp(b ln a): its derivatives need
//! a > 0 (the value is a.powf(b), so `(-2)^t` has the value 4 at t = 2 but NaN derivatives).
//!
//! # Speed
//!
//! The two expressions are compiled into one flat instruction list (constant subexpressions
//! folded, common subexpressions shared between x and y), evaluated with plain f64 for points and
//! with jets for derivatives.

use std::collections::HashMap;
use std::fmt;

use glam::DVec2;

use super::curve::{Derivs, GeomError, MAX_DERIV, ParamCurve};
use super::jet::{Jet, Taylor};

/// Deepest expression tree the parser accepts (keeps every recursive walk far from the stack
/// limit; formulas written by hand are much shallower).
pub const MAX_DEPTH: usize = 200;

/// Samples [`FormulaCurve::validate`] takes across the range (both end points included).
pub const DEFAULT_VALIDATE_SAMPLES: usize = 1001;

// ---------------------------------------------------------------------------------------------
// AST

/// The elementary functions of the formula language.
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

// ---------------------------------------------------------------------------------------------
// Scalars: f64 and jets share one evaluator.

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
fn as_int(b: f64) -> Option<i32> {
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
// Errors

/// What went wrong while parsing.
#[derive(Debug, Clone, PartialEq)]
pub enum ParseErrorKind {
    /// Something else was expected: `expected` says what, `found` what was there.
    Expected {
        /// e.g. `')'`, `a number, 't', 'pi', 'e', a function or '('`.
        expected: String,
        /// e.g. `';'`, `end of input`, `'foo'`.
        found: String,
    },
    /// An identifier that is neither t, a constant nor a function.
    UnknownName {
        /// The identifier.
        name: String,
        /// A suggestion (`pi` for `PI`), if one is close.
        suggestion: Option<String>,
    },
    /// `t` in a constant expression (a range end).
    VariableInConstant,
    /// A character that starts no token.
    UnexpectedChar(char),
    /// A malformed or out-of-range number literal.
    BadNumber {
        /// The literal's text.
        text: String,
        /// Why (`exponent has no digits`, `too large`).
        reason: &'static str,
    },
    /// More than [`MAX_DEPTH`] levels of nesting.
    TooDeep,
}

/// A syntax error: [`ParseErrorKind`] at a 0-based character column of the parsed text.
#[derive(Debug, Clone, PartialEq)]
pub struct ParseError {
    /// 0-based column (index in `chars()` of the text given to the parser).
    pub column: usize,
    /// What went wrong.
    pub kind: ParseErrorKind,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let col = self.column;
        match &self.kind {
            ParseErrorKind::Expected { expected, found } => {
                write!(f, "expected {expected} at column {col}, found {found}")
            }
            ParseErrorKind::UnknownName { name, suggestion } => {
                write!(f, "unknown name '{name}' at column {col}")?;
                match suggestion {
                    Some(s) => write!(f, " (did you mean '{s}'?)"),
                    None => write!(
                        f,
                        " (known: t, pi, e, {})",
                        Func::ALL.map(Func::name).join(", ")
                    ),
                }
            }
            ParseErrorKind::VariableInConstant => {
                write!(
                    f,
                    "'t' at column {col}: a range must be a constant expression"
                )
            }
            ParseErrorKind::UnexpectedChar(c) => {
                write!(f, "unexpected character '{c}' at column {col}")
            }
            ParseErrorKind::BadNumber { text, reason } => {
                write!(f, "bad number '{text}' at column {col}: {reason}")
            }
            ParseErrorKind::TooDeep => write!(
                f,
                "expression nested more than {MAX_DEPTH} levels deep at column {col}"
            ),
        }
    }
}

impl std::error::Error for ParseError {}

/// Which text a [`FormulaError::Syntax`] refers to (its column counts in that text).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FormulaPart {
    /// The combined `X(t); Y(t)` text.
    Formula,
    /// The x(t) text alone.
    X,
    /// The y(t) text alone.
    Y,
    /// The range text `A, B`.
    Range,
}

impl fmt::Display for FormulaPart {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FormulaPart::Formula => "formula",
            FormulaPart::X => "x(t)",
            FormulaPart::Y => "y(t)",
            FormulaPart::Range => "range",
        })
    }
}

/// Errors of formula curves.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FormulaError {
    /// A syntax error in one of the texts.
    #[error("{part}: {error}")]
    Syntax {
        /// Which text.
        part: FormulaPart,
        /// The error, with its column in that text.
        error: ParseError,
    },
    /// The range is not a < b with both finite.
    #[error("range: need finite a < b, got a = {a}, b = {b}")]
    BadRange {
        /// Start.
        a: f64,
        /// End.
        b: f64,
    },
    /// The curve or one of its derivatives is NaN or infinite at a parameter.
    #[error("{}", describe_non_finite(*coordinate, *order, *t, *value))]
    NonFinite {
        /// The parameter.
        t: f64,
        /// 'x' or 'y'.
        coordinate: char,
        /// Derivative order (0 = the value).
        order: usize,
        /// The offending value.
        value: f64,
    },
}

fn describe_non_finite(coord: char, order: usize, t: f64, value: f64) -> String {
    if order == 0 {
        format!("{coord}(t) is {value} at t = {t} (outside the domain of a function?)")
    } else {
        let suffix = match order {
            1 => "st",
            2 => "nd",
            3 => "rd",
            _ => "th",
        };
        format!(
            "the {order}{suffix} derivative of {coord}(t) is {value} at t = {t}: the curve is not \
             smooth there (sqrt, ln, asin/acos, a power or abs at the edge of its domain?)"
        )
    }
}

impl From<FormulaError> for GeomError {
    fn from(e: FormulaError) -> Self {
        match e {
            FormulaError::NonFinite { .. } => GeomError::NonFinite(e.to_string()),
            _ => GeomError::Invalid(e.to_string()),
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Lexer

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Ident(String),
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    LParen,
    RParen,
    Semi,
    Comma,
    BadNumber(String, &'static str),
    Bad(char),
    End,
}

fn describe(t: &Tok) -> String {
    match t {
        Tok::Num(v) => format!("the number {v}"),
        Tok::Ident(s) => format!("'{s}'"),
        Tok::Plus => "'+'".into(),
        Tok::Minus => "'-'".into(),
        Tok::Star => "'*'".into(),
        Tok::Slash => "'/'".into(),
        Tok::Caret => "'^'".into(),
        Tok::LParen => "'('".into(),
        Tok::RParen => "')'".into(),
        Tok::Semi => "';'".into(),
        Tok::Comma => "','".into(),
        Tok::BadNumber(s, _) => format!("'{s}'"),
        Tok::Bad(c) => format!("'{c}'"),
        Tok::End => "end of input".into(),
    }
}

/// Tokens with their 0-based character columns; always ends with `End`.
fn lex(src: &str) -> Vec<(Tok, usize)> {
    let chars: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        let start = i;
        let tok = match c {
            '+' => Tok::Plus,
            '-' => Tok::Minus,
            '*' => Tok::Star,
            '/' => Tok::Slash,
            '^' => Tok::Caret,
            '(' => Tok::LParen,
            ')' => Tok::RParen,
            ';' => Tok::Semi,
            ',' => Tok::Comma,
            '0'..='9' | '.' => {
                let (tok, end) = lex_number(&chars, i);
                out.push((tok, start));
                i = end;
                continue;
            }
            c if c.is_ascii_alphabetic() || c == '_' => {
                while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                    i += 1;
                }
                out.push((Tok::Ident(chars[start..i].iter().collect()), start));
                continue;
            }
            c => Tok::Bad(c),
        };
        out.push((tok, start));
        i += 1;
    }
    out.push((Tok::End, chars.len()));
    out
}

/// A number starting at `i`: `2`, `2.`, `.5`, `1e-3`, `1.5E+2`. Returns the token and the end.
fn lex_number(chars: &[char], mut i: usize) -> (Tok, usize) {
    let start = i;
    let digits = |i: &mut usize| {
        let s = *i;
        while *i < chars.len() && chars[*i].is_ascii_digit() {
            *i += 1;
        }
        *i - s
    };
    let mut n = digits(&mut i);
    if i < chars.len() && chars[i] == '.' {
        i += 1;
        n += digits(&mut i);
    }
    let text = |i: usize| chars[start..i].iter().collect::<String>();
    if n == 0 {
        return (
            Tok::BadNumber(text(i), "a number needs at least one digit"),
            i,
        );
    }
    if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
        // An exponent only if digits follow (optionally signed); `2e` is a bad number, not 2·e.
        let mut j = i + 1;
        if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
            j += 1;
        }
        let mut k = j;
        if digits(&mut k) == 0 {
            // Swallow the letters of the would-be exponent so the message shows them.
            let mut end = i + 1;
            while end < chars.len() && chars[end].is_ascii_alphanumeric() {
                end += 1;
            }
            if end == i + 1 && j > i + 1 {
                end = j;
            }
            return (Tok::BadNumber(text(end), "the exponent has no digits"), end);
        }
        i = k;
    }
    let s = text(i);
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => (Tok::Num(v), i),
        Ok(_) => (Tok::BadNumber(s, "too large for a 64-bit float"), i),
        Err(_) => (Tok::BadNumber(s, "not a number"), i),
    }
}

// ---------------------------------------------------------------------------------------------
// Parser

struct Parser {
    toks: Vec<(Tok, usize)>,
    pos: usize,
    allow_t: bool,
    depth: usize,
}

/// A subtree and its depth.
type Node = (Expr, usize);

const ATOM_EXPECTED: &str = "a number, 't', 'pi', 'e', a function or '('";

impl Parser {
    fn new(src: &str, allow_t: bool) -> Self {
        Self {
            toks: lex(src),
            pos: 0,
            allow_t,
            depth: 0,
        }
    }

    fn peek(&self) -> &Tok {
        &self.toks[self.pos.min(self.toks.len() - 1)].0
    }

    fn col(&self) -> usize {
        self.toks[self.pos.min(self.toks.len() - 1)].1
    }

    fn bump(&mut self) {
        if self.pos + 1 < self.toks.len() {
            self.pos += 1;
        }
    }

    fn err(&self, kind: ParseErrorKind) -> ParseError {
        ParseError {
            column: self.col(),
            kind,
        }
    }

    /// "expected X, found <current token>", or the lexical error the current token carries.
    fn expected(&self, what: &str) -> ParseError {
        match self.peek() {
            Tok::Bad(c) => self.err(ParseErrorKind::UnexpectedChar(*c)),
            Tok::BadNumber(text, reason) => self.err(ParseErrorKind::BadNumber {
                text: text.clone(),
                reason,
            }),
            t => self.err(ParseErrorKind::Expected {
                expected: what.to_string(),
                found: describe(t),
            }),
        }
    }

    fn node(&self, e: Expr, depth: usize, col: usize) -> Result<Node, ParseError> {
        if depth > MAX_DEPTH {
            Err(ParseError {
                column: col,
                kind: ParseErrorKind::TooDeep,
            })
        } else {
            Ok((e, depth))
        }
    }

    fn expr(&mut self) -> Result<Node, ParseError> {
        let (mut lhs, mut d) = self.term()?;
        loop {
            let op = match self.peek() {
                Tok::Plus => BinOp::Add,
                Tok::Minus => BinOp::Sub,
                _ => return Ok((lhs, d)),
            };
            let col = self.col();
            self.bump();
            let (rhs, dr) = self.term()?;
            (lhs, d) = self.node(
                Expr::Bin(op, Box::new(lhs), Box::new(rhs)),
                d.max(dr) + 1,
                col,
            )?;
        }
    }

    fn term(&mut self) -> Result<Node, ParseError> {
        let (mut lhs, mut d) = self.unary()?;
        loop {
            let op = match self.peek() {
                Tok::Star => BinOp::Mul,
                Tok::Slash => BinOp::Div,
                _ => return Ok((lhs, d)),
            };
            let col = self.col();
            self.bump();
            let (rhs, dr) = self.unary()?;
            (lhs, d) = self.node(
                Expr::Bin(op, Box::new(lhs), Box::new(rhs)),
                d.max(dr) + 1,
                col,
            )?;
        }
    }

    fn unary(&mut self) -> Result<Node, ParseError> {
        self.depth += 1;
        let col = self.col();
        if self.depth > MAX_DEPTH {
            return Err(self.err(ParseErrorKind::TooDeep));
        }
        let r = match self.peek() {
            Tok::Minus => {
                self.bump();
                let (a, d) = self.unary()?;
                self.node(Expr::Neg(Box::new(a)), d + 1, col)
            }
            Tok::Plus => {
                self.bump();
                self.unary()
            }
            _ => self.power(),
        };
        self.depth -= 1;
        r
    }

    fn power(&mut self) -> Result<Node, ParseError> {
        let (base, db) = self.atom()?;
        if *self.peek() == Tok::Caret {
            let col = self.col();
            self.bump();
            let (exp, de) = self.unary()?;
            return self.node(
                Expr::Bin(BinOp::Pow, Box::new(base), Box::new(exp)),
                db.max(de) + 1,
                col,
            );
        }
        Ok((base, db))
    }

    fn atom(&mut self) -> Result<Node, ParseError> {
        let col = self.col();
        match self.peek().clone() {
            Tok::Num(v) => {
                self.bump();
                Ok((Expr::Num(v), 1))
            }
            Tok::LParen => {
                self.bump();
                let inner = self.expr()?;
                if *self.peek() != Tok::RParen {
                    return Err(self.expected("')'"));
                }
                self.bump();
                Ok(inner)
            }
            Tok::Ident(name) => {
                self.bump();
                match name.as_str() {
                    "t" => {
                        if self.allow_t {
                            Ok((Expr::T, 1))
                        } else {
                            Err(ParseError {
                                column: col,
                                kind: ParseErrorKind::VariableInConstant,
                            })
                        }
                    }
                    "pi" => Ok((Expr::Const(Constant::Pi), 1)),
                    "e" => Ok((Expr::Const(Constant::E), 1)),
                    _ => match Func::from_name(&name) {
                        Some(func) => {
                            if *self.peek() != Tok::LParen {
                                return Err(self.expected(&format!("'(' after '{name}'")));
                            }
                            self.bump();
                            let (arg, d) = self.expr()?;
                            if *self.peek() != Tok::RParen {
                                return Err(self.expected("')'"));
                            }
                            self.bump();
                            self.node(Expr::Call(func, Box::new(arg)), d + 1, col)
                        }
                        None => Err(ParseError {
                            column: col,
                            kind: ParseErrorKind::UnknownName {
                                suggestion: suggest(&name),
                                name,
                            },
                        }),
                    },
                }
            }
            _ => Err(self.expected(ATOM_EXPECTED)),
        }
    }

    /// Expect `tok` (described as `what`) after a complete expression.
    fn expect_after_expr(&mut self, tok: Tok, what: &str) -> Result<(), ParseError> {
        if *self.peek() == tok {
            self.bump();
            Ok(())
        } else {
            Err(self.expected(what))
        }
    }
}

/// A known name that differs only in case (e.g. `PI`, `Sin`), or `ln` for `log`.
fn suggest(name: &str) -> Option<String> {
    let lower = name.to_ascii_lowercase();
    if lower == "log" {
        return Some("ln".into());
    }
    if ["t", "pi", "e"].contains(&lower.as_str()) || Func::from_name(&lower).is_some() {
        return Some(lower);
    }
    None
}

/// Parse one expression in t (the whole text).
pub fn parse_expr(src: &str) -> Result<Expr, ParseError> {
    let mut p = Parser::new(src, true);
    let (e, _) = p.expr()?;
    p.expect_after_expr(Tok::End, "an operator or end of input")?;
    Ok(e)
}

/// Parse and evaluate a constant expression (no t), e.g. `-3*pi/4`. The value may be
/// non-finite (`1/0`, `ln(0)`): callers check (as [`parse_range`] does).
pub fn parse_constant(src: &str) -> Result<f64, ParseError> {
    let mut p = Parser::new(src, false);
    let (e, _) = p.expr()?;
    p.expect_after_expr(Tok::End, "an operator or end of input")?;
    Ok(e.eval(0.0))
}

/// The spans and trees of `X(t); Y(t)`: `(x, y, x_text, y_text)` with the texts trimmed.
pub fn parse_formula(src: &str) -> Result<(Expr, Expr, String, String), ParseError> {
    let mut p = Parser::new(src, true);
    let (x, _) = p.expr()?;
    let semi = p.col();
    p.expect_after_expr(Tok::Semi, "an operator or ';' (between x(t) and y(t))")?;
    let (y, _) = p.expr()?;
    p.expect_after_expr(Tok::End, "an operator or end of input")?;
    let chars: Vec<char> = src.chars().collect();
    let xs: String = chars[..semi].iter().collect();
    let ys: String = chars[semi + 1..].iter().collect();
    Ok((x, y, xs.trim().to_string(), ys.trim().to_string()))
}

/// Parse a range `A, B` of two constant expressions (`pi/6, 2*pi`, `-3*pi/4,3*pi/4`).
pub fn parse_range(src: &str) -> Result<(f64, f64), FormulaError> {
    let syntax = |error| FormulaError::Syntax {
        part: FormulaPart::Range,
        error,
    };
    let mut p = Parser::new(src, false);
    let (a, _) = p.expr().map_err(syntax)?;
    p.expect_after_expr(Tok::Comma, "an operator or ',' (between the range's ends)")
        .map_err(syntax)?;
    let (b, _) = p.expr().map_err(syntax)?;
    p.expect_after_expr(Tok::End, "an operator or end of input")
        .map_err(syntax)?;
    let (a, b) = (a.eval(0.0), b.eval(0.0));
    check_range(a, b)?;
    Ok((a, b))
}

fn check_range(a: f64, b: f64) -> Result<(), FormulaError> {
    if a.is_finite() && b.is_finite() && a < b {
        Ok(())
    } else {
        Err(FormulaError::BadRange { a, b })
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
struct Program {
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
    fn compile(&mut self, e: &Expr) -> Val {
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
    fn compile(x: &Expr, y: &Expr) -> Program {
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
    fn run<S: Scalar>(&self, t: S) -> (S, S) {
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

// ---------------------------------------------------------------------------------------------
// The curve

/// A formula curve t ↦ (x(t), y(t)) on [a, b]. Derivatives up to order 6 are exact (jets).
///
/// Serialised as its source texts and range (plus the range's text if it was parsed from one);
/// the expressions are parsed again when read, so a stored curve with a broken formula fails to
/// load with the parse error.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "FormulaRepr", into = "FormulaRepr")]
pub struct FormulaCurve {
    x_src: String,
    y_src: String,
    range: (f64, f64),
    range_src: Option<String>,
    x: Expr,
    y: Expr,
    program: Program,
}

impl PartialEq for FormulaCurve {
    fn eq(&self, o: &Self) -> bool {
        self.x_src == o.x_src
            && self.y_src == o.y_src
            && self.range == o.range
            && self.range_src == o.range_src
    }
}

#[derive(Clone, serde::Serialize, serde::Deserialize)]
struct FormulaRepr {
    x: String,
    y: String,
    range: (f64, f64),
    #[serde(default, skip_serializing_if = "Option::is_none")]
    range_src: Option<String>,
}

impl TryFrom<FormulaRepr> for FormulaCurve {
    type Error = FormulaError;
    fn try_from(r: FormulaRepr) -> Result<Self, FormulaError> {
        let mut c = FormulaCurve::new(&r.x, &r.y, r.range)?;
        c.range_src = r.range_src;
        Ok(c)
    }
}

impl From<FormulaCurve> for FormulaRepr {
    fn from(c: FormulaCurve) -> Self {
        FormulaRepr {
            x: c.x_src,
            y: c.y_src,
            range: c.range,
            range_src: c.range_src,
        }
    }
}

impl FormulaCurve {
    /// From separate x(t) and y(t) texts and a numeric range (finite, a < b). Syntax errors carry
    /// [`FormulaPart::X`] or [`FormulaPart::Y`] and a column in that text.
    pub fn new(x_src: &str, y_src: &str, range: (f64, f64)) -> Result<Self, FormulaError> {
        let x = parse_expr(x_src).map_err(|error| FormulaError::Syntax {
            part: FormulaPart::X,
            error,
        })?;
        let y = parse_expr(y_src).map_err(|error| FormulaError::Syntax {
            part: FormulaPart::Y,
            error,
        })?;
        check_range(range.0, range.1)?;
        let program = Program::compile(&x, &y);
        Ok(Self {
            x_src: x_src.trim().to_string(),
            y_src: y_src.trim().to_string(),
            range,
            range_src: None,
            x,
            y,
            program,
        })
    }

    /// From `X(t); Y(t)` and a range text `A, B`, e.g.
    /// `FormulaCurve::parse("t*cos(t); t*sin(t)", "pi/6, 2*pi")`. Errors carry
    /// [`FormulaPart::Formula`] or [`FormulaPart::Range`] and a column in that text.
    pub fn parse(formula: &str, range: &str) -> Result<Self, FormulaError> {
        let (x, y, x_src, y_src) =
            parse_formula(formula).map_err(|error| FormulaError::Syntax {
                part: FormulaPart::Formula,
                error,
            })?;
        let r = parse_range(range)?;
        let program = Program::compile(&x, &y);
        Ok(Self {
            x_src,
            y_src,
            range: r,
            range_src: Some(range.trim().to_string()),
            x,
            y,
            program,
        })
    }

    /// The x(t) text.
    pub fn x_src(&self) -> &str {
        &self.x_src
    }

    /// The y(t) text.
    pub fn y_src(&self) -> &str {
        &self.y_src
    }

    /// The formula as `X(t); Y(t)`.
    pub fn formula(&self) -> String {
        format!("{}; {}", self.x_src, self.y_src)
    }

    /// The range (a, b).
    pub fn range(&self) -> (f64, f64) {
        self.range
    }

    /// The range's text, if it was parsed from one.
    pub fn range_src(&self) -> Option<&str> {
        self.range_src.as_deref()
    }

    /// The parsed x(t).
    pub fn x_expr(&self) -> &Expr {
        &self.x
    }

    /// The parsed y(t).
    pub fn y_expr(&self) -> &Expr {
        &self.y
    }

    /// The same formulas on another range.
    pub fn with_range(&self, range: (f64, f64)) -> Result<Self, FormulaError> {
        check_range(range.0, range.1)?;
        let mut c = self.clone();
        c.range = range;
        c.range_src = None;
        Ok(c)
    }

    /// Number of compiled instructions (after folding and sharing).
    pub fn instruction_count(&self) -> usize {
        self.program.ops.len()
    }

    /// Derivatives 0..N−1 from series with N coefficients (N ≤ 7), zero above.
    #[inline]
    fn derivs_n<const N: usize>(&self, t: f64) -> Derivs {
        let mut out = [DVec2::ZERO; MAX_DERIV + 1];
        let (x, y) = self.program.run(Taylor::<N>::variable(t));
        let (dx, dy) = (x.derivatives(), y.derivatives());
        for k in 0..N.min(MAX_DERIV + 1) {
            out[k] = DVec2::new(dx[k], dy[k]);
        }
        out
    }

    /// The jets (Taylor coefficients to order 6) of x and y at t.
    #[inline]
    pub fn jets(&self, t: f64) -> (Jet, Jet) {
        self.program.run(Jet::variable(t))
    }

    /// Check that the curve and its derivatives up to `order` are finite at `samples` points
    /// spread uniformly over the range (both ends included), with
    /// [`DEFAULT_VALIDATE_SAMPLES`] and order 6 in [`Self::validate`]. Returns the first
    /// offending parameter, coordinate and order. A singularity strictly between two samples
    /// (e.g. `1/(t-0.123456)`) can be missed; one at a range end or at a sample cannot.
    pub fn validate_with(&self, samples: usize, order: usize) -> Result<(), FormulaError> {
        let (a, b) = self.range;
        let n = samples.max(2);
        let order = order.min(MAX_DERIV);
        for i in 0..n {
            let t = if i + 1 == n {
                b
            } else {
                a + (b - a) * (i as f64 / (n - 1) as f64)
            };
            let (x, y) = self.jets(t);
            for (coordinate, j) in [('x', x), ('y', y)] {
                if let Some(k) = j.c[..=order].iter().position(|v| !v.is_finite()) {
                    return Err(FormulaError::NonFinite {
                        t,
                        coordinate,
                        order: k,
                        value: j.c[k],
                    });
                }
            }
        }
        Ok(())
    }

    /// [`Self::validate_with`] with [`DEFAULT_VALIDATE_SAMPLES`] samples and order 6.
    pub fn validate(&self) -> Result<(), FormulaError> {
        self.validate_with(DEFAULT_VALIDATE_SAMPLES, MAX_DERIV)
    }
}

impl ParamCurve for FormulaCurve {
    fn domain(&self) -> (f64, f64) {
        self.range
    }

    /// Order 0 evaluates in plain f64; higher orders with Taylor series truncated just above
    /// `order` (exact, f^(k) = k! c_k; entries above `order` are zero; the entries computed are
    /// the same bits whatever the truncation). Never panics: outside a function's domain the
    /// entries are NaN/inf (see [`Self::validate`]).
    #[inline]
    fn derivs(&self, t: f64, order: usize) -> Derivs {
        match order {
            0 => {
                let mut out = [DVec2::ZERO; MAX_DERIV + 1];
                let (x, y) = self.program.run(t);
                out[0] = DVec2::new(x, y);
                out
            }
            1 => self.derivs_n::<2>(t),
            2 => self.derivs_n::<3>(t),
            3 => self.derivs_n::<4>(t),
            4 => self.derivs_n::<5>(t),
            5 => self.derivs_n::<6>(t),
            _ => self.derivs_n::<7>(t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(s: &str) -> f64 {
        parse_expr(s).expect("parses").eval(0.0)
    }

    #[test]
    fn compiled_program_shares_and_folds() {
        let c = FormulaCurve::parse("t*cos(t); t*sin(t)", "pi/6, 2*pi").expect("ok");
        // t, sin t (computing cos t too), cos t, t cos t, t sin t.
        assert_eq!(c.instruction_count(), 5);
        let c = FormulaCurve::new("2*pi*t + sin(2*pi*t)", "cos(2*pi*t)", (0.0, 1.0)).expect("ok");
        // 2π folded into one constant: const, t, mul, sin (+ cos), cos, add.
        assert_eq!(c.instruction_count(), 6);
    }

    #[test]
    fn constants_and_precedence() {
        assert_eq!(v("2+3*4"), 14.0);
        assert_eq!(v("-2^2"), -4.0);
        assert_eq!(v("2^3^2"), 512.0);
        assert_eq!(v("2^-1"), 0.5);
        assert_eq!(v("8/4/2"), 1.0);
        assert_eq!(v("(1-2)-3"), -4.0);
        assert_eq!(v("1-2-3"), -4.0);
    }

    #[test]
    fn truncated_orders_give_the_same_bits() {
        let c = FormulaCurve::new("t^t + atan(t)/sinh(t)", "exp(sin(t))*ln(t)", (0.5, 2.0))
            .expect("ok");
        for k in 0..=10 {
            let t = 0.5 + 1.5 * k as f64 / 10.0;
            let full = c.derivs(t, 6);
            for order in 0..=6 {
                let d = c.derivs(t, order);
                assert_eq!(d[..=order], full[..=order], "order {order}");
                assert!(d[order + 1..].iter().all(|v| *v == DVec2::ZERO));
            }
        }
    }

    #[test]
    fn eval_equals_value_of_jet() {
        let c = FormulaCurve::new("t^t + abs(t-1)", "sqrt(t)*ln(t)", (0.5, 2.0)).expect("ok");
        for k in 0..=20 {
            let t = 0.5 + 1.5 * k as f64 / 20.0;
            assert_eq!(c.derivs(t, 0)[0], c.derivs(t, 6)[0]);
        }
    }
}
