#!/usr/bin/env bash
# The library boundaries, checked on the build's target graph (what layers.sh cannot see in the
# sources: a library that links another PUBLICly drags it into every program that links it).
# Configures the source tree once more into a temporary directory with `cmake --graphviz` and
# checks what each target reaches through its link dependencies:
#   fdi-monitor, fdi-ctl   no runtime or simulation library (the wire only);
#   fdi-service            no simulation library;
#   fdi_config             core/model only of the FDI libraries;
#   fdi_dds_wire           no runtime or simulation library.
# Usage: target_graph.sh SOURCE_DIR [DOT_FILE]   (DOT_FILE: check that graph instead, for the
# self-test of this script).
set -u
src=${1:?usage: target_graph.sh SOURCE_DIR [DOT_FILE]}
dot=${2:-}
work=$(mktemp -d "${TMPDIR:-/tmp}/fdi-graph.XXXXXX")
trap 'rm -rf "$work"' EXIT
if [ -z "$dot" ]; then
  dot=$work/graph.dot
  if ! cmake -S "$src" -B "$work/build" -DFDI_BUILD_TESTS=OFF --graphviz="$dot" >"$work/configure.log" 2>&1; then
    echo "FAIL: configuring $src for the target graph:"; tail -20 "$work/configure.log"; exit 1
  fi
fi
python3 - "$dot" <<'EOF'
import re, sys
text = open(sys.argv[1]).read()
names = {}  # node id -> target name
for node, label in re.findall(r'"(node\d+)" \[ label = "([^"]+)"', text):
    names[node] = label.split("\\n")[0]
edges = {}
for a, b in re.findall(r'"(node\d+)" -> "(node\d+)"', text):
    edges.setdefault(names[a], set()).add(names[b])
by_name = set(names.values())

def reach(t):
    seen, todo = set(), [t]
    while todo:
        for n in edges.get(todo.pop(), ()):
            if n not in seen:
                seen.add(n); todo.append(n)
    return seen

runtime = {"fdi_runtime"}
simulation = {"fdi_simulation", "fdi_sim_config", "fdi_recording", "fdi_montecarlo", "fdi_experiment_config",
              "fdi_scenario_config", "fdi_attitude_config", "fdi_attitude_study"}
fdi_libs = {n for n in by_name if n.startswith("fdi_") and not n.startswith("fdi_strategy_")}
rules = [
    ("fdi-monitor", runtime | simulation, "fdi-monitor depends on no runtime or simulation library"),
    ("fdi-ctl", runtime | simulation, "fdi-ctl depends on no runtime or simulation library"),
    ("fdi-service", simulation, "fdi-service depends on no simulation library"),
    ("fdi_dds_wire", runtime | simulation, "fdi_dds_wire (the DDS wire) depends on no runtime or simulation library"),
    ("fdi_config", fdi_libs - {"fdi_model"}, "fdi_config depends on core/model only"),
]
fail = 0
for target, forbidden, why in rules:
    if target not in by_name:
        print(f"FAIL {why}: no target {target} in the graph"); fail = 1; continue
    bad = sorted(reach(target) & forbidden)
    if bad:
        print(f"FAIL {why}: {target} reaches {', '.join(bad)}"); fail = 1
    else:
        print(f"ok   {why}")
sys.exit(fail)
EOF
