#!/usr/bin/env bash
# The command-line conventions of every installed program (README "Command-line programs"):
# installs the build into a scratch prefix, then for each program in its bin/ (and each `aquavis`
# command): --help exits 0 and mentions every flag the parser knows (--list-flags), the parser
# accepts each of them, --version exits 0 and names the libraries, a bad flag exits 2 with one line
# naming it. Then `man -l` renders every installed man page and the installed bash completion
# completes commands, flags and file names.
# Programs that are built but not installed (the benches, plan_probe) are checked from the build
# tree when given after WORK_DIR.
# Usage: tests/programs_test.sh BUILD_DIR WORK_DIR [UNINSTALLED_PROGRAM...]
set -euo pipefail
build=$1 work=$2
shift 2
uninstalled=("$@")
src=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}:detect_leaks=0
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# check_program NAME CMD...: the conventions for the command line CMD (e.g. "aquavis plan").
check_program() {
  local name=$1; shift
  local help version list err rc
  help=$("$@" --help) || fail "$name --help: exit $?"
  [ -n "$help" ] || fail "$name --help: empty"
  grep -q "^Usage: $name " <<<"${help%%$'\n'*}" || fail "$name --help: no 'Usage: $name' line"
  grep -q "^Exit status:" <<<"$help" || fail "$name --help: no exit status"
  list=$("$@" --list-flags) || fail "$name --list-flags: exit $?"
  [ "$(echo "$list" | wc -l)" -ge 2 ] || fail "$name --list-flags: too few flags"
  local every=()
  while read -r flag value; do
    grep -qE -- "(^|[ ,])$flag( |,|$)" <<<"$help" || fail "$name --help does not mention $flag"
    [ "$flag" = --help ] || [ "$flag" = --version ] || every+=("$flag" ${value:+some-value})
  done <<<"$list"
  # The parser knows them all: every flag (with a value, any text, where it takes one) beside
  # --help is still help; an unknown one would be a usage error naming it.
  err=$("$@" "${every[@]}" --help 2>&1 >/dev/null) || fail "$name: the parser refuses a listed flag: $err"
  version=$("$@" --version) || fail "$name --version: exit $?"
  grep -qE "^$name [0-9]+\.[0-9]+\.[0-9]+$" <<<"${version%%$'\n'*}" ||
    fail "$name --version: first line '$(echo "$version" | head -1)'"
  for lib in gRPC protobuf Ipopt FCL PCL; do
    grep -qE "$lib [0-9]" <<<"$version" || fail "$name --version: no $lib version"
  done
  grep -qE "^revision: ([0-9a-f]{12}(-dirty)?|unknown)" <<<"$version" ||
    fail "$name --version: no revision line"
  set +e
  err=$("$@" --no-such-flag 2>&1 >/dev/null)
  rc=$?
  set -e
  [ "$rc" = 2 ] || fail "$name --no-such-flag: exit $rc, not 2"
  [ "$(echo "$err" | wc -l)" = 1 ] || fail "$name --no-such-flag: not one line: $err"
  [ "$err" = "$name: --no-such-flag: unknown flag (see $name --help)" ] ||
    fail "$name --no-such-flag: '$err'"
  echo "ok: $name ($(echo "$list" | wc -l) flags)"
}

programs=0
for exe in "$work/prefix/bin/"*; do
  name=$(basename "$exe")
  check_program "$name" "$exe"
  programs=$((programs + 1))
  [ -f "$work/prefix/share/man/man1/$name.1" ] || fail "$name: no man page installed"
done
[ "$programs" -ge 6 ] || fail "only $programs programs installed"
for exe in "${uninstalled[@]}"; do check_program "$(basename "$exe")" "$exe"; done

# The revision: a checkout gives its commit, a tree without .git (a tarball) "unknown".
mkdir -p "$work/tarball"
cmake -DSOURCE_DIR="$work/tarball" -DOUT="$work/tarball.cc" -P "$src/cmake/revision.cmake"
grep -q 'kRevision = "unknown"' "$work/tarball.cc" || fail "revision outside a checkout: $(cat "$work/tarball.cc")"
if [ -d "$src/.git" ]; then
  cmake -DSOURCE_DIR="$src" -DOUT="$work/checkout.cc" -P "$src/cmake/revision.cmake"
  head=$(git -C "$src" rev-parse --short=12 HEAD)
  grep -qE "kRevision = \"$head(-dirty)?\"" "$work/checkout.cc" || fail "revision of the checkout: $(cat "$work/checkout.cc")"
fi

# Every command of aquavis, as its --help lists them.
commands=$("$work/prefix/bin/aquavis" --help | sed -n '/^Commands:/,/^$/p' | awk '/^  [^ ]/ {print $1}')
[ "$(echo "$commands" | wc -w)" -ge 5 ] || fail "aquavis --help lists too few commands: $commands"
for c in $commands; do check_program "aquavis $c" "$work/prefix/bin/aquavis" "$c"; done

