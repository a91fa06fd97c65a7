//! SVG path data (the `d` attribute): the lexer and the parser of every command, with the
//! specification's error rule (everything before the first error is kept).

use glam::DVec2;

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

/// What is wrong at a path-data error ("found" names the character there, or "the end").
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PathDataErrorKind {
    /// A letter that is no command.
    #[error("unknown command '{0}'")]
    UnknownCommand(char),
    /// The data does not begin with M or m.
    #[error("path data must start with a moveto (M or m)")]
    NoInitialMoveto,
    /// Closepath takes no numbers.
    #[error("a number cannot follow closepath (z)")]
    NumberAfterClosepath,
    /// Neither a command nor a number where one was due.
    #[error("expected a command or a number, found {0}")]
    ExpectedCommand(String),
    /// A number was due.
    #[error("expected a number, found {0}")]
    ExpectedNumber(String),
    /// A number that is not finite in f64.
    #[error("number {0} is out of range")]
    NumberOutOfRange(String),
    /// An arc flag other than the single character 0 or 1.
    #[error("an arc flag must be 0 or 1, found {0}")]
    ArcFlag(String),
    /// A relative coordinate that overflows f64 once added to the current point.
    #[error("coordinate out of range (overflows f64)")]
    CoordinateOverflow,
}

/// A path-data syntax error: where and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "path data error at line {line}, column {column} (byte {offset}){}: {kind}",
    command.map(|c| format!(" in the '{c}' command")).unwrap_or_default()
)]
pub struct PathDataError {
    /// Byte offset into the attribute value.
    pub offset: usize,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (characters).
    pub column: usize,
    /// What was expected or found.
    pub kind: PathDataErrorKind,
    /// The command whose arguments were being read (`None`: the error is where a command or
    /// the implicit repetition of one was expected).
    pub command: Option<char>,
}

/// Parsed path data: everything before the first error, and the error.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ParsedPathData {
    /// Subpaths (a lone moveto gives a subpath with no segments).
    pub subpaths: Vec<Subpath>,
    /// The first error; parsing stops there (SVG: render up to the error).
    pub error: Option<PathDataError>,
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

    fn error(&self, at: usize, kind: PathDataErrorKind) -> PathDataError {
        let before = &self.src[..at.min(self.src.len())];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |k| k + 1);
        let column = self.src[line_start..at.min(self.src.len())].chars().count() + 1;
        PathDataError {
            offset: at,
            line,
            column,
            kind,
            command: None,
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
            return Err(self.error(start, PathDataErrorKind::ExpectedNumber(self.found())));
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
            _ => Err(self.error(start, PathDataErrorKind::NumberOutOfRange(text.to_string()))),
        }
    }

    /// An arc flag: the single character '0' or '1' (so "11" is two flags). Anything else is
    /// an error (SVG 2 §9.5.2 grammar; SVG 1.1 F.2: the path is drawn up to the last good
    /// command).
    fn flag(&mut self) -> Result<bool, PathDataError> {
        match self.peek() {
            Some(b'0') => {
                self.i += 1;
                Ok(false)
            }
            Some(b'1') => {
                self.i += 1;
                Ok(true)
            }
            _ => Err(self.error(self.i, PathDataErrorKind::ArcFlag(self.found()))),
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

    // The command whose arguments are being read (named in an error).
    let mut reading: Option<u8>;
    macro_rules! fail {
        ($e:expr) => {{
            let mut e = $e;
            e.command = reading.map(char::from);
            out.error = Some(e);
            break;
        }};
    }

    lx.skip_wsp();
    loop {
        reading = None;
        lx.skip_wsp();
        let Some(c) = lx.peek() else { break };
        let this: u8;
        if c.is_ascii_alphabetic() {
            if !b"MmLlHhVvCcSsQqTtAaZz".contains(&c) {
                fail!(lx.error(lx.i, PathDataErrorKind::UnknownCommand(char::from(c))));
            }
            if first && c != b'M' && c != b'm' {
                fail!(lx.error(lx.i, PathDataErrorKind::NoInitialMoveto));
            }
            lx.i += 1;
            this = c;
        } else if lx.number_starts() {
            // Implicit repetition of the previous command.
            match cmd {
                None => fail!(lx.error(lx.i, PathDataErrorKind::NoInitialMoveto)),
                Some(b'Z' | b'z') => {
                    fail!(lx.error(lx.i, PathDataErrorKind::NumberAfterClosepath))
                }
                Some(b'M') => this = b'L',
                Some(b'm') => this = b'l',
                Some(p) => this = p,
            }
        } else {
            fail!(lx.error(lx.i, PathDataErrorKind::ExpectedCommand(lx.found())));
        }
        first = false;
        reading = Some(this);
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
                    fail!(lx.error(lx.i, PathDataErrorKind::CoordinateOverflow));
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
                let large = match lx.flag() {
                    Ok(f) => f,
                    Err(e) => fail!(e),
                };
                lx.skip_comma_wsp();
                let sweep = match lx.flag() {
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
            _ => fail!(lx.error(lx.i, PathDataErrorKind::UnknownCommand(char::from(upper)))),
        }
        if let Some(sg) = &seg
            && !sg.is_finite()
        {
            fail!(lx.error(lx.i, PathDataErrorKind::CoordinateOverflow));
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
