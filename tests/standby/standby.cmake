# Hot standby (included by tests/CMakeLists.txt): two instances, the primary SIGKILLed or
# SIGSTOPped and coming back; with shared outputs (the default: the instances arbitrate, only
# the owner writes) and exclusive ones (DDS arbitrates). Domains 117-118. Alone: the takeover's
# deadline is a timing.
fdi_add_dds_test(NAME dds.standby_takes_over_primary_killed SCRIPT standby/standby.sh DOMAIN 117 ARGS kill shared SERIAL)
fdi_add_dds_test(NAME dds.standby_takes_over_primary_stopped SCRIPT standby/standby.sh DOMAIN 118 ARGS stop exclusive SERIAL)
