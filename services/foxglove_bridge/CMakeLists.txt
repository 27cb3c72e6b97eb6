# walk-foxglove-bridge: the live topics to Foxglove over its WebSocket protocol, on websocketpp
# (header-only, Debian libwebsocketpp-dev) with standalone asio (libasio-dev).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_path(WEBSOCKETPP_INCLUDE_DIR websocketpp/server.hpp REQUIRED)
find_path(ASIO_INCLUDE_DIR asio.hpp REQUIRED)

add_library(walk_foxglove_bridge ws_server.cc bridge.cc)
target_include_directories(walk_foxglove_bridge PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(walk_foxglove_bridge SYSTEM PRIVATE ${WEBSOCKETPP_INCLUDE_DIR} ${ASIO_INCLUDE_DIR})
target_link_libraries(walk_foxglove_bridge PUBLIC walk_dds walk_dds_json PRIVATE nlohmann_json::nlohmann_json
                      Threads::Threads)
walk_warnings(walk_foxglove_bridge)

add_executable(walk-foxglove-bridge main.cc)
target_link_libraries(walk-foxglove-bridge PRIVATE walk_foxglove_bridge walk_service CLI11::CLI11)
walk_warnings(walk-foxglove-bridge)
install(TARGETS walk-foxglove-bridge RUNTIME DESTINATION bin)
# asio's scheduler, inlined into ws_server.cc, trips -Wnull-dereference (its own code, not ours).
set_source_files_properties(ws_server.cc PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
