# DDS Security over loopback: a secure curbsided (PKI-DH, Access-Permissions, AES-GCM) against
# authorised, rogue-CA, unsecured and under-privileged participants. The PKI is generated at test
# time into the build tree by scripts/make-pki.
curbside_add_dds_test(NAME security_dds_test SOURCES security_dds_test.cpp LIBS curbside::model TIMEOUT 120)
add_dependencies(security_dds_test curbsided curbside-dds-probe)
# This is the one test that deliberately publishes UNSECURED traffic (the "no security" case). The
# per-tree allocation (100..230) repeats in every build tree on the host, so on a shared machine
# another tree's test can run on the same domain id at the same time and would receive it: run on
# domain 231, outside that range (DdsEnvironment accepts 0..232).
set_property(TEST security_dds_test APPEND PROPERTY ENVIRONMENT_MODIFICATION "CURBSIDE_DDS_DOMAIN=set:231")
