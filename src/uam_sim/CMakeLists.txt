cmake_minimum_required(VERSION 3.10)
project(uam_sim)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp uam_msgs uam_vehicle_models std_msgs geometry_msgs
  rosgraph_msgs visualization_msgs tf2 tf2_ros diagnostic_updater diagnostic_msgs sensor_msgs)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
# the headless run (uam_headless) only: the scheduler and trajectory cores and the bag writer
find_package(uam_scheduler REQUIRED)
find_package(uam_trajopt REQUIRED)
find_package(rosbag REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES uam_sim_core uam_sim_vehicles uam_sim_ros
  CATKIN_DEPENDS roscpp uam_msgs uam_vehicle_models std_msgs geometry_msgs rosgraph_msgs visualization_msgs tf2 tf2_ros
    diagnostic_updater diagnostic_msgs sensor_msgs
)

# ---- ROS-free core: scenario/vertiport YAML, Poisson traffic, traffic CSV, profiles, simulator ----
add_library(uam_sim_core
  src/scenario.cpp
  src/traffic.cpp
  src/profile.cpp
  src/simulator.cpp
  src/aircraft_battery.cpp
  src/battery_telemetry.cpp
  src/scenario_overrides.cpp
  src/wind_flight.cpp
)
target_include_directories(uam_sim_core PUBLIC include)
target_link_libraries(uam_sim_core PUBLIC uam_vehicle_models nlohmann_json::nlohmann_json PRIVATE yaml-cpp)
target_compile_options(uam_sim_core PRIVATE -Wall -Wextra)

