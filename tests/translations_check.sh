#!/usr/bin/env bash
# CI check of translations/cdhm_zh_CN.ts without touching the source tree: lupdate runs on a copy,
# and the check fails if the sources have strings the file lacks, or any entry is unfinished.
# Usage: translations_check.sh LUPDATE SOURCE_DIR
set -euo pipefail
lupdate="$1"
src="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$src/translations/cdhm_zh_CN.ts" "$tmp/check.ts"
out=$("$lupdate" -I"$src" "$src/widgets" "$src/app/console" "$src/core/session/session.cpp" "$src/core/session/session.h" "$src/core/monitor/monitor_worker.cpp" \
      -ts "$tmp/check.ts" -target-language zh_CN -locations none -no-obsolete 2>&1)
echo "$out" | tail -1
if ! echo "$out" | grep -q "(0 new and"; then
  echo "translations_check: the sources have strings that cdhm_zh_CN.ts does not list; run the update_translations target and translate them" >&2
  exit 1
fi
unfinished=$(grep -c 'type="unfinished"' "$tmp/check.ts" || true)
if [ "$unfinished" != "0" ]; then
  echo "translations_check: $unfinished unfinished entries in cdhm_zh_CN.ts:" >&2
  grep -B2 'type="unfinished"' "$tmp/check.ts" | grep '<source>' >&2 || true
  exit 1
fi
echo "translations_check: cdhm_zh_CN.ts is complete"
