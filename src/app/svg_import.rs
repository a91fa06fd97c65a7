//! SVG import: every `path`, `rect` (with rx/ry), `circle`, `ellipse`, `line`, `polyline` and
//! `polygon`, through nested `g`/`a`/`svg`/`switch`, `use` (x/y, `href` and `xlink:href`, symbols),
//! every form of `transform`, `viewBox` with `preserveAspectRatio`, and lengths in px, mm, cm, in,
//! pt, pc, em, ex and %. Each subpath becomes one [`CurveItem`] holding a [`Path`] (closed where
//! the subpath ends with `z`).
//!
//! Coordinates: by default the document is in the user units of the root `<svg>` (the numbers of
//! the file, `viewBox` not applied) with y pointing up, i.e. a document point is (x, −y) of the
//! SVG user space; [`ImportOptions`] chooses CSS pixels (root viewBox → width/height applied) and
//! whether to flip y. [`super::svg_export`] uses the same convention, so SVG → document → SVG
//! keeps every number.
//!
//! Elliptical arcs (and circles, ellipses, rounded rect corners) become cubic Béziers, the
//! number per arc chosen from the error bound of the standard cubic arc: a cubic with handles
//! h = 4/3·tan(β/4) on a unit-circle arc of angle β deviates radially by at most
//! e(β) = (2/27)·sin⁶(β/4)/cos²(β/4) (Goldapp 1991); the affine image of the unit circle under
//! the arc's matrix R(φ)·diag(rx, ry) followed by the element's transform T deviates by at most
//! ‖T‖·max(rx, ry)·e(β), and n pieces are used with that ≤ the tolerance
//! ([`ImportOptions::arc_tolerance`] × the drawing's size, default 1e-6). The report says so.
//!
//! What is not geometry (text, images, gradients, filters, metadata, editor data…) is listed in
//! the [`ImportReport`], never silently dropped. Malformed path data is handled as the SVG
//! specification says: everything up to the error is drawn (imported) and the error is reported
//! with its line and column.

use std::collections::HashMap;
use std::fmt;
use std::str::FromStr;

use glam::{DAffine2, DMat2, DVec2};

use super::document::{CurveItem, Document};
use crate::geom::Bezier;
use crate::geom::path::Path;

const SVG_NS: &str = "http://www.w3.org/2000/svg";
const XLINK_NS: &str = "http://www.w3.org/1999/xlink";

/// Default arc-to-cubic tolerance, relative to the drawing's size (diagonal of the root viewport).
pub const DEFAULT_ARC_TOLERANCE: f64 = 1e-6;

/// Most cubics for one elliptical arc (reached only for absurd tolerances).
const MAX_CUBICS_PER_ARC: usize = 1024;

/// Deepest nesting of `use` references (a cycle is detected before this).
const MAX_USE_DEPTH: usize = 32;

/// Which coordinates the document gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ImportSpace {
    /// User units of the root `<svg>` (its `viewBox` is not applied).
    #[default]
    UserUnits,
    /// CSS pixels: the root `viewBox` is mapped onto `width`×`height`.
    Pixels,
}

/// Import options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImportOptions {
    /// Coordinates of the document.
    pub space: ImportSpace,
    /// Map SVG's y-down to the document's y-up: a point (x, y) becomes (x, −y).
    pub flip_y: bool,
    /// Arc-to-cubic tolerance relative to the drawing's size.
    pub arc_tolerance: f64,
    /// Keep elliptical arcs exact: each becomes a formula curve c + N·(cos t, sin t) (consecutive
    /// arcs of one ellipse, such as a `circle`, are joined into one), and the subpath is split
    /// around it. Otherwise (default) arcs become cubics within `arc_tolerance`.
    pub exact_arcs: bool,
}

impl Default for ImportOptions {
    fn default() -> Self {
        Self {
            space: ImportSpace::UserUnits,
            flip_y: true,
            arc_tolerance: DEFAULT_ARC_TOLERANCE,
            exact_arcs: false,
        }
    }
}

/// One thing that was not imported (or only partly).
#[derive(Debug, Clone, PartialEq)]
pub struct Skipped {
    /// Element name (`text`, `path`, `inkscape:namedview`, …).
    pub element: String,
    /// Its `id`, where it has one.
    pub id: Option<String>,
    /// Why.
    pub reason: String,
}

/// What the import did besides producing curves.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ImportReport {
    /// Elements (and parts of elements) that were not imported, with the reason.
    pub skipped: Vec<Skipped>,
    /// General notes (arc conversion, assumed units, …).
    pub notes: Vec<String>,
    /// Elliptical arcs (including circles, ellipses and rounded corners) converted to cubics.
    pub arcs_converted: usize,
    /// Cubics produced by those arcs.
    pub arc_cubics: usize,
    /// The absolute tolerance (document units) used for the arc conversion.
    pub arc_tolerance_abs: f64,
    /// The drawing size that tolerance is relative to (document units).
    pub drawing_size: f64,
    /// Root viewport in CSS pixels (width, height), where the file states or implies it.
    pub viewport_px: Option<(f64, f64)>,
    /// Root `viewBox` (x, y, width, height) in user units, where present.
    pub view_box: Option<[f64; 4]>,
}

impl ImportReport {
    fn skip(&mut self, element: &str, id: Option<&str>, reason: impl Into<String>) {
        self.skipped.push(Skipped {
            element: element.to_string(),
            id: id.map(str::to_string),
            reason: reason.into(),
        });
    }
}

impl fmt::Display for ImportReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for n in &self.notes {
            writeln!(f, "note: {n}")?;
        }
        for s in &self.skipped {
            match &s.id {
                Some(id) => writeln!(f, "skipped <{}> id=\"{}\": {}", s.element, id, s.reason)?,
                None => writeln!(f, "skipped <{}>: {}", s.element, s.reason)?,
            }
        }
        Ok(())
    }
}

/// A document read from SVG, with its report.
#[derive(Debug, Clone, PartialEq)]
pub struct SvgImport {
    /// The curves (one per subpath), default settings, a view fitted to the curves.
    pub document: Document,
    /// What was skipped and how arcs were converted.
    pub report: ImportReport,
}

/// Errors that stop the whole import.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SvgImportError {
    /// Not well-formed XML.
    #[error("not well-formed XML: {0}")]
    Xml(String),
    /// The root element is not `<svg>` in the SVG namespace.
    #[error("the root element is <{0}>, not <svg> (in the SVG namespace)")]
    NotSvg(String),
    /// The file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The OS error.
        message: String,
    },
}

// ---------------------------------------------------------------------------------------------
// Path data
// ---------------------------------------------------------------------------------------------

/// One segment of a subpath in absolute coordinates (the start is the previous end point).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathSeg {
    /// Line to the point.
    Line(DVec2),
    /// Quadratic Bézier (control, end).
    Quad(DVec2, DVec2),
    /// Cubic Bézier (control 1, control 2, end).
    Cubic(DVec2, DVec2, DVec2),
    /// Elliptical arc as written (radii as given, flags already normalised to bool).
    Arc {
        /// (rx, ry) as written (signs included).
        radii: DVec2,
        /// x-axis-rotation in degrees.
        rotation_deg: f64,
        /// large-arc-flag.
        large_arc: bool,
        /// sweep-flag.
        sweep: bool,
        /// End point.
        to: DVec2,
    },
}

impl PathSeg {
    /// Whether every number of the segment is finite (relative coordinates can overflow).
    pub fn is_finite(&self) -> bool {
        match *self {
            PathSeg::Line(p) => p.is_finite(),
            PathSeg::Quad(a, p) => a.is_finite() && p.is_finite(),
            PathSeg::Cubic(a, b, p) => a.is_finite() && b.is_finite() && p.is_finite(),
            PathSeg::Arc {
                radii,
                rotation_deg,
                to,
                ..
            } => radii.is_finite() && rotation_deg.is_finite() && to.is_finite(),
        }
    }

    /// The end point.
    pub fn end(&self) -> DVec2 {
        match *self {
            PathSeg::Line(p) | PathSeg::Quad(_, p) | PathSeg::Cubic(_, _, p) => p,
            PathSeg::Arc { to, .. } => to,
        }
    }
}

