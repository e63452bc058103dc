//! The design file written by `sta design --save` and read by `--load`: its format, its
//! fields, the check it carries and the ways a file can be refused. The reading and writing
//! are in `source.rs`.
//!
//! A file holds the description of a design (`sta_design::DesignSpec`: the plant's l, m, g
//! and orientation, the move, the ansatz, objective, limits and robustness of
//! `docs/theory.md` §4–§5), the coefficients it gave, and a [`DesignCheck`]: a digest of each
//! part of the description and the designed motion at a few instants. Loading re-derives the
//! design from the description and compares all three, because the coefficients alone cannot
//! see every edit: a chain's coefficients are those of its flat output z (T7.4), the same for
//! every plant, while the cart's x0 and the angles depend on l, m, g and the orientation.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use sta_core::CartMotion;
use sta_design::DesignSpec;
use thiserror::Error;

/// The `format` field of a design file.
pub const FORMAT: &str = "sta-design";
/// The version of the design-file format this build writes (4: the plant's kind and any of
/// its parameters, each with its digest). It also reads version 3 (a chain's `l` and `m` only,
/// digested as `plant.l` and `plant.m`) and version 2 (the same fields without the
/// [`DesignCheck`]: the coefficients are all it can compare); version 1 (a single pendulum's
/// file, from before chains) is refused.
pub const VERSION: u32 = 4;
/// The first version whose plant may be of any kind and carry any of its parameters.
pub const KINDS_SINCE: u32 = 4;
/// The earliest version this build reads.
pub const OLDEST_READ: u32 = 2;
/// The largest design file read, bytes (a file of bernstein:1000 is about 30 kB).
pub const MAX_BYTES: u64 = 16 << 20;

/// Largest relative difference between a saved and a re-derived sample of the motion (of the
/// largest value of its kind).
const SAMPLE_RTOL: f64 = 1e-9;
/// Interior instants of the motion in a check (`tf · k / (n + 1)`, k = 1…n).
const CHECK_INSTANTS: usize = 9;

/// A design file that cannot be used.
#[derive(Debug, Error)]
pub enum DesignFileError {
    /// The file cannot be read.
    #[error("cannot read design file {path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not a design file of this format.
    #[error("{path} is not a valid sta design file: {reason}")]
    Invalid {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
    /// A part of the description differs from the one the design was saved with.
    #[error(
        "{path} was edited after it was saved: its {field} is not the one its design was made \
         for (design again and save instead of editing the file)"
    )]
    Edited {
        /// The file.
        path: String,
        /// The part that differs (`plant.l`, `system`, `limits`, `label`, …).
        field: String,
    },
    /// The description no longer produces the saved coefficients.
    #[error(
        "{path} does not reproduce its design: coefficient {index} is {saved:e} in the file and \
         {derived:e} re-derived (the file was edited or written by a version that designs \
         differently; save it again)"
    )]
    Mismatch {
        /// The file.
        path: String,
        /// The first coefficient that differs.
        index: usize,
        /// Its saved value.
        saved: f64,
        /// Its re-derived value.
        derived: f64,
    },
    /// The description no longer produces the saved motion.
    #[error(
        "{path} does not reproduce its design: {what} at t = {t:e} s is {saved:e} in the file \
         and {derived:e} re-derived (the file was edited or written by a version that designs \
         differently; save it again)"
    )]
    Motion {
        /// The file.
        path: String,
        /// The value that differs (`x0`, `theta2`, …).
        what: String,
        /// Its instant, s.
        t: f64,
        /// Its saved value.
        saved: f64,
        /// Its re-derived value.
        derived: f64,
    },
}

/// The description of a design: everything needed to derive it again.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// [`VERSION`] when written.
    pub version: u32,
    /// The version of sta that wrote it (for information).
    pub written_by: String,
    /// What to design.
    pub description: DesignSpec,
    /// The design's label (ansatz name).
    pub label: String,
    /// The coefficients in the ansatz's basis, to verify the re-derived design.
    pub basis_coefficients: Vec<f64>,
    /// What the design was made for and what it did (version 3; absent in version 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub check: Option<DesignCheck>,
}

