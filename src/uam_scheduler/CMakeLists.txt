cmake_minimum_required(VERSION 3.10)
project(uam_scheduler)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp uam_msgs uam_vehicle_models diagnostic_updater)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CBC REQUIRED cbc)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES uam_scheduler_core uam_scheduler_ros
  CATKIN_DEPENDS roscpp uam_msgs uam_vehicle_models diagnostic_updater
)

include_directories(include ${catkin_INCLUDE_DIRS} ${CBC_INCLUDE_DIRS})

# ROS-free core library. Scheduling methods: every src/methods/*.cpp (a new method is one new file there
# plus its line in builtin_methods.cpp; CONFIGURE_DEPENDS picks a new file up at the next build).
file(GLOB UAM_SCHEDULER_METHOD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/methods/*.cpp)
add_library(uam_scheduler_core
  src/problem.cpp
  src/time_advance.cpp
  src/ils.cpp
  src/exact_dp.cpp
  src/milp.cpp
  src/solve.cpp
  ${UAM_SCHEDULER_METHOD_SOURCES}
  src/io.cpp
  src/scenario_config.cpp
  src/rta_stability.cpp
  src/arrival_manager.cpp
  src/battery_policy.cpp
  src/yaml_parameters.cpp
)
target_compile_options(uam_scheduler_core PRIVATE ${CBC_CFLAGS_OTHER})
target_link_libraries(uam_scheduler_core ${CBC_LIBRARIES} uam_vehicle_models nlohmann_json::nlohmann_json yaml-cpp)

# ROS node (thin layer over the core).
add_library(uam_scheduler_ros src/nodes/scheduler_node.cpp)
add_dependencies(uam_scheduler_ros ${catkin_EXPORTED_TARGETS})
target_link_libraries(uam_scheduler_ros uam_scheduler_core ${catkin_LIBRARIES})
add_executable(uam_scheduler_node src/nodes/uam_scheduler_node.cpp)
target_link_libraries(uam_scheduler_node uam_scheduler_ros)

# Command-line tool (docs/messages.md): rosrun uam_scheduler uam_schedule INPUT.csv ...
add_executable(uam_schedule src/tools/uam_schedule.cpp)
target_link_libraries(uam_schedule uam_scheduler_core nlohmann_json::nlohmann_json)

# Benchmarks (run by hand, not part of the tests).
add_executable(scheduler_bench src/tools/scheduler_bench.cpp)
target_link_libraries(scheduler_bench uam_scheduler_core)
add_executable(arrival_manager_bench src/tools/arrival_manager_bench.cpp)
target_link_libraries(arrival_manager_bench uam_scheduler_core nlohmann_json::nlohmann_json)
add_executable(orlib_bench src/tools/orlib_bench.cpp)
target_link_libraries(orlib_bench uam_scheduler_core)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_uam_scheduler_core
    test/test_main.cpp
    test/test_problem.cpp
    test/test_algorithms.cpp
    test/test_io.cpp
    test/test_rta_stability.cpp
    test/test_scenario_config.cpp
    test/test_arrival_manager.cpp
    test/test_cli.cpp
    test/test_scheduling_methods.cpp
    test/test_battery_policy.cpp
  )
  target_link_libraries(test_uam_scheduler_core uam_scheduler_core nlohmann_json::nlohmann_json)
  target_compile_definitions(test_uam_scheduler_core PRIVATE
    UAM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    UAM_TEST_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../config"
    UAM_SCHEDULE_EXE="$<TARGET_FILE:uam_schedule>")
  add_dependencies(test_uam_scheduler_core uam_schedule)
  # run_command.h: the command-line test helper of uam_vehicle_models (sibling package in src/)
  target_include_directories(test_uam_scheduler_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../uam_vehicle_models/test)
  catkin_add_gtest(test_scheduler_node_conversions test/test_main.cpp test/test_node_conversions.cpp
    test/test_yaml_parameters.cpp)
  target_link_libraries(test_scheduler_node_conversions uam_scheduler_ros)
  target_compile_definitions(test_scheduler_node_conversions PRIVATE
    UAM_TEST_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../config")
  find_package(rostest REQUIRED)
  add_rostest(test/scheduler_node.test DEPENDENCIES uam_scheduler_node)
  add_rostest(test/scheduler_load.test DEPENDENCIES uam_scheduler_node)
  add_rostest(test/scheduler_battery.test DEPENDENCIES uam_scheduler_node)
endif()
