//! Every character the UI can show has a glyph — in the browser there are no system fonts to fall
//! back on, so a character that none of the app's fonts has renders as tofu (a hollow box).
//!
//! The characters are the non-ASCII characters of every string and char literal in `src/` (the
//! UI's labels, and the core's messages that the UI shows; comments are not shown). For each
//! font family the UI uses (proportional and monospace), each of them must be in the family's
//! fonts: egui's default fonts of that family, then the app's fallback font
//! (`rkhs_mrac::ui::theme::FALLBACK_FONT_TTF`, a subset of DejaVu Sans). A character is in a font
//! when the font's cmap maps it to a glyph — an exact question, no tolerance. When this fails,
//! `scripts/subset-font.sh` regenerates the subset with the new characters.

use proc_macro2::{Delimiter, TokenStream, TokenTree};
use rkhs_mrac::egui::{FontDefinitions, FontFamily};
use rkhs_mrac::ui::theme::FALLBACK_FONT_TTF;
use skrifa::MetadataProvider;
use std::collections::BTreeSet;
use std::path::Path;

/// The non-ASCII characters of the string and char literals of `tokens`, doc comments excluded.
fn literal_chars(tokens: TokenStream, out: &mut BTreeSet<char>) {
    for token in tokens {
        match token {
            // `///` and `//!` arrive as `#[doc = "…"]`: documentation, never on screen.
            TokenTree::Group(group) if group.delimiter() == Delimiter::Bracket && is_doc(&group) => {}
            TokenTree::Group(group) => literal_chars(group.stream(), out),
            TokenTree::Literal(literal) => {
                let text = literal.to_string();
                out.extend(text.chars().filter(|c| !c.is_ascii()));
                out.extend(unicode_escapes(&text));
            }
            TokenTree::Ident(_) | TokenTree::Punct(_) => {}
        }
    }
}

fn is_doc(group: &proc_macro2::Group) -> bool {
    matches!(group.stream().into_iter().next(), Some(TokenTree::Ident(i)) if i == "doc")
}

/// The characters written as `\u{…}` escapes in a literal's source text.
fn unicode_escapes(text: &str) -> Vec<char> {
    text.split("\\u{")
        .skip(1)
        .filter_map(|rest| rest.split('}').next())
        .filter_map(|hex| u32::from_str_radix(hex, 16).ok())
        .filter_map(char::from_u32)
        .filter(|c| !c.is_ascii())
        .collect()
}

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|x| x == "rs") {
            out.push(path);
        }
    }
}

/// The non-ASCII characters of the literals of every `.rs` file under `src/`.
fn source_chars() -> BTreeSet<char> {
    let mut files = Vec::new();
    rust_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &mut files);
    assert!(files.len() > 10, "found only {} files in src/", files.len());
    let mut chars = BTreeSet::new();
    for file in files {
        let text = std::fs::read_to_string(&file).expect("readable source file");
        let tokens: TokenStream = text
            .parse()
            .unwrap_or_else(|e| panic!("{} does not lex: {e:?}", file.display()));
        literal_chars(tokens, &mut chars);
    }
    chars
}

fn has_glyph(font_bytes: &[u8], index: u32, c: char) -> bool {
    let font = skrifa::FontRef::from_index(font_bytes, index).expect("a valid font file");
    font.charmap().map(c).is_some()
}

/// For each family, the characters that none of its fonts (egui's defaults, then ours) has.
fn missing_per_family(chars: &BTreeSet<char>) -> Vec<(FontFamily, Vec<char>)> {
    let defaults = FontDefinitions::default();
    [FontFamily::Proportional, FontFamily::Monospace]
        .into_iter()
        .map(|family| {
            let fonts = defaults.families.get(&family).cloned().unwrap_or_default();
            let missing = chars
                .iter()
                .copied()
                .filter(|&c| {
                    let in_egui = fonts.iter().any(|name| {
                        let data = &defaults.font_data[name];
                        has_glyph((*data.font).as_ref(), data.index, c)
                    });
                    !in_egui && !has_glyph(FALLBACK_FONT_TTF, 0, c)
                })
                .collect();
            (family, missing)
        })
        .collect()
}

#[test]
fn every_character_of_the_ui_has_a_glyph_in_each_family() {
    let chars = source_chars();
    let report: Vec<String> = missing_per_family(&chars)
        .into_iter()
        .filter(|(_, missing)| !missing.is_empty())
        .map(|(family, missing)| {
            let list: Vec<String> = missing
                .iter()
                .map(|c| format!("{c} (U+{:04X})", u32::from(*c)))
                .collect();
            format!("{family:?}: {}", list.join(", "))
        })
        .collect();
    assert!(
        report.is_empty(),
        "characters of src/ that no font of the app has (they would render as tofu); run \
         scripts/subset-font.sh:\n{}",
        report.join("\n")
    );
}

/// The check above can fail: the scan finds the UI's symbols, egui's fonts lack some of them
/// (so the fallback is needed), and a character that no font has is reported.
#[test]
fn the_scan_finds_the_symbols_and_egui_alone_lacks_some() {
    let chars = source_chars();
    for c in ['‖', 'ℓ', '≥', 'Θ', '\u{302}'] {
        assert!(chars.contains(&c), "{c} not found in the literals of src/");
    }
    let defaults = FontDefinitions::default();
    let proportional = &defaults.families[&FontFamily::Proportional];
    let egui_has = |c: char| {
        proportional.iter().any(|name| {
            let data = &defaults.font_data[name];
            has_glyph((*data.font).as_ref(), data.index, c)
        })
    };
    let needs_fallback: Vec<char> = chars.iter().copied().filter(|&c| !egui_has(c)).collect();
    assert!(
        !needs_fallback.is_empty(),
        "egui's fonts alone cover every character: the fallback font would be unnecessary"
    );
    // A character in none of the fonts (U+1F680 ROCKET, an emoji) is reported as missing.
    let rocket = BTreeSet::from(['\u{1F680}']);
    assert!(
        missing_per_family(&rocket)
            .iter()
            .all(|(_, missing)| missing == &['\u{1F680}'])
    );
}

/// The lexer reads literals, not comments or doc comments, and decodes `\u{…}` escapes.
#[test]
fn only_literals_count() {
    let source = r##"
        /// ∑ in a doc comment
        fn f() -> (&'static str, char, &'static str) {
            // ≈ in a comment
            /* ∫ in a block comment */
            ("a‖b", 'ℓ', r#"Θ \u{2265}"#)
        }
        const X: &str = "\u{2264}";
    "##;
    let mut chars = BTreeSet::new();
    literal_chars(source.parse().expect("lexes"), &mut chars);
    // The raw string keeps `\u{2265}` as text; it counts too (a superset is harmless).
    assert_eq!(chars, BTreeSet::from(['‖', 'ℓ', 'Θ', '≥', '≤']));
}

/// The fallback font is a subset, not a whole font committed by mistake.
#[test]
fn the_fallback_font_is_a_subset() {
    let font = skrifa::FontRef::new(FALLBACK_FONT_TTF).expect("a valid font file");
    let mapped = font.charmap().mappings().count();
    assert!(
        (50..1000).contains(&mapped) && FALLBACK_FONT_TTF.len() < 100_000,
        "{mapped} characters, {} bytes",
        FALLBACK_FONT_TTF.len()
    );
}
