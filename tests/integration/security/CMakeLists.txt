# DDS Security: the secure walk, intruders without credentials, identities without permission.
if(NOT WALK_BUILD_TESTS)
  return()
endif()
add_executable(walk-security-mesh-probe mesh_probe.cc)
walk_warnings(walk-security-mesh-probe)
target_link_libraries(walk-security-mesh-probe PRIVATE walk_dds)
set_target_properties(walk-security-mesh-probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
