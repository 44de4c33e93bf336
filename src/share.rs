//! Shareable links: a [`Scenario`] encoded into a URL fragment and back.
//!
//! Format: `#s1=<payload>`, where `s1` is the link version and `<payload>` is the base64url
//! encoding (RFC 4648 §5, no padding) of a JSON object holding only the fields that differ from
//! [`Scenario::default`], nested as in the scenario file (`{"rkhs":{"length_scale":0.5}}`). The
//! default scenario is therefore `#s1=e30` (`{}`). Decoding merges the object onto the defaults and
//! validates the result with [`Scenario::from_value`], so a tampered link fails with the usual
//! field-path message (`rkhs.length_scale: must be > 0, got -1`) instead of loading anything.
//!
//! Floats survive exactly: serde_json writes the shortest decimal that reads back to the same
//! `f64` and reads it back with `float_roundtrip`.
//!
//! Anyone can send a link, so decoding trusts nothing: a fragment longer than
//! [`limits::SHARE_FRAGMENT_CHARS`] is refused before it is decoded, and the scenario it carries
//! passes every bound of the scenario format (a `diagnostics.grid_per_axis` of 5000 is refused
//! with its field path). Every failure is a [`ShareError`] that says why, for a notice.
//!
//! Pure: no UI, web or clock dependency.

use crate::sim::json;
use crate::sim::limits;
use crate::sim::{Scenario, ScenarioError};
use serde_json::{Map, Value};
use std::fmt;

/// The link version this build writes and reads.
pub const VERSION: &str = "s1";

/// Why a fragment could not be turned into a scenario.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ShareError {
    /// The fragment is not of the form `s<N>=…`.
    NotALink,
    /// The fragment is longer than [`limits::SHARE_FRAGMENT_CHARS`] (checked before decoding).
    TooLong(usize),
    /// A link of another version (e.g. `s2` from a newer app).
    UnsupportedVersion(String),
    /// The payload has a character outside the base64url alphabet, or an impossible length.
    Base64(String),
    /// The payload decodes to bytes that are not UTF-8 JSON.
    Json(String),
    /// The payload is JSON but not an object of scenario fields.
    NotAnObject,
    /// The fields do not make a valid scenario (the field path says which).
    Scenario(ScenarioError),
    /// The scenario cannot be written as JSON (only possible for non-finite numbers).
    Encode(String),
}

impl fmt::Display for ShareError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotALink => write!(f, "not a scenario link: expected `#{VERSION}=…`"),
            Self::TooLong(chars) => write!(
                f,
                "the link is too long: {}",
                limits::SHARE_FRAGMENT_CHARS.refusal(*chars as u64)
            ),
            Self::UnsupportedVersion(v) => write!(
                f,
                "link version `{v}` is not supported (this app reads `{VERSION}`)"
            ),
            Self::Base64(why) => write!(f, "the link is damaged: {why}"),
            Self::Json(why) => write!(f, "the link is damaged: not JSON ({why})"),
            Self::NotAnObject => write!(f, "the link is damaged: not an object of scenario fields"),
            Self::Scenario(e) => write!(f, "{e}"),
            Self::Encode(why) => write!(f, "the scenario cannot be encoded: {why}"),
        }
    }
}

impl std::error::Error for ShareError {}

/// The fragment of a link to `scenario`, with its `#`: `#s1=<base64url>`.
pub fn encode_fragment(scenario: &Scenario) -> Result<String, ShareError> {
    let value = serde_json::to_value(scenario).map_err(|e| ShareError::Encode(e.to_string()))?;
    let defaults =
        serde_json::to_value(Scenario::default()).map_err(|e| ShareError::Encode(e.to_string()))?;
    let delta = diff(&value, &defaults).unwrap_or_else(|| Value::Object(Map::new()));
    let json = serde_json::to_string(&delta).map_err(|e| ShareError::Encode(e.to_string()))?;
    let fragment = format!("#{VERSION}={}", base64url_encode(json.as_bytes()));
    // A link this app could not read back is not offered.
    if fragment.len() as u64 > limits::SHARE_FRAGMENT_CHARS.max {
        return Err(ShareError::TooLong(fragment.len()));
    }
    Ok(fragment)
}

