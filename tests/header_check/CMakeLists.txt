# Every public header compiles on its own (label header_check): see header_check.cmake.
# The core and the portable port headers as on a microcontroller (no exceptions, no RTTI); the
# Linux port headers with the Linux port library.
include(${CMAKE_CURRENT_SOURCE_DIR}/header_check.cmake)

set(freestanding -fno-exceptions -fno-rtti)
roam_add_header_check(core ROOT ${PROJECT_SOURCE_DIR}/core/include GLOB roam/*.hpp
                      LINK roam::core OPTIONS ${freestanding})
if(ROAM_BUILD_PORT)
  roam_add_header_check(port ROOT ${PROJECT_SOURCE_DIR}/port/include GLOB roam/port/*.hpp
                        LINK roam::port_headers OPTIONS ${freestanding})
  if(TARGET roam::port)
    roam_add_header_check(port_linux ROOT ${PROJECT_SOURCE_DIR}/port/include GLOB roam/port/linux/*.hpp
                          LINK roam::port)
  endif()
  # The simulated drives, once they have their own folder (port/sim/include): with their
  # library (rename here if it is not roam::port_sim).
  if(EXISTS ${PROJECT_SOURCE_DIR}/port/sim/include)
    roam_add_header_check(port_sim ROOT ${PROJECT_SOURCE_DIR}/port/sim/include GLOB roam/port/sim/*.hpp roam/port/*.hpp
                          LINK roam::port_sim)
  endif()
endif()
