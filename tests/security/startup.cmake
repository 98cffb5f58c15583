# DDS Security at start-up (docs/security.md): bad security files refused with one line and
# exit 2 before Fast DDS is asked; a valid set comes up secured (an unsecured monitor on the
# same domain receives nothing). Each test makes its own PKI with scripts/make-pki.sh.
# Domains 200-201.
fdi_add_dds_test(NAME security.startup_refused_one_line SCRIPT security/startup_refused.sh DOMAIN 200 LABELS security)
fdi_add_dds_test(NAME security.secured_health_unsecured_sees_nothing SCRIPT security/secured_health.sh DOMAIN 201
  LABELS security)
# (check_security's cases beyond the end-to-end ones, not yet valid, a CA of the same name, files
# that do not parse, the grant's attribute order and validity: unit/test_security_check.cpp in
# fdi-service-tests)
