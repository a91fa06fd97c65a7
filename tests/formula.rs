//! Formula curves: exact jet derivatives against closed forms, the parser's precedence, number
//! notations and error positions, validation, serde, and property tests (random text never
//! panics; printed trees parse back to the same values).

use std::f64::consts::PI;

use conica::geom::ParamCurve;
use conica::geom::formula::{
    BinOp, Constant, Expr, FormulaCurve, FormulaError, FormulaPart, Func, ParseErrorKind,
    parse_constant, parse_expr, parse_formula, parse_range,
};
use conica::geom::jet::Jet;
use proptest::prelude::*;

const FACT: [f64; 7] = [1.0, 1.0, 2.0, 6.0, 24.0, 120.0, 720.0];

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * (1.0 + b.abs())
}

/// Derivatives 0..=6 of the formula `src` (used as x(t)) at t.
fn derivs_of(src: &str, t: f64) -> [f64; 7] {
    let c = FormulaCurve::new(src, "0", (t - 1.0, t + 1.0)).expect("parses");
    let d = c.derivs(t, 6);
    std::array::from_fn(|k| d[k].x)
}

fn check(src: &str, t: f64, expect: [f64; 7], rel: f64) {
    let d = derivs_of(src, t);
    for k in 0..7 {
        assert!(
            close(d[k], expect[k], rel),
            "{src} at t = {t}, order {k}: jet {} vs closed form {}",
            d[k],
            expect[k]
        );
    }
}

#[test]
fn t_cos_t_by_leibniz() {
    // (t cos t)^(k) = t cos(t + kπ/2) + k cos(t + (k−1)π/2).
    for &t in &[0.3f64, 1.7, -2.4, 5.0] {
        let e = std::array::from_fn(|k| {
            let kf = k as f64;
            t * (t + kf * PI / 2.0).cos()
                + if k > 0 {
                    kf * (t + (kf - 1.0) * PI / 2.0).cos()
                } else {
                    0.0
                }
        });
        check("t*cos(t)", t, e, 1e-13);
    }
}

/// Polynomials in (s, c) = (sin t, cos t): coefficient of s^i c^j at [i][j].
type SC = [[f64; 8]; 8];

#[test]
fn exp_sin_by_symbolic_recurrence() {
    // f = e^{sin t}: f^(k) = P_k(s, c) f with P_0 = 1, P_{k+1} = dP_k/dt + c P_k, differentiating
    // monomials symbolically: d(s^i c^j) = i s^{i−1} c^{j+1} − j s^{i+1} c^{j−1}.
    let mut p: SC = [[0.0; 8]; 8];
    p[0][0] = 1.0;
    let mut polys = vec![p];
    for _ in 0..6 {
        let mut q: SC = [[0.0; 8]; 8];
        for i in 0..7 {
            for j in 0..7 {
                let a = p[i][j];
                if a == 0.0 {
                    continue;
                }
                if i > 0 {
                    q[i - 1][j + 1] += a * i as f64;
                }
                if j > 0 {
                    q[i + 1][j - 1] -= a * j as f64;
                }
                q[i][j + 1] += a;
            }
        }
        p = q;
        polys.push(p);
    }
    // Spot check the hand derivation P_2 = c² − s.
    assert_eq!(polys[2][0][2], 1.0);
    assert_eq!(polys[2][1][0], -1.0);
    for &t in &[0.0, 0.8, 2.9, -1.3] {
        let (s, c) = (f64::sin(t), f64::cos(t));
        let f = s.exp();
        let e = std::array::from_fn(|k| {
            let mut v = 0.0;
            for i in 0..8 {
                for j in 0..8 {
                    v += polys[k][i][j] * s.powi(i as i32) * c.powi(j as i32);
                }
            }
            v * f
        });
        check("exp(sin(t))", t, e, 1e-12);
    }
}

