# Real hosts from Linux network namespaces (tests/multihost/netns.sh). Included from
# tests/CMakeLists.txt. Root only (ip netns): otherwise each test exits 77, SKIPPED.
# DDS domains 140-143 (inside the test's own namespaces). Alone: link cuts, stale deadlines and
# the standby's takeover are timings.
fdi_add_dds_test(NAME dds.multihost_multicast_discovery SCRIPT multihost/multicast_discovery.sh DOMAIN 140 NETNS SERIAL)
fdi_add_dds_test(NAME dds.multihost_link_cut_stale_and_back SCRIPT multihost/link_cut.sh DOMAIN 142 NETNS SERIAL)
fdi_add_dds_test(NAME dds.multihost_discovery_server_without_multicast SCRIPT multihost/discovery_server.sh DOMAIN 141
  NETNS SERIAL)
# The hot standby across hosts (the service's hot standby, service.ownership_strength).
fdi_add_dds_test(NAME dds.multihost_standby_serves_through_primary_cut SCRIPT multihost/standby_cut.sh DOMAIN 143
  NETNS SERIAL)
