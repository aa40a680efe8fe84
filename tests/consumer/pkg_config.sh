#!/usr/bin/env bash
# A build without CMake: the README's example compiled with `pkg-config --cflags --libs toonamp`
# against an installed prefix, then run (it checks its own output).
# Usage: pkg_config.sh PREFIX SOURCE_DIR WORK_DIR
set -euo pipefail
prefix="$1" src="$2" work="$3"
rm -rf "$work" && mkdir -p "$work"
pc_dir="$(dirname "$(find "$prefix" -name toonamp.pc | head -n 1)")"
[ -f "$pc_dir/toonamp.pc" ] || { echo "no toonamp.pc under $prefix" >&2; exit 1; }
export PKG_CONFIG_PATH="$pc_dir"
version="$(pkg-config --modversion toonamp)"
echo "pkg-config finds toonamp $version: $(pkg-config --cflags --libs toonamp)"
cmake -DOUT="$work" -DREADME="$src/README.md" -P "$src/tests/consumer/readme_example.cmake"
# shellcheck disable=SC2046
c++ -std=c++20 -Wall -Wextra -Werror -I"$work" "$src/tests/consumer/readme_main.cpp" -o "$work/readme_example" \
  $(pkg-config --cflags --libs toonamp) -Wl,-rpath,"$(pkg-config --variable=libdir toonamp)"
"$work/readme_example"