# Man pages render, each with EXIT STATUS, ENVIRONMENT (every variable its --help names, for
# aquavis every command's) and SEE ALSO (every other page, none missing); examples one per line.
pages=$(cd "$work/prefix/share/man/man1" && ls *.1)
for page in "$work/prefix/share/man/man1/"*.1; do
  name=$(basename "$page" .1)
  text=$(MANWIDTH=100 man -l "$page" 2>/dev/null) || fail "man -l $page: exit $?"
  for section in NAME ENVIRONMENT "SEE ALSO"; do
    grep -q "^$section" <<<"$text" || fail "$page: no $section section"
  done
  [ "$name" = aquavis_ros_bridge ] || grep -q "^EXIT STATUS" <<<"$text" || fail "$page: no EXIT STATUS"
  env_text=$(sed -n '/^ENVIRONMENT/,/^[A-Z]/p' <<<"$text")
  exe="$work/prefix/bin/$name"
  if [ -x "$exe" ]; then
    help_text=$("$exe" --help; [ "$name" != aquavis ] || "$exe" --help-all)
    for var in $(grep -oE "environment: AQUAVIS_[A-Z0-9_]+" <<<"$help_text" | sort -u | cut -d' ' -f2); do
      grep -q "^       $var$" <<<"$env_text" || fail "man $name: ENVIRONMENT has no $var"
    done
  fi
  see=$(sed -n '/^.SH "SEE ALSO"/,/^.SH/p' "$page" | sed 's/\\-/-/g')
  for other in $pages; do
    [ "$other" = "$name.1" ] && continue
    grep -qF ".BR ${other%.1} (1)" <<<"$see" || fail "man $name: SEE ALSO has no ${other%.1}(1)"
  done
done
examples=$(MANWIDTH=100 man -l "$work/prefix/share/man/man1/aquavis.1" 2>/dev/null | sed -n '/^EXAMPLES/,/^[A-Z]/p')
grep -qx "       aquavis plan --request pillars.json --svg pics/" <<<"$examples" ||
  fail "man aquavis: the first example is not a line of its own: $examples"
aquavis_man=$(MANWIDTH=100 man -l "$work/prefix/share/man/man1/aquavis.1" 2>/dev/null)
for c in $commands; do
  grep -q "aquavis $c options:" <<<"$aquavis_man" || fail "man aquavis: no 'aquavis $c options'"
done
grep -q -- "--replan-distance" <<<"$aquavis_man" || fail "man aquavis: no --replan-distance"
echo "ok: man pages ($(ls "$work/prefix/share/man/man1" | wc -l))"

# The installed completion: commands, a command's flags, file names after a FILE flag.
completion="$work/prefix/share/bash-completion/completions/aquavis"
touch "$work/pillars.request.json"
out=$(cd "$work" && bash -c '
  . "$1"
  complete_words() { COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); COMPREPLY=(); _aquavis; echo "${COMPREPLY[*]}"; }
  echo "1: $(complete_words aquavis pl)"
  echo "2: $(complete_words aquavis plan --go)"
  echo "3: $(complete_words aquavis plan --request pillars.req)"
  echo "4: $(complete_words aquavis health --tls)"
  echo "5: $(complete_words aquavis health --go)"' _ "$completion")
grep -qx "1: plan" <<<"$out" || fail "completion of 'aquavis pl': $out"
grep -qx "2: --goal" <<<"$out" || fail "completion of 'aquavis plan --go': $out"
grep -qx "3: pillars.request.json" <<<"$out" || fail "completion of a --request FILE: $out"
grep -qx "4: --tls-ca --tls-cert --tls-key --tls-server-name" <<<"$out" ||
  fail "completion of 'aquavis health --tls': $out"
grep -qx "5: " <<<"$out" || fail "completion offers --goal to health: $out"
# A flag's choices: the robot presets (and files: PRESET|FILE), the balancing policies.
out=$(cd "$work" && bash -c '
  . "$1"
  complete_words() { COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); COMPREPLY=(); _aquavis; echo "${COMPREPLY[*]}"; }
  echo "6: $(complete_words aquavis plan --robot aqua)"
  echo "7: $(complete_words aquavis health --balancing p)"' _ "$completion")
grep -qx "6: aqua2 aqua2_dual" <<<"$out" || fail "completion of 'aquavis plan --robot aqua': $out"
grep -qx "7: power_of_two" <<<"$out" || fail "completion of '--balancing p': $out"
# Every other installed program has its completion, from its flag table.
for prog in aquavis-server aquavis-scene aquavis-demo aquavis-experiments \
            aquavis-follower-receiver aquavis-probe aquavis-load; do
  file="$work/prefix/share/bash-completion/completions/$prog"
  [ -f "$file" ] || fail "no installed completion for $prog"
done
out=$(cd "$work" && bash -c '
  dir=$1
  words() { local p=$1; shift; . "$dir/$p"; COMP_WORDS=("$p" "$@"); COMP_CWORD=$#; COMPREPLY=();
            "_${p//-/_}"; echo "${COMPREPLY[*]}"; }
  echo "8: $(words aquavis-server --wor)"
  echo "9: $(words aquavis-load --balancing r)"
  echo "10: $(words aquavis-scene --out pillars.req)"
  echo "11: $(words aquavis-server --workers "")"' _ "$work/prefix/share/bash-completion/completions")
grep -qx "8: --workers --worker-memory-limit --worker-hang-margin" <<<"$out" ||
  fail "completion of 'aquavis-server --wor': $out"
grep -qx "9: round_robin" <<<"$out" || fail "completion of 'aquavis-load --balancing r': $out"
grep -qx "10: pillars.request.json" <<<"$out" || fail "completion of 'aquavis-scene --out': $out"
grep -qx "11: " <<<"$out" || fail "completion offers words after --workers: $out"
echo "ok: bash completion"

if [ "$failures" -gt 0 ]; then
  echo "programs: $failures failures"
  exit 1
fi
echo "programs: conventions hold for $programs programs and every aquavis command"
