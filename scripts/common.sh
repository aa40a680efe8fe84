# Shared set-up for scripts/demo and scripts/test: install what is missing, configure, build.
# Sourced, not run. Idempotent: a second run installs nothing and rebuilds only what changed.
set -euo pipefail

TOONAMP_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
TOONAMP_BUILD="${TOONAMP_BUILD:-$TOONAMP_ROOT/build}"

# Every dependency is a Debian 12 package, installed without the packages they only recommend
# (scripts/check-headers proves the list covers every system header the build includes, and
# scripts/check-fresh-machine that the README's commands pass on a minimal Debian 12).
TOONAMP_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslang-tools
  libglm-dev libglfw3-dev libxrandr-dev libimgui-dev libpng-dev libgif-dev
  libgtest-dev libbenchmark-dev libcairo2-dev
  xvfb xauth xdotool x11-utils python3 love
)

log() { printf '\033[1m[toonamp]\033[0m %s\n' "$*" >&2; }

as_root() {
  if [ "$(id -u)" = 0 ]; then
    "$@"
  elif command -v sudo >/dev/null 2>&1; then
    sudo "$@"
  else
    log "need root to install packages: run as root or install sudo"
    return 1
  fi
}

ensure_packages() {
  local missing=()
  local p
  for p in "${TOONAMP_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    return 0
  fi
  log "installing missing Debian packages: ${missing[*]}"
  as_root env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

configure_toonamp() {
  log "configuring in $TOONAMP_BUILD"
  cmake -S "$TOONAMP_ROOT" -B "$TOONAMP_BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
}

# build_toonamp [TARGET...]: builds the targets named (default: everything).
build_toonamp() {
  local targets=()
  [ $# -gt 0 ] && targets=(--target "$@")
  log "building ${*:-everything} ($(nproc) jobs)"
  cmake --build "$TOONAMP_BUILD" -j "$(nproc)" "${targets[@]}"
}
