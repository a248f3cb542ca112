# Deploy scenarios over real DDS on loopback (docs/deploy.md): a Fast DDS Discovery Server with
# several clients and no multicast, and two curbsided instances sharding 40 vehicles by partition.
set(deploy_test_libs curbside::client curbside::model curbside::dds)
curbside_add_dds_test(NAME deploy_discovery_server_test SOURCES discovery_server_test.cpp LIBS ${deploy_test_libs} TIMEOUT 120)
add_dependencies(deploy_discovery_server_test curbsided curbside-dds-probe)
curbside_add_dds_test(NAME deploy_sharding_test SOURCES sharding_test.cpp LIBS ${deploy_test_libs} TIMEOUT 120)
add_dependencies(deploy_sharding_test curbsided)
