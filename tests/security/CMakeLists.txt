# DDS Security over loopback: a secure curbsided (PKI-DH, Access-Permissions, AES-GCM) against
# authorised, rogue-CA, unsecured and under-privileged participants. The PKI is generated at test
# time into the build tree by scripts/make-pki.
curbside_add_dds_test(NAME security_dds_test SOURCES security_dds_test.cpp LIBS curbside::model TIMEOUT 120)
add_dependencies(security_dds_test curbsided curbside-dds-probe)
# It gets its domain like every DDS test (CURBSIDE_TEST_DOMAIN_BASE): it is the one test that
# publishes unsecured traffic on purpose, so concurrent build trees must keep their bases apart.
