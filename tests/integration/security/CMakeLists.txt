# DDS Security: the secure walk, intruders without credentials, identities without permission.
if(NOT WALK_BUILD_TESTS)
  return()
endif()
add_executable(walk-security-mesh-probe mesh_probe.cc)
walk_warnings(walk-security-mesh-probe)
target_link_libraries(walk-security-mesh-probe PRIVATE walk_dds)
set_target_properties(walk-security-mesh-probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
# Both lockstep (the intruder's walk paced by the clock): beside other tests.
foreach(mode walk intruder)
  add_test(NAME security_${mode}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh ${mode} ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin
            ${CMAKE_CURRENT_BINARY_DIR}/work-${mode})
  set_tests_properties(security_${mode} PROPERTIES TIMEOUT 240 SKIP_RETURN_CODE 77 LABELS "integration;security")
endforeach()
