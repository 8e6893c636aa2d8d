#!/usr/bin/env bash
# The slide check (fit_check.mjs): every deck in slides/build/ in Debian's headless chromium at
# 1280x720, driven by playwright-core from tests/serve/package-lock.json (npm ci into
# BUILD_DIR/serve-test, the same install as the --serve test; it downloads no browser).
# Usage: tests/slides/run.sh [BUILD_DIR (build/solutions)] [SCREENSHOT_DIR]
# Exit status: 0 every deck fits, 1 a problem (listed), 2 the check could not run.
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build/solutions}"
shots="${2:-}"
command -v chromium >/dev/null || { echo "slide check: needs chromium (apt-get install chromium)" >&2; exit 2; }
command -v npm >/dev/null || { echo "slide check: needs npm (apt-get install npm)" >&2; exit 2; }
dir="$build/serve-test"
mkdir -p "$dir"
cp tests/serve/package.json tests/serve/package-lock.json tests/slides/fit_check.mjs "$dir/"
if [ ! -f "$dir/node_modules/playwright-core/package.json" ]; then
  (cd "$dir" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --ignore-scripts --loglevel=error) \
    || { echo "slide check: npm ci (playwright-core) failed" >&2; exit 2; }
fi
exec node "$dir/fit_check.mjs" slides/build ${shots:+"$shots"}
