#!/usr/bin/env bash
# Every example program's command line behaves alike (examples/command_line.hpp): --help prints
# the options on stdout and exits 0; an unknown option, or a number option given text, names the
# program and the problem on stderr and exits 2, before any work.
#   check_command_lines.sh EXAMPLES_DIR
set -uo pipefail
dir="$1"
status=0
fail() { echo "command_lines: $*"; status=1; }
for p in make_character make_dataset train export_model transfer interpolate evaluate annotate; do
  exe="$dir/$p"
  [ -x "$exe" ] || { fail "$p: not built in $dir"; continue; }
  out=$("$exe" --help 2> /dev/null); rc=$?
  [ $rc -eq 0 ] || fail "$p --help exits $rc, not 0"
  grep -q "Usage: $p" <<< "$out" || fail "$p --help does not print 'Usage: $p'"
  case "$p" in  # the required arguments, so that the unknown option is what is wrong
    make_character|make_dataset) args=(out) ;;
    export_model) args=(in.smfc out.smfc) ;;
    transfer) args=(--checkpoint m --mesh x --annotation a --motion b --out o) ;;
    interpolate) args=(--checkpoint m --motion-a a --motion-b b --mesh x --annotation a --out o) ;;
    annotate) args=(mesh joints.json annotation.json) ;;
    *) args=() ;;
  esac
  err=$("$exe" "${args[@]}" --no-such-option 2>&1 > /dev/null); rc=$?
  [ $rc -eq 2 ] || fail "$p --no-such-option exits $rc, not 2"
  grep -q "^$p: .*no-such-option" <<< "$err" || fail "$p --no-such-option does not say '$p: ... no-such-option': $err"
done
for cmd in "transfer --checkpoint m --mesh x --annotation a --motion b --out o --frames ten" "make_character out --faces many"; do
  p=${cmd%% *}
  err=$("$dir/$p" ${cmd#* } 2>&1 > /dev/null); rc=$?
  [ $rc -eq 2 ] || fail "'$cmd' exits $rc, not 2"
  grep -q "^$p: " <<< "$err" || fail "'$cmd' does not name the program: $err"
done
# A program's own error (exit 1) names the program once, also where the library's message leads
# with the function of the same name (smf::make_dataset).
err=$("$dir/make_dataset" "$(mktemp -u)" --rest-poses 2 2>&1 > /dev/null); rc=$?
[ $rc -eq 1 ] || fail "make_dataset --rest-poses 2 exits $rc, not 1"
grep -qx "make_dataset: rest_poses must be in \[0, 1\]" <<< "$err" || fail "make_dataset --rest-poses 2 does not say 'make_dataset: rest_poses ...' once: $err"
[ $status -eq 0 ] && echo "command_lines: 8 programs: --help exits 0, an unknown option or a bad number exits 2 with the program's name, an error names it once"
exit $status
