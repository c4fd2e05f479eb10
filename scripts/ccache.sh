# Sourced by the build scripts from the checkout's root: sets `launcher` (CMake arguments) to
# compile through ccache when it is installed. Paths relative to the checkout make the objects of
# clones of the same commit alike (CI clones afresh), so such a clone compiles only what changed.
# USV_FUSION_CCACHE=0 turns it off.
launcher=()
if [ "${USV_FUSION_CCACHE:-1}" = 1 ] && command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$(pwd)} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
fi