/// The motion at one instant of a [`DesignCheck`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckSample {
    /// The instant, s.
    pub t_s: f64,
    /// The cart's position x0, m.
    pub x_m: f64,
    /// The designed angle of each link, rad, cart outward.
    pub theta_rad: Vec<f64>,
}

/// The check a design file carries: a digest of each part of the description (so that an
/// edit is named) and the designed motion at [`CHECK_INSTANTS`] interior instants (so that a
/// description that designs another motion is seen whatever its coefficients).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignCheck {
    /// 64-bit FNV-1a digests (hex) of the canonical JSON of each part, by part name.
    pub digests: BTreeMap<String, String>,
    /// The motion at the interior instants.
    pub samples: Vec<CheckSample>,
}

/// 64-bit FNV-1a of `bytes`, as 16 hex digits: a digest that needs no dependency and is
/// the same on every machine (not a protection against a deliberate forgery, only against
/// an edit by mistake).
fn fnv1a(bytes: &[u8]) -> String {
    let h = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    format!("{h:016x}")
}

fn digest(v: &impl Serialize) -> String {
    // the parts are plain data: serialising them cannot fail
    fnv1a(serde_json::to_string(v).unwrap_or_default().as_bytes())
}

/// The digest of each part of `spec` and of `label`, by the part's name in messages, as a file
/// of format `version` has them: from version 4 the plant's kind and each parameter stored
/// (`plant.com`, …), before it a chain's `plant.l` and `plant.m`.
fn digests(spec: &DesignSpec, label: &str, version: u32) -> BTreeMap<String, String> {
    let (p, c) = (&spec.plant, &spec.choice);
    let plant: Vec<(String, String)> = if version >= KINDS_SINCE {
        std::iter::once(("plant.kind".to_string(), digest(&p.kind)))
            .chain(
                p.parameter_names()
                    .map(|n| (format!("plant.{n}"), digest(&p.stored(n)))),
            )
            .collect()
    } else {
        vec![
            ("plant.l".into(), digest(&p.stored("l"))),
            ("plant.m".into(), digest(&p.stored("m"))),
        ]
    };
    plant
        .into_iter()
        .chain(
            [
                ("plant.g", digest(&p.g)),
                ("plant.system", digest(&p.system)),
                ("d", digest(&spec.d)),
                ("tf", digest(&spec.tf)),
                ("ansatz", digest(&c.ansatz)),
                ("objective", digest(&c.objective)),
                ("limits", digest(&c.limits)),
                ("robust", digest(&c.robust)),
                ("label", digest(&label)),
            ]
            .into_iter()
            .map(|(k, v)| (k.to_string(), v)),
        )
        .collect()
}

fn samples(motion: &dyn CartMotion) -> Vec<CheckSample> {
    let tf = motion.duration();
    let mut r = vec![[0.0; 3]; motion.plant().coordinates()];
    (1..=CHECK_INSTANTS)
        .map(|k| {
            let t = tf * k as f64 / (CHECK_INSTANTS + 1) as f64;
            motion.reference(t, &mut r);
            CheckSample {
                t_s: t,
                x_m: motion.cart(t).position,
                theta_rad: r.iter().map(|q| q[0]).collect(),
            }
        })
        .collect()
}

impl DesignCheck {
    /// The check of a design described by `spec`, labelled `label`, with motion `motion`.
    pub fn of(spec: &DesignSpec, label: &str, motion: &dyn CartMotion) -> Self {
        Self {
            digests: digests(spec, label, VERSION),
            samples: samples(motion),
        }
    }

    /// The first part of `spec` (or the label) that is not the one the check of a file of
    /// format `version` was made for.
    pub fn edited_part(&self, spec: &DesignSpec, label: &str, version: u32) -> Option<String> {
        let now = digests(spec, label, version);
        now.iter()
            .find(|(k, v)| self.digests.get(*k) != Some(*v))
            .map(|(k, _)| k.clone())
            .or_else(|| {
                self.digests
                    .keys()
                    .find(|k| !now.contains_key(*k))
                    .map(|k| format!("check entry '{k}'"))
            })
    }

