//! The pieces of the affine arc length polyline (Käferböck 4.4): the curve split at its
//! inflections (and cusps), the samples and the replacement curve f̃ over all of it (4.1), each
//! piece's edges n_i − n_{i−1} in proportion to its affine arc length with its own signed A, the
//! pieces constructed one after the other from the previous piece's last vertex (4.2–4.3), then
//! k_i, κ^m_i and ψ of the whole polyline.

// `!(x > 0.0)` and friends are deliberate here: they are also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec2;

use super::super::curve::ParamCurve;
use super::super::discrete::discrete_affine_curvature;
use super::super::error::{Degenerate, GeomError, Invalid, NonFinite};
use super::construct::{Built, PieceSpec, construct, golden};
use super::replacement::{Replacement, curve_param, replacement_curve};
use super::sampling::Eval;
use super::{AalParams, AalPiece, AalPolyline, GoldenDiagnostics, check_domain, default_samples};

/// Inflections within this fraction of the domain's length of an end or of each other are
/// rounding artefacts (e.g. a segment cut at an inflection) and would give empty pieces.
const INFLECTION_MERGE: f64 = 1e-6;

/// The curve is straight to rounding where S³ (an area: S is its affine arc length) is below this
/// fraction of the squared length of its sample polygon: for a curve of curvature κ over length
/// L, S³ ≈ κ L³ · L, so this is κ L ≈ 1e-12, a turn of the tangent below rounding.
const STRAIGHT_AREA_RATIO: f64 = 1e-12;

/// The first edge's initial end t1 is at least this fraction of an edge's affine length beyond
/// the piece's start (in the replacement parameter), so the golden bracket is never empty.
const MIN_FIRST_EDGE: f64 = 1e-9;

/// A piece's last vertex may miss the piece's end by at most this many edges (in affine arc
/// length): the construction's error stays within one edge where it follows the curve, so more
/// means it did not.
const MAX_END_OFFSET: f64 = 2.0;

/// How often a piece's A may be rescaled when its polygon ends off the piece's end (see
/// [`PieceContext::construct_piece`]): the covered length is nearly proportional to |A|^(1/3),
/// so one or two rescales normally land the end within an edge.
const MAX_RESCALES: usize = 8;

/// A piece built again may have inner edges between 1/1.5 and 1.5 edges |A|^(1/3) long in affine
/// arc length ([`PieceContext::follows`]): where the polygon follows the curve they stay within
/// ~10 % of |A|^(1/3), while one that zig-zags has edges 5 to 10 times apart.
const FOLLOW_RATIO: f64 = 1.5;

