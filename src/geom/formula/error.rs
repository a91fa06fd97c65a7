//! What can go wrong with a formula: syntax errors with their column ([`ParseError`]), a bad
//! range, and non-finite values or derivatives ([`FormulaError`]), each with its Display text.

use std::fmt;

use super::super::error::{GeomError, Invalid, NonFinite};
use super::MAX_DEPTH;
use super::ast::Func;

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
            FormulaError::NonFinite { .. } => GeomError::NonFinite(NonFinite::Formula(Box::new(e))),
            _ => GeomError::Invalid(Invalid::Formula(Box::new(e))),
        }
    }
}
