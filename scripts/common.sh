# Shared set-up for scripts/demo and scripts/test: install what is missing, configure, build.
# Sourced, not run. Idempotent: a second run installs nothing and rebuilds only what changed.
set -euo pipefail

TOONAMP_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
TOONAMP_BUILD="${TOONAMP_BUILD:-$TOONAMP_ROOT/build}"

# Every dependency is a Debian 12 package.
TOONAMP_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslang-tools
  libglm-dev libglfw3-dev libimgui-dev libpng-dev libgif-dev
  nlohmann-json3-dev libtinygltf-dev
  libgtest-dev libbenchmark-dev libcairo2-dev
  xvfb xauth xdotool x11-utils python3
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

build_toonamp() {
  log "configuring in $TOONAMP_BUILD"
  cmake -S "$TOONAMP_ROOT" -B "$TOONAMP_BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  log "building ($(nproc) jobs)"
  cmake --build "$TOONAMP_BUILD" -j "$(nproc)"
}
