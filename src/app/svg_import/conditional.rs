//! Conditional processing (SVG 2 §5.8, "Conditional processing"): `requiredExtensions` and
//! `systemLanguage` on any element decide whether it is rendered, and a `<switch>` renders the
//! first of its direct children that passes them.
//!
//! - `requiredExtensions`: a space-separated list of extension URIs; the element passes when every
//!   one is supported. Supported are the namespaces browsers accept there (XHTML and MathML, the
//!   content a `foreignObject` may hold); anything else, Adobe Illustrator's private extension
//!   included, fails. An empty value fails (SVG 2).
//! - `systemLanguage`: a comma-separated list of BCP 47 tags; the element passes when one of the
//!   user's languages ([`USER_LANGUAGES`]) equals a tag or is a prefix of it followed by `-`
//!   (`en` matches `en-US`). An empty value fails.
//! - `requiredFeatures` (SVG 1.1) was removed by SVG 2; browsers ignore it (it always passes).
//!   So does Conica, and the report says so.

/// Extension URIs counted as supported in `requiredExtensions`: those browsers accept.
pub(super) const SUPPORTED_EXTENSIONS: &[&str] = &[
    "http://www.w3.org/1999/xhtml",
    "http://www.w3.org/1998/Math/MathML",
];

/// The user's languages for `systemLanguage`, in order of preference.
pub const USER_LANGUAGES: &[&str] = &["en"];

/// Why an element fails conditional processing.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub(super) enum ConditionFailed {
    /// `requiredExtensions` names an extension that is not supported (or is empty).
    #[error(
        "requiredExtensions=\"{0}\" names an extension that is not supported (conditional \
         processing)"
    )]
    Extensions(String),
    /// `systemLanguage` names no language of the user (or is empty).
    #[error(
        "systemLanguage=\"{0}\" matches none of the user's languages ({langs}) (conditional \
         processing)",
        langs = USER_LANGUAGES.join(", ")
    )]
    Language(String),
}

/// Evaluates the conditional processing attributes of an element.
pub(super) fn evaluate(n: &roxmltree::Node) -> Result<(), ConditionFailed> {
    if let Some(v) = n.attribute("requiredExtensions") {
        let mut exts = v.split_ascii_whitespace().peekable();
        if exts.peek().is_none() || !exts.all(|e| SUPPORTED_EXTENSIONS.contains(&e)) {
            return Err(ConditionFailed::Extensions(v.to_string()));
        }
    }
    if let Some(v) = n.attribute("systemLanguage")
        && !v.split(',').map(str::trim).any(language_matches)
    {
        return Err(ConditionFailed::Language(v.to_string()));
    }
    Ok(())
}

/// Whether a language tag of `systemLanguage` matches one of the user's languages: equal (ASCII
/// case-insensitive, as BCP 47 tags are), or the user's language followed by `-` begins it.
fn language_matches(tag: &str) -> bool {
    !tag.is_empty()
        && USER_LANGUAGES.iter().any(|u| {
            tag.eq_ignore_ascii_case(u)
                || (tag.len() > u.len()
                    && tag.as_bytes()[u.len()] == b'-'
                    && tag.is_char_boundary(u.len())
                    && tag[..u.len()].eq_ignore_ascii_case(u))
        })
}

/// The SVG elements a `<switch>` can choose: those that render (SVG 1.1 §5.8.2's content model:
/// shapes, containers, `use`, `image`, `text`, `foreignObject`). Descriptive, animation and
/// non-rendering elements are never the choice.
pub(super) fn switch_candidate(tag: &str) -> bool {
    matches!(
        tag,
        "path"
            | "rect"
            | "circle"
            | "ellipse"
            | "line"
            | "polyline"
            | "polygon"
            | "g"
            | "a"
            | "svg"
            | "switch"
            | "use"
            | "image"
            | "text"
            | "foreignObject"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(attrs: &str) -> Result<(), ConditionFailed> {
        let text = format!("<g xmlns=\"http://www.w3.org/2000/svg\" {attrs}/>");
        let doc = roxmltree::Document::parse(&text).expect("xml");
        evaluate(&doc.root_element())
    }

    #[test]
    fn extensions_languages_features() {
        assert!(eval("").is_ok());
        assert!(eval("requiredExtensions=\"http://www.w3.org/1999/xhtml\"").is_ok());
        assert!(eval("requiredExtensions=\"\"").is_err());
        assert!(eval("requiredExtensions=\"http://ns.adobe.com/AdobeIllustrator/10.0/\"").is_err());
        assert!(
            eval("requiredExtensions=\"http://www.w3.org/1999/xhtml http://example.com/x\"")
                .is_err()
        );
        assert!(eval("systemLanguage=\"en\"").is_ok());
        assert!(eval("systemLanguage=\"fr, en-GB\"").is_ok());
        assert!(eval("systemLanguage=\"EN-us\"").is_ok());
        assert!(eval("systemLanguage=\"eng\"").is_err());
        assert!(eval("systemLanguage=\"fr\"").is_err());
        assert!(eval("systemLanguage=\"\"").is_err());
        // requiredFeatures is ignored, whatever it names.
        assert!(eval("requiredFeatures=\"http://example.com/nothing\"").is_ok());
    }
}
