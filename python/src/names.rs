//! Errors in Python's words: the library's and the command line's messages name options as the
//! command line spells them (`--a-max`, `(--m)`, `invalid plant-l = …`); the package's keywords
//! are those options with `_` for `-` (`a_max=`, `m=`, `plant_l=`), by construction of every
//! function's signature. This module is the one place where a message crosses into Python, so
//! every exception's text names the keyword a caller can pass, and the command line keeps its
//! wording.

/// `message` with every option named as a keyword: `--a-max <A_MAX>` and `--a-max` become
/// `a_max=`, `--a-max = 3` and `invalid a-max = 3` become `a_max = 3` and `invalid a_max = 3`.
pub(crate) fn pythonic(message: &str) -> String {
    let mut out = String::with_capacity(message.len() + 8);
    let mut rest = message;
    while let Some(i) = rest.find("--") {
        let (before, after) = rest.split_at(i);
        let name_len = after[2..]
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
            .unwrap_or(after.len() - 2);
        let name = after[2..2 + name_len].trim_end_matches('-');
        let starts_word =
            !matches!(before.chars().next_back(), Some(c) if c.is_ascii_alphanumeric());
        if name.is_empty() || !starts_word || !name.starts_with(|c: char| c.is_ascii_lowercase()) {
            out.push_str(before);
            out.push_str("--");
            rest = &after[2..];
            continue;
        }
        out.push_str(before);
        out.push_str(&name.replace('-', "_"));
        rest = &after[2 + name.len()..];
        // `--tf-max = 1000 s` names a value already: `tf_max = 1000 s`
        if !rest.starts_with(" =") {
            out.push('=');
        }
        // clap's value placeholder after the flag (`--tf <TF>`) says nothing a keyword needs
        if let Some(tail) = rest.strip_prefix(" <") {
            if let Some(end) = tail.find('>') {
                if tail[..end]
                    .chars()
                    .all(|c| c.is_ascii_uppercase() || "_.0-9".contains(c))
                {
                    rest = &tail[end + 1..];
                }
            }
        }
        // `--m=3` written with its value: keep the value after the keyword's `=`
        rest = rest.strip_prefix('=').unwrap_or(rest);
    }
    out.push_str(rest);
    invalid_names(&out)
}

/// `invalid a-max = 3` (the messages' form for a bad value) as `invalid a_max = 3`.
fn invalid_names(message: &str) -> String {
    const LEAD: &str = "invalid ";
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(i) = rest.find(LEAD) {
        let start = i + LEAD.len();
        out.push_str(&rest[..start]);
        let word_len = rest[start..]
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
            .unwrap_or(rest.len() - start);
        let word = &rest[start..start + word_len];
        let named = rest[start + word_len..].starts_with(" =") && word.contains('-');
        if named {
            out.push_str(&word.replace('-', "_"));
        } else {
            out.push_str(word);
        }
        rest = &rest[start + word_len..];
    }
    out.push_str(rest);
    out
}

/// [`pythonic`] for the package's tests (`python/tests/test_errors.py`).
#[pyo3::pyfunction]
pub(crate) fn _pythonic(message: &str) -> String {
    pythonic(message)
}