/// One subpath: a start point, segments, closed or not.
#[derive(Debug, Clone, PartialEq)]
pub struct Subpath {
    /// The moveto point.
    pub start: DVec2,
    /// Segments in order (a `z` whose current point differs from the start adds a [`PathSeg::Line`]).
    pub segments: Vec<PathSeg>,
    /// Ended with `z`.
    pub closed: bool,
}

/// A path-data syntax error: where and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("path data error at line {line}, column {column} (byte {offset}): {message}")]
pub struct PathDataError {
    /// Byte offset into the attribute value.
    pub offset: usize,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (characters).
    pub column: usize,
    /// What was expected or found.
    pub message: String,
}

/// Parsed path data: everything before the first error, and the error.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ParsedPathData {
    /// Subpaths (a lone moveto gives a subpath with no segments).
    pub subpaths: Vec<Subpath>,
    /// The first error; parsing stops there (SVG: render up to the error).
    pub error: Option<PathDataError>,
    /// Arc flags that were neither 0 nor 1 (each treated as 1).
    pub out_of_range_flags: usize,
}

struct Lexer<'a> {
    s: &'a [u8],
    src: &'a str,
    i: usize,
}

fn is_wsp(c: u8) -> bool {
    matches!(c, b' ' | b'\t' | b'\n' | b'\r' | 0x0c)
}

impl<'a> Lexer<'a> {
    fn skip_wsp(&mut self) {
        while self.i < self.s.len() && is_wsp(self.s[self.i]) {
            self.i += 1;
        }
    }

    /// Skips whitespace and at most one comma (with whitespace after it).
    fn skip_comma_wsp(&mut self) {
        self.skip_wsp();
        if self.peek() == Some(b',') {
            self.i += 1;
            self.skip_wsp();
        }
    }

    fn peek(&self) -> Option<u8> {
        self.s.get(self.i).copied()
    }

    fn error(&self, at: usize, message: impl Into<String>) -> PathDataError {
        let before = &self.src[..at.min(self.src.len())];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |k| k + 1);
        let column = self.src[line_start..at.min(self.src.len())].chars().count() + 1;
        PathDataError {
            offset: at,
            line,
            column,
            message: message.into(),
        }
    }

    fn found(&self) -> String {
        match self.src[self.i.min(self.src.len())..].chars().next() {
            Some(c) => format!("'{c}'"),
            None => "the end".to_string(),
        }
    }

    /// Does a number start here (sign, digit or point)?
    fn number_starts(&self) -> bool {
        matches!(self.peek(), Some(b'+' | b'-' | b'.' | b'0'..=b'9'))
    }

    /// An SVG number: sign? (digits ('.' digits?)? | '.' digits) (('e'|'E') sign? digits)?
    fn number(&mut self) -> Result<f64, PathDataError> {
        let start = self.i;
        let s = self.s;
        let mut j = self.i;
        if j < s.len() && (s[j] == b'+' || s[j] == b'-') {
            j += 1;
        }
        let int_start = j;
        while j < s.len() && s[j].is_ascii_digit() {
            j += 1;
        }
        let mut mantissa_digits = j - int_start;
        if j < s.len() && s[j] == b'.' {
            let k = j + 1;
            let mut m = k;
            while m < s.len() && s[m].is_ascii_digit() {
                m += 1;
            }
            mantissa_digits += m - k;
            if mantissa_digits > 0 {
                j = m;
            }
        }
        if mantissa_digits == 0 {
            return Err(self.error(start, format!("expected a number, found {}", self.found())));
        }
        if j < s.len() && (s[j] == b'e' || s[j] == b'E') {
            let mut k = j + 1;
            if k < s.len() && (s[k] == b'+' || s[k] == b'-') {
                k += 1;
            }
            let ds = k;
            while k < s.len() && s[k].is_ascii_digit() {
                k += 1;
            }
            if k > ds {
                j = k;
            }
        }
        let text = &self.src[start..j];
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => {
                self.i = j;
                Ok(v)
            }
            _ => Err(self.error(start, format!("number {text} is out of range"))),
        }
    }

    /// An arc flag: '0' or '1' (one character, so "11" is two flags); any other number is read
    /// whole and treated as 1 when nonzero (SVG 1.1 F.6.2, out-of-range parameters).
    fn flag(&mut self, out_of_range: &mut usize) -> Result<bool, PathDataError> {
        match self.peek() {
            Some(b'0') => {
                self.i += 1;
                Ok(false)
            }
            Some(b'1') => {
                self.i += 1;
                Ok(true)
            }
            _ if self.number_starts() => {
                let v = self.number()?;
                *out_of_range += 1;
                Ok(v != 0.0)
            }
            _ => Err(self.error(
                self.i,
                format!("expected an arc flag, found {}", self.found()),
            )),
        }
    }
}

