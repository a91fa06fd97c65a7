//! The lexer of the formula language (see the grammar in [`super`]): tokens with their 0-based
//! character columns.

#[derive(Debug, Clone, PartialEq)]
pub(super) enum Tok {
    Num(f64),
    Ident(String),
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    LParen,
    RParen,
    Semi,
    Comma,
    BadNumber(String, &'static str),
    Bad(char),
    End,
}

pub(super) fn describe(t: &Tok) -> String {
    match t {
        Tok::Num(v) => format!("the number {v}"),
        Tok::Ident(s) => format!("'{s}'"),
        Tok::Plus => "'+'".into(),
        Tok::Minus => "'-'".into(),
        Tok::Star => "'*'".into(),
        Tok::Slash => "'/'".into(),
        Tok::Caret => "'^'".into(),
        Tok::LParen => "'('".into(),
        Tok::RParen => "')'".into(),
        Tok::Semi => "';'".into(),
        Tok::Comma => "','".into(),
        Tok::BadNumber(s, _) => format!("'{s}'"),
        Tok::Bad(c) => format!("'{c}'"),
        Tok::End => "end of input".into(),
    }
}

/// Tokens with their 0-based character columns; always ends with `End`.
pub(super) fn lex(src: &str) -> Vec<(Tok, usize)> {
    let chars: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        let start = i;
        let tok = match c {
            '+' => Tok::Plus,
            '-' => Tok::Minus,
            '*' => Tok::Star,
            '/' => Tok::Slash,
            '^' => Tok::Caret,
            '(' => Tok::LParen,
            ')' => Tok::RParen,
            ';' => Tok::Semi,
            ',' => Tok::Comma,
            '0'..='9' | '.' => {
                let (tok, end) = lex_number(&chars, i);
                out.push((tok, start));
                i = end;
                continue;
            }
            c if c.is_ascii_alphabetic() || c == '_' => {
                while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                    i += 1;
                }
                out.push((Tok::Ident(chars[start..i].iter().collect()), start));
                continue;
            }
            c => Tok::Bad(c),
        };
        out.push((tok, start));
        i += 1;
    }
    out.push((Tok::End, chars.len()));
    out
}

/// A number starting at `i`: `2`, `2.`, `.5`, `1e-3`, `1.5E+2`. Returns the token and the end.
fn lex_number(chars: &[char], mut i: usize) -> (Tok, usize) {
    let start = i;
    let digits = |i: &mut usize| {
        let s = *i;
        while *i < chars.len() && chars[*i].is_ascii_digit() {
            *i += 1;
        }
        *i - s
    };
    let mut n = digits(&mut i);
    if i < chars.len() && chars[i] == '.' {
        i += 1;
        n += digits(&mut i);
    }
    let text = |i: usize| chars[start..i].iter().collect::<String>();
    if n == 0 {
        return (
            Tok::BadNumber(text(i), "a number needs at least one digit"),
            i,
        );
    }
    if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
        // An exponent only if digits follow (optionally signed); `2e` is a bad number, not 2·e.
        let mut j = i + 1;
        if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
            j += 1;
        }
        let mut k = j;
        if digits(&mut k) == 0 {
            // Swallow the letters of the would-be exponent so the message shows them.
            let mut end = i + 1;
            while end < chars.len() && chars[end].is_ascii_alphanumeric() {
                end += 1;
            }
            if end == i + 1 && j > i + 1 {
                end = j;
            }
            return (Tok::BadNumber(text(end), "the exponent has no digits"), end);
        }
        i = k;
    }
    let s = text(i);
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => (Tok::Num(v), i),
        Ok(_) => (Tok::BadNumber(s, "too large for a 64-bit float"), i),
        Err(_) => (Tok::BadNumber(s, "not a number"), i),
    }
}
