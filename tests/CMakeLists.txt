# Cross-component tests: real DDS over loopback, end-to-end, golden outputs.
add_subdirectory(support)
add_subdirectory(dds)
add_subdirectory(parity)
add_subdirectory(service)
add_subdirectory(clients)
add_subdirectory(deploy)
add_subdirectory(security)
add_subdirectory(foreign)
