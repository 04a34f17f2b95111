# Shared by the scripts in this folder: where the repository is, and how a build directory is configured and built.
# Sourced, not run.
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
JOBS=${JOBS:-2}  # the project's machines have 2 cores shared by everyone

# say MESSAGE: a progress line on stderr, prefixed by the script's name.
say() { echo "$(basename "$0"): $*" >&2; }

# configure_and_build DIR [CMAKE_ARGS...] [-- TARGETS...]: configure DIR from the repository, then build TARGETS
# (everything if none). Re-running only rebuilds what changed.
configure_and_build() {
  local dir=$1; shift
  local args=() targets=()
  while [ $# -gt 0 ] && [ "$1" != -- ]; do args+=("$1"); shift; done
  [ $# -gt 0 ] && shift
  targets=("$@")
  say "configuring $dir"
  mkdir -p "$ROOT/$dir"
  # PCL's config is chatty: keep its output in a log and show it only when something goes wrong.
  cmake -S "$ROOT" -B "$ROOT/$dir" "${args[@]}" > "$ROOT/$dir/configure.log" 2>&1 \
    || { cat "$ROOT/$dir/configure.log" >&2; say "cmake configure failed (log: $dir/configure.log)"; return 1; }
  say "building $dir${targets[*]:+ (${targets[*]})} with $JOBS jobs"
  if [ ${#targets[@]} -gt 0 ]; then
    cmake --build "$ROOT/$dir" -j "$JOBS" --target "${targets[@]}"
  else
    cmake --build "$ROOT/$dir" -j "$JOBS"
  fi
}
