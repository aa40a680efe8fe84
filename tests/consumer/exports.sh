#!/usr/bin/env bash
# A shared libtoonamp (and libtoonamp_io) exports only the public API: C symbols prefixed
# toonamp_, and the C++ API's namespace toonamp (with its vtables and type info). Anything else
# (a std:: or glm:: instantiation, a helper of the sources) fails, named.
# Usage: exports.sh PREFIX
set -euo pipefail
prefix="$1"
status=0
for lib in libtoonamp.so libtoonamp_io.so; do
  so="$(find "$prefix" -name "$lib" | head -n 1)"
  [ -n "$so" ] || { echo "no $lib under $prefix" >&2; exit 1; }
  all="$(nm -D --defined-only "$so" | awk '{print $3}')"
  total="$(printf '%s\n' "$all" | grep -c . || true)"
  c_api="$(printf '%s\n' "$all" | grep -c '^toonamp_' || true)"
  bad="$(printf '%s\n' "$all" | grep -v '^toonamp_' | c++filt | grep -v -E '^(toonamp::|vtable for toonamp::|typeinfo for toonamp::|typeinfo name for toonamp::|VTT for toonamp::)' || true)"
  echo "$lib: $total symbols exported, $c_api of them the C API"
  if [ "$total" -lt 10 ]; then
    echo "$lib exports almost nothing ($total symbols): the public API is missing" >&2; status=1
  fi
  if [ "$lib" = libtoonamp.so ] && [ "$c_api" -lt 1 ]; then
    echo "$lib exports no toonamp_ function: the C API is missing" >&2; status=1
  fi
  if [ -n "$bad" ]; then
    echo "$lib exports symbols outside the public API:" >&2
    printf '%s\n' "$bad" | head -n 20 | sed 's/^/  /' >&2
    status=1
  fi
done
exit $status
