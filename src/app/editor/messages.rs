//! Messages to the user: the status bar's message (it expires, and a later change of the
//! document clears it), the short notes the canvas draws next to a curve that cannot show an
//! overlay (with the remedy; the full text on hover), and text the UI font can draw (characters
//! it lacks become ASCII, never a missing-glyph box).

use std::borrow::Cow;

use super::derived::DerivedError;
use crate::geom::{Degenerate, GeomError, Invalid, NoConvergence};

/// Seconds a status message stays when nothing else happens.
pub const STATUS_SECONDS: f64 = 10.0;
/// Seconds after which a change of the document clears a status message.
pub const STATUS_MIN_SECONDS: f64 = 1.5;

/// The status bar's message and when it appeared.
#[derive(Debug, Clone, PartialEq)]
pub struct StatusMessage {
    /// The text.
    pub text: String,
    /// `egui` time when it was first shown.
    pub since: f64,
    /// The document revision then.
    pub revision: u64,
}

impl StatusMessage {
    /// Whether the message is stale at `now` with the document at `revision`: shown for
    /// [`STATUS_SECONDS`], or for [`STATUS_MIN_SECONDS`] once the document changed after it.
    pub fn expired(&self, now: f64, revision: u64) -> bool {
        let age = now - self.since;
        age >= STATUS_SECONDS || (revision != self.revision && age >= STATUS_MIN_SECONDS)
    }
}

/// ASCII for the mathematical characters the messages use and the UI font may lack.
const FALLBACKS: &[(char, &str)] = &[
    ('≡', "=="),
    ('≠', "!="),
    ('≤', "<="),
    ('≥', ">="),
    ('≈', "~"),
    ('∞', "inf"),
    ('∈', " in "),
    ('−', "-"),
    ('×', "x"),
    ('·', "*"),
    ('…', "..."),
    ('′', "'"),
    ('″', "''"),
    ('→', "->"),
    ('←', "<-"),
    ('↑', "^"),
    ('↓', "v"),
    ('⁻', "^-"),
    ('¹', "1"),
    ('²', "^2"),
    ('³', "^3"),
    ('⁴', "^4"),
    ('⁵', "^5"),
    ('√', "sqrt"),
    ('∫', "integral "),
    ('∑', "sum "),
    ('±', "+/-"),
    ('°', " deg"),
    ('▯', "?"),
];

/// `text` with every character the font (`has_glyph`) lacks replaced by its ASCII fallback
/// ([`FALLBACKS`]) or `?`. Borrowed when nothing changes.
pub fn displayable_with<'a>(
    text: &'a str,
    has_glyph: &mut dyn FnMut(char) -> bool,
) -> Cow<'a, str> {
    if text.chars().all(|c| c.is_ascii() || has_glyph(c)) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if c.is_ascii() || has_glyph(c) {
            out.push(c);
        } else if let Some((_, s)) = FALLBACKS.iter().find(|(k, _)| *k == c) {
            out.push_str(s);
        } else {
            out.push('?');
        }
    }
    Cow::Owned(out)
}

/// [`displayable_with`] with the context's proportional and monospace fonts (a character must
/// be in both: messages appear in either).
pub fn displayable<'a>(ctx: &egui::Context, text: &'a str) -> Cow<'a, str> {
    if text.is_ascii() {
        return Cow::Borrowed(text);
    }
    let prop = egui::FontId::proportional(14.0);
    let mono = egui::FontId::monospace(14.0);
    ctx.fonts_mut(|f| {
        displayable_with(text, &mut |c| {
            f.has_glyph(&prop, c) && f.has_glyph(&mono, c)
        })
        .into_owned()
    })
    .into()
}

/// Which overlay a canvas note is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoteTopic {
    /// The affine arc length polyline and what is built on it.
    Polyline,
    /// The spline fit.
    Fit,
    /// The curve's drawing (a vertex budget made it coarser).
    Drawing,
}

