//! A designed move as code a controller runs (`docs/theory.md` §14.2, (T14.20)–(T14.26)): the
//! cart's position, velocity and acceleration as a piecewise polynomial — the design's own
//! monomials for a linear design (one piece in τ = t/tf, (T14.20)), a quintic Hermite fit
//! refined until it matches the library's evaluation for any other (T14.21)–(T14.24) — written
//! as a self-contained C99 header ([`c_header`]) or as IEC 61131-3 Structured Text
//! ([`structured_text`]), both evaluated by Horner's rule with no allocation.

mod c;
mod error;
mod name;
mod number;
mod piecewise;
mod st;

pub use c::c_header;
pub use error::CodegenError;
pub use name::check_name;
pub use piecewise::{fit, Fit, Piecewise, FIT_TOLERANCE, MAX_PIECES};
pub use st::structured_text;

/// The name of the generated code when none is given.
pub const DEFAULT_NAME: &str = "sta_move";