/// Parses SVG path data (the `d` attribute): every command, absolute and relative, implicit
/// repetition (after `M`/`m` as `L`/`l`), `H`/`V`, `S`/`T` reflection, `A` with compact flags,
/// `z` followed by a command other than a moveto (the next subpath starts at the closed one's
/// start). Stops at the first error and returns what parsed before it.
pub fn parse_path_data(d: &str) -> ParsedPathData {
    let mut lx = Lexer {
        s: d.as_bytes(),
        src: d,
        i: 0,
    };
    let mut out = ParsedPathData::default();
    let mut cur = DVec2::ZERO;
    let mut sub: Option<Subpath> = None;
    // Last control point of a C/S (for S) or Q/T (for T).
    let mut last_cubic_ctrl: Option<DVec2> = None;
    let mut last_quad_ctrl: Option<DVec2> = None;
    let mut cmd: Option<u8> = None;
    let mut first = true;
    let mut after_close = false;

    macro_rules! fail {
        ($e:expr) => {{
            out.error = Some($e);
            break;
        }};
    }

    lx.skip_wsp();
    loop {
        lx.skip_wsp();
        let Some(c) = lx.peek() else { break };
        let this: u8;
        if c.is_ascii_alphabetic() {
            if !b"MmLlHhVvCcSsQqTtAaZz".contains(&c) {
                fail!(lx.error(lx.i, format!("unknown command '{}'", c as char)));
            }
            if first && c != b'M' && c != b'm' {
                fail!(lx.error(lx.i, "path data must start with a moveto (M or m)"));
            }
            lx.i += 1;
            this = c;
        } else if lx.number_starts() {
            // Implicit repetition of the previous command.
            match cmd {
                None => fail!(lx.error(lx.i, "path data must start with a moveto (M or m)")),
                Some(b'Z' | b'z') => {
                    fail!(lx.error(lx.i, "a number cannot follow closepath (z)"))
                }
                Some(b'M') => this = b'L',
                Some(b'm') => this = b'l',
                Some(p) => this = p,
            }
        } else {
            fail!(lx.error(
                lx.i,
                format!("expected a command or a number, found {}", lx.found())
            ));
        }
        first = false;
        let rel = this.is_ascii_lowercase();
        let base = if rel { cur } else { DVec2::ZERO };
        let upper = this.to_ascii_uppercase();

        // A drawing command right after z starts a new subpath at the closed one's start.
        if upper != b'M' && upper != b'Z' && after_close {
            sub = Some(Subpath {
                start: cur,
                segments: Vec::new(),
                closed: false,
            });
        }
        after_close = false;

        macro_rules! num {
            () => {{
                lx.skip_wsp();
                match lx.number() {
                    Ok(v) => {
                        lx.skip_comma_wsp();
                        v
                    }
                    Err(e) => fail!(e),
                }
            }};
        }
        macro_rules! pt {
            () => {{
                let x = num!();
                let y = num!();
                DVec2::new(x, y)
            }};
        }

        let mut seg: Option<PathSeg> = None;
        let mut new_cubic_ctrl = None;
        let mut new_quad_ctrl = None;
        match upper {
            b'M' => {
                let p = base + pt!();
                if !p.is_finite() {
                    fail!(lx.error(lx.i, "coordinate out of range (overflows f64)"));
                }
                if let Some(s) = sub.take() {
                    out.subpaths.push(s);
                }
                sub = Some(Subpath {
                    start: p,
                    segments: Vec::new(),
                    closed: false,
                });
                cur = p;
            }
            b'Z' => {
                lx.skip_comma_wsp();
                if let Some(mut s) = sub.take() {
                    if cur != s.start {
                        s.segments.push(PathSeg::Line(s.start));
                    }
                    s.closed = true;
                    cur = s.start;
                    out.subpaths.push(s);
                }
                after_close = true;
            }
            b'L' => seg = Some(PathSeg::Line(base + pt!())),
            b'H' => {
                let x = num!();
                let x = if rel { cur.x + x } else { x };
                seg = Some(PathSeg::Line(DVec2::new(x, cur.y)));
            }
            b'V' => {
                let y = num!();
                let y = if rel { cur.y + y } else { y };
                seg = Some(PathSeg::Line(DVec2::new(cur.x, y)));
            }
            b'C' => {
                let c1 = base + pt!();
                let c2 = base + pt!();
                let p = base + pt!();
                new_cubic_ctrl = Some(c2);
                seg = Some(PathSeg::Cubic(c1, c2, p));
            }
            b'S' => {
                let c1 = match last_cubic_ctrl {
                    Some(c) => 2.0 * cur - c,
                    None => cur,
                };
                let c2 = base + pt!();
                let p = base + pt!();
                new_cubic_ctrl = Some(c2);
                seg = Some(PathSeg::Cubic(c1, c2, p));
            }
            b'Q' => {
                let c = base + pt!();
                let p = base + pt!();
                new_quad_ctrl = Some(c);
                seg = Some(PathSeg::Quad(c, p));
            }
            b'T' => {
                let c = match last_quad_ctrl {
                    Some(c) => 2.0 * cur - c,
                    None => cur,
                };
                let p = base + pt!();
                new_quad_ctrl = Some(c);
                seg = Some(PathSeg::Quad(c, p));
            }
            b'A' => {
                let rx = num!();
                let ry = num!();
                let rot = num!();
                let large = match lx.flag(&mut out.out_of_range_flags) {
                    Ok(f) => f,
                    Err(e) => fail!(e),
                };
                lx.skip_comma_wsp();
                let sweep = match lx.flag(&mut out.out_of_range_flags) {
                    Ok(f) => f,
                    Err(e) => fail!(e),
                };
                lx.skip_comma_wsp();
                let p = base + pt!();
                seg = Some(PathSeg::Arc {
                    radii: DVec2::new(rx, ry),
                    rotation_deg: rot,
                    large_arc: large,
                    sweep,
                    to: p,
                });
            }
            _ => fail!(lx.error(lx.i, "internal: unknown command")),
        }
        if let Some(sg) = &seg
            && !sg.is_finite()
        {
            fail!(lx.error(lx.i, "coordinate out of range (overflows f64)"));
        }
        last_cubic_ctrl = new_cubic_ctrl;
        last_quad_ctrl = new_quad_ctrl;
        if let Some(sg) = seg {
            cur = sg.end();
            if let Some(s) = sub.as_mut() {
                s.segments.push(sg);
            }
        }
        cmd = Some(this);
    }
    if let Some(s) = sub.take() {
        out.subpaths.push(s);
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Arcs
// ---------------------------------------------------------------------------------------------

/// Radial error bound of the standard cubic approximation of a unit-circle arc of angle β:
/// e(β) = (2/27)·sin⁶(β/4)/cos²(β/4) (Goldapp 1991).
pub fn cubic_arc_error(beta: f64) -> f64 {
    let q = beta.abs() / 4.0;
    2.0 / 27.0 * q.sin().powi(6) / (q.cos() * q.cos())
}

/// An SVG elliptical arc in the centre parametrisation relative to its start point:
/// p(θ) = c + M·(cos θ, sin θ), M = R(φ)·diag(rx, ry), θ from `theta1` to `theta1 + dtheta`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CenterArc {
    /// R(φ)·diag(rx, ry) with the corrected radii.
    pub m: DMat2,
    /// Start angle.
    pub theta1: f64,
    /// Signed sweep.
    pub dtheta: f64,
    /// Corrected radii (rx, ry) ≥ 0.
    pub radii: DVec2,
}

/// What an SVG arc command is, after the specification's out-of-range handling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ArcKind {
    /// Identical end points: the segment is omitted.
    Omitted,
    /// A zero radius: a straight line.
    Line,
    /// A proper arc.
    Arc(CenterArc),
}

/// Endpoint → centre conversion (SVG 1.1 implementation notes F.6.5, with F.6.6's radius
/// correction: radii too small are scaled up by √Λ, Λ = x1'²/rx² + y1'²/ry²). Written in the
/// scaled quantities ax = x1'/rx, ay = y1'/ry so that huge radii neither overflow nor cancel:
/// the minor sweep is 2·asin(√Λ), the start angle that of (ax − k·ay, ay + k·ax) with
/// k = ±√((1 − Λ)/Λ).
pub fn arc_to_center(
    p1: DVec2,
    p2: DVec2,
    radii: DVec2,
    rotation_deg: f64,
    large_arc: bool,
    sweep: bool,
) -> ArcKind {
    if p1 == p2 {
        return ArcKind::Omitted;
    }
    let mut rx = radii.x.abs();
    let mut ry = radii.y.abs();
    if rx == 0.0 || ry == 0.0 || !rx.is_finite() || !ry.is_finite() {
        return ArcKind::Line;
    }
    let phi = rotation_deg.rem_euclid(360.0).to_radians();
    let (s, c) = phi.sin_cos();
    let h = (p1 - p2) * 0.5;
    let x1 = c * h.x + s * h.y;
    let y1 = -s * h.x + c * h.y;
    let mut ax = x1 / rx;
    let mut ay = y1 / ry;
    let lambda = ax * ax + ay * ay;
    if lambda.is_nan() || lambda <= 0.0 || !lambda.is_finite() {
        return ArcKind::Line;
    }
    let mut k = 0.0;
    if lambda >= 1.0 {
        let r = lambda.sqrt();
        rx *= r;
        ry *= r;
        ax /= r;
        ay /= r;
    } else {
        k = ((1.0 - lambda) / lambda).sqrt();
        if large_arc == sweep {
            k = -k;
        }
    }
    let minor = 2.0 * lambda.min(1.0).sqrt().asin();
    let mut dtheta = if large_arc {
        2.0 * std::f64::consts::PI - minor
    } else {
        minor
    };
    if !sweep {
        dtheta = -dtheta;
    }
    let u = DVec2::new(ax - k * ay, ay + k * ax);
    let theta1 = u.y.atan2(u.x);
    let m = DMat2::from_cols(DVec2::new(c * rx, s * rx), DVec2::new(-s * ry, c * ry));
    if !rx.is_finite() || !ry.is_finite() {
        return ArcKind::Line;
    }
    ArcKind::Arc(CenterArc {
        m,
        theta1,
        dtheta,
        radii: DVec2::new(rx, ry),
    })
}

/// Number of cubics for an arc of sweep `dtheta` with largest radius `r` (times the transform
/// norm `scale`) so that `scale·r·e(|dtheta|/n) ≤ tol`; at least one per quarter turn.
pub fn cubics_for_arc(dtheta: f64, r: f64, scale: f64, tol: f64) -> usize {
    let a = dtheta.abs();
    // (the 1e-9 keeps a quarter turn that rounding made a hair longer at one piece)
    let mut n = ((a / std::f64::consts::FRAC_PI_2 - 1e-9).ceil() as usize).max(1);
    while n < MAX_CUBICS_PER_ARC && scale * r * cubic_arc_error(a / n as f64) > tol {
        n += 1;
    }
    n
}

