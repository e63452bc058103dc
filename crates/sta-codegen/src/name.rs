//! The generated code's name: an identifier in both C99 and IEC 61131-3 Structured Text, so
//! that one `--name` serves either format.

use crate::CodegenError;

/// C99's keywords (§6.4.1) and the Structured Text keywords a block name could clash with.
const KEYWORDS: &[&str] = &[
    "auto",
    "break",
    "case",
    "char",
    "const",
    "continue",
    "default",
    "do",
    "double",
    "else",
    "enum",
    "extern",
    "float",
    "for",
    "goto",
    "if",
    "inline",
    "int",
    "long",
    "register",
    "restrict",
    "return",
    "short",
    "signed",
    "sizeof",
    "static",
    "struct",
    "switch",
    "typedef",
    "union",
    "unsigned",
    "void",
    "volatile",
    "while",
    "_bool",
    "_complex",
    "_imaginary",
    "and",
    "array",
    "by",
    "constant",
    "end_for",
    "end_if",
    "end_var",
    "end_while",
    "function",
    "function_block",
    "lreal",
    "mod",
    "not",
    "of",
    "or",
    "program",
    "real",
    "then",
    "to",
    "var",
    "var_input",
    "var_output",
    "xor",
    "dint",
    "elsif",
    "true",
    "false",
];

/// Checks that `name` is an identifier of both targets: ASCII letters, digits and single
/// underscores, not starting with a digit or an underscore (reserved in C), not a keyword.
///
/// # Errors
/// [`CodegenError::Name`] naming what is wrong.
pub fn check_name(name: &str) -> Result<(), CodegenError> {
    let fail = |why| {
        Err(CodegenError::Name {
            name: name.to_owned(),
            why,
        })
    };
    let Some(first) = name.chars().next() else {
        return fail("it is empty");
    };
    if !first.is_ascii_alphabetic() {
        return fail("it must start with an ASCII letter");
    }
    if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return fail("only ASCII letters, digits and '_' are allowed");
    }
    if name.contains("__") || name.ends_with('_') {
        return fail("Structured Text allows no double or trailing '_'");
    }
    if name.len() > 40 {
        return fail("at most 40 characters (the generated names add suffixes)");
    }
    if KEYWORDS.contains(&name.to_ascii_lowercase().as_str()) {
        return fail("it is a keyword of C or Structured Text");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identifiers_pass_and_others_are_refused() {
        for ok in ["sta_move", "Move2", "a"] {
            assert_eq!(check_name(ok), Ok(()), "{ok}");
        }
        for bad in [
            "", "2move", "_x", "my-move", "a__b", "x_", "double", "END_IF", "mövé",
        ] {
            assert!(check_name(bad).is_err(), "{bad}");
        }
    }
}
