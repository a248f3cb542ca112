#!/usr/bin/env bash
# The installed package as an integrator meets it: install the build tree into a scratch prefix,
# check the files a user and systemd expect, build clients/examples against find_package(Curbside)
# outside the tree, and run that example against the installed curbsided, bundle and profile.
#   out_of_tree_test.sh SOURCE_DIR BUILD_DIR WORK_DIR     (DDS environment from CTest: loopback)
set -euo pipefail
src="$1" build="$2" work="$3"
stage="$work/stage"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$stage" >"$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }
for f in bin/curbsided bin/curbside-planner bin/curbside-replay bin/curbside-synth \
         lib/cmake/Curbside/CurbsideConfig.cmake lib/cmake/Curbside/CurbsideTargets.cmake \
         include/curbside/clients/client.hpp include/curbside/idl/curbside.h include/curbside/base/status.hpp \
         share/curbside/model/model.json share/curbside/model/model.safetensors \
         share/curbside/model-perception-only/model.json share/curbside/model-perception-only/model.safetensors \
         share/curbside/profiles/loopback.xml share/curbside/profiles/qos.xml share/curbside/idl/curbside.idl \
         lib/systemd/system/curbsided.service etc/curbside/curbsided.json; do
  [[ -e "$stage/$f" ]] || fail "installed tree has no $f"
done
for f in bin/curbside-synth-bench include/curbside/clients/client_test_tree.hpp include/curbside/model/engine_test_util.hpp; do
  [[ ! -e "$stage/$f" ]] || fail "installed tree has $f (a research tool or test helper)"
done
grep -qx "ExecStart=$stage/bin/curbsided --config $stage/etc/curbside/curbsided.json" "$stage/lib/systemd/system/curbsided.service" \
  || fail "the installed unit does not start the installed curbsided with the installed config"
grep -q "\"model\": \"$stage/share/curbside/model\"" "$stage/etc/curbside/curbsided.json" \
  || fail "the installed host config does not name the installed bundle"
grep -q "\"perception_model\": \"$stage/share/curbside/model-perception-only\"" "$stage/etc/curbside/curbsided.json" \
  || fail "the installed host config does not name the installed perception-only bundle"
grep -q "\"profile\": \"$stage/share/curbside/profiles/host.xml\"" "$stage/etc/curbside/curbsided.json" \
  || fail "the installed host config does not name the installed host profile"

cmake -S "$src/clients/examples" -B "$work/example" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$stage" >"$work/example-configure.log" 2>&1 || { cat "$work/example-configure.log"; fail "configure"; }
cmake --build "$work/example" >"$work/example-build.log" 2>&1 || { cat "$work/example-build.log"; fail "build"; }

export CURBSIDE_DDS_PROFILE="$stage/share/curbside/profiles/loopback.xml"
"$stage/bin/curbside-synth" --preset tiny --seed 3 --out "$work/tree" >"$work/synth.log" 2>&1 || { cat "$work/synth.log"; fail "curbside-synth"; }
"$stage/bin/curbsided" --model "$stage/share/curbside/model" --instance-id package-test >"$work/curbsided.log" 2>&1 &
service=$!
trap 'kill "$service" 2>/dev/null || true' EXIT
for _ in $(seq 300); do grep -q "curbsided: READY" "$work/curbsided.log" && break; sleep 0.1; done
grep -q "curbsided: READY" "$work/curbsided.log" || { cat "$work/curbsided.log"; fail "curbsided did not start"; }
"$work/example/publish_and_listen" "$stage/share/curbside/model" "$work/tree" >"$work/example.log" 2>&1 \
  || { cat "$work/example.log" "$work/curbsided.log"; fail "the out-of-tree example got no answer"; }
cat "$work/example.log"
kill -TERM "$service"
wait "$service" || fail "curbsided exited with $? after SIGTERM"
trap - EXIT
echo "PASS: installed, built out of tree, answered"
