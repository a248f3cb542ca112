# Deploy: high availability (primary/standby curbsided with EXCLUSIVE ownership) over loopback DDS.
curbside_add_dds_test(NAME ha_failover_test SOURCES ha_failover_test.cpp LIBS curbside::client curbside::model TIMEOUT 120)
add_dependencies(ha_failover_test curbsided curbside-planner)