/// d^n/dt^n 1/(1+t²) = (−1)^n n! sin((n+1)φ) / (1+t²)^((n+1)/2), φ = atan2(1, t)
/// (partial fractions 1/(1+t²) = Im 1/(t − i)).
fn lorentz(n: usize, t: f64) -> f64 {
    let phi = 1f64.atan2(t);
    let r2 = 1.0 + t * t;
    (-1f64).powi(n as i32) * FACT[n] * ((n as f64 + 1.0) * phi).sin()
        / r2.powf((n as f64 + 1.0) / 2.0)
}

#[test]
fn one_over_one_plus_t_squared_and_atan() {
    for &t in &[0.0f64, 0.4, -1.1, 3.0] {
        check(
            "1/(1+t^2)",
            t,
            std::array::from_fn(|k| lorentz(k, t)),
            1e-13,
        );
        check(
            "(1+t*t)^-1",
            t,
            std::array::from_fn(|k| lorentz(k, t)),
            1e-13,
        );
        let e = std::array::from_fn(|k| if k == 0 { t.atan() } else { lorentz(k - 1, t) });
        check("atan(t)", t, e, 1e-13);
    }
}

#[test]
fn t_to_the_t_by_leibniz_recurrence() {
    // f = t^t, f' = f g with g = ln t + 1, g^(m) = (−1)^(m−1) (m−1)!/t^m (m ≥ 1):
    // f^(n) = Σ_{k=0}^{n−1} C(n−1, k) f^(k) g^(n−1−k).
    for &t in &[0.5f64, 1.0, 1.9, 3.2] {
        let g = |m: usize| {
            if m == 0 {
                t.ln() + 1.0
            } else {
                (-1f64).powi(m as i32 - 1) * FACT[m - 1] / t.powi(m as i32)
            }
        };
        let binom = |n: usize, k: usize| FACT[n] / (FACT[k] * FACT[n - k]);
        let mut f = [0.0; 7];
        f[0] = t.powf(t);
        for n in 1..7 {
            f[n] = (0..n).map(|k| binom(n - 1, k) * f[k] * g(n - 1 - k)).sum();
        }
        check("t^t", t, f, 1e-12);
    }
}

#[test]
fn sqrt_one_plus_t_squared_by_hand() {
    // With f = √(1+t²): f' = t/f, f'' = 1/f³, f''' = −3t/f⁵, f⁗ = (12t² − 3)/f⁷,
    // f⁽⁵⁾ = (45t − 60t³)/f⁹, f⁽⁶⁾ = (45 − 540t² + 360t⁴)/f¹¹ (at t = 0: 1, 0, 1, 0, −3, 0, 45,
    // the Maclaurin series 1 + t²/2 − t⁴/8 + t⁶/16 times k!).
    for &t in &[0.0f64, 0.7, -2.0, 4.5] {
        let f = (1.0 + t * t).sqrt();
        let e = [
            f,
            t / f,
            1.0 / f.powi(3),
            -3.0 * t / f.powi(5),
            (12.0 * t * t - 3.0) / f.powi(7),
            (45.0 * t - 60.0 * t.powi(3)) / f.powi(9),
            (45.0 - 540.0 * t * t + 360.0 * t.powi(4)) / f.powi(11),
        ];
        check("sqrt(1+t^2)", t, e, 1e-13);
    }
}