# ---- adapter from uam_vehicle_models to the simulator's VehiclePerformance (ROS-free) ----
add_library(uam_sim_vehicles src/vehicle_performance.cpp src/run_setup.cpp)
target_include_directories(uam_sim_vehicles PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(uam_sim_vehicles PUBLIC uam_sim_core ${uam_vehicle_models_LIBRARIES})
target_compile_options(uam_sim_vehicles PRIVATE -Wall -Wextra)

# ---- uam_msgs <-> simulator types (message headers, no master): the node and the headless run ----
add_library(uam_sim_ros src/ros_conversions.cpp)
target_include_directories(uam_sim_ros PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(uam_sim_ros PUBLIC uam_sim_core ${catkin_LIBRARIES})
add_dependencies(uam_sim_ros ${catkin_EXPORTED_TARGETS})
target_compile_options(uam_sim_ros PRIVATE -Wall -Wextra)

# ---- node ----
add_executable(uam_sim_node src/nodes/uam_sim_node.cpp)
target_include_directories(uam_sim_node PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(uam_sim_node uam_sim_ros uam_sim_vehicles ${catkin_LIBRARIES} nlohmann_json::nlohmann_json)
add_dependencies(uam_sim_node ${catkin_EXPORTED_TARGETS})
target_compile_options(uam_sim_node PRIVATE -Wall -Wextra)

# ---- CLI: rosrun uam_sim uam_traffic --scenario NAME [--output OUT.csv] ----
add_executable(uam_traffic src/tools/generate_traffic.cpp)
target_link_libraries(uam_traffic uam_sim_core ${uam_vehicle_models_LIBRARIES} nlohmann_json::nlohmann_json)
target_include_directories(uam_traffic PRIVATE include ${catkin_INCLUDE_DIRS})
target_compile_options(uam_traffic PRIVATE -Wall -Wextra)

# ---- launch helper: rosrun uam_sim uam_scenario_param --scenario-file F --config-dir D --key K (the value the
# trajectory optimizer gets from the scenario: wind_file, route_planner, no_fly_file) ----
add_executable(uam_scenario_param src/tools/scenario_param.cpp)
target_link_libraries(uam_scenario_param uam_sim_core ${uam_vehicle_models_LIBRARIES})
target_include_directories(uam_scenario_param PRIVATE include ${catkin_INCLUDE_DIRS})
target_compile_options(uam_scenario_param PRIVATE -Wall -Wextra)

# ---- benchmark: rosrun uam_sim uam_sim_battery_bench --config-dir DIR (per-tick cost of the packs) ----
add_executable(uam_sim_battery_bench src/tools/sim_battery_bench.cpp)
target_link_libraries(uam_sim_battery_bench uam_sim_vehicles nlohmann_json::nlohmann_json)
target_include_directories(uam_sim_battery_bench PRIVATE include ${catkin_INCLUDE_DIRS})
target_compile_options(uam_sim_battery_bench PRIVATE -Wall -Wextra)

# ---- headless run: rosrun uam_sim uam_headless --scenario NAME [--seed N] [--set KEY=VALUE ...] [--out DIR] ----
add_executable(uam_headless src/tools/uam_headless.cpp)
target_include_directories(uam_headless PRIVATE include ${catkin_INCLUDE_DIRS} ${uam_scheduler_INCLUDE_DIRS}
  ${uam_trajopt_INCLUDE_DIRS} ${rosbag_INCLUDE_DIRS})
target_link_libraries(uam_headless uam_sim_ros uam_sim_vehicles ${uam_scheduler_LIBRARIES} ${uam_trajopt_LIBRARIES}
  ${rosbag_LIBRARIES} ${catkin_LIBRARIES} nlohmann_json::nlohmann_json yaml-cpp)
add_dependencies(uam_headless ${catkin_EXPORTED_TARGETS})
target_compile_definitions(uam_headless PRIVATE
  UAM_SIM_ANALYZE_BAG="${CMAKE_CURRENT_SOURCE_DIR}/scripts/analyze_bag")
target_compile_options(uam_headless PRIVATE -Wall -Wextra)

# ---- analysis (Python, rosbag API): rosrun uam_sim analyze_bag BAG ----
catkin_install_python(PROGRAMS scripts/analyze_bag DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# ---- parameter studies of headless runs (Python): rosrun uam_sim uam_study STUDY.yaml [--backend local|slurm] ----
catkin_install_python(PROGRAMS scripts/uam_study DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_core_test
    test/test_scenario.cpp
    test/test_traffic.cpp
    test/test_profile.cpp
    test/test_simulator.cpp
    test/test_vehicle_performance.cpp
    test/test_battery_sim.cpp
    test/test_scenario_overrides.cpp
    test/test_wind_sim.cpp
  )
  target_link_libraries(${PROJECT_NAME}_core_test uam_sim_vehicles gtest_main)
  target_compile_definitions(${PROJECT_NAME}_core_test PRIVATE
    UAM_SIM_TEST_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../config")

  # Integration tests: the whole pipeline (needs uam_scheduler_node; the short one also uam_trajopt_node).
  find_package(rostest REQUIRED)
  add_rostest(test/sim_only.test DEPENDENCIES uam_sim_node)
  add_rostest(test/pipeline_overload.test DEPENDENCIES uam_sim_node)
  add_rostest(test/pipeline_short_fallback.test DEPENDENCIES uam_sim_node)
  add_rostest(test/pipeline_short.test DEPENDENCIES uam_sim_node)
  add_rostest(test/analyze_bag_errors.test)
  # The headless run (uam_headless, no master): emergent against make run's numbers, determinism, --set errors.
  catkin_run_tests_target("pyunit" "headless" "rosunit-headless.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_headless.py ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}/uam_headless --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-headless.xml"
    DEPENDENCIES uam_headless)
  # uam_study: expansion, validation, resume, failures, merge statistics (fake uam_headless) and a tiny real study;
  # the Slurm backend on a single-node Slurm the test starts on localhost (root, slurm-wlm and munge: make deps).
  catkin_run_tests_target("pyunit" "study" "rosunit-study.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_study.py ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}/uam_headless --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-study.xml"
    DEPENDENCIES uam_headless)
  catkin_run_tests_target("pyunit" "study_slurm" "rosunit-study_slurm.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_study_slurm.py ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}/uam_headless --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-study_slurm.xml"
    DEPENDENCIES uam_headless)
  # The sim's recovery logic against a scripted scheduler (no scheduler, optimizer or recorder).
  add_rostest(test/sim_recovery.test DEPENDENCIES uam_sim_node)
  # Fault tests: the scheduler, then one of two trajectory workers, SIGKILLed mid-run.
  add_rostest(test/pipeline_fault_scheduler.test DEPENDENCIES uam_sim_node)
  add_rostest(test/pipeline_fault_worker.test DEPENDENCIES uam_sim_node)
endif()
