#!/usr/bin/env bash
# package_check.sh BUILD_DIR: builds the Debian package (cpack -G DEB), unpacks it into an empty
# directory (dpkg-deb -x) and runs the programs from there, the source tree's resources hidden
# (issue 33): the package's name and its
# dependencies; each program's --version and man page; cdhm doctor naming the packaged arm file;
# cdhm run on a packaged experiment; cdhm-console --screenshot in zh_CN under Xvfb where xvfb-run
# is here (offscreen otherwise); the postinst's real-time group; lintian where it is installed.
set -euo pipefail
build=$(cd "$1" && pwd)
work=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
fail() { echo "package_check: $*" >&2; exit 1; }
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build/CMakeCache.txt")
(cd "$build" && cpack -G DEB -B "$work/deb" >"$work/cpack.log" 2>&1) || fail "cpack: $(tail -5 "$work/cpack.log")"
deb=$work/deb/cdhm_${version}_amd64.deb
[ -f "$deb" ] || fail "no $deb (cpack wrote: $(ls "$work/deb"))"
info=$(dpkg-deb -I "$deb")
grep -q '^ Depends: .*libqt6core6' <<<"$info" || fail "no Qt in Depends: $info"
grep -q '^ Depends: .*libmujoco' <<<"$info" || fail "no MuJoCo in Depends: $info"
grep -q 'postinst' <<<"$info" || fail "no postinst"
dpkg-deb -x "$deb" "$work/root"
# The programs run with the source tree's resources out of reach: an empty tmpfs over them in a
# mount namespace of their own (as root, or in a user namespace); where neither is allowed the
# check is skipped (77), not passed.
src=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$build/CMakeCache.txt")
hide=()
if unshare -m --propagation private true 2>/dev/null; then
  hide=(unshare -m --propagation private)
elif unshare -r -m --propagation private true 2>/dev/null; then  # a user namespace, unprivileged
  hide=(unshare -r -m --propagation private)
else
  echo "package_check: skipped: no mount namespace allowed here (root, as CI is), so the source tree's resources cannot be hidden" >&2
  exit 77
fi
run() {  # run COMMAND...: with $src/resources hidden where allowed
  if [ ${#hide[@]} -gt 0 ]; then
    "${hide[@]}" bash -c 'mount -t tmpfs none "$0/resources" && [ -z "$(ls -A "$0/resources")" ] && shift && exec "$@"' "$src" _ "$@"
  else
    "$@"
  fi
}
bin=$work/root/usr/bin
share=$work/root/usr/share
for p in cdhm cdhm-console cdhm-armsim cdhm-plot; do
  v=$(run env -u DISPLAY QT_QPA_PLATFORM=xcb "$bin/$p" --version) || fail "$p --version failed"
  [[ "$v" =~ ^$p\ $version ]] || fail "$p --version said \"$v\""
  MANWIDTH=100 man -l "$share/man/man1/$p.1.gz" >/dev/null 2>&1 || fail "man -l $p.1.gz"
done
doctor=$(run "$bin/cdhm" doctor) || true
grep -Eq "ok +arm file +$share/cdhm/arms/sjtu-cdhm12.json" <<<"$doctor" || fail "cdhm doctor did not read the packaged arm file: $doctor"
run "$bin/cdhm" run "$share/cdhm/experiments/single-joint-alpha-step.json" --out "$work/out" >/dev/null || fail "cdhm run"
[ -s "$work/out/summary.json" ] || fail "no summary.json"
shot=$work/console-zh.png
if command -v xvfb-run >/dev/null; then
  run xvfb-run -a -s "-screen 0 1600x1000x24" env QT_QPA_PLATFORM=xcb HOME="$work" \
    "$bin/cdhm-console" --lang zh_CN --screenshot "$shot" --after-s 1 >"$work/console.log" 2>&1 || fail "cdhm-console --screenshot: $(tail -5 "$work/console.log")"
else
  run env QT_QPA_PLATFORM=offscreen HOME="$work" "$bin/cdhm-console" --lang zh_CN --screenshot "$shot" --after-s 1 >"$work/console.log" 2>&1 ||
    fail "cdhm-console --screenshot: $(tail -5 "$work/console.log")"
fi
[ -s "$shot" ] || fail "no screenshot"
grep -q "zh_CN from $work/root/usr/share/cdhm/translations/cdhm_zh_CN.qm" "$work/console.log" ||
  fail "the console did not take the packaged translations: $(cat "$work/console.log")"
# The postinst's real-time set-up, in the package's control archive.
dpkg-deb -e "$deb" "$work/control"
grep -q 'addgroup --system --quiet cdhm' "$work/control/postinst" && grep -q 'rtprio 50' "$work/control/postinst" ||
  fail "the postinst does not set up the real-time group"
if command -v lintian >/dev/null; then
  lintian --fail-on error "$deb" >"$work/lintian.log" 2>&1 || fail "lintian: $(cat "$work/lintian.log")"
  echo "package_check: lintian: $(grep -c '^E:' "$work/lintian.log" || true) errors, $(grep -c '^W:' "$work/lintian.log" || true) warnings"
fi
echo "package_check: $(basename "$deb") ($(du -k "$deb" | cut -f1) KiB) unpacked and run from $work/root"