#[test]
fn every_function_against_known_derivative_identities() {
    let t: f64 = 0.37;
    // sinh/cosh: 4th derivative equals the function; tanh' = 1 − tanh², tan' = 1 + tan²,
    // asin' = 1/√(1−t²), acos' = −asin', ln' = 1/t, exp' = exp, abs' = sign, sqrt' = 1/(2√t).
    let d = |s: &str| derivs_of(s, t);
    assert!(close(d("sinh(t)")[4], t.sinh(), 1e-14));
    assert!(close(d("cosh(t)")[6], t.cosh(), 1e-14));
    assert!(close(d("tanh(t)")[1], 1.0 - t.tanh().powi(2), 1e-14));
    assert!(close(d("tan(t)")[1], 1.0 + t.tan().powi(2), 1e-14));
    assert!(close(d("asin(t)")[1], 1.0 / (1.0 - t * t).sqrt(), 1e-14));
    assert!(close(d("acos(t)")[1], -1.0 / (1.0 - t * t).sqrt(), 1e-14));
    assert!(close(d("ln(t)")[6], -120.0 / t.powi(6), 1e-13));
    assert!(close(d("exp(t)")[5], t.exp(), 1e-14));
    assert!(close(d("abs(t-1)")[1], -1.0, 0.0));
    assert!(close(d("sqrt(t)")[2], -0.25 * t.powf(-1.5), 1e-14));
    assert!(close(d("e^t")[3], t.exp(), 1e-14));
    assert!(close(d("2^t")[2], 2f64.powf(t) * 2f64.ln().powi(2), 1e-14));
    assert!(close(d("t^2.5")[2], 2.5 * 1.5 * t.powf(0.5), 1e-14));
    assert!(close(d("t^-2")[1], -2.0 / t.powi(3), 1e-14));
}

#[test]
fn finite_differences_agree_as_a_secondary_check() {
    // Eighth-order central differences for f' and f'' of a formula mixing most functions.
    let src = "tanh(t)*exp(-t^2/3) + atan(t)/(2+sin(t)) + sqrt(1+t^2)*ln(2+t)";
    let c = FormulaCurve::new(src, "t", (-1.0, 1.0)).expect("ok");
    let f = |t: f64| c.eval(t).x;
    let w1 = [4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0];
    let w2 = [8.0 / 5.0, -1.0 / 5.0, 8.0 / 315.0, -1.0 / 560.0];
    let h = 1e-2;
    for &t in &[-0.6, 0.1, 0.75] {
        let mut d1 = 0.0;
        let mut d2 = -205.0 / 72.0 * f(t);
        for (i, (a, b)) in w1.iter().zip(w2.iter()).enumerate() {
            let k = (i + 1) as f64;
            d1 += a * (f(t + k * h) - f(t - k * h));
            d2 += b * (f(t + k * h) + f(t - k * h));
        }
        d1 /= h;
        d2 /= h * h;
        let d = c.derivs(t, 2);
        assert!((d[1].x - d1).abs() < 1e-9, "{} vs {d1}", d[1].x);
        assert!((d[2].x - d2).abs() < 1e-7, "{} vs {d2}", d[2].x);
    }
}

#[test]
fn sources_either_side_of_the_semicolon_with_wide_spaces() {
    // U+2003 (3 bytes in UTF-8) and U+00A0 (2 bytes) are whitespace to the lexer: the ';' is at
    // character 10 but byte 13, so the sources must be cut at the character, not the byte.
    let f = "\u{a0}t*cos(t)\u{2003}; \u{2003}t*sin(t)\u{a0}";
    let (_, _, xs, ys) = parse_formula(f).expect("parses");
    let (left, right) = f.split_once(';').expect("one ';'");
    assert_eq!((xs.as_str(), ys.as_str()), (left.trim(), right.trim()));
    assert_eq!((xs.as_str(), ys.as_str()), ("t*cos(t)", "t*sin(t)"));
    let c = FormulaCurve::parse(f, "0, 1").expect("ok");
    assert_eq!((c.x_src(), c.y_src()), ("t*cos(t)", "t*sin(t)"));
    // An empty-looking part around the ';' keeps its real text ("(t)" with inner spaces).
    let (_, _, xs, ys) = parse_formula("( t );t").expect("parses");
    assert_eq!((xs.as_str(), ys.as_str()), ("( t )", "t"));
}

