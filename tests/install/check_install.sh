#!/usr/bin/env bash
# The three ways in, checked (CTest install.package): `cmake --install` into a temporary prefix;
# the installed storm from another folder (version, demo, data found under the prefix); an
# out-of-tree CMake project that finds the package and tracks a moving box; the Debian package,
# built by CPack and its control data and contents checked.
#   tests/install/check_install.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
BUILD=$(cd "$1" && pwd)
SRC=$(cd "$2" && pwd)
WORK=$(mktemp -d /tmp/storm-install.XXXXXX)
trap '[[ -n "${KEEP:-}" ]] || rm -rf "$WORK"' EXIT
PREFIX="$WORK/prefix"
fail() { echo "check_install: $*" >&2; exit 1; }

cmake --install "$BUILD" --prefix "$PREFIX" > "$WORK/install.log"
for f in bin/storm bin/storm-exec-client share/storm-sil/models/gridnet.pt share/storm-sil/reports/plots.py \
         share/storm-sil/scenarios/paper/humans_31.yaml share/storm-sil/scenarios/suites/ci.yaml \
         include/storm-sil/detector/detector.hpp include/storm-sil/sim/simulator.hpp \
         lib/cmake/StormSil/StormSilConfig.cmake lib/cmake/StormSil/StormSilConfigVersion.cmake; do
  [[ -e "$PREFIX/$f" ]] || fail "not installed: $f"
done
if grep -rq -- "$BUILD" "$PREFIX/include" "$PREFIX/lib/cmake"; then fail "the build tree is named in installed files"; fi

# The installed storm, from a folder that is neither the source nor the build tree.
mkdir -p "$WORK/elsewhere" && cd "$WORK/elsewhere"
"$PREFIX/bin/storm" --version | grep -Eq '^storm [0-9]+\.[0-9]+\.[0-9]+ \(commit [^)]+\)$' || fail "storm --version"
"$PREFIX/bin/storm" demo --seconds 4 --quiet > demo.txt || fail "storm demo (installed): $(cat demo.txt)"
grep -q '^storm ' demo.txt || fail "storm demo printed no storm row"
"$PREFIX/bin/storm" scenario check "$PREFIX/share/storm-sil/scenarios/suites/ci.yaml" > /dev/null || fail "installed suite"

# An out-of-tree consumer of the CMake package.
cmake -S "$SRC/tests/install/consumer" -B "$WORK/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$PREFIX" > "$WORK/consumer.log" 2>&1 || { cat "$WORK/consumer.log"; fail "consumer configure"; }
cmake --build "$WORK/consumer" >> "$WORK/consumer.log" 2>&1 || { cat "$WORK/consumer.log"; fail "consumer build"; }
"$WORK/consumer/track_box" || fail "the consumer did not track the box"

# The Debian package.
(cd "$BUILD" && cpack -G DEB -B "$WORK/deb" > "$WORK/cpack.log" 2>&1) || { cat "$WORK/cpack.log"; fail "cpack"; }
DEB=$(ls "$WORK"/deb/storm-sil_*_amd64.deb)
dpkg-deb --info "$DEB" > "$WORK/info.txt"
grep -q '^ Package: storm-sil$' "$WORK/info.txt" || fail "deb: package name"
grep -Eq '^ Depends: .*libembree3-3.*' "$WORK/info.txt" || fail "deb: no Embree in Depends: $(grep Depends "$WORK/info.txt")"
grep -Eq '^ Depends: .*python3-matplotlib' "$WORK/info.txt" || fail "deb: no python3-matplotlib in Depends"
dpkg-deb --contents "$DEB" > "$WORK/contents.txt"
for f in ./usr/bin/storm ./usr/share/storm-sil/models/gridnet.pt ./usr/share/storm-sil/scenarios/paper/humans_31.yaml \
         ./usr/lib/cmake/StormSil/StormSilConfig.cmake; do
  grep -q " $f\$" "$WORK/contents.txt" || fail "deb: no $f"
done
echo "check_install: prefix, installed storm demo, consumer, $(basename "$DEB") ($(du -h "$DEB" | cut -f1)): ok"