/// The cubics of an arc from `p1` to `p2` (end points exact), `n` pieces. Points are computed
/// relative to `p1` with the identities cos θ − cos θ1 = −2 sin((θ+θ1)/2) sin((θ−θ1)/2),
/// sin θ − sin θ1 = 2 cos((θ+θ1)/2) sin((θ−θ1)/2), so that no huge centre is subtracted.
pub fn arc_cubics(p1: DVec2, p2: DVec2, arc: &CenterArc, n: usize) -> Vec<[DVec2; 4]> {
    let n = n.max(1);
    let beta = arc.dtheta / n as f64;
    let hk = 4.0 / 3.0 * (beta / 4.0).tan();
    let t1 = arc.theta1;
    let point = |th: f64| -> DVec2 {
        let sm = (th + t1) * 0.5;
        let sd = ((th - t1) * 0.5).sin();
        p1 + arc.m * DVec2::new(-2.0 * sm.sin() * sd, 2.0 * sm.cos() * sd)
    };
    let tangent = |th: f64| -> DVec2 { arc.m * DVec2::new(-th.sin(), th.cos()) };
    let mut out = Vec::with_capacity(n);
    let mut a = p1;
    for i in 0..n {
        let ta = t1 + beta * i as f64;
        let tb = t1 + beta * (i + 1) as f64;
        let b = if i + 1 == n { p2 } else { point(tb) };
        let c1 = a + tangent(ta) * hk;
        let c2 = b - tangent(tb) * hk;
        out.push([a, c1, c2, b]);
        a = b;
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Lengths, transforms, viewports
// ---------------------------------------------------------------------------------------------

/// CSS pixels per unit (px, in, cm, mm, pt, pc); em and ex assume a 16 px font.
fn unit_px(u: svgtypes::LengthUnit) -> Option<f64> {
    use svgtypes::LengthUnit as U;
    Some(match u {
        U::None | U::Px => 1.0,
        U::In => 96.0,
        U::Cm => 96.0 / 2.54,
        U::Mm => 96.0 / 25.4,
        U::Pt => 4.0 / 3.0,
        U::Pc => 16.0,
        U::Em => 16.0,
        U::Ex => 8.0,
        U::Percent => return None,
    })
}

#[derive(Clone, Copy)]
enum Axis {
    X,
    Y,
    Other,
}

/// Largest singular value of the linear part (how much the map can stretch a length).
fn map_norm(m: &DAffine2) -> f64 {
    let a = m.matrix2;
    let (p, q, r, s) = (a.x_axis.x, a.y_axis.x, a.x_axis.y, a.y_axis.y);
    let t = p * p + q * q + r * r + s * s;
    let d = p * s - q * r;
    let disc = (t * t - 4.0 * d * d).max(0.0).sqrt();
    ((t + disc) * 0.5).sqrt()
}

fn svg_transform(t: svgtypes::Transform) -> DAffine2 {
    DAffine2::from_cols_array(&[t.a, t.b, t.c, t.d, t.e, t.f])
}

/// The viewBox → viewport map of `preserveAspectRatio` (SVG 1.1 §7.8).
fn viewbox_map(
    vb: [f64; 4],
    par: svgtypes::AspectRatio,
    x: f64,
    y: f64,
    w: f64,
    h: f64,
) -> DAffine2 {
    use svgtypes::Align as A;
    let sx = w / vb[2];
    let sy = h / vb[3];
    if par.align == A::None {
        return DAffine2::from_translation(DVec2::new(x, y))
            * DAffine2::from_scale(DVec2::new(sx, sy))
            * DAffine2::from_translation(DVec2::new(-vb[0], -vb[1]));
    }
    let s = if par.slice { sx.max(sy) } else { sx.min(sy) };
    let (fx, fy) = match par.align {
        A::XMinYMin => (0.0, 0.0),
        A::XMidYMin => (0.5, 0.0),
        A::XMaxYMin => (1.0, 0.0),
        A::XMinYMid => (0.0, 0.5),
        A::XMidYMid | A::None => (0.5, 0.5),
        A::XMaxYMid => (1.0, 0.5),
        A::XMinYMax => (0.0, 1.0),
        A::XMidYMax => (0.5, 1.0),
        A::XMaxYMax => (1.0, 1.0),
    };
    let tx = x + (w - vb[2] * s) * fx;
    let ty = y + (h - vb[3] * s) * fy;
    DAffine2::from_translation(DVec2::new(tx, ty))
        * DAffine2::from_scale(DVec2::splat(s))
        * DAffine2::from_translation(DVec2::new(-vb[0], -vb[1]))
}

fn parse_view_box(s: &str) -> Option<[f64; 4]> {
    let v = svgtypes::ViewBox::from_str(s).ok()?;
    let a = [v.x, v.y, v.w, v.h];
    (a.iter().all(|x| x.is_finite()) && v.w > 0.0 && v.h > 0.0).then_some(a)
}

// ---------------------------------------------------------------------------------------------
// The tree walk
// ---------------------------------------------------------------------------------------------

#[derive(Clone)]
struct State {
    /// User space of the element → document.
    ctm: DAffine2,
    /// Current viewport size in user units (for % lengths).
    viewport: DVec2,
    /// Inherited `visibility: hidden`.
    hidden: bool,
    /// Name prefix from enclosing `use` elements.
    prefix: String,
}

struct Walker<'a, 'input> {
    ids: HashMap<&'a str, roxmltree::Node<'a, 'input>>,
    report: ImportReport,
    curves: Vec<CurveItem>,
    /// Absolute tolerance in document units.
    tol: f64,
    /// [`ImportOptions::exact_arcs`].
    exact_arcs: bool,
    use_stack: Vec<roxmltree::NodeId>,
    counters: HashMap<String, usize>,
    em_used: bool,
}

fn qualified_name(n: &roxmltree::Node) -> String {
    let tag = n.tag_name();
    match tag.namespace() {
        Some(SVG_NS) | None => tag.name().to_string(),
        Some(ns) => match n.lookup_prefix(ns) {
            Some(p) if !p.is_empty() => format!("{p}:{}", tag.name()),
            _ => format!("{{{ns}}}{}", tag.name()),
        },
    }
}

/// A property from the `style` attribute or the presentation attribute.
fn property<'a>(n: &roxmltree::Node<'a, '_>, name: &str) -> Option<String> {
    if let Some(style) = n.attribute("style") {
        for decl in style.split(';') {
            if let Some((k, v)) = decl.split_once(':')
                && k.trim() == name
            {
                return Some(v.trim().trim_end_matches("!important").trim().to_string());
            }
        }
    }
    n.attribute(name).map(|s| s.trim().to_string())
}

impl<'a, 'input> Walker<'a, 'input> {
    fn length(
        &mut self,
        n: &roxmltree::Node,
        attr: &str,
        axis: Axis,
        st: &State,
        default: f64,
    ) -> f64 {
        let Some(s) = n.attribute(attr) else {
            return default;
        };
        match svgtypes::Length::from_str(s) {
            Ok(l) if l.number.is_finite() => self.resolve(l, axis, st.viewport),
            _ => {
                self.report.skip(
                    &qualified_name(n),
                    n.attribute("id"),
                    format!("attribute {attr}=\"{s}\" is not a length; used {default}"),
                );
                default
            }
        }
    }

    fn resolve(&mut self, l: svgtypes::Length, axis: Axis, viewport: DVec2) -> f64 {
        if matches!(l.unit, svgtypes::LengthUnit::Em | svgtypes::LengthUnit::Ex) {
            self.em_used = true;
        }
        match unit_px(l.unit) {
            Some(k) => l.number * k,
            None => {
                let base = match axis {
                    Axis::X => viewport.x,
                    Axis::Y => viewport.y,
                    Axis::Other => (viewport.length_squared() / 2.0).sqrt(),
                };
                l.number / 100.0 * base
            }
        }
    }

    fn name_for(&mut self, n: &roxmltree::Node, st: &State) -> String {
        let base = match n.attribute("id") {
            Some(id) => id.to_string(),
            None => {
                let tag = n.tag_name().name().to_string();
                let k = self.counters.entry(tag.clone()).or_insert(0);
                *k += 1;
                format!("{tag} {k}")
            }
        };
        if st.prefix.is_empty() {
            base
        } else {
            format!("{}/{}", st.prefix, base)
        }
    }

    fn children(&mut self, n: roxmltree::Node<'a, 'input>, st: &State) {
        for c in n.children() {
            if c.is_element() {
                self.element(c, st);
            }
        }
    }

    fn element(&mut self, n: roxmltree::Node<'a, 'input>, parent: &State) {
        let name = qualified_name(&n);
        let id = n.attribute("id");
        if n.tag_name().namespace() != Some(SVG_NS) {
            self.report.skip(
                &name,
                id,
                "element outside the SVG namespace (editor or application data): no geometry",
            );
            return;
        }
        if property(&n, "display").as_deref() == Some("none") {
            self.report.skip(&name, id, "display: none (not rendered)");
            return;
        }
        let mut st = parent.clone();
        if let Some(t) = n.attribute("transform") {
            match svgtypes::Transform::from_str(t) {
                Ok(t) => st.ctm = parent.ctm * svg_transform(t),
                Err(e) => {
                    self.report.skip(
                        &name,
                        id,
                        format!("invalid transform \"{t}\" ({e}): the element is not rendered"),
                    );
                    return;
                }
            }
        }
        match property(&n, "visibility").as_deref() {
            Some("hidden") | Some("collapse") => st.hidden = true,
            Some("visible") => st.hidden = false,
            _ => {}
        }
        let tag = n.tag_name().name();
        match tag {
            "g" | "a" => self.children(n, &st),
            "switch" => {
                let mut first = true;
                for c in n.children().filter(|c| c.is_element()) {
                    if first {
                        self.element(c, &st);
                        first = false;
                    } else {
                        self.report.skip(
                            &qualified_name(&c),
                            c.attribute("id"),
                            "alternative of a <switch> after the first: not rendered",
                        );
                    }
                }
            }
            "svg" => self.nested_svg(n, &st, None),
            "use" => self.use_element(n, &st),
            "path" | "rect" | "circle" | "ellipse" | "line" | "polyline" | "polygon" => {
                for attr in ["clip-path", "mask", "filter"] {
                    if let Some(v) = property(&n, attr)
                        && v != "none"
                    {
                        self.report.skip(
                            &name,
                            id,
                            format!("{attr}={v} ignored: geometry imported without it"),
                        );
                    }
                }
                self.shape(n, &st)
            }
            "defs" => {
                for c in n.children().filter(|c| c.is_element()) {
                    self.undrawn(c, "inside <defs>");
                }
            }
            "symbol" => self.report.skip(
                &name,
                id,
                "symbol: not drawn directly (imported where a <use> references it)",
            ),
            "linearGradient" | "radialGradient" | "pattern" => {
                self.report.skip(&name, id, "paint server (fill/stroke style): no geometry")
            }
            "filter" => self.report.skip(&name, id, "filter effect: not imported"),
            "clipPath" | "mask" => self
                .report
                .skip(&name, id, "clipping path / mask: not drawn, not applied"),
            "marker" => self.report.skip(&name, id, "marker: not drawn"),
            "text" | "tspan" | "textPath" => {
                self.report.skip(&name, id, "text is not imported (convert it to paths first)")
            }
            "image" => self.report.skip(&name, id, "raster image: not imported"),
            "foreignObject" => self.report.skip(&name, id, "foreign object: not imported"),
            "style" => self.report.skip(
                &name,
                id,
                "style sheet: not applied (only style attributes and presentation attributes are read)",
            ),
            "script" => self.report.skip(&name, id, "script: not run"),
            "metadata" | "title" | "desc" => {
                self.report.skip(&name, id, "metadata: no geometry")
            }
            _ => self.report.skip(&name, id, "element not supported: not imported"),
        }
    }

    /// Reports an element that is not rendered where it stands (children of `<defs>`).
    fn undrawn(&mut self, n: roxmltree::Node<'a, 'input>, wher: &str) {
        let name = qualified_name(&n);
        let id = n.attribute("id");
        let reason = match n.tag_name().name() {
            "linearGradient" | "radialGradient" | "pattern" => {
                "paint server (fill/stroke style): no geometry"
            }
            "filter" => "filter effect: not imported",
            "clipPath" | "mask" => "clipping path / mask: not drawn, not applied",
            "marker" => "marker: not drawn",
            "style" => "style sheet: not applied",
            "text" => "text is not imported",
            _ => "not drawn directly (imported where a <use> references it)",
        };
        self.report.skip(&name, id, format!("{wher}: {reason}"));
    }

    /// A nested `<svg>` (or a `<symbol>` instanced by `<use>`): a new viewport.
    fn nested_svg(&mut self, n: roxmltree::Node<'a, 'input>, st: &State, size: Option<(f64, f64)>) {
        let x = self.length(&n, "x", Axis::X, st, 0.0);
        let y = self.length(&n, "y", Axis::Y, st, 0.0);
        let (mut w, mut h) = (
            self.length(&n, "width", Axis::X, st, st.viewport.x),
            self.length(&n, "height", Axis::Y, st, st.viewport.y),
        );
        if let Some((uw, uh)) = size {
            w = uw;
            h = uh;
        }
        if !(w > 0.0 && h > 0.0) {
            self.report.skip(
                &qualified_name(&n),
                n.attribute("id"),
                "viewport of zero width or height: not rendered",
            );
            return;
        }
        let mut inner = st.clone();
        let par = n
            .attribute("preserveAspectRatio")
            .and_then(|s| svgtypes::AspectRatio::from_str(s).ok())
            .unwrap_or_default();
        match n.attribute("viewBox").and_then(parse_view_box) {
            Some(vb) => {
                inner.ctm = st.ctm * viewbox_map(vb, par, x, y, w, h);
                inner.viewport = DVec2::new(vb[2], vb[3]);
            }
            None => {
                inner.ctm = st.ctm * DAffine2::from_translation(DVec2::new(x, y));
                inner.viewport = DVec2::new(w, h);
            }
        }
        self.report.notes.push(format!(
            "nested viewport <{}>{}: content imported unclipped",
            n.tag_name().name(),
            n.attribute("id")
                .map(|i| format!(" id=\"{i}\""))
                .unwrap_or_default()
        ));
        self.children(n, &inner);
    }

    fn use_element(&mut self, n: roxmltree::Node<'a, 'input>, st: &State) {
        let name = qualified_name(&n);
        let id = n.attribute("id");
        let href = n
            .attribute((XLINK_NS, "href"))
            .or_else(|| n.attribute("href"));
        let Some(href) = href else {
            self.report
                .skip(&name, id, "use without href: nothing to draw");
            return;
        };
        let Some(target_id) = href.trim().strip_prefix('#') else {
            self.report.skip(
                &name,
                id,
                format!("reference {href} to another file: not followed"),
            );
            return;
        };
        let Some(&target) = self.ids.get(target_id) else {
            self.report
                .skip(&name, id, format!("reference #{target_id} not found"));
            return;
        };
        if self.use_stack.contains(&target.id()) || self.use_stack.len() >= MAX_USE_DEPTH {
            self.report.skip(
                &name,
                id,
                format!("reference #{target_id} is circular: not drawn"),
            );
            return;
        }
        let x = self.length(&n, "x", Axis::X, st, 0.0);
        let y = self.length(&n, "y", Axis::Y, st, 0.0);
        let mut inner = st.clone();
        inner.ctm = st.ctm * DAffine2::from_translation(DVec2::new(x, y));
        let label = id
            .map(str::to_string)
            .unwrap_or_else(|| format!("use→{target_id}"));
        inner.prefix = if st.prefix.is_empty() {
            label
        } else {
            format!("{}/{}", st.prefix, label)
        };
        self.use_stack.push(target.id());
        let tag = target.tag_name().name();
        if target.tag_name().namespace() == Some(SVG_NS) && (tag == "symbol" || tag == "svg") {
            if property(&target, "display").as_deref() == Some("none") && tag == "svg" {
                self.report
                    .skip(tag, Some(target_id), "display: none (not rendered)");
            } else {
                let w = n
                    .attribute("width")
                    .map(|_| self.length(&n, "width", Axis::X, st, 0.0));
                let h = n
                    .attribute("height")
                    .map(|_| self.length(&n, "height", Axis::Y, st, 0.0));
                let size = match (w, h) {
                    (None, None) if tag == "svg" => None,
                    _ => Some((
                        w.unwrap_or_else(|| {
                            self.length(&target, "width", Axis::X, st, st.viewport.x)
                        }),
                        h.unwrap_or_else(|| {
                            self.length(&target, "height", Axis::Y, st, st.viewport.y)
                        }),
                    )),
                };
                let mut s2 = inner.clone();
                if let Some(t) = target.attribute("transform").filter(|_| tag == "symbol")
                    && let Ok(t) = svgtypes::Transform::from_str(t)
                {
                    s2.ctm = inner.ctm * svg_transform(t);
                }
                self.nested_svg(target, &s2, size);
            }
        } else {
            self.element(target, &inner);
        }
        self.use_stack.pop();
    }

    fn shape(&mut self, n: roxmltree::Node<'a, 'input>, st: &State) {
        let name = qualified_name(&n);
        let id = n.attribute("id");
        let tag = n.tag_name().name();
        let mut subpaths: Vec<Subpath> = Vec::new();
        match tag {
            "path" => {
                let d = n.attribute("d").unwrap_or("");
                let parsed = parse_path_data(d);
                if parsed.out_of_range_flags > 0 {
                    self.report.notes.push(format!(
                        "<path{}>: {} arc flag(s) neither 0 nor 1, treated as 1 (SVG 1.1 F.6.2)",
                        id.map(|i| format!(" id=\"{i}\"")).unwrap_or_default(),
                        parsed.out_of_range_flags
                    ));
                }
                if let Some(e) = &parsed.error {
                    self.report.skip(
                        &name,
                        id,
                        format!(
                            "{e}; the {} subpath(s) before it were imported (drawn up to the error)",
                            parsed.subpaths.len()
                        ),
                    );
                }
                subpaths = parsed.subpaths;
            }
            "rect" => {
                let x = self.length(&n, "x", Axis::X, st, 0.0);
                let y = self.length(&n, "y", Axis::Y, st, 0.0);
                let w = self.length(&n, "width", Axis::X, st, 0.0);
                let h = self.length(&n, "height", Axis::Y, st, 0.0);
                if !(w > 0.0 && h > 0.0) {
                    self.report
                        .skip(&name, id, "rect of zero (or negative) size: not rendered");
                    return;
                }
                let rx_a = n
                    .attribute("rx")
                    .map(|_| self.length(&n, "rx", Axis::X, st, 0.0));
                let ry_a = n
                    .attribute("ry")
                    .map(|_| self.length(&n, "ry", Axis::Y, st, 0.0));
                let valid = |v: Option<f64>| v.filter(|v| *v >= 0.0);
                let (rx, ry) = match (valid(rx_a), valid(ry_a)) {
                    (None, None) => (0.0, 0.0),
                    (Some(a), None) => (a, a),
                    (None, Some(b)) => (b, b),
                    (Some(a), Some(b)) => (a, b),
                };
                let rx = rx.min(w / 2.0);
                let ry = ry.min(h / 2.0);
                let p = |px: f64, py: f64| DVec2::new(px, py);
                let arc = |to: DVec2| PathSeg::Arc {
                    radii: DVec2::new(rx, ry),
                    rotation_deg: 0.0,
                    large_arc: false,
                    sweep: true,
                    to,
                };
                let segs = if rx > 0.0 && ry > 0.0 {
                    vec![
                        PathSeg::Line(p(x + w - rx, y)),
                        arc(p(x + w, y + ry)),
                        PathSeg::Line(p(x + w, y + h - ry)),
                        arc(p(x + w - rx, y + h)),
                        PathSeg::Line(p(x + rx, y + h)),
                        arc(p(x, y + h - ry)),
                        PathSeg::Line(p(x, y + ry)),
                        arc(p(x + rx, y)),
                    ]
                } else {
                    vec![
                        PathSeg::Line(p(x + w, y)),
                        PathSeg::Line(p(x + w, y + h)),
                        PathSeg::Line(p(x, y + h)),
                        PathSeg::Line(p(x, y)),
                    ]
                };
                subpaths.push(Subpath {
                    start: p(x + rx, y),
                    segments: remove_zero_lines(p(x + rx, y), segs),
                    closed: true,
                });
            }
            "circle" | "ellipse" => {
                let cx = self.length(&n, "cx", Axis::X, st, 0.0);
                let cy = self.length(&n, "cy", Axis::Y, st, 0.0);
                let (rx, ry) = if tag == "circle" {
                    let r = self.length(&n, "r", Axis::Other, st, 0.0);
                    (r, r)
                } else {
                    let rx = n
                        .attribute("rx")
                        .map(|_| self.length(&n, "rx", Axis::X, st, 0.0));
                    let ry = n
                        .attribute("ry")
                        .map(|_| self.length(&n, "ry", Axis::Y, st, 0.0));
                    match (rx, ry) {
                        (Some(a), Some(b)) => (a, b),
                        (Some(a), None) => (a, a),
                        (None, Some(b)) => (b, b),
                        (None, None) => (0.0, 0.0),
                    }
                };
                if !(rx > 0.0 && ry > 0.0) {
                    self.report
                        .skip(&name, id, "zero (or negative) radius: not rendered");
                    return;
                }
                let arc = |to: DVec2| PathSeg::Arc {
                    radii: DVec2::new(rx, ry),
                    rotation_deg: 0.0,
                    large_arc: false,
                    sweep: true,
                    to,
                };
                let start = DVec2::new(cx + rx, cy);
                subpaths.push(Subpath {
                    start,
                    segments: vec![
                        arc(DVec2::new(cx, cy + ry)),
                        arc(DVec2::new(cx - rx, cy)),
                        arc(DVec2::new(cx, cy - ry)),
                        arc(start),
                    ],
                    closed: true,
                });
            }
            "line" => {
                let a = DVec2::new(
                    self.length(&n, "x1", Axis::X, st, 0.0),
                    self.length(&n, "y1", Axis::Y, st, 0.0),
                );
                let b = DVec2::new(
                    self.length(&n, "x2", Axis::X, st, 0.0),
                    self.length(&n, "y2", Axis::Y, st, 0.0),
                );
                subpaths.push(Subpath {
                    start: a,
                    segments: vec![PathSeg::Line(b)],
                    closed: false,
                });
            }
            "polyline" | "polygon" => {
                let text = n.attribute("points").unwrap_or("");
                let mut nums = Vec::new();
                let mut bad = None;
                for v in svgtypes::NumberListParser::from(text) {
                    match v {
                        Ok(v) if v.is_finite() => nums.push(v),
                        Ok(v) => {
                            bad = Some(format!("number {v} out of range"));
                            break;
                        }
                        Err(e) => {
                            bad = Some(e.to_string());
                            break;
                        }
                    }
                }
                if nums.len() % 2 == 1 {
                    nums.pop();
                    bad.get_or_insert_with(|| "odd number of coordinates".to_string());
                }
                if let Some(b) = bad {
                    self.report.skip(
                        &name,
                        id,
                        format!(
                            "points: {b}; the {} point(s) before it were imported",
                            nums.len() / 2
                        ),
                    );
                }
                let pts: Vec<DVec2> = nums.chunks(2).map(|c| DVec2::new(c[0], c[1])).collect();
                if pts.len() < 2 {
                    self.report
                        .skip(&name, id, "fewer than two points: nothing to draw");
                    return;
                }
                subpaths.push(Subpath {
                    start: pts[0],
                    segments: pts[1..].iter().map(|&p| PathSeg::Line(p)).collect(),
                    closed: tag == "polygon",
                });
                if tag == "polygon"
                    && let Some(s) = subpaths.last_mut()
                    && pts[pts.len() - 1] != pts[0]
                {
                    s.segments.push(PathSeg::Line(pts[0]));
                }
            }
            _ => {}
        }
        let base = self.name_for(&n, st);
        let count = subpaths.len();
        for (k, sp) in subpaths.into_iter().enumerate() {
            let label = if count > 1 {
                format!("{base} #{}", k + 1)
            } else {
                base.clone()
            };
            match self.subpath_to_curves(&sp, &st.ctm) {
                Ok(curves) if !curves.is_empty() => {
                    let many = curves.len() > 1;
                    for (j, curve) in curves.into_iter().enumerate() {
                        self.curves.push(CurveItem {
                            name: if many {
                                format!("{label} ({})", j + 1)
                            } else {
                                label.clone()
                            },
                            visible: !st.hidden,
                            curve,
                        });
                    }
                }
                Ok(_) => self.report.skip(
                    &name,
                    id,
                    format!(
                        "subpath {} has no segments (a lone moveto): nothing to draw",
                        k + 1
                    ),
                ),
                Err(e) => {
                    self.report
                        .skip(&name, id, format!("subpath {} not imported: {e}", k + 1))
                }
            }
        }
    }

    /// Converts a subpath (user units) into document curves through `ctm`: one path, or with
    /// [`ImportOptions::exact_arcs`] paths and exact elliptic formula curves in order.
    fn subpath_to_curves(
        &mut self,
        sp: &Subpath,
        ctm: &DAffine2,
    ) -> Result<Vec<crate::geom::AnyCurve>, String> {
        if !self.exact_arcs {
            return Ok(self
                .subpath_to_path(sp, ctm)?
                .map(|p| vec![p.into()])
                .unwrap_or_default());
        }
        let mut out: Vec<crate::geom::AnyCurve> = Vec::new();
        // Runs of non-arc segments become paths; arcs become formula curves (joined when
        // consecutive arcs lie on one ellipse).
        let mut run: Vec<PathSeg> = Vec::new();
        let mut run_start = sp.start;
        let mut cur = sp.start;
        // (centre, N, t0, t1) of the pending arc in document coordinates.
        let mut pending: Option<(DVec2, DMat2, f64, f64)> = None;
        let flush_arc = |p: &mut Option<(DVec2, DMat2, f64, f64)>,
                         out: &mut Vec<crate::geom::AnyCurve>|
         -> Result<(), String> {
            if let Some((c, n, t0, t1)) = p.take() {
                out.push(exact_ellipse_arc(c, n, t0, t1)?.into());
            }
            Ok(())
        };
        for s in &sp.segments {
            let arc = match *s {
                PathSeg::Arc {
                    radii,
                    rotation_deg,
                    large_arc,
                    sweep,
                    to,
                } => match arc_to_center(cur, to, radii, rotation_deg, large_arc, sweep) {
                    ArcKind::Arc(a) => Some(a),
                    _ => None,
                },
                _ => None,
            };
            match arc {
                Some(a) => {
                    if !run.is_empty() {
                        flush_arc(&mut pending, &mut out)?;
                        let piece = Subpath {
                            start: run_start,
                            segments: std::mem::take(&mut run),
                            closed: false,
                        };
                        if let Some(p) = self.subpath_to_path(&piece, ctm)? {
                            out.push(p.into());
                        }
                    }
                    let lin = ctm.matrix2;
                    let centre = cur - a.m * DVec2::new(a.theta1.cos(), a.theta1.sin());
                    let (c, n) = (ctm.transform_point2(centre), lin * a.m);
                    let (t0, t1) = (a.theta1, a.theta1 + a.dtheta);
                    let same = |pc: DVec2, pn: DMat2, pt1: f64| {
                        let tol =
                            1e-12 * (1.0 + n.x_axis.length() + n.y_axis.length() + c.length());
                        (pc - c).length() <= tol
                            && (pn.x_axis - n.x_axis).length() <= tol
                            && (pn.y_axis - n.y_axis).length() <= tol
                            && {
                                // Angles continue modulo 2π (each arc's start is normalised).
                                let tau = std::f64::consts::TAU;
                                let d = t0 - pt1;
                                (d - tau * (d / tau).round()).abs() <= 1e-12 * (1.0 + t0.abs())
                            }
                    };
                    let joined = match pending {
                        Some((pc, pn, pt0, pt1))
                            if same(pc, pn, pt1) && (pt1 - pt0).signum() == a.dtheta.signum() =>
                        {
                            pending = Some((pc, pn, pt0, pt1 + a.dtheta));
                            true
                        }
                        _ => false,
                    };
                    if !joined {
                        flush_arc(&mut pending, &mut out)?;
                        pending = Some((c, n, t0, t1));
                    }
                    self.report.arcs_converted += 1;
                    run_start = s.end();
                }
                None => {
                    if run.is_empty() {
                        run_start = cur;
                    }
                    run.push(*s);
                }
            }
            cur = s.end();
        }
        flush_arc(&mut pending, &mut out)?;
        if !run.is_empty() {
            let piece = Subpath {
                start: run_start,
                segments: run,
                closed: false,
            };
            if let Some(p) = self.subpath_to_path(&piece, ctm)? {
                out.push(p.into());
            }
        }
        Ok(out)
    }

    /// Converts a subpath (user units) into a document path through `ctm`.
    fn subpath_to_path(&mut self, sp: &Subpath, ctm: &DAffine2) -> Result<Option<Path>, String> {
        let scale = map_norm(ctm);
        let mut segs: Vec<Bezier> = Vec::new();
        let mut cur = sp.start;
        let tp = |p: DVec2| ctm.transform_point2(p);
        let mk = |pts: Vec<DVec2>| Bezier::new(pts).map_err(|e| e.to_string());
        for s in &sp.segments {
            match *s {
                PathSeg::Line(p) => segs.push(mk(vec![tp(cur), tp(p)])?),
                PathSeg::Quad(c, p) => segs.push(mk(vec![tp(cur), tp(c), tp(p)])?),
                PathSeg::Cubic(c1, c2, p) => segs.push(mk(vec![tp(cur), tp(c1), tp(c2), tp(p)])?),
                PathSeg::Arc {
                    radii,
                    rotation_deg,
                    large_arc,
                    sweep,
                    to,
                } => match arc_to_center(cur, to, radii, rotation_deg, large_arc, sweep) {
                    ArcKind::Omitted => {}
                    ArcKind::Line => segs.push(mk(vec![tp(cur), tp(to)])?),
                    ArcKind::Arc(arc) => {
                        let r = arc.radii.max_element();
                        let n = cubics_for_arc(arc.dtheta, r, scale, self.tol);
                        self.report.arcs_converted += 1;
                        self.report.arc_cubics += n;
                        for c in arc_cubics(cur, to, &arc, n) {
                            segs.push(mk(c.iter().map(|&p| tp(p)).collect())?);
                        }
                    }
                },
            }
            cur = s.end();
        }
        if segs.is_empty() {
            return Ok(None);
        }
        Path::from_beziers(segs, sp.closed)
            .map(Some)
            .map_err(|e| e.to_string())
    }
}

/// The exact elliptic arc c + N·(cos t, sin t), t from `t0` to `t1`, as a formula curve (numbers
/// written as shortest round-trip decimals; a decreasing sweep is parametrised by s = −t).
fn exact_ellipse_arc(
    c: DVec2,
    n: DMat2,
    t0: f64,
    t1: f64,
) -> Result<crate::geom::formula::FormulaCurve, String> {
    let (sgn, a, b) = if t1 >= t0 {
        (1.0, t0, t1)
    } else {
        (-1.0, -t0, -t1)
    };
    let f = |v: f64| format!("({v:?})");
    // sin(sgn·s) = sgn·sin(s).
    let x = format!(
        "{} + {}*cos(t) + {}*sin(t)",
        f(c.x),
        f(n.x_axis.x),
        f(sgn * n.y_axis.x)
    );
    let y = format!(
        "{} + {}*cos(t) + {}*sin(t)",
        f(c.y),
        f(n.x_axis.y),
        f(sgn * n.y_axis.y)
    );
    crate::geom::formula::FormulaCurve::parse(&format!("{x}; {y}"), &format!("{a:?}, {b:?}"))
        .map_err(|e| format!("exact arc: {e}"))
}

fn remove_zero_lines(start: DVec2, segs: Vec<PathSeg>) -> Vec<PathSeg> {
    let mut cur = start;
    let mut out = Vec::with_capacity(segs.len());
    for s in segs {
        if let PathSeg::Line(p) = s
            && p == cur
        {
            continue;
        }
        cur = s.end();
        out.push(s);
    }
    out
}

/// Imports an SVG document from its text.
pub fn import_svg(text: &str, opts: &ImportOptions) -> Result<SvgImport, SvgImportError> {
    let xml = roxmltree::Document::parse_with_options(
        text,
        roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        },
    )
    .map_err(|e| SvgImportError::Xml(e.to_string()))?;
    let root = xml.root_element();
    if root.tag_name().namespace() != Some(SVG_NS) || root.tag_name().name() != "svg" {
        return Err(SvgImportError::NotSvg(qualified_name(&root)));
    }
    let mut ids = HashMap::new();
    for n in xml.descendants().filter(|n| n.is_element()) {
        if let Some(id) = n.attribute("id") {
            ids.entry(id).or_insert(n);
        }
    }
    let mut w = Walker {
        ids,
        report: ImportReport::default(),
        curves: Vec::new(),
        tol: 0.0,
        exact_arcs: opts.exact_arcs,
        use_stack: Vec::new(),
        counters: HashMap::new(),
        em_used: false,
    };
    // Root viewport.
    let vb = root.attribute("viewBox").and_then(parse_view_box);
    if root.attribute("viewBox").is_some() && vb.is_none() {
        w.report
            .skip("svg", root.attribute("id"), "invalid viewBox: ignored");
    }
    let probe = State {
        ctm: DAffine2::IDENTITY,
        viewport: vb.map_or(DVec2::new(100.0, 100.0), |v| DVec2::new(v[2], v[3])),
        hidden: false,
        prefix: String::new(),
    };
    let abs_len = |w: &mut Walker, attr: &str, axis: Axis| -> Option<f64> {
        let s = root.attribute(attr)?;
        let l = svgtypes::Length::from_str(s).ok()?;
        if l.unit == svgtypes::LengthUnit::Percent {
            // % of an unknown outer viewport: take the viewBox size.
            let v = vb?;
            let base = match axis {
                Axis::X => v[2],
                _ => v[3],
            };
            return Some(l.number / 100.0 * base);
        }
        let v = w.resolve(l, axis, probe.viewport);
        (v > 0.0 && v.is_finite()).then_some(v)
    };
    let width = abs_len(&mut w, "width", Axis::X);
    let height = abs_len(&mut w, "height", Axis::Y);
    let (vw, vh) = match (width, height, vb) {
        (Some(a), Some(b), _) => (a, b),
        (Some(a), None, Some(v)) => (a, a * v[3] / v[2]),
        (None, Some(b), Some(v)) => (b * v[2] / v[3], b),
        (None, None, Some(v)) => (v[2], v[3]),
        (Some(a), None, None) => (a, 150.0),
        (None, Some(b), None) => (300.0, b),
        (None, None, None) => (300.0, 150.0),
    };
    w.report.viewport_px = Some((vw, vh));
    w.report.view_box = vb;
    let par = root
        .attribute("preserveAspectRatio")
        .and_then(|s| svgtypes::AspectRatio::from_str(s).ok())
        .unwrap_or_default();
    let to_px = match vb {
        Some(v) => viewbox_map(v, par, 0.0, 0.0, vw, vh),
        None => DAffine2::IDENTITY,
    };
    let flip = if opts.flip_y {
        DAffine2::from_scale(DVec2::new(1.0, -1.0))
    } else {
        DAffine2::IDENTITY
    };
    let (ctm, size) = match opts.space {
        ImportSpace::UserUnits => (
            flip,
            vb.map_or(DVec2::new(vw, vh).length(), |v| {
                DVec2::new(v[2], v[3]).length()
            }),
        ),
        ImportSpace::Pixels => (flip * to_px, DVec2::new(vw, vh).length()),
    };
    let rel = if opts.arc_tolerance.is_finite() && opts.arc_tolerance > 0.0 {
        opts.arc_tolerance
    } else {
        w.report.notes.push(format!(
            "arc tolerance {} is not a positive number: used the default {DEFAULT_ARC_TOLERANCE}",
            opts.arc_tolerance
        ));
        DEFAULT_ARC_TOLERANCE
    };
    w.tol = rel * size;
    w.report.drawing_size = size;
    w.report.arc_tolerance_abs = w.tol;
    let st = State {
        ctm,
        viewport: probe.viewport,
        hidden: false,
        prefix: String::new(),
    };
    w.children(root, &st);
    if w.em_used {
        w.report
            .notes
            .push("em/ex lengths assume a 16 px font (1ex = 8 px)".to_string());
    }
    if w.report.arcs_converted > 0 && opts.exact_arcs {
        w.report.notes.push(format!(
            "{} elliptical arc(s) (circles, ellipses and rounded corners included) kept exact as \
             formula curves c + N·(cos t, sin t) (consecutive arcs of one ellipse joined; their \
             subpaths split around them)",
            w.report.arcs_converted
        ));
    } else if w.report.arcs_converted > 0 {
        w.report.notes.push(format!(
            "{} elliptical arc(s) (circles, ellipses and rounded corners included) converted to {} \
             cubic Bézier segment(s) within {:e} document units ({:e} of the drawing size {}), \
             pieces chosen from the cubic arc error bound (2/27)·sin⁶(β/4)/cos²(β/4)",
            w.report.arcs_converted, w.report.arc_cubics, w.tol, rel, size
        ));
    }
    let mut document = Document {
        curves: w.curves,
        ..Document::default()
    };
    fit_view(&mut document);
    Ok(SvgImport {
        document,
        report: w.report,
    })
}

