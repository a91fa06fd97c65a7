//! A chain of conic arcs and line segments: the document's form of a conic spline (the pencil's
//! conic output, an optimal spline kept as a curve).
//!
//! Each arc is a [`ConicArc`] in pencil form (end points, end tangents, μ), so half an ellipse or
//! an arc turning by π or more is one piece. Piece i has the parameter range [i, i + 1]; inside
//! it u ∈ [0, 1] maps linearly to the ray angle φ = u φ_c of [`ConicArc::point_on_ray`] (the
//! rays from P0 sweep the arc once, so the parametrisation is regular: at φ = 0 the speed is
//! along T0). Derivatives of every order come from evaluating that formula on Taylor jets
//! ([`super::jet`]), so they are exact up to rounding.
//!
//! Under an affine map x ↦ Mx + v a conic arc maps to a conic arc: the end points and tangents
//! map, and μ is the pencil member through the image of the arc's middle point.

use glam::{DAffine2, DVec2};

use super::bezier::Bezier;
use super::conic::ConicKind;
use super::conic_arc::{ConicArc, EndFrame};
use super::conic_spline::{ArcType, ConicSpline};
use super::curve::{Derivs, MAX_DERIV, ParamCurve};
use super::error::{GeomError, Invalid, NonFinite};
use super::jet::Taylor;

/// One piece of a [`ConicPath`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum ConicPiece {
    /// A straight segment.
    Line {
        /// Start point.
        p0: DVec2,
        /// End point.
        p2: DVec2,
    },
    /// A conic arc.
    Arc {
        /// The arc.
        arc: ConicArc,
    },
}

impl ConicPiece {
    /// Start point.
    pub fn start(&self) -> DVec2 {
        match self {
            ConicPiece::Line { p0, .. } => *p0,
            ConicPiece::Arc { arc } => arc.p0,
        }
    }

    /// End point.
    pub fn end(&self) -> DVec2 {
        match self {
            ConicPiece::Line { p2, .. } => *p2,
            ConicPiece::Arc { arc } => arc.p2,
        }
    }

    /// The affine type (lines are [`ArcType::Line`]).
    pub fn arc_type(&self) -> ArcType {
        match self {
            ConicPiece::Line { .. } => ArcType::Line,
            ConicPiece::Arc { arc } => match arc.kind() {
                ConicKind::Ellipse => ArcType::Ellipse,
                ConicKind::Hyperbola => ArcType::Hyperbola,
                _ => ArcType::Parabola,
            },
        }
    }

    /// Derivatives up to `order` at u ∈ [0, 1] (piece parameter).
    fn derivs(&self, u: f64, order: usize) -> Derivs {
        let mut out = [DVec2::ZERO; MAX_DERIV + 1];
        match self {
            ConicPiece::Line { p0, p2 } => {
                out[0] = *p0 + (*p2 - *p0) * u;
                if order >= 1 {
                    out[1] = *p2 - *p0;
                }
            }
            ConicPiece::Arc { arc } => {
                // Only as many Taylor coefficients as asked for (the drawing and the overlays
                // mostly want f and f'; the jet costs N² per product).
                let mut put = |xs: &[f64], ys: &[f64]| {
                    for (k, o) in out.iter_mut().enumerate().take(xs.len().min(order + 1)) {
                        *o = DVec2::new(xs[k], ys[k]);
                    }
                };
                match order {
                    0 | 1 => {
                        let [x, y] = arc_jet::<2>(arc, u);
                        put(&x.derivatives(), &y.derivatives());
                    }
                    2 => {
                        let [x, y] = arc_jet::<3>(arc, u);
                        put(&x.derivatives(), &y.derivatives());
                    }
                    _ => {
                        let [x, y] = arc_jet::<{ MAX_DERIV + 1 }>(arc, u);
                        put(&x.derivatives(), &y.derivatives());
                    }
                }
            }
        }
        out
    }
}

