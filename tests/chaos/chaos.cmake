# Chaos (tests/chaos/chaos.sh): seeded random SIGKILL + restart of the simulator, the primary and
# standby services and the monitor, and link flaps, on hosts from network namespaces
# (tests/multihost/netns.sh), invariants checked after every event. Included from
# tests/CMakeLists.txt. Root only (ip netns): otherwise exit 77, SKIPPED. Alone: its takeover
# and recovery deadlines are timings.
fdi_add_dds_test(NAME dds.chaos_kill_restart_flap SCRIPT chaos/chaos.sh DOMAIN 145 NETNS SERIAL)