/// As [`affine_arc_length_polyline`](super::affine_arc_length_polyline), with the inflection
/// parameters given (sorted, strictly inside the domain; others are ignored). Each gives a piece
/// boundary, a sample with the exact tangent, and a shared vertex.
pub fn affine_arc_length_polyline_split<C: ParamCurve + ?Sized>(
    curve: &C,
    params: &AalParams,
    inflections: &[f64],
) -> Result<AalPolyline, GeomError> {
    let (ta, tb) = curve.domain();
    check_domain(ta, tb)?;
    let samples = checked_samples(params)?;
    let splits = piece_splits(ta, tb, inflections);
    let bounds: Vec<f64> = std::iter::once(ta)
        .chain(splits.iter().copied())
        .chain(std::iter::once(tb))
        .collect();
    check_pieces(params, samples, &splits)?;
    let ev = Eval::of(curve);
    let (rep, boundary_idx) = replacement_curve(curve, &ev, params.sampling, &bounds, samples)?;
    let s_total = check_not_straight(&rep)?;
    let edges = Edges::allocate(
        &rep,
        &boundary_idx,
        params.edges,
        s_total,
        params.min_piece_edges,
    )?;

    // Construct the pieces one after the other.
    let mut vertices: Vec<DVec2> = vec![rep.p[0]];
    let mut taus: Vec<f64> = vec![0.0];
    let mut pieces = Vec::with_capacity(bounds.len() - 1);
    for i in 0..bounds.len() - 1 {
        let x0 = *vertices.last().unwrap_or(&rep.p[0]);
        let tau0 = *taus.last().unwrap_or(&0.0);
        let ctx = PieceContext {
            rep: &rep,
            params,
            edges: &edges,
            end_arc: boundary_idx[i + 1],
            last_piece: i + 2 == bounds.len(),
        };
        let (mut piece, built) = ctx.construct_piece(i, x0, tau0)?;
        piece.span = (bounds[i], bounds[i + 1]);
        piece.golden.t1_curve = curve_param(&rep, &ev, piece.golden.t1);
        vertices.extend_from_slice(&built.x[1..]);
        taus.extend_from_slice(&built.tau[1..]);
        pieces.push(piece);
    }
    let params_out: Vec<f64> = taus
        .iter()
        .map(|&tau| curve_param(&rep, &ev, tau))
        .collect();
    let (k, kappa_m, psi) = curvatures_and_psi(&vertices, &mut pieces, params.edges);
    if vertices.iter().any(|v| !v.is_finite()) || !psi.is_finite() {
        return Err(NonFinite::Computed("the constructed polyline").into());
    }
    Ok(AalPolyline {
        vertices,
        params: params_out,
        pieces,
        k,
        kappa_m,
        psi,
        splits,
        samples: rep.p.len(),
        affine_length: s_total,
    })
}

/// The number of samples, after checking the edges, samples and golden-section tolerance.
fn checked_samples(params: &AalParams) -> Result<usize, GeomError> {
    let n = params.edges;
    if n < 2 {
        return Err(Invalid::TooFew {
            what: "an affine arc length polyline",
            items: "edges",
            needed: 2,
            got: n,
        }
        .into());
    }
    let samples = params.samples.unwrap_or_else(|| default_samples(n));
    if samples < n + 1 || samples < 3 {
        return Err(Invalid::SamplesForEdges { samples, edges: n }.into());
    }
    if !(params.tolerance > 0.0 && params.tolerance < 1.0) {
        return Err(Invalid::Tolerance {
            name: "golden-section tolerance",
            allowed: "in (0, 1)",
            value: params.tolerance,
        }
        .into());
    }
    Ok(samples)
}

/// The inflections strictly inside (ta, tb), sorted, without near-duplicates or near-ends
/// ([`INFLECTION_MERGE`]).
fn piece_splits(ta: f64, tb: f64, inflections: &[f64]) -> Vec<f64> {
    let mut splits: Vec<f64> = inflections
        .iter()
        .copied()
        .filter(|t| t.is_finite() && *t > ta && *t < tb)
        .collect();
    splits.sort_by(f64::total_cmp);
    let eps = INFLECTION_MERGE * (tb - ta);
    splits.retain(|t| *t - ta > eps && tb - *t > eps);
    splits.dedup_by(|x, y| (*x - *y).abs() <= eps);
    splits
}

/// Whether the pieces between the splits fit the parameters: one fixed t1 each, an edge each,
/// three sample arcs each.
fn check_pieces(params: &AalParams, samples: usize, splits: &[f64]) -> Result<(), GeomError> {
    let q = splits.len() + 1;
    if let Some(v) = &params.fixed_t1
        && v.len() != q
    {
        return Err(Invalid::FixedT1Count {
            given: v.len(),
            pieces: q,
        }
        .into());
    }
    if q > params.edges {
        return Err(Degenerate::TooManyInflections {
            inflections: splits.to_vec(),
            cusps: Vec::new(),
            edges: params.edges,
        }
        .into());
    }
    if samples < 3 * q + 1 {
        return Err(Invalid::SamplesForPieces { samples, pieces: q }.into());
    }
    Ok(())
}