/// The Taylor jets of x(u) and y(u) of an arc (u ∈ [0, 1] ↦ φ = u φ_c), N coefficients:
/// [`ConicArc::point_on_ray`] evaluated on jets.
fn arc_jet<const N: usize>(arc: &ConicArc, u: f64) -> [Taylor<N>; 2] {
    let f = arc.frame();
    let span = arc.ray_span();
    let phi = Taylor::<N>::variable(u) * (f.sense * span);
    let (s, c) = phi.sin_cos();
    let vx = c * f.t0.x - s * f.t0.y;
    let vy = s * f.t0.x + c * f.t0.y;
    let det_with = |w: DVec2| vy * w.x - vx * w.y; // [w, v]
    let l2p0 = super::curve::det(f.t2, f.p0 - f.p2);
    let a = det_with(f.t0);
    let m = det_with(f.chord);
    let den = a * det_with(f.t2) - m * m * arc.mu;
    let r = a * (-l2p0) / den;
    [r * vx + f.p0.x, r * vy + f.p0.y]
}

/// A chain of [`ConicPiece`]s, each starting where the previous one ends.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "Vec<ConicPiece>", into = "Vec<ConicPiece>")]
pub struct ConicPath {
    pieces: Vec<ConicPiece>,
}

impl TryFrom<Vec<ConicPiece>> for ConicPath {
    type Error = GeomError;
    fn try_from(pieces: Vec<ConicPiece>) -> Result<Self, GeomError> {
        ConicPath::new(pieces)
    }
}

impl From<ConicPath> for Vec<ConicPiece> {
    fn from(p: ConicPath) -> Self {
        p.pieces
    }
}

impl ConicPath {
    /// A path from its pieces. Errors: no pieces; non-finite data; an arc that is not a valid
    /// pencil arc (re-validated through [`ConicArc::new`]); a gap between consecutive pieces
    /// larger than 1e-9 of the pieces' extent (smaller gaps are closed by moving the later
    /// start).
    pub fn new(mut pieces: Vec<ConicPiece>) -> Result<Self, GeomError> {
        if pieces.is_empty() {
            return Err(Invalid::TooFew {
                what: "a conic path",
                items: "pieces",
                needed: 1,
                got: 0,
            }
            .into());
        }
        for (i, p) in pieces.iter_mut().enumerate() {
            match p {
                ConicPiece::Line { p0, p2 } => {
                    if !(p0.is_finite() && p2.is_finite()) {
                        let point = if p0.is_finite() { *p2 } else { *p0 };
                        return Err(NonFinite::PiecePoint { piece: i, point }.into());
                    }
                }
                ConicPiece::Arc { arc } => {
                    *arc = ConicArc::new(arc.p0, arc.tangent0, arc.p2, arc.tangent2, arc.mu)
                        .map_err(|e| Invalid::ConicPathPiece {
                            index: i,
                            error: Box::new(e),
                        })?;
                }
            }
        }
        let extent = pieces
            .iter()
            .flat_map(|p| [p.start(), p.end()])
            .map(|q| q.abs().max_element())
            .fold(0.0, f64::max)
            .max(1e-300);
        for i in 1..pieces.len() {
            let (end, start) = (pieces[i - 1].end(), pieces[i].start());
            let gap = (end - start).length();
            if gap > 1e-9 * extent {
                return Err(Invalid::PiecesDoNotMeet {
                    from: i - 1,
                    to: i,
                    gap,
                }
                .into());
            }
            match &mut pieces[i] {
                ConicPiece::Line { p0, .. } => *p0 = end,
                ConicPiece::Arc { arc } => arc.p0 = end,
            }
        }
        Ok(Self { pieces })
    }

    /// The arcs of an optimal spline, in order (arcs without a pencil form are its lines).
    pub fn from_spline(spline: &ConicSpline) -> Result<Self, GeomError> {
        let pieces = spline
            .arcs
            .iter()
            .map(|a| match (&a.arc, a.arc_type) {
                (Some(arc), t) if t != ArcType::Line => ConicPiece::Arc { arc: *arc },
                _ => ConicPiece::Line { p0: a.p0, p2: a.p2 },
            })
            .collect();
        Self::new(pieces)
    }

