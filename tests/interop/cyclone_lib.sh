# Cyclone DDS 0.10 programs built at test time (sourced after tests/integration/lib.sh, with
# REPO set to the source tree): the types come from idl/fdi.idl alone, through idlc.
# cyclone_build NAME SOURCE: compiles SOURCE with those types into $WORK/cyclone/NAME, and
# writes $WORK/cyclone.xml, a Cyclone config for discovery on this host only (unicast to
# 127.0.0.1, no multicast): give it to the program as CYCLONEDDS_URI=file://$WORK/cyclone.xml.
cyclone_build() { cyclone_build_idl "$1" "$2" "$REPO/idl/fdi.idl"; }
# cyclone_build_idl NAME SOURCE IDL: the same with the types of another IDL file (ROS 2's)
cyclone_build_idl() {
  local name=$1 source=$2 idl=$3 tool stem
  stem=$(basename "$idl" .idl)
  for tool in idlc cc; do command -v "$tool" >/dev/null || fail "needs $tool (cyclonedds-tools, gcc: scripts/bootstrap.sh)"; done
  mkdir -p "$WORK/cyclone"
  cp "$idl" "$WORK/cyclone/"
  (cd "$WORK/cyclone" && idlc "$stem.idl") >"$WORK/idlc.log" 2>&1 || fail "idlc failed: $(tail -5 "$WORK/idlc.log")"
  cc -std=c11 -O2 -Wall -Wextra -Werror -I"$WORK/cyclone" -o "$WORK/cyclone/$name" "$source" "$WORK/cyclone/$stem.c" -lddsc -lm \
    >"$WORK/cc.log" 2>&1 || fail "cc of $name failed: $(tail -5 "$WORK/cc.log")"
  cat >"$WORK/cyclone.xml" <<'XML'
<CycloneDDS><Domain id="any">
  <General><Interfaces><NetworkInterface autodetermine="true"/></Interfaces><AllowMulticast>false</AllowMulticast></General>
  <Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
    <Peers><Peer address="127.0.0.1"/></Peers></Discovery>
</Domain></CycloneDDS>
XML
}
