# Shared by scripts/test and scripts/demo: install what is missing, configure, build.
# Source it; it defines functions only.

LFC_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)

lfc_log() { printf '\033[1m==> %s\033[0m\n' "$*" >&2; }
lfc_die() { printf 'error: %s\n' "$*" >&2; exit 1; }

# Installs the Debian packages of scripts/packages.txt that are missing (as root), or names
# them and stops (otherwise).
lfc_ensure_packages() {
  local wanted missing=()
  wanted=$(grep -vE '^\s*(#|$)' "$LFC_ROOT/scripts/packages.txt")
  for p in $wanted; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    lfc_die "missing Debian packages; install them with:
  sudo apt-get install -y ${missing[*]}"
  fi
  lfc_log "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q >/dev/null || lfc_die "apt-get update failed"
  apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null || lfc_die "apt-get install ${missing[*]} failed"
  command -v node >/dev/null || lfc_die "Node.js is needed for the MCAP reader test (apt-get install nodejs npm)"
}

# Compiler cache: ccache (scripts/packages.txt) when it is installed, unless LFC_CCACHE=0. Paths
# are hashed relative to the checkout and its folder is not hashed, so a fresh clone of the same
# commit (CI) hits the cache an earlier build filled, wherever it lies (the debug information of
# a cached object may then name the folder of the build that filled the cache).
lfc_compiler_cache() {
  [ "${LFC_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null || return 0
  export CMAKE_C_COMPILER_LAUNCHER=ccache CMAKE_CXX_COMPILER_LAUNCHER=ccache
  export CCACHE_BASEDIR="$LFC_ROOT" CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-20G}"
  export CCACHE_NOHASHDIR=true
  return 0
}

# lfc_build PRESET [TARGET...]: configure once, then build incrementally.
lfc_build() {
  local preset=$1; shift
  local dir="$LFC_ROOT/build/$preset"
  lfc_compiler_cache
  if [ ! -f "$dir/build.ninja" ]; then
    lfc_log "configuring ($preset)"
    (cd "$LFC_ROOT" && cmake --preset "$preset" >/dev/null) || lfc_die "cmake configure ($preset) failed"
  fi
  lfc_log "building ($preset)"
  local targets=()
  for t in "$@"; do targets+=(--target "$t"); done
  (cd "$LFC_ROOT" && cmake --build --preset "$preset" "${targets[@]}") || lfc_die "build ($preset) failed"
}

lfc_jobs() { nproc 2>/dev/null || echo 2; }