    /// The pieces.
    pub fn pieces(&self) -> &[ConicPiece] {
        &self.pieces
    }

    /// The end points of the pieces (n + 1 points): the path's on-curve control points.
    pub fn joints(&self) -> Vec<DVec2> {
        let mut v = vec![self.pieces[0].start()];
        v.extend(self.pieces.iter().map(ConicPiece::end));
        v
    }

    /// The path with joint `i` (numbered as in [`Self::joints`]) moved to `p`: the pieces
    /// meeting there keep their end tangents and their shape parameter μ/μ_p (μ_p: the
    /// parabola of the new pencil; 1/w² of the rational form; μ itself where the tangents are
    /// parallel). Errors: no joint i, or an arc the move makes invalid (its tangents must both
    /// turn towards the new chord).
    pub fn with_joint_moved(&self, i: usize, p: DVec2) -> Result<ConicPath, GeomError> {
        let n = self.pieces.len();
        if i > n {
            return Err(Invalid::NoJoint(i).into());
        }
        let mut pieces = self.pieces.clone();
        let moved = |piece: &mut ConicPiece, start: bool| -> Result<(), GeomError> {
            match piece {
                ConicPiece::Line { p0, p2 } => {
                    if start {
                        *p0 = p;
                    } else {
                        *p2 = p;
                    }
                }
                ConicPiece::Arc { arc } => {
                    let old = arc.frame();
                    let (p0, p2) = if start { (p, arc.p2) } else { (arc.p0, p) };
                    let f = EndFrame::new(p0, arc.tangent0, p2, arc.tangent2)?;
                    let mu = if old.mu_parabola > 0.0 && f.mu_parabola > 0.0 {
                        arc.mu / old.mu_parabola * f.mu_parabola
                    } else {
                        arc.mu
                    };
                    *arc = ConicArc::from_frame(&f, mu)?;
                }
            }
            Ok(())
        };
        if i > 0 {
            moved(&mut pieces[i - 1], false)?;
        }
        if i < n {
            moved(&mut pieces[i], true)?;
        }
        ConicPath::new(pieces)
    }

    /// The image under an affine map (`None` where the map is singular or an arc degenerates).
    pub fn transformed(&self, map: &DAffine2) -> Option<ConicPath> {
        let pieces = self
            .pieces
            .iter()
            .map(|p| match p {
                ConicPiece::Line { p0, p2 } => Some(ConicPiece::Line {
                    p0: map.transform_point2(*p0),
                    p2: map.transform_point2(*p2),
                }),
                ConicPiece::Arc { arc } => {
                    let mid = map.transform_point2(arc.point_on_ray(0.5 * arc.ray_span()));
                    let (p0, p2) = (map.transform_point2(arc.p0), map.transform_point2(arc.p2));
                    let (t0, t2) = (
                        map.transform_vector2(arc.tangent0),
                        map.transform_vector2(arc.tangent2),
                    );
                    let f = EndFrame::new(p0, t0, p2, t2).ok()?;
                    let mu = f.mu_through(mid)?;
                    Some(ConicPiece::Arc {
                        arc: ConicArc::from_frame(&f, mu).ok()?,
                    })
                }
            })
            .collect::<Option<Vec<_>>>()?;
        ConicPath::new(pieces).ok()
    }
}

impl ParamCurve for ConicPath {
    fn domain(&self) -> (f64, f64) {
        (0.0, self.pieces.len() as f64)
    }

    fn derivs(&self, t: f64, order: usize) -> Derivs {
        let (i, u) = super::curve::unit_piece(t, self.pieces.len());
        self.pieces[i].derivs(u, order)
    }

    fn breaks(&self) -> Vec<f64> {
        (1..self.pieces.len()).map(|i| i as f64).collect()
    }