/// A note next to a curve: a short line (with the remedy) and the full message.
#[derive(Debug, Clone, PartialEq)]
pub struct CanvasNote {
    /// The curve.
    pub curve: usize,
    /// What it is about.
    pub topic: NoteTopic,
    /// One short line.
    pub short: String,
    /// The whole message (shown on hover).
    pub full: String,
    /// Whether the note offers "Split at corners" as a button (the polyline needs a curve
    /// without corners).
    pub split_at_corners: bool,
}

/// The most notes the canvas shows one by one; beyond that the last line summarises the rest
/// (an imported drawing with dozens of straight paths had a dozen overlapping labels running
/// off the canvas).
pub const MAX_CANVAS_NOTES: usize = 4;

/// A note's one-line label: "curve N: short" (N counted from 1), or the short text alone for
/// a note about the whole canvas.
pub fn note_label(n: &CanvasNote) -> String {
    if n.curve == usize::MAX {
        n.short.clone()
    } else {
        format!("curve {}: {}", n.curve.wrapping_add(1), n.short)
    }
}

/// The notes to paint: all of them up to [`MAX_CANVAS_NOTES`], else the first
/// `MAX_CANVAS_NOTES − 1` and one note for the whole canvas that counts the others and lists
/// them in full (its hover text).
pub fn notes_to_show(notes: &[CanvasNote]) -> Vec<CanvasNote> {
    if notes.len() <= MAX_CANVAS_NOTES {
        return notes.to_vec();
    }
    let keep = MAX_CANVAS_NOTES - 1;
    let rest = &notes[keep..];
    let mut out = notes[..keep].to_vec();
    out.push(CanvasNote {
        curve: usize::MAX,
        topic: rest[0].topic,
        short: format!("{} more notes (hover to list them)", rest.len()),
        full: rest.iter().map(note_label).collect::<Vec<_>>().join("\n"),
        split_at_corners: false,
    });
    out
}

/// The short form of an overlay's note: what went wrong and what to do, in a few words, chosen
/// by the error's kind (`None` for a drawing note, which has no error).
pub fn short_reason(topic: NoteTopic, err: Option<&DerivedError>) -> String {
    let what = match topic {
        NoteTopic::Polyline => "no AAL polyline",
        NoteTopic::Fit => "no spline fit",
        NoteTopic::Drawing => "drawing simplified",
    };
    let why = match err {
        _ if topic == NoteTopic::Drawing => "too many vertices at this zoom",
        None | Some(DerivedError::NoPolylinePiece) => "hover for details",
        Some(DerivedError::Undefined { .. }) => "the curve does not evaluate everywhere",
        Some(DerivedError::Geom(g)) => remedy(g),
    };
    format!("{what}: {why}")
}

