//! Names of exact designs as the CLI spells them: `exact` (the default ansatz) and
//! `exact:BASIS` over any ansatz name of `sta_core::bases` (e.g. `exact:poly:9`).

use std::sync::Arc;

use sta_core::Ansatz;

use crate::error::ExactError;

/// Whether `name` asks for an exact design (`exact` or `exact:…`).
pub fn is_exact_name(name: &str) -> bool {
    name == "exact" || name.starts_with("exact:")
}

/// The ansatz of θ named by `exact` (`None`: the default) or `exact:BASIS`.
///
/// ```
/// use sta_exact::parse_name;
/// assert!(parse_name("exact")?.is_none());
/// assert_eq!(parse_name("exact:poly:9")?.unwrap().len(), 10);
/// assert!(parse_name("poly7").is_err());
/// assert!(parse_name("exact:poly:8").is_err());
/// # Ok::<(), sta_exact::ExactError>(())
/// ```
pub fn parse_name(name: &str) -> Result<Option<Arc<dyn Ansatz>>, ExactError> {
    if name == "exact" {
        return Ok(None);
    }
    match name.strip_prefix("exact:") {
        Some(basis) if !basis.is_empty() => Ok(Some(Arc::from(sta_core::bases::from_name(basis)?))),
        Some(_) => Err(ExactError::InvalidName {
            name: name.into(),
            reason: "expects a basis after 'exact:', e.g. exact:poly:9".into(),
        }),
        None => Err(ExactError::InvalidName {
            name: name.into(),
            reason: "an exact design is named 'exact' or 'exact:BASIS'".into(),
        }),
    }
}

/// The label of an exact design: `exact:poly7`, `exact:poly:9 (robust)`.
pub fn design_name(ansatz: &dyn Ansatz, robust: bool) -> String {
    if robust {
        format!("exact:{} (robust)", ansatz.name())
    } else {
        format!("exact:{}", ansatz.name())
    }
}