#[test]
fn spiral_from_the_issue() {
    let c = FormulaCurve::parse("t*cos(t); t*sin(t)", "pi/6, 2*pi").expect("ok");
    assert_eq!(c.domain(), (PI / 6.0, 2.0 * PI));
    assert_eq!(c.x_src(), "t*cos(t)");
    assert_eq!(c.y_src(), "t*sin(t)");
    assert_eq!(c.range_src(), Some("pi/6, 2*pi"));
    c.validate().expect("smooth");
    for &t in &[1.0, 3.0, 6.0] {
        let d = c.derivs(t, 6);
        for k in 0..7 {
            let kf = k as f64;
            let x = t * (t + kf * PI / 2.0).cos()
                + if k > 0 {
                    kf * (t + (kf - 1.0) * PI / 2.0).cos()
                } else {
                    0.0
                };
            let y = t * (t + kf * PI / 2.0).sin()
                + if k > 0 {
                    kf * (t + (kf - 1.0) * PI / 2.0).sin()
                } else {
                    0.0
                };
            assert!(
                close(d[k].x, x, 1e-13) && close(d[k].y, y, 1e-13),
                "order {k}"
            );
        }
        assert_eq!(c.eval(t), d[0]);
        assert_eq!(c.deriv(t), d[1]);
    }
}

// ---------------------------------------------------------------------------------------------
// Parser

fn p(s: &str) -> Expr {
    parse_expr(s).unwrap_or_else(|e| panic!("{s}: {e}"))
}

fn val(s: &str) -> f64 {
    parse_constant(s).unwrap_or_else(|e| panic!("{s}: {e}"))
}

#[test]
fn precedence_and_associativity() {
    assert_eq!(p("-t^2"), p("-(t^2)"));
    assert_ne!(p("-t^2"), p("(-t)^2"));
    assert_eq!(p("2^3^t"), p("2^(3^t)"));
    assert_eq!(p("t-1-2"), p("(t-1)-2"));
    assert_eq!(p("t/2/3"), p("(t/2)/3"));
    assert_eq!(p("1+2*t^3"), p("1+(2*(t^3))"));
    assert_eq!(p("2^-t"), p("2^(-t)"));
    assert_eq!(p("+t"), Expr::T);
    assert_eq!(p("--t"), Expr::Neg(Box::new(Expr::Neg(Box::new(Expr::T)))));
    assert_eq!(
        p("2*-t"),
        Expr::Bin(
            BinOp::Mul,
            Box::new(Expr::Num(2.0)),
            Box::new(Expr::Neg(Box::new(Expr::T)))
        )
    );
    assert_eq!(p("sin(t)^2"), p("(sin(t))^2"));
    assert_eq!(p("pi"), Expr::Const(Constant::Pi));
    assert_eq!(p("e^t"), p("(e)^(t)"));
    assert_eq!(p("  t\t*\n2 "), p("t*2"));
    assert_eq!(val("-2^2"), -4.0);
    assert_eq!(val("2^3^2"), 512.0);
    assert_eq!(val("-2^-2"), -0.25);
    assert_eq!(val("(-2)^2"), 4.0);
    assert_eq!(val("(-2)^3"), -8.0);
    assert_eq!(val("10-4-3"), 3.0);
    assert_eq!(val("64/4/2"), 8.0);
    assert_eq!(val("2+3*4^2/8"), 8.0);
    assert_eq!(val("-3*pi/4"), -3.0 * PI / 4.0);
    assert_eq!(val("2*pi"), 2.0 * PI);
    assert_eq!(val("e"), std::f64::consts::E);
    assert_eq!(val("abs(-3)+sqrt(16)"), 7.0);
}

