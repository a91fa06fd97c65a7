//! The recursive-descent parser of the formula language (see the grammar in [`super`]): one
//! method per grammar rule, errors with the column of the offending token.

use super::MAX_DEPTH;
use super::ast::{BinOp, Constant, Expr, Func};
use super::error::{FormulaError, FormulaPart, ParseError, ParseErrorKind};
use super::lexer::{Tok, describe, lex};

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
    // The two sources either side of the ';' (at character `semi`), sliced in place.
    let at = src.char_indices().nth(semi).map_or(src.len(), |(i, _)| i);
    let after = src[at..].chars().next().map_or(at, |c| at + c.len_utf8());
    Ok((
        x,
        y,
        src[..at].trim().to_string(),
        src[after..].trim().to_string(),
    ))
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

pub(super) fn check_range(a: f64, b: f64) -> Result<(), FormulaError> {
    if a.is_finite() && b.is_finite() && a < b {
        Ok(())
    } else {
        Err(FormulaError::BadRange { a, b })
    }
}
