# walk_dds: the only code that touches Fast DDS (RAII participant, writers, readers, raw access,
# discovery, status). walk_dds_json: JSON views of the topic types for tools.
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(walk_dds
  options.cc participant.cc endpoint.cc trace.cc types.cc raw.cc discovery_monitor.cc status_publisher.cc naming.cc
  domain_lock.cc)
walk_warnings(walk_dds)
target_include_directories(walk_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_dds PUBLIC walk_idl fastrtps fastcdr)
target_compile_definitions(walk_dds PRIVATE
  WALK_SOURCE_QOS_FILE="${PROJECT_SOURCE_DIR}/deploy/qos/walk_qos.xml")

add_library(walk_dds_json msg_json.cc)
walk_warnings(walk_dds_json)
target_include_directories(walk_dds_json PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_dds_json PUBLIC walk_dds nlohmann_json::nlohmann_json)

install(FILES ${PROJECT_SOURCE_DIR}/deploy/qos/walk_qos.xml DESTINATION share/walk/qos)

if(WALK_BUILD_TESTS)
  walk_gtest(walk_dds_test SOURCES test/dds_test.cc LIBS walk_dds walk_dds_json walk_test_support LABELS dds)
  # What the loop thread allocates in the DDS layer (take: nothing; write: measured).
  walk_gtest(dds_loop_alloc_test SOURCES test/loop_alloc_test.cc LIBS walk_dds walk_test_support walk_alloc_counter
    LABELS dds)
  walk_gtest(walk_dds_security_test SOURCES test/security_test.cc LIBS walk_dds walk_test_support LABELS "dds;security")
  target_compile_definitions(walk_dds_security_test PRIVATE WALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
