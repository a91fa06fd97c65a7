//! Subpaths (user units) → document curves through the element's transform: Bézier paths with
//! arcs as cubics, or with exact arcs paths and exact elliptic formula curves.

use glam::{DAffine2, DMat2, DVec2};

use super::arc::{ArcKind, arc_cubics, cubics_for_arc};
use super::error::CurveError;
use super::path_data::{PathSeg, Subpath};
use super::transform::map_norm;
use super::walk::Walker;
use crate::geom::Bezier;
use crate::geom::path::Path;

impl Walker<'_, '_> {
    /// Converts a subpath (user units) into document curves through `ctm`: one path, or with
    /// [`super::ImportOptions::exact_arcs`] paths and exact elliptic formula curves in order.
    pub(super) fn subpath_to_curves(
        &mut self,
        sp: &Subpath,
        ctm: &DAffine2,
    ) -> Result<Vec<crate::geom::AnyCurve>, CurveError> {
        // Without exact arcs, or in a subpath with no proper arc, the subpath is one path
        // (closed where it ends with z).
        let mut cur = sp.start;
        let has_arc = sp.segments.iter().any(|s| {
            let proper = matches!(s.arc_kind(cur), Some(ArcKind::Arc(_)));
            cur = s.end();
            proper
        });
        if !self.exact_arcs || !has_arc {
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
         -> Result<(), CurveError> {
            if let Some((c, n, t0, t1)) = p.take() {
                out.push(exact_ellipse_arc(c, n, t0, t1)?.into());
            }
            Ok(())
        };
        for s in &sp.segments {
            let arc = match s.arc_kind(cur) {
                Some(ArcKind::Arc(a)) => Some(a),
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
    fn subpath_to_path(
        &mut self,
        sp: &Subpath,
        ctm: &DAffine2,
    ) -> Result<Option<Path>, CurveError> {
        let scale = map_norm(ctm);
        let mut segs: Vec<Bezier> = Vec::new();
        let mut cur = sp.start;
        let tp = |p: DVec2| ctm.transform_point2(p);
        let mk = |pts: Vec<DVec2>| Bezier::new(pts).map_err(CurveError::from);
        for s in &sp.segments {
            match *s {
                PathSeg::Line(p) => segs.push(mk(vec![tp(cur), tp(p)])?),
                PathSeg::Quad(c, p) => segs.push(mk(vec![tp(cur), tp(c), tp(p)])?),
                PathSeg::Cubic(c1, c2, p) => segs.push(mk(vec![tp(cur), tp(c1), tp(c2), tp(p)])?),
                PathSeg::Arc { to, .. } => match s.arc_kind(cur).unwrap_or(ArcKind::Omitted) {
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
            .map_err(CurveError::from)
    }
}

/// The exact elliptic arc c + N·(cos t, sin t), t from `t0` to `t1`, as a formula curve (numbers
/// written as shortest round-trip decimals; a decreasing sweep is parametrised by s = −t).
fn exact_ellipse_arc(
    c: DVec2,
    n: DMat2,
    t0: f64,
    t1: f64,
) -> Result<crate::geom::formula::FormulaCurve, CurveError> {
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
        .map_err(CurveError::from)
}