/// What to do about a geometry error, by its kind.
fn remedy(err: &GeomError) -> &'static str {
    const CUSP: &str = "a cusp: split the curve there";
    match err {
        GeomError::Degenerate(d) => match d {
            Degenerate::AtCorners { .. } => "the curve has corners: split it there",
            Degenerate::Straight
            | Degenerate::NearlyStraight { .. }
            | Degenerate::StraightPiece { .. }
            | Degenerate::ClosedStraightPiece { .. } => {
                "the curve is straight here (affine length 0)"
            }
            Degenerate::Cusp { .. } | Degenerate::Singular { .. } | Degenerate::ZeroVelocity => {
                CUSP
            }
            Degenerate::TooManyInflections { cusps, .. } if !cusps.is_empty() => CUSP,
            Degenerate::TooManyInflections { .. } => {
                "more edges (n): one per inflection-free piece"
            }
            Degenerate::SinglePoint => "the curve is a single point",
            Degenerate::RunsPastEnd { .. }
            | Degenerate::MissesEnd { .. }
            | Degenerate::LeavesCurve { .. } => "fewer edges (n) or more samples may help",
            Degenerate::AalTooShort => "fewer edges (n)",
            _ => "hover for details",
        },
        GeomError::Invalid(
            Invalid::TooFew { .. }
            | Invalid::SamplesForEdges { .. }
            | Invalid::SamplesForPieces { .. },
        ) => "fewer edges (n)",
        GeomError::Invalid(Invalid::Tolerance { .. })
        | GeomError::NoConvergence(NoConvergence::NoArcWithin { .. }) => "try a larger tolerance",
        GeomError::NonFinite(_) => "the curve does not evaluate everywhere",
        _ => "hover for details",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn many_canvas_notes_are_summarised_in_one_line() {
        let note = |curve| CanvasNote {
            curve,
            topic: NoteTopic::Polyline,
            short: format!("reason {curve}"),
            full: String::new(),
            split_at_corners: false,
        };
        let few: Vec<CanvasNote> = (0..MAX_CANVAS_NOTES).map(note).collect();
        assert_eq!(notes_to_show(&few), few);
        let many: Vec<CanvasNote> = (0..12).map(note).collect();
        let shown = notes_to_show(&many);
        assert_eq!(shown.len(), MAX_CANVAS_NOTES);
        assert_eq!(shown[..3], many[..3]);
        let last = &shown[3];
        assert_eq!(last.curve, usize::MAX);
        assert_eq!(last.short, "9 more notes (hover to list them)");
        let lines: Vec<&str> = last.full.lines().collect();
        assert_eq!(lines.len(), 9);
        assert_eq!(lines[0], "curve 4: reason 3");
        assert_eq!(lines[8], "curve 12: reason 11");
    }

    #[test]
    fn missing_glyphs_become_ascii_and_known_ones_stay() {
        // A font with Greek but no mathematical operators.
        let mut has = |c: char| ('α'..='ω').contains(&c) || c == 'ψ';
        assert_eq!(
            displayable_with("det(f', f'') ≡ 0 for ψ", &mut has),
            "det(f', f'') == 0 for ψ"
        );
        assert!(matches!(
            displayable_with("plain text", &mut has),
            Cow::Borrowed(_)
        ));
        assert_eq!(displayable_with("a ⊕ b", &mut has), "a ? b");
    }

    #[test]
    fn status_messages_expire_and_clear_after_a_change() {
        let m = StatusMessage {
            text: "saved".into(),
            since: 100.0,
            revision: 3,
        };
        assert!(!m.expired(101.0, 3));
        assert!(!m.expired(101.0, 4), "too young to clear");
        assert!(m.expired(102.0, 4), "the document changed since");
        assert!(!m.expired(109.0, 3));
        assert!(m.expired(110.0, 3));
    }

    #[test]
    fn short_reasons_name_the_remedy_of_the_kind() {
        let geom = |e: GeomError| short_reason(NoteTopic::Polyline, Some(&DerivedError::Geom(e)));
        let corners = Degenerate::AtCorners {
            cause: Box::new(Degenerate::RunsPastEnd {
                piece: 0,
                tau: 1.5,
                n: 8,
            }),
            corners: vec![1.0, 2.0],
        };
        assert_eq!(
            geom(corners.into()),
            "no AAL polyline: the curve has corners: split it there"
        );
        assert_eq!(
            short_reason(
                NoteTopic::Fit,
                Some(&DerivedError::Geom(Degenerate::Straight.into()))
            ),
            "no spline fit: the curve is straight here (affine length 0)"
        );
        let inflections = |cusps: Vec<f64>| Degenerate::TooManyInflections {
            inflections: vec![0.25],
            cusps,
            edges: 1,
        };
        assert_eq!(
            geom(inflections(vec![0.5]).into()),
            "no AAL polyline: a cusp: split the curve there"
        );
        assert_eq!(
            geom(inflections(vec![]).into()),
            "no AAL polyline: more edges (n): one per inflection-free piece"
        );
        assert_eq!(
            short_reason(NoteTopic::Fit, Some(&DerivedError::Undefined { t: 0.5 })),
            "no spline fit: the curve does not evaluate everywhere"
        );
        assert_eq!(
            short_reason(NoteTopic::Drawing, None),
            "drawing simplified: too many vertices at this zoom"
        );
    }
}
