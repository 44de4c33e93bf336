#!/usr/bin/env bash
# Regenerates the app's fonts in assets/fonts/ (installed by src/ui/theme.rs): subsets of egui's
# two default fonts and of the fallback font, cut down to the characters the UI shows.
#
#   scripts/subset-font.sh
#
# * Hack-subset.ttf (monospace) and UbuntuLight-subset.ttf (proportional): egui 0.37's default
#   fonts, from the epaint_default_fonts crate that Cargo.lock pins, kept for ASCII, Latin-1, the
#   Greek letters, the common punctuation (dashes, quotes, bullets, …), the euro sign, a few math
#   symbols and every character of the UI
#   (see below) that the font has. Text typed into the UI in other scripts (Cyrillic, Latin
#   Extended) then has no glyph in the browser; natively the system fonts supply it.
# * DejaVuSans-subset.ttf: the fallback for the symbols egui's fonts lack, DejaVu Sans 2.37
#   (Debian's fonts-dejavu-core) cut down to the UI's characters plus a small margin of the
#   symbols a control engineer writes next (the Greek alphabet, sub- and superscript digits,
#   arrows, common operators, combining accents for Θ̂-style estimates).
#
# The UI's characters are every non-ASCII character of a string or char literal in src/ (the
# labels, and the core's messages that the UI shows). tests/fonts.rs fails when one of them has
# no glyph, or would come from another font than with egui's whole default fonts: run this then.
# Each subset keeps its layout tables (kerning, mark positioning) but not the TrueType hinting
# instructions: epaint then hints with skrifa's autohinter (its HintingInstance falls back to it),
# and the three subsets are 60 kB gzipped instead of 117 kB — what brought the web bundle back
# under its 2 MB gzipped limit after the SPEC v2 UI landed (docs/web.md). Ubuntu Light is renamed "Ubuntu Light
# derivative rkhs-mrac", as its licence (UFL 1.0, §2c) asks of a modified version.
#
# Needs python3 (pyftsubset from PyPI `fonttools`, pinned below, is installed into a temporary
# virtualenv that is deleted afterwards), cargo (to locate epaint_default_fonts) and Debian's
# fonts-dejavu-core (installed when missing). CI does not run this: the subsets are committed.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"

dejavu=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
fonttools_version=4.69.1

if [[ ! -f "$dejavu" ]]; then
    sudo_cmd=()
    [[ $EUID -eq 0 ]] || sudo_cmd=(sudo)
    "${sudo_cmd[@]}" apt-get update -qq
    "${sudo_cmd[@]}" apt-get install -y -qq fonts-dejavu-core >/dev/null
fi

# egui's fonts, from the version of epaint_default_fonts in Cargo.lock.
egui_fonts="$(cargo metadata --format-version 1 --locked | python3 -c '
import json, os, sys
meta = json.load(sys.stdin)
paths = [p["manifest_path"] for p in meta["packages"] if p["name"] == "epaint_default_fonts"]
if len(paths) != 1:
    sys.exit(f"expected one epaint_default_fonts in Cargo.lock, found {len(paths)}")
print(os.path.join(os.path.dirname(paths[0]), "fonts"))
')"

venv="$(mktemp -d)"
trap 'rm -rf "$venv"' EXIT
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check "fonttools==$fonttools_version"

# The UI's code points (line 1) and the fallback's margin (line 2), as pyftsubset's lists.
code_points="$(python3 - <<'PYTHON'
import pathlib, re

# Rust tokens that can hold text, in the order they must be tried at one position: comments
# (skipped), raw strings, strings (byte strings too), char literals, and a lifetime (not a char).
TOKEN = re.compile(r'''
    (?P<comment>//[^\n]*|/\*[\s\S]*?\*/)
  | (?P<raw>b?r(?P<hashes>\#*)"[\s\S]*?"(?P=hashes))
  | (?P<string>b?"(?:[^"\\]|\\[\s\S])*")
  | (?P<char>b?'(?:[^'\\\n]|\\(?:u\{[0-9a-fA-F]{1,6}\}|[^\n]))')
  | (?P<other>'[A-Za-z_][A-Za-z0-9_]*|[\s\S])
''', re.VERBOSE)
ESCAPE = re.compile(r'\\u\{([0-9a-fA-F]{1,6})\}')

used = set()
for path in sorted(pathlib.Path("src").rglob("*.rs")):
    for m in TOKEN.finditer(path.read_text(encoding="utf-8")):
        text = m.group("raw") or m.group("string") or m.group("char")
        if text:
            used.update(ord(c) for c in text if ord(c) > 0x7F)
            used.update(int(h, 16) for h in ESCAPE.findall(text))