/// The total affine arc length S of f̃, or the error for a curve that is a point or straight to
/// rounding ([`STRAIGHT_AREA_RATIO`]).
fn check_not_straight(rep: &Replacement) -> Result<f64, GeomError> {
    let chord: f64 = rep.p.windows(2).map(|w| (w[1] - w[0]).length()).sum();
    let s_total = rep.cum[rep.arcs()];
    if !(chord > 0.0) {
        return Err(Degenerate::SinglePoint.into());
    }
    if !(s_total.powi(3) > STRAIGHT_AREA_RATIO * chord * chord) {
        return Err(Degenerate::NearlyStraight {
            affine_length: s_total,
            length: chord,
        }
        .into());
    }
    Ok(s_total)
}

/// The pieces' affine lengths S̃_i, the signs of their A, and the edge allocation n_i
/// (Käferböck 4.4, step 2: n_1 : … : n_k : n ≈ S̃_1 : … : S̃_k : S, each piece at least
/// [`AalParams::min_piece_edges`] edges where n allows, else one).
struct Edges {
    /// Edges n of the whole polyline.
    n: usize,
    piece_len: Vec<f64>,
    piece_sign: Vec<f64>,
    /// n_0 = 0, n_1, …, n_q = n: the first vertex index of each piece, then n.
    nb: Vec<usize>,
}

impl Edges {
    fn allocate(
        rep: &Replacement,
        boundary_idx: &[usize],
        n: usize,
        s_total: f64,
        min_piece_edges: usize,
    ) -> Result<Self, GeomError> {
        let q = boundary_idx.len() - 1;
        let min = if min_piece_edges > 1 && n >= min_piece_edges * q {
            min_piece_edges
        } else {
            1
        };
        let piece_len: Vec<f64> = (0..q)
            .map(|i| rep.cum[boundary_idx[i + 1]] - rep.cum[boundary_idx[i]])
            .collect();
        let piece_sign: Vec<f64> = (0..q)
            .map(|i| {
                let s: f64 = rep.s[boundary_idx[i]..boundary_idx[i + 1]].iter().sum();
                if s < 0.0 { -1.0 } else { 1.0 }
            })
            .collect();
        if let Some(piece) = piece_len.iter().position(|&l| !(l > 0.0)) {
            return Err(Degenerate::StraightPiece { piece }.into());
        }
        let mut nb = vec![0usize];
        let mut acc = 0.0;
        for i in 0..q {
            acc += piece_len[i];
            let ideal = if i + 1 == q {
                n
            } else {
                (n as f64 * acc / s_total).round() as usize
            };
            let lo = nb[i] + min;
            let hi = n - min * (q - 1 - i);
            nb.push(ideal.clamp(lo, hi));
        }
        Ok(Self {
            n,
            piece_len,
            piece_sign,
            nb,
        })
    }
}

/// What the construction of one piece needs to know of the whole.
struct PieceContext<'a> {
    rep: &'a Replacement,
    params: &'a AalParams,
    edges: &'a Edges,
    /// The arc index of the piece's end on f̃.
    end_arc: usize,
    last_piece: bool,
}

/// How the first edge's end t1 of a piece was chosen.
struct FirstEdge {
    t1: f64,
    built: Built,
    iterations: usize,
    evaluations: usize,
    bracket: (f64, f64),
    initial_bracket: (f64, f64),
    converged: bool,
}

impl FirstEdge {
    /// A t1 that was not searched for (fixed, forced or initial), with its construction.
    fn fixed(t1: f64, built: Built, evaluations: usize) -> Self {
        Self {
            t1,
            built,
            iterations: 0,
            evaluations,
            bracket: (t1, t1),
            initial_bracket: (t1, t1),
            converged: true,
        }
    }
}

