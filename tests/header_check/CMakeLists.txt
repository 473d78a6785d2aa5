# Every public header compiles on its own (label header_check): see header_check.cmake.
# The core and the portable port headers as on a microcontroller (no exceptions, no RTTI); the
# Linux port headers with the Linux port library; the simulators, host libraries and codegen
# with theirs.
include(${CMAKE_CURRENT_SOURCE_DIR}/header_check.cmake)

set(freestanding -fno-exceptions -fno-rtti)
roam_add_header_check(core ROOT ${PROJECT_SOURCE_DIR}/core/include GLOB roam/*.hpp
                      LINK roam::core OPTIONS ${freestanding})
if(ROAM_BUILD_PORT)
  roam_add_header_check(port ROOT ${PROJECT_SOURCE_DIR}/port/include GLOB roam/port/*.hpp
                        LINK roam::port OPTIONS ${freestanding})
  if(TARGET roam::port_linux)
    roam_add_header_check(port_linux ROOT ${PROJECT_SOURCE_DIR}/port/include GLOB roam/port/linux/*.hpp
                          LINK roam::port_linux)
  endif()
  # The simulated drives: host code, but no OS headers either.
  roam_add_header_check(port_sim ROOT ${PROJECT_SOURCE_DIR}/port/sim/include GLOB roam/port/sim/*.hpp
                        LINK roam::port_sim)
endif()
# The host libraries and codegen, each with its own library (exceptions allowed: host code).
foreach(lib schema demonstrations learning plot)
  if(TARGET roam::${lib})
    roam_add_header_check(${lib} ROOT ${PROJECT_SOURCE_DIR}/host_tools/${lib}/include
                          GLOB roam_${lib}/*.hpp LINK roam::${lib})
  endif()
endforeach()
if(TARGET roam::codegen)
  roam_add_header_check(codegen ROOT ${PROJECT_SOURCE_DIR}/codegen/include GLOB roam_codegen/*.hpp
                        LINK roam::codegen)
endif()
