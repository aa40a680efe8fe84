#!/usr/bin/env bash
# The CLI's help: `toonamp --help` lists every clip/bake option with the range the parser
# enforces (read back from the parser's own error for an out-of-range value), every command's
# --help (and `toonamp help COMMAND`) works, and an option that does nothing without another
# says so in the help and, given alone, as one warning on stderr.
source "$(dirname "$0")/lib/checks.bash"

if ! "$cli" --help >"$tmp/help" 2>"$tmp/stderr" || [ -s "$tmp/stderr" ]; then fail "--help: exit or stderr"; fi
"$cli" clip --help >"$tmp/clip_help" 2>/dev/null
# The help's lines for an option (in FILE, default the whole help): from the flag to the next
# option's line.
help_of() { awk -v f="$1" 'index($0, "      " f " ") == 1 || $0 == "      " f {on = 1; print; next}
                           on && /^      -/ {exit} on && /^  [a-zA-Z]/ {exit} on {print}' "${2:-$tmp/help}" | tr -s ' \n' '  '; }

for flag in --exaggerate --mode --cartoon-filter --time-shift --foot-lock --feet-together --jump --springs \
            --spring-stiffness --spring-damping --bone-squash --squash-strength --clip --size --phase --gif --out \
            --frames --overlay --columns --cell --style --style-neutral --style-table --style-amount; do
  [ -n "$(help_of "$flag")" ] && echo "ok   --help lists $flag" || fail "--help does not list $flag"
done
# Every number's range, as the parser says it.
for flag in --exaggerate --cartoon-filter --time-shift --feet-together --spring-stiffness --spring-damping \
            --squash-strength --style-amount; do
  "$cli" bake "$walk" -o "$tmp/x.bvh" "$flag" 1e9 >/dev/null 2>"$tmp/stderr"
  range="$(sed -n 's/.*expected a number from \(.* to [^ ]*\)$/\1/p' "$tmp/stderr")"
  if [ -z "$range" ]; then
    fail "$flag 1e9: no range in the error: $(cat "$tmp/stderr")"
  elif help_of "$flag" | grep -qF -- "$range"; then
    echo "ok   $flag: range $range in the help"
  else
    fail "$flag: the help does not give the range $range: $(help_of "$flag")"
  fi
done
for pair in "--feet-together --foot-lock" "--spring-stiffness --springs" "--spring-damping --springs" \
            "--squash-strength --bone-squash" "--phase --out" \
            "--style-neutral --style" "--style-amount --style"; do
  set -- $pair
  help_of "$1" "$tmp/clip_help" | grep -qF -- "only with $2" && echo "ok   help: $1 only with $2" || fail "help: $1 does not say it needs $2"
done

# Each command's own help, on stdout, exit 0; the same from `toonamp help COMMAND`.
for command in render sheet clip bake style version; do
  for how in "$command --help" "$command -h" "help $command"; do
    if "$cli" $how >"$tmp/one" 2>"$tmp/stderr" && [ ! -s "$tmp/stderr" ] && grep -q "^usage: toonamp $command" "$tmp/one"; then
      echo "ok   toonamp $how"
    else
      fail "toonamp $how: $(cat "$tmp/stderr")"
    fi
  done
done
"$cli" clip "$walk" --gif "$tmp/never.gif" --help >"$tmp/one" 2>&1
if grep -q -- "--time-shift S" "$tmp/one" && grep -q -- "--phase P" "$tmp/one" && [ ! -e "$tmp/never.gif" ]; then
  echo "ok   clip ... --help: the clip help, nothing rendered"
else
  fail "clip ... --help"
fi
if "$cli" help nosuch >/dev/null 2>"$tmp/stderr"; then fail "help nosuch: exit 0"; else echo "ok   help nosuch: $(cat "$tmp/stderr")"; fi

# An option alone that needs another: one warning, the work still done; with its partner, none.
warns() {  # NAME PATTERN ARGS...: exit 0 and stderr is exactly one line matching PATTERN ("" none)
  local name="$1" pattern="$2"
  shift 2
  if ! "$cli" "$@" >/dev/null 2>"$tmp/stderr"; then fail "$name: failed: $(cat "$tmp/stderr")"; return; fi
  if [ -z "$pattern" ]; then
    [ ! -s "$tmp/stderr" ] && echo "ok   $name: no warning" || fail "$name: unexpected stderr: $(cat "$tmp/stderr")"
  elif [ "$(wc -l <"$tmp/stderr")" = 1 ] && grep -Eq -- "$pattern" "$tmp/stderr"; then
    echo "ok   $name: $(cat "$tmp/stderr")"
  else
    fail "$name: expected one warning matching '$pattern', got: $(cat "$tmp/stderr")"
  fi
}
warns feet_alone "^toonamp: warning: --feet-together does nothing without --foot-lock$" \
  bake "$walk" -o "$tmp/a.bvh" --feet-together 0.5
warns feet_with_lock "" bake "$walk" -o "$tmp/b.bvh" --feet-together 0.5 --foot-lock
warns damping_alone "--spring-damping does nothing without --springs" bake "$walk" -o "$tmp/c.bvh" --spring-damping 1
warns squash_alone "--squash-strength does nothing without --bone-squash" bake "$walk" -o "$tmp/d.bvh" --squash-strength 0.5
warns jump_at_zero "--jump does nothing at --exaggerate 0" bake "$walk" -o "$tmp/e.bvh" --jump --exaggerate 0
warns phase_gif "--phase does nothing without --out" clip "$walk" --gif "$tmp/p.gif" --size 40x20 --phase 0.5
cmp -s "$tmp/a.bvh" <("$cli" bake "$walk" -o "$tmp/f.bvh" >/dev/null 2>&1 && cat "$tmp/f.bvh") &&
  echo "ok   --feet-together alone bakes what no option bakes" || fail "--feet-together alone changed the bake"

[ "$failures" = 0 ] && echo "all help checks passed" || echo "$failures failure(s)"
[ "$failures" = 0 ]