impl PieceContext<'_> {
    /// Piece i from x0 = f̃(τ0): its [`AalPiece`] (span and t1_curve left for the caller) and its
    /// vertices, or the error where the construction does not follow the curve.
    ///
    /// First as Käferböck 4.2 has it: A = ±(S_i/m)³ and t1 minimising ψ. The edges of an
    /// equal-area polygon are only approximately |A|^(1/3) long in affine arc length: where the
    /// affine curvature is large against the edges (the inner turns of a spiral) each edge is
    /// longer (or shorter) by a fraction that adds up over the piece; and ψ does not see whether
    /// the polygon follows the curve (on the parabola continued past the end its k are nearly
    /// constant, so a t1 whose polygon leaves the curve early can have the smallest ψ). Where
    /// that construction ends off the piece's end ([`Degenerate::RunsPastEnd`],
    /// [`Degenerate::MissesEnd`]), the piece is built again with constructions whose vertices
    /// stay on the curve preferred in the search ([`PieceSpec::strict_end`]), then with the edge
    /// |A|^(1/3) scaled by T / C (T the affine length from x_0 to the piece's end, C the length
    /// the polygon covered; geometric bisection once the end is bracketed), up to
    /// [`MAX_RESCALES`] times. A piece that ends within the tolerances at once is unchanged.
    fn construct_piece(
        &self,
        i: usize,
        x0: DVec2,
        tau0: f64,
    ) -> Result<(AalPiece, Built), GeomError> {
        let (rep, e) = (self.rep, self.edges);
        let m = e.nb[i + 1] - e.nb[i];
        let mut edge = e.piece_len[i] / m as f64;
        let mut strict_end = false;
        let mut first_error: Option<GeomError> = None;
        // Edges whose polygon ended short of the piece's end, and past it.
        let (mut short, mut long): (Option<f64>, Option<f64>) = (None, None);
        let mut rescales = 0;
        let (spec, first, end_offset) = loop {
            let mut spec = self.spec(i, m, e.piece_sign[i] * edge.powi(3));
            spec.strict_end = strict_end;
            let first = match self.first_edge(i, &spec, x0, tau0, self.t1_init(tau0, edge)) {
                Ok(first) => first,
                Err(err) => return Err(first_error.unwrap_or(err)),
            };
            let err = match self.check_piece(i, &spec, &first.built, tau0, edge) {
                Ok(end_offset) if !strict_end || self.follows(&first.built, edge) => {
                    break (spec, first, end_offset);
                }
                Ok(_) => match first_error {
                    Some(err) => return Err(err),
                    None => unreachable!("strict_end is set after the first error"),
                },
                Err(err) => err,
            };
            let ends_off = matches!(
                err,
                GeomError::Degenerate(
                    Degenerate::RunsPastEnd { .. } | Degenerate::MissesEnd { .. }
                )
            );
            let tau_last = *first.built.tau.last().unwrap_or(&tau0);
            let covered = rep.length_at(tau_last) - rep.length_at(tau0);
            let target = rep.cum[self.end_arc] - rep.length_at(tau0);
            let first_error = first_error.get_or_insert(err);
            if !(ends_off && rescales < MAX_RESCALES && covered > 0.0 && target > 0.0) {
                return Err(first_error.clone());
            }
            if !strict_end {
                strict_end = true;
                continue;
            }
            if covered < target {
                short = Some(edge);
            } else {
                long = Some(edge);
            }
            let guess = edge * target / covered;
            edge = match (short, long) {
                (Some(s), Some(l)) if !(guess > s.min(l) && guess < s.max(l)) => (s * l).sqrt(),
                _ => guess,
            };
            rescales += 1;
        };
        let t1_init = self.t1_init(tau0, edge);
        let piece = AalPiece {
            first: e.nb[i],
            last: e.nb[i + 1],
            a: spec.a,
            psi: 0.0,
            psi_range: (e.nb[i] + spec.k_lo, e.nb[i] + spec.k_hi),
            span: (0.0, 0.0),
            end_offset,
            golden: GoldenDiagnostics {
                iterations: first.iterations,
                evaluations: first.evaluations,
                initial_bracket: first.initial_bracket,
                bracket: first.bracket,
                t1_initial: t1_init,
                t1: first.t1,
                t1_curve: f64::NAN,
                converged: first.converged,
            },
        };
        Ok((piece, first.built))
    }

    /// Whether every inner edge (all but the first, which the search moves, and the last) of a
    /// construction covers between 1/[`FOLLOW_RATIO`] and [`FOLLOW_RATIO`] edges |A|^(1/3) of
    /// affine arc length on f̃: the test a piece built again ([`Self::construct_piece`]) must
    /// pass, so that a changed A or search order never gives a polygon that zig-zags along the
    /// curve (edges alternately short and long, as where an edge would span the inner turns of
    /// a spiral).
    fn follows(&self, built: &Built, edge: f64) -> bool {
        let inner = &built.tau[1..built.tau.len().saturating_sub(1).max(1)];
        inner.windows(2).all(|w| {
            let covered = (self.rep.length_at(w[1]) - self.rep.length_at(w[0])) / edge;
            (1.0 / FOLLOW_RATIO..=FOLLOW_RATIO).contains(&covered)
        })
    }

    /// The initial first-edge end: where the affine arc length of f̃ from τ0 reaches one edge
    /// (Käferböck 4.2), at least [`MIN_FIRST_EDGE`] of an edge beyond τ0, at most f̃'s end.
    fn t1_init(&self, tau0: f64, edge: f64) -> f64 {
        let rep = self.rep;
        rep.tau_at_length(rep.length_at(tau0) + edge)
            .max(tau0 + MIN_FIRST_EDGE * edge.max(1e-300))
            .min(rep.arcs() as f64)
    }

    /// The construction's specification for piece i with m edges and area a: where it may scan
    /// to on f̃, and which k make up its ψ (the `skip` values nearest an inflection left out).
    fn spec(&self, i: usize, m: usize, a: f64) -> PieceSpec {
        let n_arcs = self.rep.arcs();
        let lookahead = (4 * n_arcs.div_ceil(self.edges.n)).max(8);
        let skip_start = if i > 0 { self.params.skip } else { 0 };
        let skip_end = if self.last_piece { 0 } else { self.params.skip };
        // k_j (local) exist for j = 1..m−2.
        let (mut k_lo, mut k_hi) = (
            1 + skip_start,
            (m as isize - 2 - skip_end as isize).max(0) as usize,
        );
        if k_hi <= k_lo && m >= 4 {
            k_lo = 1;
            k_hi = m - 2;
        }
        PieceSpec {
            m,
            a,
            arc_limit: if self.last_piece {
                n_arcs
            } else {
                (self.end_arc + lookahead).min(n_arcs)
            },
            extend: true,
            k_lo,
            k_hi,
            end_fallback: if self.last_piece {
                None
            } else {
                Some(self.end_arc as f64)
            },
            strict_end: false,
        }
    }

    /// The first edge's end: fixed by the caller, the piece's end for a one-edge piece, the
    /// initial value where ψ has no terms, else the golden section search on
    /// [τ0, τ0 + 2 (t1_init − τ0)] (Käferböck 4.2).
    fn first_edge(
        &self,
        i: usize,
        spec: &PieceSpec,
        x0: DVec2,
        tau0: f64,
        t1_init: f64,
    ) -> Result<FirstEdge, GeomError> {
        let rep = self.rep;
        let n_arcs = rep.arcs();
        let fixed = self
            .params
            .fixed_t1
            .as_ref()
            .and_then(|v| v.get(i).copied());
        if let Some(ft) = fixed {
            if !(ft.is_finite() && ft > tau0 && ft <= n_arcs as f64) {
                return Err(Invalid::FixedT1Range {
                    piece: i,
                    value: ft,
                    lo: tau0,
                    hi: n_arcs as f64,
                }
                .into());
            }
            let mut built = Built::default();
            construct(rep, spec, x0, tau0, ft, &mut built);
            return Ok(FirstEdge::fixed(ft, built, 1));
        }
        if spec.m == 1 {
            let tau_end = self.end_arc as f64;
            let built = Built {
                x: vec![x0, rep.p[self.end_arc]],
                tau: vec![tau0, tau_end],
                ..Default::default()
            };
            return Ok(FirstEdge::fixed(tau_end, built, 0));
        }
        if spec.k_hi <= spec.k_lo {
            let mut built = Built::default();
            construct(rep, spec, x0, tau0, t1_init, &mut built);
            return Ok(FirstEdge::fixed(t1_init, built, 1));
        }
        let hi = (tau0 + 2.0 * (t1_init - tau0)).min(n_arcs as f64);
        let g = golden(
            rep,
            spec,
            x0,
            tau0,
            tau0,
            hi,
            self.params.tolerance,
            self.params.max_iterations,
        );
        Ok(FirstEdge {
            t1: g.x,
            built: g.value,
            iterations: g.iterations,
            evaluations: g.evaluations,
            bracket: g.bracket,
            initial_bracket: (tau0, hi),
            converged: g.converged,
        })
    }

    /// Whether the constructed piece follows the curve: every vertex built, all but the last on
    /// f̃ itself, the last within [`MAX_END_OFFSET`] edges of the piece's end. Returns that
    /// offset ([`AalPiece::end_offset`]).
    fn check_piece(
        &self,
        i: usize,
        spec: &PieceSpec,
        built: &Built,
        tau0: f64,
        edge: f64,
    ) -> Result<f64, GeomError> {
        let (rep, n) = (self.rep, self.edges.n);
        if built.missing > 0 {
            return Err(Degenerate::LeavesCurve {
                piece: i,
                area: spec.a,
                built: spec.m - built.missing,
                edges: spec.m,
                n,
            }
            .into());
        }
        let tau_last = *built.tau.last().unwrap_or(&tau0);
        if let Some(&tau) = built.tau[..built.tau.len() - 1]
            .iter()
            .find(|&&t| t > rep.arcs() as f64)
        {
            return Err(Degenerate::RunsPastEnd { piece: i, tau, n }.into());
        }
        let offset = (rep.length_at(tau_last) - rep.cum[self.end_arc]) / edge;
        if offset.abs() > MAX_END_OFFSET {
            return Err(Degenerate::MissesEnd {
                piece: i,
                offset,
                n,
            }
            .into());
        }
        Ok(offset)
    }
}