/// The scenario of a fragment (with or without its leading `#`).
pub fn decode_fragment(fragment: &str) -> Result<Scenario, ShareError> {
    if fragment.len() as u64 > limits::SHARE_FRAGMENT_CHARS.max {
        return Err(ShareError::TooLong(fragment.len()));
    }
    let fragment = fragment.strip_prefix('#').unwrap_or(fragment);
    let (version, payload) = fragment.split_once('=').ok_or(ShareError::NotALink)?;
    let looks_versioned = version
        .strip_prefix('s')
        .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()));
    if !looks_versioned {
        return Err(ShareError::NotALink);
    }
    if version != VERSION {
        return Err(ShareError::UnsupportedVersion(version.to_owned()));
    }
    let bytes = base64url_decode(payload).map_err(ShareError::Base64)?;
    let text = String::from_utf8(bytes).map_err(|e| ShareError::Json(e.to_string()))?;
    let delta: Value = serde_json::from_str(&text).map_err(|e| ShareError::Json(e.to_string()))?;
    if !delta.is_object() {
        return Err(ShareError::NotAnObject);
    }
    let mut merged =
        serde_json::to_value(Scenario::default()).map_err(|e| ShareError::Encode(e.to_string()))?;
    json::merge(&mut merged, delta);
    Scenario::from_value(merged).map_err(ShareError::Scenario)
}

/// `base_url` (any fragment dropped) with the fragment of `scenario` appended.
pub fn share_url(base_url: &str, scenario: &Scenario) -> Result<String, ShareError> {
    let base = base_url.split('#').next().unwrap_or(base_url);
    Ok(format!("{base}{}", encode_fragment(scenario)?))
}

/// The parts of `value` that differ from `default`: objects recursively, anything else whole;
/// `None` when nothing differs.
fn diff(value: &Value, default: &Value) -> Option<Value> {
    match (value, default) {
        (Value::Object(v), Value::Object(d)) => {
            let changed: Map<String, Value> = v
                .iter()
                .filter_map(|(k, x)| match d.get(k) {
                    Some(dx) => diff(x, dx).map(|c| (k.clone(), c)),
                    None => Some((k.clone(), x.clone())),
                })
                .collect();
            (!changed.is_empty()).then_some(Value::Object(changed))
        }
        _ => (value != default).then(|| value.clone()),
    }
}

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

/// Base64url without padding (RFC 4648 §5): every 3 bytes become 4 characters of 6 bits each.
pub fn base64url_encode(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk.first().copied().unwrap_or(0),
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = u32::from(b[0]) << 16 | u32::from(b[1]) << 8 | u32::from(b[2]);
        // A chunk of k bytes carries 8k bits: k + 1 characters.
        for i in 0..=chunk.len() {
            let sextet = (n >> (18 - 6 * i)) & 0x3f;
            out.push(char::from(ALPHABET[sextet as usize]));
        }
    }
    out
}

