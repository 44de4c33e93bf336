//! Every character the UI can show has a glyph, and the same glyph as with egui's whole default
//! fonts. In the browser there are no system fonts to fall back on, so a character that none of
//! the app's fonts has renders as tofu (a hollow box); and the app installs subsets of egui's
//! fonts (`rkhs_mrac::ui::theme::font_definitions`), which must not change how the UI looks.
//!
//! The characters are the non-ASCII characters of every string and char literal in `src/` (the
//! UI's labels, and the core's messages that the UI shows; comments are not shown). For each
//! font family the UI uses (proportional and monospace) and each of them, the first font of the
//! family that has it must be the one that has it first with egui's whole default fonts, or the
//! fallback (a subset of DejaVu Sans) when none of those has it. A character is in a font when
//! the font's cmap maps it to a glyph — an exact question, no tolerance. When this fails,
//! `scripts/subset-font.sh` regenerates the subsets with the new characters.

#![cfg(feature = "app")]

use proc_macro2::{Delimiter, TokenStream, TokenTree};
use rkhs_mrac::egui::{FontDefinitions, FontFamily};
use rkhs_mrac::ui::theme::{FALLBACK_FONT_TTF, font_definitions};
use skrifa::MetadataProvider;
use std::collections::BTreeSet;
use std::path::Path;

/// The non-ASCII characters of the string and char literals of `tokens`, doc comments excluded.
fn literal_chars(tokens: TokenStream, out: &mut BTreeSet<char>) {
    for token in tokens {
        match token {
            // `///` and `//!` arrive as `#[doc = "…"]`: documentation, never on screen.
            TokenTree::Group(group)
                if group.delimiter() == Delimiter::Bracket && is_doc(&group) => {}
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
    rust_files(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
        &mut files,
    );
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

const FALLBACK: &str = "DejaVuSans-subset";
const FAMILIES: [FontFamily; 2] = [FontFamily::Proportional, FontFamily::Monospace];

/// The name of the first font of `family` in `fonts` that has `c`.
fn source_of(fonts: &FontDefinitions, family: &FontFamily, c: char) -> Option<String> {
    fonts.families.get(family)?.iter().find_map(|name| {
        let data = fonts.font_data.get(name)?;
        has_glyph((*data.font).as_ref(), data.index, c).then(|| name.clone())
    })
}

/// For each family, the characters whose font in the app differs from the expected one: egui's
/// whole default font that has it first, else the fallback ("-" for tofu).
fn misplaced_per_family(chars: &BTreeSet<char>) -> Vec<(FontFamily, Vec<String>)> {
    let (app, egui) = (font_definitions(), FontDefinitions::default());
    FAMILIES
        .into_iter()
        .map(|family| {
            let misplaced = chars
                .iter()
                .filter_map(|&c| {
                    let expected = source_of(&egui, &family, c).unwrap_or_else(|| FALLBACK.into());
                    let actual = source_of(&app, &family, c).unwrap_or_else(|| "-".into());
                    (actual != expected).then(|| {
                        format!("{c} (U+{:04X}) from {actual}, not {expected}", u32::from(c))
                    })
                })
                .collect();
            (family, misplaced)
        })
        .collect()
}

#[test]
fn every_character_of_the_ui_comes_from_the_same_font_as_with_eguis_whole_fonts() {
    let report: Vec<String> = misplaced_per_family(&source_chars())
        .into_iter()
        .filter(|(_, misplaced)| !misplaced.is_empty())
        .map(|(family, misplaced)| format!("{family:?}: {}", misplaced.join(", ")))
        .collect();
    assert!(
        report.is_empty(),
        "characters of src/ that the app's fonts would draw differently (\"-\": as tofu); run \
         scripts/subset-font.sh:\n{}",
        report.join("\n")
    );
}

/// The app's families are egui's default ones with the fallback appended, and the fonts that
/// stand in for egui's keep its tweaks (the icon font's scale).
#[test]
fn the_families_are_eguis_with_the_fallback_last() {
    let (app, egui) = (font_definitions(), FontDefinitions::default());
    for family in FAMILIES {
        let mut expected = egui.families[&family].clone();
        expected.push(FALLBACK.to_owned());
        assert_eq!(app.families[&family], expected, "{family:?}");
        for name in &egui.families[&family] {
            assert_eq!(
                app.font_data[name].tweak, egui.font_data[name].tweak,
                "{name}"
            );
        }
    }
}

/// The check above can fail: the scan finds the UI's symbols, egui's fonts lack some of them
/// (so the fallback is needed), and a character that no font has, or that the subsets dropped,
/// is reported.
#[test]
fn the_check_finds_the_symbols_and_reports_what_is_missing() {
    let chars = source_chars();
    for c in ['‖', 'ℓ', '≥', 'Θ', '\u{302}'] {
        assert!(chars.contains(&c), "{c} not found in the literals of src/");
    }
    let egui = FontDefinitions::default();
    assert!(
        chars
            .iter()
            .any(|&c| source_of(&egui, &FontFamily::Proportional, c).is_none()),
        "egui's fonts alone cover every character: the fallback font would be unnecessary"
    );
    // U+1F680 ROCKET (an emoji) is in no font: tofu. U+0416 CYRILLIC ZHE is in egui's whole
    // Ubuntu Light and Hack but not in the subsets: drawn from no font either.
    for c in ['\u{1F680}', 'Ж'] {
        let report = misplaced_per_family(&BTreeSet::from([c]));
        assert!(
            report
                .iter()
                .all(|(_, m)| m.len() == 1 && m[0].contains("from -")),
            "{report:?}"
        );
    }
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

/// The fonts are subsets, not whole fonts committed by mistake.
#[test]
fn the_fonts_are_subsets() {
    let font = skrifa::FontRef::new(FALLBACK_FONT_TTF).expect("a valid font file");
    let mapped = font.charmap().mappings().count();
    assert!(
        (50..1000).contains(&mapped) && FALLBACK_FONT_TTF.len() < 100_000,
        "{mapped} characters, {} bytes",
        FALLBACK_FONT_TTF.len()
    );
    // The subsets of egui's fonts are a fraction of the whole fonts.
    for (name, data) in &font_definitions().font_data {
        assert!(data.font.as_ref().as_ref().len() < 150_000, "{name}");
    }
}
