#!/usr/bin/env bash
# install_check.sh BUILD_DIR: installs the build into an empty prefix (cmake --install) and runs the
# installed programs from there (issue 33): each answers --version and has its man page; cdhm finds the installed
# share/cdhm before the source tree's resources (cdhm doctor names the arm file it read) and runs a
# shipped experiment of the installed tree; the desktop entry and the AppStream metainfo validate;
# the bash completion completes cdhm's commands and their options.
set -euo pipefail
build=$1
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
fail() { echo "install_check: $*" >&2; exit 1; }
cmake --install "$build" --prefix "$prefix/usr" >/dev/null
bin=$prefix/usr/bin
share=$prefix/usr/share
for p in cdhm cdhm-console cdhm-armsim cdhm-plot; do
  [ -x "$bin/$p" ] || fail "$bin/$p was not installed"
  v=$(env -u DISPLAY QT_QPA_PLATFORM=xcb "$bin/$p" --version) || fail "$p --version failed"
  [[ "$v" =~ ^$p\ [0-9]+\.[0-9]+\.[0-9]+ ]] || fail "$p --version said \"$v\""
  page=$(MANWIDTH=100 man -l "$share/man/man1/$p.1.gz" 2>/dev/null) || fail "man -l $p.1.gz"
  grep -q "$p" <<<"$page" && grep -q -- "--version" <<<"$page" || fail "the man page of $p says nothing of it: $page"
done
doctor=$("$bin/cdhm" doctor) || true
grep -Eq "ok +arm file +$share/cdhm/arms/sjtu-cdhm12.json" <<<"$doctor" ||
  fail "the installed cdhm did not read the installed arm file: $doctor"
"$bin/cdhm" run "$share/cdhm/experiments/single-joint-alpha-step.json" --out "$prefix/out" >/dev/null ||
  fail "cdhm run on the installed experiment failed"
[ -s "$prefix/out/summary.json" ] || fail "no summary.json"
[ -f "$share/icons/hicolor/scalable/apps/cdhm-console.svg" ] || fail "no icon"
desktop-file-validate "$share/applications/cdhm-console.desktop" || fail "desktop-file-validate"
appstreamcli validate --no-net --pedantic "$share/metainfo/io.github.cdhm.console.metainfo.xml" >/dev/null ||
  fail "appstreamcli validate: $(appstreamcli validate --no-net "$share/metainfo/io.github.cdhm.console.metainfo.xml")"
# bash completion: the command, then its options from its --help.
completion=$share/bash-completion/completions/cdhm
[ -f "$completion" ] || fail "no bash completion"
got=$(PATH="$bin:$PATH" bash -c "source '$completion'; COMP_WORDS=(cdhm do); COMP_CWORD=1; _cdhm; echo \${COMPREPLY[*]};
                                  COMP_WORDS=(cdhm run --ha); COMP_CWORD=2; _cdhm; echo \${COMPREPLY[*]}")
[ "$got" = $'doctor\n--hardware' ] || fail "bash completion gave \"$got\""
echo "install_check: installed into a fresh prefix; the programs ran from there on its share/cdhm"
