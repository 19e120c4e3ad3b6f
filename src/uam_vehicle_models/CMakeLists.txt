cmake_minimum_required(VERSION 3.10)
project(uam_vehicle_models)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT REQUIRED nlopt)

# Other packages: find_package(catkin COMPONENTS uam_vehicle_models) gives headers + both libraries.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES uam_vehicle_models uam_vehicle_models_ros
  CATKIN_DEPENDS roscpp
  DEPENDS EIGEN3
)

# ---- ROS-free core library (Eigen, NLopt, yaml-cpp) ----
add_library(uam_vehicle_models
  src/atmosphere.cpp
  src/multirotor.cpp
  src/tiltwing.cpp
  src/vehicle.cpp
  src/battery.cpp
  src/cell_model.cpp
  src/electrochem_kernel.cpp
  src/battery_pack.cpp
  src/feasibility.cpp
  src/battery_estimator.cpp
  src/text_input.cpp
  src/yaml_util.cpp
  src/wind.cpp
  src/wind_grid.cpp
  src/wind_turbulence.cpp
  src/wind_config.cpp
)
target_include_directories(uam_vehicle_models PUBLIC include ${EIGEN3_INCLUDE_DIRS} PRIVATE ${NLOPT_INCLUDE_DIRS})
target_link_libraries(uam_vehicle_models PUBLIC yaml-cpp PRIVATE ${NLOPT_LIBRARIES})
target_compile_definitions(uam_vehicle_models PRIVATE
  UAM_CONFIG_DIR_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/../../config")
target_compile_options(uam_vehicle_models PRIVATE -Wall -Wextra)

# ---- rosparam loader (separate so the core does not link roscpp) ----
add_library(uam_vehicle_models_ros src/ros_loader.cpp)
target_include_directories(uam_vehicle_models_ros PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(uam_vehicle_models_ros PUBLIC uam_vehicle_models ${catkin_LIBRARIES} PRIVATE yaml-cpp)
target_compile_options(uam_vehicle_models_ros PRIVATE -Wall -Wextra)

# ---- CLI: rosrun uam_vehicle_models uam_vehicle_info --vehicle NAME [--speed V] ----
add_executable(uam_vehicle_info src/tools/vehicle_info.cpp)
target_link_libraries(uam_vehicle_info uam_vehicle_models nlohmann_json::nlohmann_json)
target_compile_options(uam_vehicle_info PRIVATE -Wall -Wextra)

# ---- CLI: rosrun uam_vehicle_models uam_battery (cell / pack simulation, Monte Carlo feasibility) ----
add_executable(uam_battery src/tools/battery_cli.cpp)
target_link_libraries(uam_battery uam_vehicle_models nlohmann_json::nlohmann_json)
target_compile_options(uam_battery PRIVATE -Wall -Wextra)

# ---- battery benchmark: rosrun uam_vehicle_models uam_battery_bench (benchmarks/battery_bench.sh) ----
add_executable(uam_battery_bench src/tools/battery_bench.cpp)
target_link_libraries(uam_battery_bench uam_vehicle_models)
target_compile_options(uam_battery_bench PRIVATE -Wall -Wextra)

# ---- UKF benchmark: rosrun uam_vehicle_models uam_battery_estimator_bench (benchmarks/battery_estimator.sh) ----
add_executable(uam_battery_estimator_bench src/tools/battery_estimator_bench.cpp)
target_link_libraries(uam_battery_estimator_bench uam_vehicle_models)
target_compile_options(uam_battery_estimator_bench PRIVATE -Wall -Wextra)

# ---- CLI: rosrun uam_vehicle_models uam_wind_sample --wind FILE --x X --y Y --h H (docs/wind.md) ----
add_executable(uam_wind_sample src/tools/uam_wind_sample.cpp)
target_link_libraries(uam_wind_sample uam_vehicle_models nlohmann_json::nlohmann_json)
target_compile_options(uam_wind_sample PRIVATE -Wall -Wextra)

# ---- benchmark table: rosrun uam_vehicle_models uam_vehicle_models_bench ----
add_executable(uam_vehicle_models_bench src/tools/vehicle_models_bench.cpp)
target_link_libraries(uam_vehicle_models_bench uam_vehicle_models)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_test
    test/test_main.cpp
    test/test_atmosphere.cpp
    test/test_multirotor.cpp
    test/test_tiltwing.cpp
    test/test_vehicle_config.cpp
    test/test_pack_cell_keys.cpp
    test/test_ros_loader.cpp
    test/test_battery.cpp
    test/test_cell_model.cpp
    test/test_electrochem_kernel.cpp
    test/test_feasibility.cpp
    test/test_battery_estimator.cpp
    test/test_battery_cli.cpp
    test/test_yaml_util.cpp
    test/test_text_input.cpp
    test/test_cli_util.cpp
    test/test_json_util.cpp
    test/test_wind.cpp
    test/test_wind_cli.cpp
  )
  if(TARGET ${PROJECT_NAME}_test)
    target_link_libraries(${PROJECT_NAME}_test uam_vehicle_models uam_vehicle_models_ros yaml-cpp nlohmann_json::nlohmann_json)
    target_compile_definitions(${PROJECT_NAME}_test PRIVATE
      UAM_TEST_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../config"
      UAM_VEHICLE_INFO_EXE="$<TARGET_FILE:uam_vehicle_info>"
      UAM_BATTERY_EXE="$<TARGET_FILE:uam_battery>")
    add_dependencies(${PROJECT_NAME}_test uam_vehicle_info)
    add_dependencies(${PROJECT_NAME}_test uam_battery)
    target_compile_definitions(${PROJECT_NAME}_test PRIVATE UAM_WIND_SAMPLE_EXE="$<TARGET_FILE:uam_wind_sample>")
    add_dependencies(${PROJECT_NAME}_test uam_wind_sample)
  endif()

  # rosparam loader against a real parameter server (rostest starts its own master).
  find_package(rostest REQUIRED)
  add_rostest_gtest(${PROJECT_NAME}_rostest test/ros_loader.test test/test_ros_loader_rostest.cpp)
  if(TARGET ${PROJECT_NAME}_rostest)
    target_link_libraries(${PROJECT_NAME}_rostest uam_vehicle_models_ros ${catkin_LIBRARIES})
    target_compile_definitions(${PROJECT_NAME}_rostest PRIVATE
      UAM_TEST_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../config")
  endif()
endif()
