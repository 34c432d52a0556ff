#!/usr/bin/env bash
# The house rules that a compiler does not check:
#  - QoS policies are set in one place only (libs/mesh/src/qos.cpp); everything else names a
#    profile;
#  - pure libraries (every libs/* but the mesh, the service cores in services/*/core and
#    services/*/include) never include Cyclone headers, the generated types or the mesh layer;
#    the IDL bridge (services/bridge) and the runtime are the service layer's, not pure.
#   layering_test.sh <source dir>
set -uo pipefail
cd "$1"
status=0
inline=$(grep -rnE --include='*.cpp' --include='*.hpp' --include='*.h' 'dds_qset_[a-z_]+ *\(' \
           libs services tools tests bench | grep -v '^libs/mesh/src/qos.cpp:')
if [ -n "$inline" ]; then
  echo "QoS set inline outside libs/mesh/src/qos.cpp:"; echo "$inline"; status=1
fi
# A service keeps its pure core in core/ and include/; src/ holds the DDS node and main.
pure_dirs=()
for d in libs/*; do
  case "$d" in libs/mesh) ;; *) [ -d "$d" ] && pure_dirs+=("$d") ;; esac
done
for d in services/*/core services/*/include; do
  case "$d" in services/runtime/* | services/bridge/*) ;; *) [ -d "$d" ] && pure_dirs+=("$d") ;; esac
done
dds=$(grep -rnE '#include *[<"](dds/|mitori/mesh/|mitori/idl/)' "${pure_dirs[@]}")
if [ -n "$dds" ]; then
  echo "a pure library includes DDS or the mesh layer:"; echo "$dds"; status=1
fi
[ $status -eq 0 ] && echo "layering rules hold (checked: ${pure_dirs[*]})"
exit $status
