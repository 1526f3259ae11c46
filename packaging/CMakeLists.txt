# The robot computer's package (make package): a Debian .deb built by CPack with the firmware, its operator tool,
# the default configuration under /etc/rmpwbc, the systemd units and the package's documentation. Only the
# "robot" install component goes into it. Built in its own folder for the robot's instruction set (x86-64-v3).
#
# The robot executables (pat-firmware, pat-ctl) and their configuration may not exist in a tree yet: each rule is
# guarded, and packaging-status.txt lists what is missing so that `make package` refuses to build a package
# without them.
include(GNUInstallDirs)

set(_missing "")
foreach(_program pat-firmware pat-ctl)
  if(TARGET ${_program})
    install(TARGETS ${_program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT robot)
  else()
    list(APPEND _missing ${_program})
  endif()
endforeach()
# Configuration: the robot's (CAN interface, IMU, operator socket) and the controller's tuned parameters.
set(_robot_config ${PROJECT_SOURCE_DIR}/firmware/app/config/pat-robot.cfg)
set(_controller_config ${PROJECT_SOURCE_DIR}/sim_host/config/pat.cfg)
set(_conffiles "")
# The robot configuration names the controller's file relative to the source tree; installed, it is the copy
# next to it in /etc/rmpwbc.
if(EXISTS ${_robot_config})
  file(READ ${_robot_config} _text)
  string(REGEX REPLACE "(\\[controller\\][^[]*\nconfig[ \t]*=[ \t]*)[^ \t\n#]+" "\\1/etc/rmpwbc/pat.cfg" _text
         "${_text}")
  if(NOT _text MATCHES "\nconfig[ \t]*=[ \t]*/etc/rmpwbc/pat.cfg")
    message(FATAL_ERROR "packaging: cannot point [controller] config in ${_robot_config} at /etc/rmpwbc/pat.cfg")
  endif()
  set(_robot_config ${CMAKE_CURRENT_BINARY_DIR}/pat-robot.cfg)
  file(WRITE ${_robot_config} "${_text}")
endif()
foreach(_config ${_robot_config} ${_controller_config})
  if(EXISTS ${_config})
    install(FILES ${_config} DESTINATION /etc/rmpwbc COMPONENT robot)
    get_filename_component(_name ${_config} NAME)
    string(APPEND _conffiles "/etc/rmpwbc/${_name}\n")
  else()
    file(RELATIVE_PATH _relative ${PROJECT_SOURCE_DIR} ${_config})
    list(APPEND _missing ${_relative})
  endif()
endforeach()
string(REPLACE ";" " " _missing_text "${_missing}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/packaging-status.txt "missing: ${_missing_text}\n")

# systemd units (Debian 12 keeps them in /lib/systemd/system).
install(FILES rmpwbc-firmware.service rmpwbc-can@.service DESTINATION /lib/systemd/system COMPONENT robot)

set(RMPWBC_PACKAGE_NAME rmpwbc-firmware)
set(RMPWBC_PACKAGE_MAINTAINER "rmpwbc maintainers <rmpwbc@example.org>")
set(_doc share/doc/${RMPWBC_PACKAGE_NAME})
set(PACKAGE_VERSION ${PROJECT_VERSION}-1)
set(PACKAGE_MAINTAINER ${RMPWBC_PACKAGE_MAINTAINER})
configure_file(debian/changelog ${CMAKE_CURRENT_BINARY_DIR}/changelog.Debian @ONLY)
# Debian wants the changelog compressed, without a time stamp in the gzip header (reproducible packages).
execute_process(COMMAND gzip -9nf ${CMAKE_CURRENT_BINARY_DIR}/changelog.Debian)
install(FILES debian/copyright debian/README.Debian ${CMAKE_CURRENT_BINARY_DIR}/changelog.Debian.gz
        DESTINATION ${_doc} COMPONENT robot)
install(FILES debian/lintian-overrides DESTINATION share/lintian/overrides RENAME ${RMPWBC_PACKAGE_NAME}
        COMPONENT robot)

# Maintainer scripts and the conffiles list (every file under /etc: dpkg keeps the user's edits on upgrade).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/conffiles "${_conffiles}")
set(_control "")
foreach(_script postinst prerm postrm)
  configure_file(debian/${_script} ${CMAKE_CURRENT_BINARY_DIR}/${_script} COPYONLY
                 FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ
                 WORLD_EXECUTE)
  list(APPEND _control ${CMAKE_CURRENT_BINARY_DIR}/${_script})
endforeach()
if(_conffiles)
  list(APPEND _control ${CMAKE_CURRENT_BINARY_DIR}/conffiles)
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ${RMPWBC_PACKAGE_NAME})
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT ${RMPWBC_PACKAGE_MAINTAINER})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_INSTALL_CMAKE_PROJECTS "${PROJECT_BINARY_DIR};${PROJECT_NAME};robot;/")
set(CPACK_STRIP_FILES ON)
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "legged-robot controller firmware (RMPflow + whole-body control)")
# The extended description (CPack puts the summary above it and indents each line as dpkg wants).
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "The real-time controller of the biped Pat: RMPflow collision avoidance fused
with null-space whole-body control, talking to the joint motors over SocketCAN.
Ships pat-firmware, pat-ctl, the default configuration in /etc/rmpwbc, the
rmpwbc-firmware systemd service and the rmpwbc-can@ unit that brings the CAN
interface up at 1 Mbit/s.")
set(CPACK_DEBIAN_PACKAGE_RELEASE 1)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE amd64)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "iproute2, systemd")
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://example.org/rmpwbc")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${_control}")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_OUTPUT_FILE_PREFIX ${PROJECT_BINARY_DIR}/package)
include(CPack)
