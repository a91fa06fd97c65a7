//! Reading fonts (issue 18, items 1 and 6): CFF outlines against the shared glyph extraction,
//! TrueType outlines against an independent decoding of the glyf table, bad input.

use std::path::{Path, PathBuf};

use conica::app::font::{Contour, FontError, FontFile, Segment};
use glam::DVec2;

fn shared_data() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    for c in [
        here.join("../shared/data"),
        here.join("shared/data"),
        PathBuf::from("/work/shared/data"),
    ] {
        if c.is_dir() {
            return c;
        }
    }
    panic!("shared/data not found beside the repository");
}

/// Item 1: every glyph of the JSON extraction (A–Z a–z 0–9 of NimbusRoman-Regular) equals the
/// outline read from the OTF, segment by segment, exactly.
#[test]
fn nimbus_otf_outlines_equal_the_shared_extraction() {
    let data = shared_data();
    let font = FontFile::open(&data.join("fonts/NimbusRoman-Regular.otf")).expect("font");
    assert_eq!(font.units_per_em(), 1000.0);
    let text = std::fs::read_to_string(data.join("glyphs/NimbusRoman-Regular.json")).expect("json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    let mut segments = 0;
    let glyphs = v["glyphs"].as_array().expect("glyphs");
    assert_eq!(glyphs.len(), 62);
    for g in glyphs {
        let name = g["name"].as_str().expect("name");
        let ch = g["char"]
            .as_str()
            .and_then(|s| s.chars().next())
            .expect("char");
        let ours = font.glyph(name).expect("glyph");
        assert!(ours.chars.contains(&ch), "{name}: {:?}", ours.chars);
        assert_eq!(font.name_for_char(ch).expect("char"), name);
        let contours = g["contours"].as_array().expect("contours");
        assert_eq!(ours.contours.len(), contours.len(), "{name}: contour count");
        for (c, jc) in ours.contours.iter().zip(contours) {
            assert!(c.closed);
            let js = jc.as_array().expect("segments");
            assert_eq!(c.segments.len(), js.len(), "{name}: segment count");
            for (s, j) in c.segments.iter().zip(js) {
                let p: Vec<f64> = j["p"]
                    .as_array()
                    .expect("p")
                    .iter()
                    .map(|x| x.as_f64().expect("number"))
                    .collect();
                let pts: Vec<DVec2> = p.chunks(2).map(|q| DVec2::new(q[0], q[1])).collect();
                match (j["type"].as_str(), s) {
                    (Some("L"), Segment::Line(q)) => assert_eq!(q.as_slice(), pts.as_slice()),
                    (Some("C"), Segment::Cubic(q)) => assert_eq!(q.as_slice(), pts.as_slice()),
                    (t, s) => panic!("{name}: {t:?} against {s:?}"),
                }
                segments += 1;
            }
        }
    }
    assert!(segments > 1000, "{segments}");
}

/// The glyf outline of glyph `gid`, decoded from the raw tables: cyclic lists of
/// (point, on-curve) per contour (simple glyphs only).
fn decode_glyf(data: &[u8], gid: u16) -> Vec<Vec<(DVec2, bool)>> {
    let u16_at = |o: usize| u16::from_be_bytes([data[o], data[o + 1]]);
    let u32_at = |o: usize| u32::from_be_bytes([data[o], data[o + 1], data[o + 2], data[o + 3]]);
    let num_tables = u16_at(4) as usize;
    let mut tables = std::collections::HashMap::new();
    for i in 0..num_tables {
        let r = 12 + 16 * i;
        tables.insert(
            data[r..r + 4].to_vec(),
            (u32_at(r + 8) as usize, u32_at(r + 12) as usize),
        );
    }
    let (head, _) = tables[&b"head".to_vec()];
    let long = u16_at(head + 50) == 1;
    let (loca, _) = tables[&b"loca".to_vec()];
    let (glyf, _) = tables[&b"glyf".to_vec()];
    let (start, end) = if long {
        (
            u32_at(loca + 4 * gid as usize) as usize,
            u32_at(loca + 4 * gid as usize + 4) as usize,
        )
    } else {
        (
            2 * u16_at(loca + 2 * gid as usize) as usize,
            2 * u16_at(loca + 2 * gid as usize + 2) as usize,
        )
    };
    assert!(end > start, "empty glyph");
    let g = glyf + start;
    let nc = u16_at(g) as i16;
    assert!(nc > 0, "composite glyph");
    let nc = nc as usize;
    let ends: Vec<usize> = (0..nc).map(|i| u16_at(g + 10 + 2 * i) as usize).collect();
    let npts = ends[nc - 1] + 1;
    let ilen = u16_at(g + 10 + 2 * nc) as usize;
    let mut o = g + 12 + 2 * nc + ilen;
    let mut flags = Vec::with_capacity(npts);
    while flags.len() < npts {
        let f = data[o];
        o += 1;
        flags.push(f);
        if f & 8 != 0 {
            let rep = data[o];
            o += 1;
            for _ in 0..rep {
                flags.push(f);
            }
        }
    }
    let coords = |short: u8, same: u8, o: &mut usize| -> Vec<f64> {
        let mut v = 0i32;
        let mut out = Vec::with_capacity(npts);
        for &f in &flags {
            if f & short != 0 {
                let d = data[*o] as i32;
                *o += 1;
                v += if f & same != 0 { d } else { -d };
            } else if f & same == 0 {
                v += i16::from_be_bytes([data[*o], data[*o + 1]]) as i32;
                *o += 2;
            }
            out.push(v as f64);
        }
        out
    };
    let xs = coords(2, 16, &mut o);
    let ys = coords(4, 32, &mut o);
    let mut out = Vec::new();
    let mut first = 0;
    for &e in &ends {
        out.push(
            (first..=e)
                .map(|i| (DVec2::new(xs[i], ys[i]), flags[i] & 1 != 0))
                .collect(),
        );
        first = e + 1;
    }
    out
}

/// Quadratic segments of a decoded contour, starting at its first on-curve point.
fn segments_of(points: &[(DVec2, bool)]) -> Vec<Segment> {
    let n = points.len();
    let s = points.iter().position(|p| p.1).expect("an on-curve point");
    let pts: Vec<(DVec2, bool)> = (0..=n).map(|k| points[(s + k) % n]).collect();
    let mut out = Vec::new();
    let mut at = pts[0].0;
    let mut i = 1;
    while i < pts.len() {
        let (p, on) = pts[i];
        if on {
            out.push(Segment::Line([at, p]));
            at = p;
        } else {
            let (q, qon) = pts[i + 1];
            let end = if qon { q } else { 0.5 * (p + q) };
            out.push(Segment::Quad([at, p, end]));
            at = end;
            if qon {
                i += 1;
            }
        }
        i += 1;
    }
    out
}

fn same_cyclic(a: &[Segment], b: &[Segment]) -> bool {
    a.len() == b.len() && (0..a.len()).any(|r| (0..a.len()).all(|k| a[(k + r) % a.len()] == b[k]))
}

/// Item 1: TrueType glyphs with implied on-curve points read as the right quadratics.
#[test]
fn dejavu_glyf_outlines_match_an_independent_decoding() {
    let path = shared_data().join("fonts/DejaVuSans.ttf");
    let bytes = std::fs::read(&path).expect("font");
    let font = FontFile::open(&path).expect("font");
    assert_eq!(font.units_per_em(), 2048.0);
    let raw = skrifa::FontRef::new(&bytes).expect("font");
    use skrifa::MetadataProvider;
    let mut implied = 0;
    for ch in ['S', 'o', 'g', '8', 'e', 'Q'] {
        let gid = raw.charmap().map(ch).expect("mapped").to_u32() as u16;
        let decoded = decode_glyf(&bytes, gid);
        let ours = font
            .glyph(font.name_for_char(ch).expect("name"))
            .expect("glyph");
        assert_eq!(ours.contours.len(), decoded.len(), "{ch}");
        for (c, d) in ours.contours.iter().zip(&decoded) {
            let expect = segments_of(d);
            implied += d.windows(2).filter(|w| !w[0].1 && !w[1].1).count();
            assert!(
                same_cyclic(&c.segments, &expect),
                "{ch}: {:?}\nagainst {:?}",
                c.segments,
                expect
            );
        }
    }
    assert!(
        implied > 20,
        "the glyphs chosen have implied on-curve points: {implied}"
    );
}

fn err_of(r: Result<FontFile, FontError>) -> String {
    r.expect_err("an error").to_string()
}

/// Item 6: not a font, a truncated table, a missing glyph, a UFO with an open contour or a lone
/// off-curve point: clear errors.
#[test]
fn bad_fonts_give_clear_errors() {
    let dir = std::env::temp_dir().join(format!("conica-font-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let junk = dir.join("junk.otf");
    std::fs::write(&junk, b"this is not a font at all, just text").expect("write");
    let e = err_of(FontFile::open(&junk));
    assert!(e.contains("not a readable font"), "{e}");
    // Truncated: the file cut in the middle of its CFF table.
    let bytes = std::fs::read(shared_data().join("fonts/NimbusRoman-Regular.otf")).expect("font");
    let cut = dir.join("cut.otf");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).expect("write");
    match FontFile::open(&cut) {
        Err(e) => assert!(e.to_string().contains("not a readable font"), "{e}"),
        Ok(f) => {
            let mut failed = 0;
            for g in f.glyphs().iter().take(200) {
                if let Err(e) = f.glyph(&g.name) {
                    assert!(e.to_string().contains("broken outline data"), "{e}");
                    failed += 1;
                }
            }
            assert!(failed > 0, "a truncated CFF table reads without an error");
        }
    }
    let font = FontFile::open(&shared_data().join("fonts/NimbusRoman-Regular.otf")).expect("font");
    let e = font
        .glyph("no-such-glyph")
        .expect_err("missing")
        .to_string();
    assert!(e.contains("no glyph named 'no-such-glyph'"), "{e}");
    let e = font
        .name_for_char('\u{1F600}')
        .expect_err("missing")
        .to_string();
    assert!(e.contains("U+1F600"), "{e}");
    // UFOs: an open contour reads (as an open path) but a lone off-curve point does not.
    for (name, points, expect) in [
        (
            "lone",
            r#"<point x="10" y="10"/>"#,
            Some("a lone off-curve point"),
        ),
        (
            "offline",
            r#"<point x="0" y="0" type="line"/><point x="5" y="9"/><point x="10" y="0" type="line"/>"#,
            Some("off-curve point"),
        ),
        (
            "open",
            r#"<point x="0" y="0" type="move"/><point x="10" y="0" type="line"/>"#,
            None,
        ),
    ] {
        let ufo = dir.join(format!("{name}.ufo"));
        write_ufo(&ufo, points);
        // norad rejects some malformed glyphs while loading; the rest are ours to find.
        let read = FontFile::open(&ufo).and_then(|f| f.glyph("a"));
        match (read, expect) {
            (Err(e), Some(x)) => assert!(e.to_string().contains(x), "{name}: {e}"),
            (Ok(g), None) => {
                assert!(!g.contours[0].closed);
            }
            (r, x) => panic!("{name}: {r:?}, expected {x:?}"),
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A minimal UFO 3 with one glyph "a" holding one contour of the given points.
pub fn write_ufo(dir: &Path, points: &str) {
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir.join("glyphs")).expect("dir");
    let plist = |body: &str| {
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE plist PUBLIC "-//Apple//DTD PLIST 1.0//EN" "http://www.apple.com/DTDs/PropertyList-1.0.dtd">
<plist version="1.0"><dict>{body}</dict></plist>"#
        )
    };
    std::fs::write(
        dir.join("metainfo.plist"),
        plist(
            "<key>creator</key><string>test</string><key>formatVersion</key><integer>3</integer>",
        ),
    )
    .expect("write");
    std::fs::write(
        dir.join("layercontents.plist"),
        r#"<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE plist PUBLIC "-//Apple//DTD PLIST 1.0//EN" "http://www.apple.com/DTDs/PropertyList-1.0.dtd">
<plist version="1.0"><array><array><string>public.default</string><string>glyphs</string></array></array></plist>"#,
    )
    .expect("write");
    std::fs::write(
        dir.join("glyphs/contents.plist"),
        plist("<key>a</key><string>a.glif</string>"),
    )
    .expect("write");
    std::fs::write(
        dir.join("glyphs/a.glif"),
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<glyph name="a" format="2"><advance width="500"/><unicode hex="0061"/><outline><contour>{points}</contour></outline></glyph>"#
        ),
    )
    .expect("write");
}

#[test]
fn contour_paths_and_glyph_documents() {
    let font = FontFile::open(&shared_data().join("fonts/NimbusRoman-Regular.otf")).expect("font");
    let a = font.glyph("A").expect("A");
    let b = font.glyph("B").expect("B");
    let doc = conica::app::font::glyphs_document(&[a.clone(), b.clone()], 1000.0).expect("doc");
    assert_eq!(doc.curves.len(), a.contours.len() + b.contours.len());
    let _: &Contour = &a.contours[0];
    // Search by name, by character and by code point.
    let found = conica::app::font::search_glyphs(&font, "B");
    assert_eq!(font.glyphs()[found[0]].name, "B");
    let found = conica::app::font::search_glyphs(&font, "U+0041");
    assert_eq!(font.glyphs()[found[0]].name, "A");
    let found = conica::app::font::search_glyphs(&font, "acute");
    assert!(
        found
            .iter()
            .all(|&i| font.glyphs()[i].name.to_lowercase().contains("acute"))
    );
    assert!(!found.is_empty());
}
