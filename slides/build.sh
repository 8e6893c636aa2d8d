#!/usr/bin/env bash
# Builds the slide decks: each lab's program regenerates the deck's figures, then pandoc makes one
# self-contained, offline HTML file per deck (dzslides, every image inlined, no external URL).
#
# Usage: bash slides/build.sh BIN_DIR [NN...]     (normally run by `./labkit slides`)
#   BIN_DIR   the folder with the lab programs, e.g. build/solutions/bin
#   NN        only these decks (01 05), else every one
# For each deck slides/NN-slug.md:
#   1. BIN_DIR/labNN-slug --headless       --out slides/figures/labNN   (the lab's figures)
#   2. BIN_DIR/labNN-slug --report --quick --out slides/figures/labNN   (report, tables, sweep)
#      (SLIDES_FULL_REPORT=1 runs the full sweep instead of --quick)
#   3. BIN_DIR/labNN-slug --headless --slides --size WxH --out slides/figures/labNN/WxH
#      (the figures again, for slides: panels of WxH, as wide as the slide shows them, and no
#      caption line under them: the slide has its own; WxH from slides/windows.txt, "figures")
#   4. every window recording of the deck in slides/windows.txt: the lab's window at the size
#      the slide shows it, run on a script, written as an animated PNG (--record FILE.png)
#   5. pandoc -> slides/build/NN-slug.html (the lecturer's deck: solution code, `::: solution`)
#      and slides/build/NN-slug.student.html (the students' deck: the task's idea and
#      pseudo-code instead, `::: idea`; audience.lua); tables marked .report-table come from
#      the report (report-table.lua); N opens the presenter view (presenter.html: notes, the next slide, a clock).
# Then `tests/slides/run.sh` checks that every slide of every deck fits at 1280x720.
set -euo pipefail

SLIDES="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

say() { printf '%s\n' "$*"; }
step() { printf '\n== %s\n' "$*"; }
die() { printf 'slides/build.sh: %s\n' "$*" >&2; exit 1; }

case "${1:-}" in
  -h|--help) sed -n '2,22p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
  "") die "needs the folder of the lab programs, e.g. bash slides/build.sh build/solutions/bin
(or run ./labkit slides, which builds them first)" ;;
esac
[ -d "$1" ] || die "'$1' is not a folder (expected the lab programs, e.g. build/solutions/bin)"
BIN="$(cd "$1" && pwd)"
shift
only=("$@")

command -v pandoc >/dev/null 2>&1 || die "pandoc is not installed. Install it with:
  sudo apt-get install -y pandoc"
# pandoc 2.19+ spells it --embed-resources --standalone; 2.17 (Debian 12) only has --self-contained.
if pandoc --help 2>/dev/null | grep -q -- '--embed-resources'; then
  EMBED=(--embed-resources --standalone)
else
  EMBED=(--self-contained)
fi
REPORT_FLAGS=(--quick)
[ "${SLIDES_FULL_REPORT:-0}" = 1 ] && REPORT_FLAGS=()

shopt -s nullglob
decks=("$SLIDES"/[0-9][0-9]-*.md)
[ ${#decks[@]} -gt 0 ] || die "no decks (slides/NN-*.md) in $SLIDES"

# run PROGRAM ARGS...: runs a lab program without a display, its output indented.
run() {
  SDL_VIDEODRIVER=dummy "$@" </dev/null 2>&1 | sed -u 's/^/   /' || die "failed: $*"
}

built=()
total=${#decks[@]} n=0
for deck in "${decks[@]}"; do
  name="$(basename "$deck" .md)"    # 01-sdf-modeling
  num="${name%%-*}"                 # 01
  id="lab$num"                      # lab01
  prog="$BIN/$id-${name#*-}"        # .../lab01-sdf-modeling
  figs="$SLIDES/figures/$id"
  n=$((n + 1))
  if [ ${#only[@]} -gt 0 ] && [[ " ${only[*]} " != *" $num "* ]]; then continue; fi
  [ -x "$prog" ] || die "deck $name.md needs the program $prog, which is not there.
Build it first: ./labkit build --solutions (or run ./labkit slides)"

  step "[$n/$total] $name: figures ($(basename "$prog"))"
  rm -rf "$figs"
  mkdir -p "$figs"
  run "$prog" --headless --out "$figs"
  run "$prog" --report "${REPORT_FLAGS[@]}" --out "$figs"
  # The deck's lines of windows.txt: "NN | figures | WxH" and "NN | FILE.png | WxH | script".
  while IFS='|' read -r deck_num file size script; do
    deck_num="$(echo "$deck_num" | xargs)" file="$(echo "$file" | xargs)" size="$(echo "$size" | xargs)"
    [ "$deck_num" = "$num" ] || continue
    if [ "$file" = figures ]; then
      run "$prog" --headless --slides --size "$size" --out "$figs/$size"
    elif [[ "$file" == still:* ]]; then  # one picture: the last frame of the script
      file="${file#still:}"
      run "$prog" --window "$size" --record "$figs/frames-${file%.png}" --script "$(echo "$script" | xargs)"
      cp "$(ls "$figs/frames-${file%.png}"/frame_*.png | tail -n 1)" "$figs/$file"
    else
      run "$prog" --window "$size" --record "$figs/$file" --script "$(echo "$script" | xargs)"
    fi
  done < <(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$SLIDES/windows.txt")

  mkdir -p "$SLIDES/build"
  for audience in lecturer student; do
    out="$SLIDES/build/$name.html"
    [ "$audience" = student ] && out="$SLIDES/build/$name.student.html"
    step "[$n/$total] $name: the ${audience}s' deck (pandoc $(pandoc --version | sed -n '1s/^pandoc //p'), dzslides)"
    # Relative paths (figures/labNN/..., style.css) resolve from slides/.
    (cd "$SLIDES" && pandoc "$name.md" \
        --from markdown --to dzslides --standalone "${EMBED[@]}" \
        --slide-level=1 --css style.css --lua-filter audience.lua -M audience="$audience" \
        --lua-filter report-table.lua --include-after-body presenter.html \
        --resource-path=. --output "$out") 2>&1 | sed -u 's/^/   /' \
      || die "pandoc failed on $name.md (messages above)"

    # Offline check: no image left as a file link, no http(s):// reference anywhere (':' never
    # occurs in the base64 of an inlined image, so this cannot match image data).
    if grep -o '<img[^>]*src="[^"]\{0,5\}' "$out" | grep -q -v 'src="data:'; then
      die "$out still links an image file instead of embedding it"
    fi
    if grep -q -i -E 'https?://' "$out"; then
      grep -n -o -i -E '.{0,40}https?://[^"<> ]*' "$out" | head -5 | sed 's/^/   /' >&2
      die "$out links an http(s):// address (lines above): it would not be fully offline"
    fi
    if grep -q 'missing table' "$out"; then die "$out has a missing report table (see above)"; fi
    if [ "$audience" = student ] && grep -q 'class="solution"' "$out"; then
      die "$out still holds a solution block"
    fi
    say "   $out ($(du -k "$out" | cut -f1) KB, $(grep -c '<section' "$out") slides, offline)"
    built+=("$out")
  done
done

step "done"
say "Decks (open in a browser; arrows or space to move, F fullscreen, O overview, N presenter view):"
for f in "${built[@]}"; do say "  ${f#"$(dirname "$SLIDES")/"}"; done
