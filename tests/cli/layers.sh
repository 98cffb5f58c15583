#!/usr/bin/env bash
# The library boundaries, checked on the sources (the include directories enforce most of them
# at build time; this also catches a system header or a path that happens to resolve):
#   core/                 pure: no YAML, no DDS, no config, no dlopen, no threads, clocks or streams;
#   core/model, runtime   never see the simulation layer; core/model never sees the runtime;
#   config/               no DDS, no plugin host, nothing of the runtime or simulation layers
#                         (fdi_config links core/model only);
#   dds/                  the wire: nothing of the pipeline except the conversions (convert.*);
#   service/engine/       no DDS (the engine is tested without a participant);
#   yaml-cpp              only inside config/src (not in any header);
#   programs' schemas     the service and the simulator see only their own.
# Usage: layers.sh SOURCE_DIR
set -u
src=${1:?usage: layers.sh SOURCE_DIR}
cd "$src" || exit 2
fail=0

# forbid DIR... -- REGEX WHY: no C/C++ file under DIRs has an #include matching REGEX
forbid() {
  local dirs=() regex why hits
  while [ "$1" != "--" ]; do dirs+=("$1"); shift; done
  shift; regex=$1; why=$2
  hits=$(grep -rnE --include='*.cpp' --include='*.hpp' --include='*.h' --include='*.cc' \
    "^[[:space:]]*#[[:space:]]*include[[:space:]]*[<\"]($regex)" "${dirs[@]}" 2>/dev/null)
  if [ -n "$hits" ]; then
    echo "FAIL $why:"
    printf '  %s\n' "$hits"
    fail=1
  else
    echo "ok   $why"
  fi
}

[ -d core/model ] && [ -d core/runtime ] && [ -d config ] && [ -d dds ] && [ -d service/engine ] || { echo "FAIL $src is not the source tree"; exit 2; }

forbid core -- 'yaml-cpp/' "core/ includes no yaml-cpp"
forbid core -- 'fastdds/|fastrtps/|fastcdr/' "core/ includes no Fast DDS"
forbid core -- 'fdi/config|fdi/service_config|fdi/plugin_host' "core/ includes no config or plugin host"
forbid core -- 'dlfcn\.h>' "core/ includes no <dlfcn.h>"
forbid core -- '(thread|chrono|future|mutex|condition_variable)>' "core/ includes no <thread>, <chrono> or other concurrency"
forbid core -- '(fstream|iostream)>' "core/ includes no <fstream> or <iostream>"
forbid core/model core/runtime -- 'fdi/simulation/' "core/model and core/runtime include nothing of fdi/simulation/"
forbid core/model -- 'fdi/runtime/' "core/model includes nothing of fdi/runtime/"
forbid config -- 'fastdds/|fastrtps/|fastcdr/' "config/ includes no Fast DDS"
forbid config -- 'fdi/plugin_host|dlfcn\.h>' "config/ includes no plugin host and no <dlfcn.h>"
forbid config -- 'fdi/(runtime|simulation|sim_config)/' "config/ includes nothing of fdi/runtime, fdi/simulation or fdi/sim_config"
forbid dds/include/fdi/dds/cli.hpp dds/include/fdi/dds/domain.hpp dds/include/fdi/dds/wire.hpp dds/include/fdi/dds/group_filter.hpp \
  dds/include/fdi/dds/security_check.hpp dds/include/fdi/dds/guarded_type.hpp dds/src/wire.cpp dds/src/domain.cpp \
  dds/src/group_filter.cpp dds/src/security_check.cpp -- 'fdi/(runtime|simulation|sim_config|service|plugin_host)' \
  "the DDS wire (dds/, but its conversions) includes nothing of the pipeline"
forbid service/engine -- 'fastdds/|fastrtps/|fastcdr/|fdi/dds/|fdi\.h"' "service/engine/ includes no DDS"
forbid service/engine service/shell -- 'fdi/sim_config/|fdi/simulation/' "the service includes nothing of the simulation"
forbid config/include cli core service simulator monitor bench plugins -- 'yaml-cpp/' \
  "yaml-cpp only inside config/src"
forbid $(ls -d plugins/*/ | grep -v "^plugins/host/$") examples -- 'fdi/(simulation|config|plugin_host|service_config|paths|cli)' \
  "plugins use only what the installed SDK offers (fdi/plugin_*, fdi/runtime, fdi/model)"
forbid monitor -- 'fdi/(runtime|simulation|config|plugin_host)' "fdi-monitor includes nothing of the pipeline"
forbid service -- '(experiment|scenario|validate)_config\.hpp' "service/ includes no other program's schema"
forbid simulator/sim -- '(experiment|validate)_config\.hpp|fdi/service_config' "simulator/sim includes no other program's schema"

exit $fail
