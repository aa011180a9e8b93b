#!/usr/bin/env bash
# The size bars of issue 14 for core/, widgets/ and app/: no source file over 600 lines, no
# function over 100 lines. Lists what is over (longest first) and exits 1 if anything is.
# Functions are found by Universal Ctags (Debian universal-ctags), which gives each function's
# first and last line; lambdas are counted within the function that holds them.
# Usage: scripts/check-sizes.sh [MAX_FUNCTION_LINES [MAX_FILE_LINES]]   (default 100, 600)
set -euo pipefail
cd "$(dirname "$0")/.."
max_function="${1:-100}"
max_file="${2:-600}"
command -v ctags >/dev/null || { echo "check-sizes: needs ctags (apt-get install universal-ctags)" >&2; exit 2; }
over=0
while read -r lines path; do
  [ "$path" = total ] && continue
  echo "file $path: $lines lines (at most $max_file)"
  over=$((over + 1))
done < <(find core widgets app \( -name '*.cpp' -o -name '*.h' \) -print0 | xargs -0 wc -l | awk -v m="$max_file" '$1 > m' | sort -rn)
functions=$(ctags -R --output-format=json --c++-kinds=f --fields=+ne --languages=C++ -o - core widgets app |
  python3 -c '
import json, sys
limit = int(sys.argv[1])
rows = []
for line in sys.stdin:
    t = json.loads(line)
    if t.get("kind") != "function" or "end" not in t or t["name"].startswith("__anon"):
        continue
    n = t["end"] - t["line"] + 1
    if n > limit:
        scope = t.get("scope", "")
        rows.append((n, t["path"], t["line"], (scope + "::" if scope else "") + t["name"]))
for n, path, line, name in sorted(rows, reverse=True):
    print(f"function {name} ({path}:{line}): {n} lines (at most {limit})")
' "$max_function")
if [ -n "$functions" ]; then
  echo "$functions"
  over=$((over + $(echo "$functions" | wc -l)))
fi
if [ "$over" -eq 0 ]; then
  echo "check-sizes: no file over $max_file lines, no function over $max_function lines"
else
  echo "check-sizes: $over over"
  exit 1
fi