    /// The first sample of `motion` that differs from the saved one: (what, t, saved,
    /// derived).
    pub fn motion_difference(&self, motion: &dyn CartMotion) -> Option<(String, f64, f64, f64)> {
        let now = samples(motion);
        if now.len() != self.samples.len()
            || now
                .iter()
                .zip(&self.samples)
                .any(|(a, b)| a.theta_rad.len() != b.theta_rad.len() || a.t_s != b.t_s)
        {
            let t = now.first().map_or(0.0, |s| s.t_s);
            let saved = self.samples.first().map_or(f64::NAN, |s| s.t_s);
            return Some(("the first check instant".into(), t, saved, t));
        }
        let largest =
            |f: &dyn Fn(&CheckSample) -> f64| now.iter().fold(0.0f64, |m, s| m.max(f(s).abs()));
        let x_scale = largest(&|s| s.x_m).max(1e-300);
        let links = now.first().map_or(0, |s| s.theta_rad.len());
        let th_scale: Vec<f64> = (0..links)
            .map(|k| largest(&|s| s.theta_rad[k]).max(1e-300))
            .collect();
        for (a, b) in now.iter().zip(&self.samples) {
            let off = |new: f64, old: f64, scale: f64| {
                !old.is_finite() || (new - old).abs() > SAMPLE_RTOL * scale
            };
            if off(a.x_m, b.x_m, x_scale) {
                return Some(("x0".into(), a.t_s, b.x_m, a.x_m));
            }
            for (k, scale) in th_scale.iter().enumerate() {
                if off(a.theta_rad[k], b.theta_rad[k], *scale) {
                    let name = if links == 1 {
                        "theta".to_string()
                    } else {
                        format!("theta{}", k + 1)
                    };
                    return Some((name, a.t_s, b.theta_rad[k], a.theta_rad[k]));
                }
            }
        }
        None
    }
}

/// The first key of `given` (a file as read) that `known` (the same file as this build
/// writes it) does not have: a key this format does not know, which a reader would ignore.
/// A key given as null where the writer leaves it out (an unset option) is not one.
pub fn unknown_key(
    given: &serde_json::Value,
    known: &serde_json::Value,
    path: &str,
) -> Option<String> {
    use serde_json::Value;
    match (given, known) {
        (Value::Object(g), Value::Object(k)) => g.iter().find_map(|(key, v)| {
            let at = if path.is_empty() {
                key.clone()
            } else {
                format!("{path}.{key}")
            };
            match k.get(key) {
                Some(kv) => unknown_key(v, kv, &at),
                None if v.is_null() => None,
                None => Some(at),
            }
        }),
        (Value::Array(g), Value::Array(k)) => g
            .iter()
            .zip(k)
            .enumerate()
            .find_map(|(i, (a, b))| unknown_key(a, b, &format!("{path}[{i}]"))),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn json(text: &str) -> serde_json::Value {
        serde_json::from_str(text).unwrap()
    }

    #[test]
    fn an_unknown_key_is_named_with_its_path_and_a_null_for_an_unset_option_is_not_one() {
        let known =
            json(r#"{"description": {"choice": {"limits": {"a_max": 1.0}}}, "label": "x"}"#);
        let given = json(
            r#"{"description": {"choice": {"limits": {"a_max": 1.0, "a_maxx": 2}}}, "label": "x"}"#,
        );
        assert_eq!(
            unknown_key(&given, &known, "").as_deref(),
            Some("description.choice.limits.a_maxx")
        );
        let nulls = json(
            r#"{"description": {"choice": {"limits": {"a_max": 1.0, "v_max": null}}}, "label": "x"}"#,
        );
        assert_eq!(unknown_key(&nulls, &known, ""), None);
        assert_eq!(unknown_key(&known, &known, ""), None);
    }

    #[test]
    fn the_digest_is_fnv1a() {
        // the published test vectors of 64-bit FNV-1a
        assert_eq!(fnv1a(b""), "cbf29ce484222325");
        assert_eq!(fnv1a(b"a"), "af63dc4c8601ec8c");
        assert_eq!(fnv1a(b"foobar"), "85944171f73967e8");
    }
}