/// Inverse of [`base64url_encode`]; also accepts (and ignores) trailing `=` padding. Rejects a
/// character outside the alphabet, a length that no byte string encodes to, and non-zero unused
/// bits (so every byte string has exactly one accepted spelling).
pub fn base64url_decode(text: &str) -> Result<Vec<u8>, String> {
    let text = text.trim_end_matches('=');
    if text.len() % 4 == 1 {
        return Err(format!(
            "{} characters cannot be base64 (a length of 4k + 1 never is)",
            text.len()
        ));
    }
    let mut out = Vec::with_capacity(text.len() / 4 * 3 + 2);
    let (mut acc, mut bits) = (0u32, 0u32);
    for (i, c) in text.char_indices() {
        let value = match c {
            'A'..='Z' => c as u32 - 'A' as u32,
            'a'..='z' => c as u32 - 'a' as u32 + 26,
            '0'..='9' => c as u32 - '0' as u32 + 52,
            '-' => 62,
            '_' => 63,
            _ => return Err(format!("character {c:?} at position {i} is not base64url")),
        };
        acc = (acc << 6 | value) & 0xff_ffff;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
        }
    }
    if acc & ((1 << bits) - 1) != 0 {
        return Err("the last character has stray bits".to_owned());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::ControllerKind;

    fn round_trip(s: &Scenario) {
        let fragment = encode_fragment(s).expect("encodes");
        let back = decode_fragment(&fragment).unwrap_or_else(|e| panic!("{fragment}: {e}"));
        assert_eq!(&back, s, "fragment {fragment}");
    }

    #[test]
    fn base64url_matches_rfc4648_vectors() {
        // RFC 4648 §10, without padding.
        let vectors = [
            ("", ""),
            ("f", "Zg"),
            ("fo", "Zm8"),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg"),
            ("fooba", "Zm9vYmE"),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, coded) in vectors {
            assert_eq!(base64url_encode(plain.as_bytes()), coded);
            assert_eq!(base64url_decode(coded).as_deref(), Ok(plain.as_bytes()));
        }
        // The two characters that differ from standard base64.
        assert_eq!(base64url_encode(&[0xfb, 0xff]), "-_8");
        let all: Vec<u8> = (0..=255).collect();
        assert_eq!(base64url_decode(&base64url_encode(&all)), Ok(all));
    }

    #[test]
    fn base64url_rejects_what_no_encoder_writes() {
        assert!(base64url_decode("Zm9v!").is_err());
        assert!(base64url_decode("Zm9vY").is_err(), "length 4k + 1");
        assert!(base64url_decode("Zh").is_err(), "stray bits after 'f'");
        assert!(base64url_decode("Zm+v").is_err(), "standard alphabet");
    }

    #[test]
    fn default_scenario_is_a_tiny_link() {
        let fragment = encode_fragment(&Scenario::default()).expect("encodes");
        assert_eq!(fragment, "#s1=e30");
        round_trip(&Scenario::default());
    }

    #[test]
    fn every_shipped_scenario_round_trips_exactly() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios");
        let mut n = 0;
        for entry in std::fs::read_dir(dir).expect("scenarios/ exists") {
            let path = entry.expect("entry").path();
            if path.extension().is_some_and(|e| e == "json") {
                let text = std::fs::read_to_string(&path).expect("readable");
                let s = Scenario::from_json(&text).expect("valid");
                round_trip(&s);
                let fragment = encode_fragment(&s).expect("encodes");
                // The v2 example that combines every extension differs from the defaults in 16
                // fields: ≈440 characters.
                assert!(
                    fragment.len() < 600,
                    "{}: {} characters",
                    path.display(),
                    fragment.len()
                );
                n += 1;
            }
        }
        assert!(n >= 12, "found {n} scenarios");
    }

    #[test]
    fn custom_centres_and_awkward_floats_round_trip_exactly() {
        let mut s = Scenario {
            name: "mine, with \"quotes\" & ünïcode #1".to_owned(),
            ..Scenario::default()
        };
        s.controller.kind = ControllerKind::RkhsCustom;
        s.rkhs.custom.centers = vec![[0.1 + 0.2, -1e-300, 1.0 / 3.0], [0.0, -0.0, 5e-324]];
        s.rkhs.length_scale = 0.1 + 0.2;
        s.outer_loop.q_diag[2] = std::f64::consts::PI;
        s.disturbance.force_axes = [1.0, 0.0, f64::MIN_POSITIVE];
        round_trip(&s);
        let back = decode_fragment(&encode_fragment(&s).expect("encodes")).expect("decodes");
        assert_eq!(back.rkhs.length_scale.to_bits(), (0.1f64 + 0.2).to_bits());
    }

    #[test]
    fn only_changed_fields_are_carried() {
        let mut s = Scenario::default();
        s.rkhs.length_scale = 0.5;
        let fragment = encode_fragment(&s).expect("encodes");
        let payload = fragment.strip_prefix("#s1=").expect("prefix");
        let json = String::from_utf8(base64url_decode(payload).expect("b64")).expect("utf8");
        assert_eq!(json, r#"{"rkhs":{"length_scale":0.5}}"#);
    }

    #[test]
    fn bad_links_give_clear_errors() {
        let cases: [(&str, &str); 7] = [
            ("", "not a scenario link"),
            ("#hello", "not a scenario link"),
            ("#s2=e30", "version `s2` is not supported"),
            ("#s1=e30!", "not base64url"),
            ("#s1=AAAA", "not JSON"),
            ("#s1=WzFd", "not an object"),
            ("#s1=eyJob3Jpem9uX3MiOnRydWV9", "horizon_s: invalid type"),
        ];
        for (fragment, expected) in cases {
            let e = decode_fragment(fragment).expect_err(fragment).to_string();
            assert!(e.contains(expected), "{fragment}: {e}");
        }
    }

    #[test]
    fn tampered_links_name_the_field() {
        let payload = base64url_encode(br#"{"rkhs":{"length_scale":-1}}"#);
        let e = decode_fragment(&format!("#s1={payload}")).expect_err("invalid");
        assert_eq!(e.to_string(), "rkhs.length_scale: must be > 0, got -1");
        let payload = base64url_encode(br#"{"rkhs":{"lenght_scale":1}}"#);
        let e = decode_fragment(&format!("s1={payload}")).expect_err("unknown field");
        assert!(
            e.to_string()
                .starts_with("rkhs.lenght_scale: unknown field"),
            "{e}"
        );
    }

    #[test]
    fn a_crafted_link_is_refused_with_the_field_path_before_anything_is_built() {
        // Issue 8: this link made the web page allocate 5000³ grid points and panic.
        let payload = base64url_encode(br#"{"diagnostics":{"grid_per_axis":5000}}"#);
        let e = decode_fragment(&format!("#s1={payload}")).expect_err("refused");
        assert!(
            e.to_string()
                .starts_with("diagnostics.grid_per_axis: must be ≤ 101, got 5000"),
            "{e}"
        );
        let e = decode_fragment("#s1=%%%").expect_err("damaged");
        assert_eq!(
            e.to_string(),
            "the link is damaged: character '%' at position 0 is not base64url"
        );
    }

    #[test]
    fn an_overlong_link_is_refused_before_decoding() {
        let max = limits::SHARE_FRAGMENT_CHARS.max as usize;
        let long = format!("#s1={}", "A".repeat(max));
        assert_eq!(decode_fragment(&long), Err(ShareError::TooLong(max + 4)));
        assert!(
            ShareError::TooLong(max + 4)
                .to_string()
                .starts_with("the link is too long: must be ≤ 262144, got 262148")
        );
        // The largest layout the format allows still makes a readable link.
        let mut s = Scenario::default();
        s.controller.kind = ControllerKind::RkhsCustom;
        s.rkhs.custom.centers = (0..limits::CENTERS.max)
            .map(|i| {
                let x = i as f64;
                [x * 0.123_456_789_012_345, -x / 7.0, x.sqrt() / 3.0]
            })
            .collect();
        round_trip(&s);
    }

    #[test]
    fn share_url_replaces_any_old_fragment() {
        let s = Scenario::default();
        assert_eq!(
            share_url("https://x.org/app/#s1=old", &s).expect("encodes"),
            "https://x.org/app/#s1=e30"
        );
        assert_eq!(
            share_url("http://127.0.0.1:8080/", &s).expect("encodes"),
            "http://127.0.0.1:8080/#s1=e30"
        );
    }
}
