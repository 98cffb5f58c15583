# Late joiners get the state within 200 ms of matching, every time, with Fast DDS and Cyclone
# DDS readers; and a sample writer that leaves cleanly is logged as gone at once (included by
# tests/CMakeLists.txt). Domains 114-116. The joins use fdi-latejoin-probe (tests/tools/).
# The 200 ms and 1 s bounds are timings: these run alone.
fdi_add_dds_test(NAME dds.late_join_fastdds_20_within_200ms SCRIPT latejoin/late_join_repeated.sh DOMAIN 114
  ARGS fastdds 20 ${PROJECT_SOURCE_DIR} SERIAL)
# Cyclone DDS 0.10 (C, types by idlc from idl/fdi.idl alone, built at test time with cc): 6 joins
# with the contract's reader QoS (its ownership asked of fdi-latejoin-probe --print-ownership),
# 6 with Cyclone's default QoS and 6 with ROS 2's default profile (VOLATILE: they get the health
# the service republishes when it sees them match).
fdi_add_dds_test(NAME dds.late_join_cyclone_default_qos_within_200ms SCRIPT latejoin/late_join_repeated.sh DOMAIN 115
  ARGS cyclone 6 ${PROJECT_SOURCE_DIR} contract,default,ros2 SERIAL)
# A sample writer that leaves cleanly (Fast DDS and Cyclone DDS) is logged as gone within 1 s.
fdi_add_dds_test(NAME dds.writer_leaving_cleanly_logged_at_once SCRIPT latejoin/writer_leaves.sh DOMAIN 116
  ARGS ${PROJECT_SOURCE_DIR} SERIAL)
