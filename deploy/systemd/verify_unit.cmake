# Checks deploy/systemd/curbsided.service with `systemd-analyze verify` (CTest deploy_systemd_verify).
#   cmake -DUNIT=<unit file> -DCURBSIDED=<built curbsided> -DWORK_DIR=<scratch dir> -P verify_unit.cmake
# verify needs the ExecStart program to exist, so the unit is checked as a copy whose
# /usr/local/bin/curbsided is the built binary; every other line is the shipped file. Any output
# (systemd prints unknown keys and bad values as warnings but still exits 0) is a failure, and a
# copy with a misspelt key must be reported, so a silent or broken systemd-analyze cannot pass.
# A missing systemd-analyze FAILS (it is not a skip): install Debian package `systemd`.
find_program(SYSTEMD_ANALYZE systemd-analyze)
if(NOT SYSTEMD_ANALYZE)
  message(FATAL_ERROR "systemd-analyze not found: install the Debian package 'systemd' "
                      "(scripts/debian-packages.txt) to check deploy/systemd/curbsided.service")
endif()
if(NOT EXISTS "${CURBSIDED}")
  message(FATAL_ERROR "curbsided binary '${CURBSIDED}' does not exist: build target curbsided first")
endif()
file(READ "${UNIT}" text)
string(FIND "${text}" "ExecStart=/usr/local/bin/curbsided " at)
if(at EQUAL -1)
  message(FATAL_ERROR "${UNIT}: ExecStart does not start /usr/local/bin/curbsided")
endif()
string(REPLACE "/usr/local/bin/curbsided" "${CURBSIDED}" text "${text}")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}/good" "${WORK_DIR}/bad")
file(WRITE "${WORK_DIR}/good/curbsided.service" "${text}")
execute_process(COMMAND "${SYSTEMD_ANALYZE}" verify "${WORK_DIR}/good/curbsided.service"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT "${out}${err}" STREQUAL "")
  message(FATAL_ERROR "systemd-analyze verify ${UNIT}: exit ${rc}\n${out}${err}")
endif()
string(REPLACE "ProtectHome=yes" "ProtectHome=yes\nProtectHomme=yes" bad "${text}")
file(WRITE "${WORK_DIR}/bad/curbsided.service" "${bad}")
execute_process(COMMAND "${SYSTEMD_ANALYZE}" verify "${WORK_DIR}/bad/curbsided.service"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT "${out}${err}" MATCHES "ProtectHomme")
  message(FATAL_ERROR "systemd-analyze verify did not report a misspelt key (exit ${rc}): the check is not working\n${out}${err}")
endif()
message(STATUS "systemd-analyze verify: ${UNIT} is clean")