/// k_i (Käferböck eq. (4), from [`discrete_affine_curvature`]) and κ^m_i = k_i A^(−2/3) (eq. (7))
/// inside each piece (`None` across piece boundaries), and ψ per piece (stored) and in all.
#[allow(clippy::type_complexity)]
fn curvatures_and_psi(
    vertices: &[DVec2],
    pieces: &mut [AalPiece],
    n: usize,
) -> (Vec<Option<f64>>, Vec<Option<f64>>, f64) {
    let k_all = discrete_affine_curvature(vertices);
    let mut k = vec![None; n + 1];
    let mut kappa_m = vec![None; n + 1];
    for pc in pieces.iter() {
        let scale = pc.a.cbrt().powi(-2);
        for j in pc.first + 1..(pc.last.saturating_sub(1)) {
            if j + 2 <= pc.last {
                k[j] = k_all[j];
                kappa_m[j] = k_all[j].map(|kj| kj * scale);
            }
        }
    }
    let mut psi = 0.0;
    for pc in pieces.iter_mut() {
        let (lo, hi) = pc.psi_range;
        let mut s = 0.0;
        for j in lo..hi {
            if let (Some(a), Some(b)) = (k[j], k[j + 1]) {
                s += (b - a) * (b - a);
            }
        }
        pc.psi = s;
        psi += s;
    }
    (k, kappa_m, psi)
}
