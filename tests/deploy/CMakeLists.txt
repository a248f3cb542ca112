# Deploy scenarios over real DDS on loopback (docs/deploy.md): a Fast DDS Discovery Server with
# several clients and no multicast, two curbsided instances sharding 40 vehicles by partition, and
# high availability (primary/standby curbsided with EXCLUSIVE ownership).
set(deploy_test_libs curbside::client curbside::model curbside::dds)
curbside_add_dds_test(NAME deploy_discovery_server_test SOURCES discovery_server_test.cpp LIBS ${deploy_test_libs} TIMEOUT 120)
add_dependencies(deploy_discovery_server_test curbsided curbside-dds-probe)
curbside_add_dds_test(NAME deploy_sharding_test SOURCES sharding_test.cpp LIBS ${deploy_test_libs} TIMEOUT 120)
add_dependencies(deploy_sharding_test curbsided)
curbside_add_dds_test(NAME ha_failover_test SOURCES ha_failover_test.cpp LIBS ${deploy_test_libs} TIMEOUT 120)
add_dependencies(ha_failover_test curbsided curbside-planner)
# Alone: its "no frame lost outside the failover gap" needs the primary and the test's reader to
# keep up at 180 frames/s, which a sanitizer build beside other tests does not (the KEEP_LAST
# histories then shed by design; docs/deploy.md).
set_tests_properties(ha_failover_test PROPERTIES RUN_SERIAL TRUE)