    fn bernstein_pieces(&self) -> Option<Vec<(Bezier, f64, f64)>> {
        None
    }

    fn conic_chain_signs(&self) -> Option<Vec<f64>> {
        Some(
            self.pieces
                .iter()
                .map(|p| match p {
                    ConicPiece::Line { .. } => 0.0,
                    // One sign on the whole arc (a conic arc does not inflect): at its middle.
                    ConicPiece::Arc { .. } => {
                        let d = p.derivs(0.5, 2);
                        let s = super::curve::det(d[1], d[2]);
                        if s > 0.0 {
                            1.0
                        } else if s < 0.0 {
                            -1.0
                        } else {
                            0.0
                        }
                    }
                })
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arc(p0: (f64, f64), t0: (f64, f64), p2: (f64, f64), t2: (f64, f64), mu: f64) -> ConicArc {
        ConicArc::new(
            DVec2::new(p0.0, p0.1),
            DVec2::new(t0.0, t0.1),
            DVec2::new(p2.0, p2.1),
            DVec2::new(t2.0, t2.1),
            mu,
        )
        .expect("arc")
    }

    /// Half of the unit circle, one arc (parallel end tangents): on the circle, derivatives
    /// equal to central differences of the points, and the ends where they should be.
    #[test]
    fn half_circle_is_one_piece_with_exact_derivatives() {
        let frame = EndFrame::new(
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 1.0),
            DVec2::new(-1.0, 0.0),
            DVec2::new(0.0, -1.0),
        )
        .expect("frame");
        let mu = frame.mu_through(DVec2::new(0.0, 1.0)).expect("mu");
        let a = ConicArc::from_frame(&frame, mu).expect("arc");
        let path = ConicPath::new(vec![ConicPiece::Arc { arc: a }]).expect("path");
        assert!((path.eval(0.0) - DVec2::new(1.0, 0.0)).length() < 1e-14);
        assert!((path.eval(1.0) - DVec2::new(-1.0, 0.0)).length() < 1e-12);
        let h = 1e-5;
        for i in 1..20 {
            let u = i as f64 / 20.0;
            let d = path.derivs(u, 3);
            assert!(
                (d[0].length() - 1.0).abs() < 1e-12,
                "{u}: radius {}",
                d[0].length()
            );
            assert!(d[0].y > 0.0);
            let fd1 = (path.eval(u + h) - path.eval(u - h)) / (2.0 * h);
            assert!((d[1] - fd1).length() < 1e-8 * d[1].length().max(1.0));
            let fd2 = (path.derivs(u + h, 1)[1] - path.derivs(u - h, 1)[1]) / (2.0 * h);
            assert!((d[2] - fd2).length() < 1e-6 * d[2].length().max(1.0));
            let fd3 = (path.derivs(u + h, 2)[2] - path.derivs(u - h, 2)[2]) / (2.0 * h);
            assert!((d[3] - fd3).length() < 1e-4 * d[3].length().max(1.0));
            // Tangent to the circle.
            assert!(d[0].dot(d[1]).abs() < 1e-10 * d[1].length());
        }
    }

    /// An affine map sends the arc onto the image conic: every mapped sample lies on the
    /// transformed path's implicit conic.
    #[test]
    fn affine_image_is_the_image_arc() {
        let a = arc((0.0, 0.0), (1.0, 0.0), (4.0, 3.0), (0.0, 1.0), 0.3);
        let path = ConicPath::new(vec![
            ConicPiece::Arc { arc: a },
            ConicPiece::Line {
                p0: DVec2::new(4.0, 3.0),
                p2: DVec2::new(4.0, 6.0),
            },
        ])
        .expect("path");
        let map = DAffine2::from_cols_array(&[2.0, 0.5, -0.3, 1.5, 7.0, -2.0]);
        let img = path.transformed(&map).expect("image");
        let ConicPiece::Arc { arc: b } = img.pieces()[0] else {
            panic!("not an arc")
        };
        for i in 0..=16 {
            let q = map.transform_point2(path.eval(i as f64 / 16.0));
            let v = b.q(q);
            assert!(v.abs() < 1e-9 * (1.0 + q.length_squared()), "{i}: {v}");
        }
        assert!((img.eval(2.0) - map.transform_point2(DVec2::new(4.0, 6.0))).length() < 1e-12);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(ConicPath::new(vec![]).is_err());
        let gap = ConicPath::new(vec![
            ConicPiece::Line {
                p0: DVec2::ZERO,
                p2: DVec2::X,
            },
            ConicPiece::Line {
                p0: DVec2::Y,
                p2: DVec2::ONE,
            },
        ]);
        assert!(gap.is_err());
        let nan = ConicPath::new(vec![ConicPiece::Line {
            p0: DVec2::NAN,
            p2: DVec2::X,
        }]);
        assert!(nan.is_err());
        // A malformed file: μ ≤ 0 is no arc.
        let text = r#"[{"type":"arc","arc":{"p0":[0,0],"p2":[1,1],"tangent0":[1,0],"tangent2":[0,1],"mu":-1}}]"#;
        assert!(serde_json::from_str::<ConicPath>(text).is_err());
        let ok = r#"[{"type":"arc","arc":{"p0":[0,0],"p2":[1,1],"tangent0":[1,0],"tangent2":[0,1],"mu":0.5}}]"#;
        let p: ConicPath = serde_json::from_str(ok).expect("valid");
        let back = serde_json::to_string(&p).expect("json");
        assert_eq!(serde_json::from_str::<ConicPath>(&back).expect("again"), p);
    }

    #[test]
    fn critical_points_of_a_conic_spline_are_its_inflection_joints() {
        use crate::geom::conic_spline::{Tolerance, optimal_conic_spline};
        use crate::geom::critical::{critical_points, cusps, inflections, sextactic_points};
        // The degree-8 default curve: two inflections and two sextactic points (Bézier closed
        // forms), where the conic spline splits.
        let b = Bezier::new(
            [
                (0.0, 0.0),
                (60.0, 160.0),
                (160.0, 200.0),
                (260.0, 120.0),
                (300.0, 0.0),
                (360.0, -100.0),
                (460.0, -60.0),
                (520.0, 60.0),
                (600.0, 80.0),
            ]
            .iter()
            .map(|&(x, y)| DVec2::new(x, y))
            .collect(),
        )
        .expect("bezier");
        let src = inflections(&b);
        assert_eq!(src.len(), 2);
        assert_eq!(sextactic_points(&b).len(), 2);
        let sp = optimal_conic_spline(&b, Tolerance::Absolute(0.5)).expect("spline");
        let cp = ConicPath::from_spline(&sp).expect("conic path");
        // Joint k of the path is between arcs k − 1 and k; the inflection joints are where an
        // arc ends at a source inflection.
        let expected: Vec<f64> = (1..sp.arcs.len())
            .filter(|&k| {
                src.iter().any(|&t| {
                    (sp.arcs[k - 1].t1 - t).abs() < 1e-9 && (sp.arcs[k].t0 - t).abs() < 1e-9
                })
            })
            .map(|k| k as f64)
            .collect();
        assert_eq!(expected.len(), 2);
        assert_eq!(inflections(&cp), expected);
        // Affine curvature is constant on each arc: no sextactic points (a search on dk/dr ≡ 0
        // found 185 from rounding noise), and the arcs are regular.
        assert!(sextactic_points(&cp).is_empty());
        assert!(cusps(&cp).is_empty());
        let (c, i, x) = critical_points(&cp, true);
        assert!(c.is_empty() && x.is_empty());
        assert_eq!(i, expected);
        // Through the document's curve type too.
        let any = crate::geom::AnyCurve::Conic { conic: cp };
        assert_eq!(inflections(&any), expected);
        assert!(sextactic_points(&any).is_empty());
    }
}
