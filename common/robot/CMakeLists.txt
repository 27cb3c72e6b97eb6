# walk_robot: the only code that touches urdfdom and Simbody (robot description, builder,
# RobotModel for controllers) plus the whole-body controller built on it.
find_package(Simbody REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)

# Debian's Simbody 3.7 libraries were built without NDEBUG and some inline State code in its
# headers differs under NDEBUG (a Release build crashed in realizeTopology): every translation
# unit that includes Simbody headers links walk_simbody, which undefines NDEBUG for it.
add_library(walk_simbody INTERFACE)
target_compile_options(walk_simbody INTERFACE -UNDEBUG)
target_include_directories(walk_simbody SYSTEM INTERFACE ${Simbody_INCLUDE_DIR})
target_link_libraries(walk_simbody INTERFACE ${Simbody_LIBRARIES})

add_library(walk_robot
  robot_description.cc
  simbody_builder.cc
  robot_config.cc
  robot_model.cc
  wbc.cc
  cop_tracking.cc
  dynamics_filter.cc)
walk_warnings(walk_robot)
target_include_directories(walk_robot PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(walk_robot SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(walk_robot PUBLIC Eigen3::Eigen walk_lipm PRIVATE walk_simbody ${urdfdom_LIBRARIES} yaml-cpp)
target_compile_definitions(walk_robot PRIVATE WALK_MODELS_DIR="${PROJECT_SOURCE_DIR}/sim/models")

if(WALK_BUILD_TESTS)
  walk_gtest(walk_robot_test
    SOURCES test/robot_description_test.cc test/robot_model_test.cc test/cop_tracking_test.cc
            test/dynamics_filter_test.cc test/swing_replan_test.cc
    LIBS walk_robot)
  # Allocation check of the controller's tick: every heap allocation of the loop counted.
  walk_gtest(robot_no_alloc_test SOURCES test/no_alloc_test.cc LIBS walk_robot walk_reference walk_alloc_counter)
endif()
