# Two real DDS participants in separate processes, over the loopback profile.
curbside_add_dds_test(NAME dds_roundtrip_test SOURCES roundtrip_test.cpp TIMEOUT 180)
add_dependencies(dds_roundtrip_test curbside-dds-probe)
# One participant, a writer and a reader: InstanceRoundRobin's take order on a real reader.
curbside_add_dds_test(NAME dds_round_robin_test SOURCES instance_round_robin_test.cpp TIMEOUT 60)