margin = set()
margin.update(range(0x0391, 0x03AA))  # Greek capitals
margin.update(range(0x03B1, 0x03CA))  # Greek small letters
margin.update([0x03D1, 0x03D5, 0x03F5])  # ϑ ϕ ϵ
margin.update(range(0x0300, 0x0309))  # combining grave … diaeresis (hats, tildes, dots, bars)
margin.update([0x00B0, 0x00B1, 0x00B2, 0x00B3, 0x00B7, 0x00B9, 0x00D7, 0x00F7])  # ° ± ² ³ · ¹ × ÷
margin.update(range(0x2070, 0x207F))  # superscripts ⁰ … ⁾
margin.update(range(0x2080, 0x208F))  # subscripts ₀ … ₎
margin.update([0x1D40, 0x2020, 0x2022, 0x2026, 0x2013, 0x2014, 0x2016, 0x2032, 0x2033])  # ᵀ † • … – — ‖ ′ ″
margin.update(range(0x2190, 0x2196))  # arrows ← ↑ → ↓ ↔ ↕
margin.update([0x21D2, 0x21D4])  # ⇒ ⇔
margin.update([0x2102, 0x2113, 0x2115, 0x211D, 0x2124])  # ℂ ℓ ℕ ℝ ℤ
margin.update([0x2200, 0x2202, 0x2207, 0x2208, 0x2209, 0x2211, 0x2212, 0x2218, 0x221A, 0x221D,
               0x221E, 0x2225, 0x2227, 0x2228, 0x2229, 0x222A, 0x222B, 0x2248, 0x2260, 0x2261,
               0x2264, 0x2265, 0x2282, 0x2286, 0x2297, 0x22C5])  # ∀ ∂ ∇ ∈ ∉ ∑ − ∘ √ ∝ ∞ ∥ ∧ ∨ ∩ ∪ ∫ ≈ ≠ ≡ ≤ ≥ ⊂ ⊆ ⊗ ⋅
margin.update([0x25B2, 0x25B6, 0x25BC, 0x25C0, 0x25CB, 0x25CF, 0x2713, 0x2715, 0x2717])  # ▲ ▶ ▼ ◀ ○ ● ✓ ✕ ✗

print(",".join(f"U+{c:04X}" for c in sorted(used)))
print(",".join(f"U+{c:04X}" for c in sorted(margin - used)))
PYTHON
)"
used="$(sed -n 1p <<<"$code_points")"
margin="$(sed -n 2p <<<"$code_points")"
# ASCII, Latin-1, the Greek letters, dashes, quotes, daggers, bullet, ellipsis, per mille, primes,
# angle quotes, the euro sign and ∂ ∆ ∑ − √ ∞ ≈ ≠ ≤ ≥: what labels and typed text (a scenario
# name) most likely need. Each of these fonts makes up ~1/8 of the web wasm when whole, so the
# base set stays small.
egui_base="U+0020-007E,U+00A0-00FF,U+0391-03A9,U+03B1-03C9,U+2013-2014,U+2018-201E,U+2020-2022,U+2026,U+2030,U+2032-2033,U+2039-203A,U+20AC,U+2202,U+2206,U+2211,U+2212,U+221A,U+221E,U+2248,U+2260,U+2264,U+2265"

subset() { # subset SOURCE OUTPUT UNICODES
    "$venv/bin/pyftsubset" "$1" --unicodes="$3" --layout-features='*' --no-hinting \
        --drop-tables+=FFTM,DSIG --output-file="$2"
    echo "$2: $(stat -c %s "$2") bytes (from $(stat -c %s "$1"))"
}
mkdir -p assets/fonts
subset "$egui_fonts/Hack-Regular.ttf" assets/fonts/Hack-subset.ttf "$egui_base,$used"
subset "$egui_fonts/Ubuntu-Light.ttf" assets/fonts/UbuntuLight-subset.ttf "$egui_base,$used"
subset "$dejavu" assets/fonts/DejaVuSans-subset.ttf "$used,$margin"

# UFL 1.0 §2c: a modified version that is not substantially changed keeps the original name
# with "derivative X" appended.
"$venv/bin/python" - assets/fonts/UbuntuLight-subset.ttf <<'PYTHON'
import sys
from fontTools.ttLib import TTFont

path = sys.argv[1]
font = TTFont(path, recalcTimestamp=False)  # reproducible: keep the source's date
names = font["name"]
new = {
    1: "Ubuntu Light derivative rkhs-mrac",  # family
    3: "Ubuntu Light derivative rkhs-mrac",  # unique identifier
    4: "Ubuntu Light derivative rkhs-mrac",  # full name
    6: "UbuntuLightDerivativeRkhs-mrac",  # PostScript name (no spaces)
    16: "Ubuntu derivative rkhs-mrac",  # typographic family
}
for record in list(names.names):
    if record.nameID in new:
        names.setName(new[record.nameID], record.nameID, record.platformID, record.platEncID,
                      record.langID)
font.save(path)
PYTHON
echo "$(tr ',' '\n' <<<"$used" | wc -l) code points of the UI, $(tr ',' '\n' <<<"$margin" | wc -l) more in the fallback"
