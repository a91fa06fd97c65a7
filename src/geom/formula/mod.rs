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
//!
//! The parts: [`ast`] (the expression tree), [`lexer`] and [`parser`] (text to tree, with the
//! columns of errors), [`eval`] (one evaluator for f64 and jets, and the compiled program),
//! [`error`] (what can go wrong, with its Display text).

mod ast;
mod error;
mod eval;
mod lexer;
mod parser;

use glam::DVec2;

use super::curve::{Derivs, MAX_DERIV, ParamCurve};
use super::jet::{Jet, Taylor};

pub use ast::{BinOp, Constant, Expr, Func};
pub use error::{FormulaError, FormulaPart, ParseError, ParseErrorKind};
pub use eval::Scalar;
pub use parser::{parse_constant, parse_expr, parse_formula, parse_range};

use eval::Program;
use parser::check_range;

/// Deepest expression tree the parser accepts (keeps every recursive walk far from the stack
/// limit; formulas written by hand are much shallower).
pub const MAX_DEPTH: usize = 200;

/// Samples [`FormulaCurve::validate`] takes across the range (both end points included).
pub const DEFAULT_VALIDATE_SAMPLES: usize = 1001;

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
        self.program.len()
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
