//! The pieces of the affine arc length polyline (Käferböck 4.4): the curve split at its
//! inflections (and cusps), the samples and the replacement curve f̃ over all of it (4.1), each
//! piece's edges n_i − n_{i−1} in proportion to its affine arc length with its own signed A, the
//! pieces constructed one after the other from the previous piece's last vertex (4.2–4.3), then
//! k_i, κ^m_i and ψ of the whole polyline.

// `!(x > 0.0)` and friends are deliberate here: they are also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec2;

use super::super::curve::{GeomError, ParamCurve};
use super::super::discrete::discrete_affine_curvature;
use super::construct::{Built, PieceSpec, construct, golden};
use super::replacement::{build_replacement, curve_param};
use super::sampling::{ArcTable, Eval, bez_pieces};
use super::{
    AalParams, AalPiece, AalPolyline, GoldenDiagnostics, SamplingMode, check_domain,
    default_samples,
};

/// As [`affine_arc_length_polyline`], with the inflection parameters given (sorted, strictly
/// inside the domain; others are ignored). Each gives a piece boundary, a sample with the exact
/// tangent, and a shared vertex.
pub fn affine_arc_length_polyline_split<C: ParamCurve + ?Sized>(
    curve: &C,
    params: &AalParams,
    inflections: &[f64],
) -> Result<AalPolyline, GeomError> {
    let (ta, tb) = curve.domain();
    check_domain(ta, tb)?;
    let n = params.edges;
    if n < 2 {
        return Err(GeomError::Invalid(format!(
            "need at least 2 edges, got {n}"
        )));
    }
    let samples = params.samples.unwrap_or_else(|| default_samples(n));
    if samples < n + 1 || samples < 3 {
        return Err(GeomError::Invalid(format!(
            "{samples} samples are too few for {n} edges (need at least n + 1)"
        )));
    }
    if !(params.tolerance > 0.0 && params.tolerance < 1.0) {
        return Err(GeomError::Invalid(format!(
            "golden-section tolerance must lie in (0, 1), got {}",
            params.tolerance
        )));
    }
    let mut splits: Vec<f64> = inflections
        .iter()
        .copied()
        .filter(|t| t.is_finite() && *t > ta && *t < tb)
        .collect();
    splits.sort_by(f64::total_cmp);
    // Inflections within 1e-6 of the domain's length of an end or of each other are rounding
    // artefacts (e.g. a segment cut at an inflection) and would give empty pieces.
    let eps = 1e-6 * (tb - ta);
    splits.retain(|t| *t - ta > eps && tb - *t > eps);
    splits.dedup_by(|x, y| (*x - *y).abs() <= eps);
    let bounds: Vec<f64> = std::iter::once(ta)
        .chain(splits.iter().copied())
        .chain(std::iter::once(tb))
        .collect();
    let q = bounds.len() - 1;
    if let Some(v) = &params.fixed_t1
        && v.len() != q
    {
        return Err(GeomError::Invalid(format!(
            "fixed_t1 has {} values for {q} pieces",
            v.len()
        )));
    }
    if q > n {
        return Err(GeomError::Degenerate(format!(
            "{} inflections need at least {q} edges, got {n}",
            q - 1
        )));
    }
    if samples < 3 * q + 1 {
        return Err(GeomError::Invalid(format!(
            "{samples} samples are too few for {q} inflection-free pieces"
        )));
    }

    let ev: Eval<'_, C> = match curve.bernstein_pieces() {
        Some(p) if !p.is_empty() => Eval::Bez(bez_pieces(p)),
        _ => Eval::Generic(curve),
    };

    // Sample allocation per piece: proportional to the affine (or parameter) length, ≥ 3 arcs.
    let mut tables = Vec::with_capacity(q);
    let mut weights = Vec::with_capacity(q);
    for i in 0..q {
        match params.sampling {
            SamplingMode::AffineArcLength => {
                let tab = ArcTable::new(&ev, bounds[i], bounds[i + 1])?;
                weights.push(tab.total);
                tables.push(Some(tab));
            }
            SamplingMode::Parameter => {
                weights.push(bounds[i + 1] - bounds[i]);
                tables.push(None);
            }
        }
    }
    let wsum: f64 = weights.iter().sum();
    if !wsum.is_finite() {
        return Err(GeomError::NonFinite("the curve's affine arc length".into()));
    }
    if wsum <= 0.0 {
        return Err(GeomError::Degenerate(
            "the curve is straight (det(f', f'') ≡ 0)".into(),
        ));
    }
    let arcs = allocate(samples - 1, &weights, 3);

    // Samples, with exact tangents at the ends and the inflections.
    let mut pt = Vec::with_capacity(samples);
    let mut tt = Vec::with_capacity(samples);
    let mut boundary_idx = vec![0usize];
    for i in 0..q {
        let (a, b) = (bounds[i], bounds[i + 1]);
        let m = arcs[i];
        if i == 0 {
            tt.push(a);
        }
        for k in 1..=m {
            let t = if k == m {
                b
            } else {
                // A straight piece (affine arc length 0, e.g. a cubic written as a line with
                // its handles on its ends) has nothing to invert: uniform in the parameter.
                match &tables[i] {
                    Some(tab) if tab.total > 0.0 => tab.invert(tab.total * k as f64 / m as f64),
                    _ => a + (b - a) * k as f64 / m as f64,
                }
            };
            tt.push(t);
        }
        boundary_idx.push(tt.len() - 1);
    }
    for &t in &tt {
        let p = ev.point(t);
        if !p.is_finite() {
            return Err(GeomError::NonFinite(format!("f({t}) = ({}, {})", p.x, p.y)));
        }
        pt.push(p);
    }
    let ns = pt.len();
    let mut in_dir = vec![DVec2::ZERO; ns];
    let mut out_dir = vec![DVec2::ZERO; ns];
    for j in 1..ns - 1 {
        in_dir[j] = pt[j + 1] - pt[j - 1];
        out_dir[j] = in_dir[j];
    }
    let tscale = (tb - ta) / (ns - 1) as f64;
    let (lo, hi) = pt
        .iter()
        .fold((pt[0], pt[0]), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let size = (hi - lo).length();
    let quad_start = 4.0 * pt[1] - 3.0 * pt[0] - pt[2];
    let quad_end = 3.0 * pt[ns - 1] - 4.0 * pt[ns - 2] + pt[ns - 3];
    out_dir[0] = Eval::tangent(curve, ta, 1.0, tscale, size).unwrap_or(quad_start);
    in_dir[ns - 1] = Eval::tangent(curve, tb, -1.0, tscale, size).unwrap_or(quad_end);
    for &j in &boundary_idx[1..q] {
        let t = tt[j];
        let fwd = Eval::tangent(curve, t, 1.0, tscale, size).unwrap_or(in_dir[j]);
        let bwd = Eval::tangent(curve, t, -1.0, tscale, size).unwrap_or(in_dir[j]);
        out_dir[j] = fwd;
        in_dir[j] = bwd;
    }
    if in_dir.iter().chain(&out_dir).any(|d| !d.is_finite()) {
        return Err(GeomError::NonFinite("a tangent of the curve".into()));
    }
    let rep = build_replacement(pt, tt, &in_dir, &out_dir);

    // Degeneracy: a point, or straight to rounding.
    let chord: f64 = rep.p.windows(2).map(|w| (w[1] - w[0]).length()).sum();
    let s_total = rep.cum[rep.arcs()];
    if !(chord > 0.0) {
        return Err(GeomError::Degenerate("the curve is a single point".into()));
    }
    if !(s_total.powi(3) > 1e-12 * chord * chord) {
        return Err(GeomError::Degenerate(format!(
            "the curve is straight: affine arc length {s_total:e} for Euclidean length {chord:e}"
        )));
    }

    // Piece lengths S̃ and edge allocation n_i (Käferböck 4.4, step 2).
    let piece_len: Vec<f64> = (0..q)
        .map(|i| rep.cum[boundary_idx[i + 1]] - rep.cum[boundary_idx[i]])
        .collect();
    let piece_sign: Vec<f64> = (0..q)
        .map(|i| {
            let s: f64 = rep.s[boundary_idx[i]..boundary_idx[i + 1]].iter().sum();
            if s < 0.0 { -1.0 } else { 1.0 }
        })
        .collect();
    if let Some(i) = piece_len.iter().position(|&l| !(l > 0.0)) {
        return Err(GeomError::Degenerate(format!(
            "piece {i} of the curve (between inflections) is straight"
        )));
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
        let lo = nb[i] + 1;
        let hi = n - (q - 1 - i);
        nb.push(ideal.clamp(lo, hi));
    }

    // Construct the pieces one after the other.
    let mut vertices: Vec<DVec2> = vec![rep.p[0]];
    let mut taus: Vec<f64> = vec![0.0];
    let mut pieces = Vec::with_capacity(q);
    let n_arcs = rep.arcs();
    for i in 0..q {
        let m = nb[i + 1] - nb[i];
        let edge = piece_len[i] / m as f64;
        let a_piece = piece_sign[i] * edge.powi(3);
        let x0 = *vertices.last().unwrap_or(&rep.p[0]);
        let tau0 = *taus.last().unwrap_or(&0.0);
        let end_arc = boundary_idx[i + 1];
        let last_piece = i + 1 == q;
        let lookahead = (4 * n_arcs.div_ceil(n)).max(8);
        let skip_start = if i > 0 { params.skip } else { 0 };
        let skip_end = if last_piece { 0 } else { params.skip };
        // k_j (local) exist for j = 1..m−2.
        let (mut k_lo, mut k_hi) = (
            1 + skip_start,
            (m as isize - 2 - skip_end as isize).max(0) as usize,
        );
        if k_hi <= k_lo && m >= 4 {
            k_lo = 1;
            k_hi = m - 2;
        }
        let spec = PieceSpec {
            m,
            a: a_piece,
            arc_limit: if last_piece {
                n_arcs
            } else {
                (end_arc + lookahead).min(n_arcs)
            },
            extend: true,
            k_lo,
            k_hi,
            end_fallback: if last_piece {
                None
            } else {
                Some(end_arc as f64)
            },
        };
        let t1_init = rep
            .tau_at_length(rep.length_at(tau0) + edge)
            .max(tau0 + 1e-9 * edge.max(1e-300))
            .min(n_arcs as f64);
        let (t1, built, iterations, evaluations, bracket, converged, initial_bracket);
        let fixed = params.fixed_t1.as_ref().and_then(|v| v.get(i).copied());
        if let Some(ft) = fixed {
            if !(ft.is_finite() && ft > tau0 && ft <= n_arcs as f64) {
                return Err(GeomError::Invalid(format!(
                    "fixed t1 = {ft} of piece {i} must lie in ({tau0}, {n_arcs}]"
                )));
            }
            let mut bb = Built::default();
            construct(&rep, &spec, x0, tau0, ft, &mut bb);
            t1 = ft;
            built = bb;
            iterations = 0;
            evaluations = 1;
            bracket = (ft, ft);
            initial_bracket = bracket;
            converged = true;
        } else if m == 1 {
            let tau_end = end_arc as f64;
            let bb = Built {
                x: vec![x0, rep.p[end_arc]],
                tau: vec![tau0, tau_end],
                ..Default::default()
            };
            t1 = tau_end;
            built = bb;
            iterations = 0;
            evaluations = 0;
            bracket = (tau_end, tau_end);
            initial_bracket = bracket;
            converged = true;
        } else if k_hi <= k_lo {
            let mut bb = Built::default();
            construct(&rep, &spec, x0, tau0, t1_init, &mut bb);
            t1 = t1_init;
            built = bb;
            iterations = 0;
            evaluations = 1;
            bracket = (t1_init, t1_init);
            initial_bracket = bracket;
            converged = true;
        } else {
            let hi = (tau0 + 2.0 * (t1_init - tau0)).min(n_arcs as f64);
            initial_bracket = (tau0, hi);
            let r = golden(
                &rep,
                &spec,
                x0,
                tau0,
                tau0,
                hi,
                params.tolerance,
                params.max_iterations,
            );
            t1 = r.0;
            built = r.1;
            iterations = r.2;
            evaluations = r.3;
            bracket = r.4;
            converged = r.5;
        }
        if built.missing > 0 {
            return Err(GeomError::Degenerate(format!(
                "piece {i}: the construction with A = {a_piece:e} leaves the curve after {} of {m} \
                 edges (curve too short or too curved for n = {n}, or a cusp)",
                m - built.missing
            )));
        }
        // All vertices but the piece's last must lie on the curve itself.
        let tau_last = *built.tau.last().unwrap_or(&tau0);
        if let Some(&bad) = built.tau[..built.tau.len() - 1]
            .iter()
            .find(|&&t| t > n_arcs as f64)
        {
            return Err(GeomError::Degenerate(format!(
                "piece {i}: vertices run past the curve's end (τ = {bad}), the curve is too short or \
                 irregular for n = {n} (a cusp, or a straight stretch, where the affine arc length \
                 is 0: an equal-area polygon cannot follow a line)"
            )));
        }
        let end_offset = (rep.length_at(tau_last) - rep.cum[end_arc]) / edge;
        if end_offset.abs() > 2.0 {
            return Err(GeomError::Degenerate(format!(
                "piece {i}: the last vertex misses the piece's end by {end_offset:.3} edges \
                 (curve too irregular for n = {n}, or a cusp)"
            )));
        }
        vertices.extend_from_slice(&built.x[1..]);
        taus.extend_from_slice(&built.tau[1..]);
        pieces.push(AalPiece {
            first: nb[i],
            last: nb[i + 1],
            a: a_piece,
            psi: 0.0,
            psi_range: (nb[i] + k_lo, nb[i] + k_hi),
            span: (bounds[i], bounds[i + 1]),
            end_offset,
            golden: GoldenDiagnostics {
                iterations,
                evaluations,
                initial_bracket,
                bracket,
                t1_initial: t1_init,
                t1,
                t1_curve: curve_param(&rep, &ev, t1),
                converged,
            },
        });
    }

    // Output: parameters, k (discrete.rs), κ^m, ψ.
    let params_out: Vec<f64> = taus
        .iter()
        .map(|&tau| curve_param(&rep, &ev, tau))
        .collect();
    let k_all = discrete_affine_curvature(&vertices);
    let mut k = vec![None; n + 1];
    let mut kappa_m = vec![None; n + 1];
    for pc in &pieces {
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
    if vertices.iter().any(|v| !v.is_finite()) || !psi.is_finite() {
        return Err(GeomError::NonFinite("the constructed polyline".into()));
    }
    Ok(AalPolyline {
        vertices,
        params: params_out,
        pieces,
        k,
        kappa_m,
        psi,
        splits,
        samples: ns,
        affine_length: s_total,
    })
}

/// Splits `total` items over weights, each at least `min` (largest remainders).
fn allocate(total: usize, weights: &[f64], min: usize) -> Vec<usize> {
    let q = weights.len();
    let free = total - min * q;
    let wsum: f64 = weights.iter().sum();
    let ideal: Vec<f64> = weights.iter().map(|w| free as f64 * w / wsum).collect();
    let mut out: Vec<usize> = ideal.iter().map(|x| x.floor() as usize).collect();
    let mut rest = free - out.iter().sum::<usize>();
    let mut order: Vec<usize> = (0..q).collect();
    order.sort_by(|&a, &b| (ideal[b] - ideal[b].floor()).total_cmp(&(ideal[a] - ideal[a].floor())));
    for &i in &order {
        if rest == 0 {
            break;
        }
        out[i] += 1;
        rest -= 1;
    }
    out.iter().map(|x| x + min).collect()
}