#[test]
fn number_notations() {
    for (s, v) in [
        ("2", 2.0),
        ("2.", 2.0),
        (".5", 0.5),
        ("0.25", 0.25),
        ("1e-3", 1e-3),
        ("1.5E+2", 150.0),
        ("3E2", 300.0),
        ("2.e1", 20.0),
        (".5e1", 5.0),
        ("007", 7.0),
        ("1e308", 1e308),
    ] {
        assert_eq!(val(s), v, "{s}");
    }
    for (s, col) in [
        ("1e", 0),
        ("t+1e+", 2),
        (".", 0),
        ("2*1e999", 2),
        ("1.5E", 0),
    ] {
        let e = parse_expr(s).expect_err(s);
        assert_eq!(e.column, col, "{s}: {e}");
        assert!(
            matches!(e.kind, ParseErrorKind::BadNumber { .. }),
            "{s}: {e}"
        );
    }
    // "1.2.3" is the number 1.2 followed by the number .3.
    let e = parse_expr("1.2.3").expect_err("two numbers");
    assert_eq!(e.column, 3);
    assert!(e.to_string().contains("expected an operator"), "{e}");
}

#[test]
fn errors_name_their_position_and_what_was_expected() {
    // The brief's example: the ')' is missing where ';' stands (column 7).
    let e = parse_expr("t*cos(t; t").expect_err("unclosed");
    assert_eq!(e.column, 7);
    assert_eq!(e.to_string(), "expected ')' at column 7, found ';'");
    match FormulaCurve::parse("t*cos(t; t", "0, 1") {
        Err(FormulaError::Syntax { part, error }) => {
            assert_eq!(part, FormulaPart::Formula);
            assert_eq!(error.column, 7);
            assert!(error.to_string().starts_with("expected ')'"));
        }
        other => panic!("{other:?}"),
    }
    let cases: &[(&str, usize, &str)] = &[
        ("t*cos(t", 7, "expected ')' at column 7, found end of input"),
        ("sin t", 4, "expected '(' after 'sin' at column 4"),
        (
            "t +",
            3,
            "expected a number, 't', 'pi', 'e', a function or '(' at column 3",
        ),
        (
            "2t",
            1,
            "expected an operator or end of input at column 1, found 't'",
        ),
        ("t $ 2", 2, "unexpected character '$' at column 2"),
        ("foo(t)", 0, "unknown name 'foo' at column 0"),
        ("PI*t", 0, "did you mean 'pi'?"),
        ("log(t)", 0, "did you mean 'ln'?"),
        ("()", 1, "expected a number"),
        ("t*(2+", 5, "found end of input"),
        ("t·2", 1, "unexpected character '·' at column 1"),
        ("é+t", 0, "unexpected character 'é' at column 0"),
        ("(t))", 3, "found ')'"),
        ("", 0, "found end of input"),
    ];
    for &(src, col, msg) in cases {
        let e = parse_expr(src).expect_err(src);
        assert_eq!(e.column, col, "{src}: {e}");
        assert!(e.to_string().contains(msg), "{src}: '{e}' lacks '{msg}'");
    }
    // Formula-level: the separator and trailing text.
    let e = parse_formula("t*cos(t)").expect_err("no y");
    assert_eq!(e.column, 8);
    assert!(e.to_string().contains("';'"), "{e}");
    let e = parse_formula("t; t; t").expect_err("three parts");
    assert_eq!(e.column, 4);
    // Separate x and y texts report which one is wrong.
    match FormulaCurve::new("t", "sin(t", (0.0, 1.0)) {
        Err(FormulaError::Syntax { part, error }) => {
            assert_eq!(part, FormulaPart::Y);
            assert_eq!(error.column, 5);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn ranges() {
    let (a, b) = parse_range("pi/6, 2*pi").expect("ok");
    assert_eq!((a, b), (PI / 6.0, 2.0 * PI));
    assert_eq!(
        parse_range("-3*pi/4,3*pi/4").expect("ok"),
        (-3.0 * PI / 4.0, 3.0 * PI / 4.0)
    );
    match parse_range("t, 2") {
        Err(FormulaError::Syntax { part, error }) => {
            assert_eq!(part, FormulaPart::Range);
            assert_eq!(error.column, 0);
            assert_eq!(error.kind, ParseErrorKind::VariableInConstant);
        }
        other => panic!("{other:?}"),
    }
    match parse_range("1 2") {
        Err(FormulaError::Syntax { error, .. }) => {
            assert_eq!(error.column, 2);
            assert!(error.to_string().contains("','"));
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        parse_range("2, 1"),
        Err(FormulaError::BadRange { .. })
    ));
    assert!(matches!(
        parse_range("0, 1/0"),
        Err(FormulaError::BadRange { .. })
    ));
    assert!(matches!(
        parse_range("1, 1"),
        Err(FormulaError::BadRange { .. })
    ));
    assert!(FormulaCurve::new("t", "t", (0.0, f64::NAN)).is_err());
}

#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    let deep = format!("{}t{}", "(".repeat(100_000), ")".repeat(100_000));
    let e = parse_expr(&deep).expect_err("too deep");
    assert_eq!(e.kind, ParseErrorKind::TooDeep);
    let long_sum = vec!["t"; 10_000].join("+");
    assert_eq!(
        parse_expr(&long_sum).expect_err("too deep").kind,
        ParseErrorKind::TooDeep
    );
    let minus = format!("{}t", "-".repeat(100_000));
    assert_eq!(
        parse_expr(&minus).expect_err("too deep").kind,
        ParseErrorKind::TooDeep
    );
    // Moderate depth is fine.
    let ok = vec!["t"; 150].join("+");
    assert!(parse_expr(&ok).is_ok());
}

// ---------------------------------------------------------------------------------------------
// Validation, robustness, serde

#[test]
fn validate_reports_the_offending_parameter() {
    let c = FormulaCurve::parse("sqrt(t); t", "0, 1").expect("parses");
    match c.validate() {
        Err(FormulaError::NonFinite {
            t,
            coordinate,
            order,
            ..
        }) => {
            assert_eq!((t, coordinate, order), (0.0, 'x', 1));
        }
        other => panic!("{other:?}"),
    }
    let c = FormulaCurve::parse("t; ln(t)", "-1, 1").expect("parses");
    let e = c.validate().expect_err("ln of negative");
    assert!(matches!(e, FormulaError::NonFinite { t, coordinate: 'y', order: 0, .. } if t == -1.0));
    assert!(e.to_string().contains("y(t) is NaN at t = -1"), "{e}");
    let c = FormulaCurve::parse("1/(t-0.5); t", "0, 1").expect("parses");
    let e = c.validate().expect_err("pole at a sample");
    assert!(
        matches!(e, FormulaError::NonFinite { t, .. } if t == 0.5),
        "{e}"
    );
    let c = FormulaCurve::parse("asin(t); t", "-1, 1").expect("parses");
    assert!(c.validate().is_err());
    // abs(t) has a corner at 0: the first derivative is NaN there.
    let c = FormulaCurve::parse("abs(t); t^2", "-1, 1").expect("parses");
    match c.validate() {
        Err(FormulaError::NonFinite { t, order, .. }) => assert_eq!((t, order), (0.0, 1)),
        other => panic!("{other:?}"),
    }
    // Smooth formulas pass; so does abs where it is smooth.
    for (f, r) in [
        ("cos(t); sin(t)", "0, 2*pi"),
        ("abs(t-2); t^3", "-1, 1"),
        ("t^t; ln(t)", "0.1, 3"),
        ("tan(t); acos(t/2)", "-1, 1"),
    ] {
        FormulaCurve::parse(f, r)
            .expect("parses")
            .validate()
            .expect(f);
    }
    // The conversion into the core error type keeps the message.
    let g: conica::geom::GeomError = c.validate().expect_err("corner").into();
    assert!(matches!(g, conica::geom::GeomError::NonFinite(_)));
}

#[test]
fn derivs_never_panic() {
    let c = FormulaCurve::parse("ln(t)/sqrt(t) + asin(t)^t; 1/t", "0.1, 0.9").expect("ok");
    for &t in &[
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0,
        -1.0,
        1e308,
        -0.0,
    ] {
        for order in 0..=6 {
            let _ = c.derivs(t, order);
        }
    }
}

#[test]
fn serde_round_trip_reparses() {
    let c = FormulaCurve::parse("t*cos(t); t*sin(t)", "pi/6, 2*pi").expect("ok");
    let s = serde_json::to_string(&c).expect("serialise");
    assert!(s.contains("t*cos(t)") && s.contains("pi/6"), "{s}");
    let d: FormulaCurve = serde_json::from_str(&s).expect("deserialise");
    assert_eq!(c, d);
    assert_eq!(c.derivs(2.0, 6), d.derivs(2.0, 6));
    let broken = r#"{"x":"t*cos(t","y":"t","range":[0.0,1.0]}"#;
    let err = serde_json::from_str::<FormulaCurve>(broken).expect_err("broken");
    assert!(err.to_string().contains("expected ')'"), "{err}");
    let bad_range = r#"{"x":"t","y":"t","range":[1.0,0.0]}"#;
    assert!(serde_json::from_str::<FormulaCurve>(bad_range).is_err());
}

#[test]
fn jets_are_usable_directly() {
    let c = FormulaCurve::new("t^3", "exp(2*t)", (0.0, 1.0)).expect("ok");
    let (x, y) = c.jets(0.5);
    assert_eq!(x.c[..4], [0.125, 0.75, 1.5, 1.0]);
    assert!(close(y.derivative(3), 8.0 * 1f64.exp(), 1e-15));
    let j = Jet::variable(0.5);
    assert_eq!(j.powi(3).c[..4], [0.125, 0.75, 1.5, 1.0]);
}

// ---------------------------------------------------------------------------------------------
// Property tests

fn same(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

fn expr_strategy() -> impl Strategy<Value = Expr> {
    let leaf = prop_oneof![
        (0.0f64..10.0).prop_map(Expr::Num),
        prop::sample::select(vec![0.5, 1.0, 2.0, 3.0, 1e-3, 1.5e5, 0.1]).prop_map(Expr::Num),
        Just(Expr::Const(Constant::Pi)),
        Just(Expr::Const(Constant::E)),
        Just(Expr::T),
        Just(Expr::T),
    ];
    leaf.prop_recursive(6, 48, 2, |inner| {
        prop_oneof![
            inner.clone().prop_map(|a| Expr::Neg(Box::new(a))),
            (
                prop::sample::select(vec![
                    BinOp::Add,
                    BinOp::Sub,
                    BinOp::Mul,
                    BinOp::Div,
                    BinOp::Pow
                ]),
                inner.clone(),
                inner.clone()
            )
                .prop_map(|(op, a, b)| Expr::Bin(op, Box::new(a), Box::new(b))),
            (prop::sample::select(Func::ALL.to_vec()), inner)
                .prop_map(|(f, a)| Expr::Call(f, Box::new(a))),
        ]
    })
}

/// Text made of the formula language's own tokens (reaches deep into the parser).
fn token_soup() -> impl Strategy<Value = String> {
    prop::collection::vec(
        prop::sample::select(vec![
            "t", "(", ")", "+", "-", "*", "/", "^", ";", ",", " ", "sin", "sqrt", "ln", "abs",
            "pi", "e", "2", ".5", "1e-3", "1e", "E", "0", "x", "@",
        ]),
        0..40,
    )
    .prop_map(|v| v.concat())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn random_ascii_never_panics(s in "[ -~]{0,60}", t in -5.0f64..5.0) {
        let _ = parse_expr(&s);
        let _ = parse_constant(&s);
        let _ = parse_range(&s);
        if let Ok(c) = FormulaCurve::parse(&s, "0, 1") {
            let _ = c.derivs(t, 6);
            let _ = c.validate_with(5, 6);
        }
    }

    #[test]
    fn token_soup_never_panics(s in token_soup(), t in -5.0f64..5.0) {
        if let Ok(e) = parse_expr(&s) {
            let _ = e.eval(t);
            let _ = e.eval(Jet::variable(t));
        }
        let _ = parse_range(&s);
        if let Ok(c) = FormulaCurve::parse(&s, "-1, 1") {
            let _ = c.derivs(t, 6);
            let _ = c.derivs(t, 0);
        }
    }

    #[test]
    fn printed_trees_parse_back_and_evaluate_identically(e in expr_strategy(), t in -3.0f64..3.0) {
        let text = e.to_string();
        let back = parse_expr(&text).map_err(|err| TestCaseError::fail(format!("{text}: {err}")))?;
        let (a, b) = (e.eval(t), back.eval(t));
        prop_assert!(same(a, b), "{text}: {a} vs {b}");
        let (ja, jb) = (e.eval(Jet::variable(t)), back.eval(Jet::variable(t)));
        for k in 0..7 {
            prop_assert!(same(ja.c[k], jb.c[k]), "{text}: c{k} {} vs {}", ja.c[k], jb.c[k]);
        }
        // The compiled curve (folded, shared) agrees with the tree walk on values, and on
        // derivatives wherever the tree walk's are finite.
        let c = FormulaCurve::new(&text, &text, (-3.0, 3.0))
            .map_err(|err| TestCaseError::fail(format!("{text}: {err}")))?;
        let v = c.derivs(t, 0)[0];
        prop_assert!(same(v.x, a) && same(v.y, a), "{text}: compiled {} vs tree {a}", v.x);
        let (cx, _) = c.jets(t);
        prop_assert!(same(cx.c[0], ja.c[0]), "{text}: jet value {} vs {}", cx.c[0], ja.c[0]);
        if ja.is_finite() {
            for k in 0..7 {
                prop_assert!(same(cx.c[k], ja.c[k]), "{text}: c{k} {} vs {}", cx.c[k], ja.c[k]);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Formula curves feed the invariants (exact jets make 5th-order quantities usable).

#[test]
fn formula_curves_feed_the_affine_invariants() {
    use conica::geom::critical::inflections;
    use conica::geom::invariants::{affine_arc_length, affine_curvature, affine_curvature_dr};
    // Ellipse (a cos t, b sin t): det(f', f'') = ab, so φ = (ab)^(1/3), k = (ab)^(−2/3),
    // dk/dr = 0 and the affine length over a period is 2π (ab)^(1/3).
    let (a, b) = (3.0f64, 2.0f64);
    let c = FormulaCurve::parse("3*cos(t); 2*sin(t)", "0, 2*pi").expect("ok");
    for k in 0..12 {
        let t = 0.1 + k as f64 * 0.5;
        let kk = affine_curvature(&c, t);
        assert!(
            close(kk, (a * b).powf(-2.0 / 3.0), 1e-12),
            "t = {t}: k = {kk}"
        );
        assert!(affine_curvature_dr(&c, t).abs() < 1e-10);
    }
    let len = affine_arc_length(&c, 0.0, 2.0 * PI, 1e-12);
    assert!(close(len, 2.0 * PI * (a * b).cbrt(), 1e-11), "{len}");
    // A parabola has k ≡ 0.
    let p = FormulaCurve::parse("t; t^2/2 + t", "-2, 2").expect("ok");
    assert!(affine_curvature(&p, 0.7).abs() < 1e-12);
    // (t, t³ − t): det(f', f'') = 6t, one inflection at t = 0.
    let s = FormulaCurve::parse("t; t^3 - t", "-1, 1.5").expect("ok");
    let infl = inflections(&s);
    assert_eq!(infl.len(), 1, "{infl:?}");
    assert!(infl[0].abs() < 1e-9);
}
