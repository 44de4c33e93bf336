#!/usr/bin/env bash
# Regenerates assets/fonts/DejaVuSans-subset.ttf, the fallback font of the app (src/ui/theme.rs):
# DejaVu Sans 2.37 cut down to the characters the UI can show that egui's own fonts may lack.
#
#   scripts/subset-font.sh
#
# The characters are every non-ASCII character of a string or char literal in src/ (the UI's
# labels, and the core's messages that the UI shows), plus a small margin of the symbols a
# control engineer writes next (the Greek alphabet, sub- and superscript digits, arrows, common
# operators, combining accents for Θ̂-style estimates), so a new label rarely needs a new run.
# tests/fonts.rs fails when a character of src/ is in none of the app's fonts: run this then.
#
# Needs: python3 (pyftsubset from PyPI `fonttools`, pinned below, is installed into a temporary
# virtualenv that is deleted afterwards) and Debian's fonts-dejavu-core (installed when missing).
# CI does not run this: the subset font is committed.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo"

source_font=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
out=assets/fonts/DejaVuSans-subset.ttf
fonttools_version=4.69.1

if [[ ! -f "$source_font" ]]; then
    sudo_cmd=()
    [[ $EUID -eq 0 ]] || sudo_cmd=(sudo)
    "${sudo_cmd[@]}" apt-get update -qq
    "${sudo_cmd[@]}" apt-get install -y -qq fonts-dejavu-core >/dev/null
fi

venv="$(mktemp -d)"
trap 'rm -rf "$venv"' EXIT
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check "fonttools==$fonttools_version"

# The code points, as pyftsubset's comma-separated hex list.
unicodes="$(python3 - <<'EOF'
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

print(",".join(f"U+{c:04X}" for c in sorted(used | margin)))
EOF
)"

mkdir -p "$(dirname "$out")"
# Keep the layout tables (mark positioning puts a combining hat over Θ) and the hinting
# instructions (egui hints glyphs as the whole font would be hinted); drop the glyph names.
"$venv/bin/pyftsubset" "$source_font" \
    --unicodes="$unicodes" \
    --layout-features='*' \
    --desubroutinize \
    --drop-tables+=FFTM \
    --output-file="$out"
echo "$out: $(stat -c %s "$out") bytes, $(tr ',' '\n' <<<"$unicodes" | wc -l) code points requested (from $(stat -c %s "$source_font") bytes)"