/// Reads and imports an SVG file.
pub fn import_svg_file(
    path: &std::path::Path,
    opts: &ImportOptions,
) -> Result<SvgImport, SvgImportError> {
    let text = std::fs::read_to_string(path).map_err(|e| SvgImportError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    import_svg(&text, opts)
}

/// Centres the view on the curves and zooms so that they span about 800 pixels.
fn fit_view(doc: &mut Document) {
    let mut lo = DVec2::splat(f64::INFINITY);
    let mut hi = DVec2::splat(f64::NEG_INFINITY);
    for c in &doc.curves {
        if let crate::geom::AnyCurve::Path { path } = &c.curve {
            let (a, b) = path.bounding_box();
            lo = lo.min(a);
            hi = hi.max(b);
        }
    }
    if lo.x <= hi.x {
        let c = (lo + hi) * 0.5;
        doc.view.center = [c.x, c.y];
        let ext = (hi - lo).max_element();
        if ext > 0.0 && ext.is_finite() {
            doc.view.zoom = 800.0 / ext;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_bound_matches_sampled_radial_error() {
        // The classical quarter-circle value is ≈ 2.7e-4; for each sweep the largest sampled
        // | |p| − 1 | of the cubic must stay below the bound and come within 0.1% of it (the
        // bound is tight).
        assert!((cubic_arc_error(std::f64::consts::FRAC_PI_2) - 2.7e-4).abs() < 0.03e-4);
        for beta in [0.1, 0.5, 1.0, std::f64::consts::FRAC_PI_2, 2.0] {
            let arc = CenterArc {
                m: DMat2::IDENTITY,
                theta1: 0.0,
                dtheta: beta,
                radii: DVec2::ONE,
            };
            let c = arc_cubics(DVec2::X, DVec2::new(beta.cos(), beta.sin()), &arc, 1)[0];
            let mut m: f64 = 0.0;
            for k in 0..=20000 {
                let p = crate::geom::bezier::de_casteljau(&c, k as f64 / 20000.0);
                m = m.max((p.length() - 1.0).abs());
            }
            let e = cubic_arc_error(beta);
            assert!(m <= e * (1.0 + 1e-9) + 1e-15, "β {beta}: {m} > {e}");
            assert!(m >= 0.999 * e, "β {beta}: {m} ≪ {e}");
        }
    }

    #[test]
    fn map_norm_is_largest_singular_value() {
        let m = DAffine2::from_cols_array(&[3.0, 0.0, 0.0, -2.0, 5.0, 5.0]);
        assert!((map_norm(&m) - 3.0).abs() < 1e-15);
        let r = DAffine2::from_angle(0.7) * m;
        assert!((map_norm(&r) - 3.0).abs() < 1e-12);
    }
}
