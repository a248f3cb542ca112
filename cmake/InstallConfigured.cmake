# Run at install time (install(CODE) in CurbsideInstall.cmake): writes a deploy file with the
# source tree's /usr/local, /etc/curbside and /etc/curbside/profiles paths replaced by the ones of this installation, so
# the systemd unit and the host config point at the installed binary, bundle and profiles.
#   SOURCE  file to copy     TARGET  destination relative to the prefix, or absolute under /etc
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(sysconf "/etc")   # GNU coding standards: a /usr installation keeps its configuration in /etc
else()
  set(sysconf "${CMAKE_INSTALL_PREFIX}/etc")
endif()
file(READ "${SOURCE}" text)
string(REPLACE "/etc/curbside/profiles/" "${CMAKE_INSTALL_PREFIX}/share/curbside/profiles/" text "${text}")
string(REPLACE "/usr/local/" "${CMAKE_INSTALL_PREFIX}/" text "${text}")
string(REPLACE "/etc/curbside/" "${sysconf}/curbside/" text "${text}")
string(REPLACE "@SYSCONFDIR@" "${sysconf}" dest "${TARGET}")
if(NOT IS_ABSOLUTE "${dest}")
  set(dest "${CMAKE_INSTALL_PREFIX}/${dest}")
endif()
message(STATUS "Installing: $ENV{DESTDIR}${dest}")
file(WRITE "$ENV{DESTDIR}${dest}" "${text}")
