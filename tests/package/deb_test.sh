#!/usr/bin/env bash
# The .deb as CPack builds it from this tree: it must hold the service, the unit, the bundle and
# the CMake package, and its Depends (dpkg-shlibdeps) must name the Fast DDS runtime.
#   deb_test.sh BUILD_DIR WORK_DIR
set -euo pipefail
build="$1" work="$2"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
(cd "$work" && cpack --config "$build/CPackConfig.cmake" -B "$work") >"$work/cpack.log" 2>&1 || { cat "$work/cpack.log"; fail "cpack"; }
deb=$(ls "$work"/curbside_*.deb 2>/dev/null | head -1)
[[ -n "$deb" ]] || { cat "$work/cpack.log"; fail "cpack wrote no .deb"; }
dpkg-deb -c "$deb" | awk '{print $6}' >"$work/contents.txt"
prefix=$(grep -m1 '/bin/curbsided$' "$work/contents.txt" | sed 's|/bin/curbsided$||')
[[ -n "$prefix" ]] || fail "no bin/curbsided in $deb"
for f in lib/systemd/system/curbsided.service share/curbside/model/model.safetensors \
         lib/cmake/Curbside/CurbsideConfig.cmake include/curbside/clients/client.hpp share/curbside/profiles/loopback.xml; do
  grep -qx "$prefix/$f" "$work/contents.txt" || fail "$deb has no $prefix/$f"
done
depends=$(dpkg-deb -f "$deb" Depends)
[[ "$depends" == *libfastrtps2.9* ]] || fail "Depends does not name the Fast DDS runtime: $depends"
echo "PASS: $(basename "$deb"): $(wc -l <"$work/contents.txt") entries, Depends: $depends"
