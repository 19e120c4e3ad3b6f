cmake_minimum_required(VERSION 3.10)
project(uam_trajopt)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp nav_msgs diagnostic_updater uam_msgs uam_vehicle_models)
find_package(Eigen3 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED ipopt)
# src/ipopt_linear_solver.cpp hands MultifrontalLdl to Ipopt through the MA27 routines of Ipopt
# 3.11's HSL loader (LSL_setMA27, 3.11 signatures); other versions changed that interface.
if(NOT IPOPT_VERSION MATCHES "^3\\.11\\.")
  message(FATAL_ERROR "uam_trajopt needs Ipopt 3.11.x (pkg-config ipopt reports '${IPOPT_VERSION}'): "
    "src/ipopt_linear_solver.cpp implements the MA27 interface of Ipopt 3.11's linear-solver loader "
    "(LSL_setMA27); port it to this version's interface first.")
endif()
pkg_check_modules(NLOPT REQUIRED nlopt)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES uam_trajopt_core uam_trajopt_ros
  CATKIN_DEPENDS roscpp nav_msgs diagnostic_updater uam_msgs uam_vehicle_models
  DEPENDS EIGEN3
)

# ---- ROS-free core: multiphase OCP on Ipopt + standard problems ----
# Vehicle types and CONOPs: every file in src/arrival/ and src/conops/ (a new one is one new file plus its
# registration line; CONFIGURE_DEPENDS picks a new file up at the next build).
file(GLOB UAM_TRAJOPT_ARRIVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/arrival/*.cpp)
file(GLOB UAM_TRAJOPT_CONOP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/conops/*.cpp)
add_library(uam_trajopt_core
  src/ocp/dynamics.cpp
  src/ocp/validation.cpp
  src/ocp/variables.cpp
  src/ocp/defects.cpp
  src/ocp/path_constraints.cpp
  src/ocp/events.cpp
  src/ocp/costs.cpp
  src/ocp/warm_start.cpp
  src/ocp/ipopt_adapter.cpp
  src/ocp/solution.cpp
  src/ocp/reintegration.cpp
  src/ocp/mesh_refinement.cpp
  src/standard_problems.cpp
  src/flight_types.cpp
  src/along_track_wind.cpp
  src/multirotor_ocp.cpp
  src/tiltwing_ocp.cpp
  src/trajectory_planner.cpp
  src/planner_pipeline.cpp
  ${UAM_TRAJOPT_ARRIVAL_SOURCES}
  ${UAM_TRAJOPT_CONOP_SOURCES}
  src/multifrontal_ldl.cpp
  src/ipopt_linear_solver.cpp
  src/worker_pool.cpp
  src/arrival_assessment.cpp
  src/lateral_ocp.cpp
  src/route_mdp.cpp
  src/rta_planning.cpp
  src/route_geometry.cpp
  src/route_arrival.cpp
)
target_include_directories(uam_trajopt_core PUBLIC include ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${IPOPT_INCLUDE_DIRS} PRIVATE ${NLOPT_INCLUDE_DIRS})
target_compile_options(uam_trajopt_core PUBLIC ${IPOPT_CFLAGS_OTHER} PRIVATE -Wall -Wextra)
# only the ROS-free vehicle-model core, never roscpp
target_link_libraries(uam_trajopt_core PUBLIC uam_vehicle_models ${IPOPT_LDFLAGS} ${NLOPT_LDFLAGS})

# ---- ROS side: message conversions + node ----
add_library(uam_trajopt_ros src/ros_conversions.cpp)
target_include_directories(uam_trajopt_ros PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(uam_trajopt_ros PUBLIC uam_trajopt_core ${catkin_LIBRARIES})
add_dependencies(uam_trajopt_ros ${catkin_EXPORTED_TARGETS})
add_executable(uam_trajopt_node src/nodes/uam_trajopt_node.cpp)
target_link_libraries(uam_trajopt_node uam_trajopt_ros)

# ---- CLIs (devel space: rosrun uam_trajopt <tool>) ----
add_executable(uam_ocp_benchmark src/tools/uam_ocp_benchmark.cpp)
target_link_libraries(uam_ocp_benchmark uam_trajopt_core nlohmann_json::nlohmann_json)
add_executable(uam_trajopt_cli src/tools/uam_trajopt_cli.cpp)
target_link_libraries(uam_trajopt_cli uam_trajopt_core nlohmann_json::nlohmann_json)
add_executable(uam_route src/tools/uam_route.cpp)
target_link_libraries(uam_route uam_trajopt_core nlohmann_json::nlohmann_json)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_core_test
    test/test_jet2.cpp
    test/test_standard_problems.cpp
    test/test_multifrontal_ldl.cpp
    test/test_ocp_sets.cpp
  )
  if(TARGET ${PROJECT_NAME}_core_test)
    target_link_libraries(${PROJECT_NAME}_core_test uam_trajopt_core gtest_main)
  endif()
  catkin_add_gtest(${PROJECT_NAME}_planner_test test/test_planner.cpp test/test_multirotor_phases.cpp test/test_arrival_wind.cpp
    test/test_tiltwing.cpp test/test_conop_registry.cpp)
  if(TARGET ${PROJECT_NAME}_planner_test)
    target_link_libraries(${PROJECT_NAME}_planner_test uam_trajopt_core gtest_main)
  endif()
  catkin_add_gtest(${PROJECT_NAME}_tiltwing_wind_test test/test_tiltwing_wind.cpp)
  if(TARGET ${PROJECT_NAME}_tiltwing_wind_test)
    target_link_libraries(${PROJECT_NAME}_tiltwing_wind_test uam_trajopt_core gtest_main)
  endif()
  catkin_add_gtest(${PROJECT_NAME}_delay_placement_test test/test_delay_placement.cpp)
  if(TARGET ${PROJECT_NAME}_delay_placement_test)
    target_link_libraries(${PROJECT_NAME}_delay_placement_test uam_trajopt_core gtest_main)
  endif()
  catkin_add_gtest(${PROJECT_NAME}_worker_pool_test test/test_worker_pool.cpp test/test_request_validation.cpp
    test/test_rta_planning.cpp)
  if(TARGET ${PROJECT_NAME}_worker_pool_test)
    target_link_libraries(${PROJECT_NAME}_worker_pool_test uam_trajopt_core gtest_main)
  endif()
  catkin_add_gtest(${PROJECT_NAME}_assessment_test test/test_arrival_assessment.cpp)
  if(TARGET ${PROJECT_NAME}_assessment_test)
    target_link_libraries(${PROJECT_NAME}_assessment_test uam_trajopt_core gtest_main)
  endif()
  catkin_add_gtest(${PROJECT_NAME}_lateral_test test/test_lateral_ocp.cpp test/test_route_mdp.cpp)
  if(TARGET ${PROJECT_NAME}_lateral_test)
    target_link_libraries(${PROJECT_NAME}_lateral_test uam_trajopt_core gtest_main)
    target_compile_definitions(${PROJECT_NAME}_lateral_test PRIVATE UAM_ROUTE_EXE="$<TARGET_FILE:uam_route>")
    add_dependencies(${PROJECT_NAME}_lateral_test uam_route)
    # run_command.h: the command-line test helper of uam_vehicle_models (sibling package in src/)
    target_include_directories(${PROJECT_NAME}_lateral_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../uam_vehicle_models/test)
  endif()
  catkin_add_gtest(${PROJECT_NAME}_route_arrival_test test/test_route_arrival.cpp)
  if(TARGET ${PROJECT_NAME}_route_arrival_test)
    target_link_libraries(${PROJECT_NAME}_route_arrival_test uam_trajopt_core gtest_main nlohmann_json::nlohmann_json)
    target_compile_definitions(${PROJECT_NAME}_route_arrival_test PRIVATE UAM_TRAJOPT_CLI_EXE="$<TARGET_FILE:uam_trajopt_cli>")
    add_dependencies(${PROJECT_NAME}_route_arrival_test uam_trajopt_cli)
    target_include_directories(${PROJECT_NAME}_route_arrival_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../uam_vehicle_models/test)
  endif()
  catkin_add_gtest(${PROJECT_NAME}_phantom_test test/test_phantom_mission.cpp)
  if(TARGET ${PROJECT_NAME}_phantom_test)
    target_link_libraries(${PROJECT_NAME}_phantom_test uam_trajopt_core gtest_main)
  endif()
  catkin_add_gtest(${PROJECT_NAME}_ros_conversions_test test/test_ros_conversions.cpp)
  if(TARGET ${PROJECT_NAME}_ros_conversions_test)
    target_link_libraries(${PROJECT_NAME}_ros_conversions_test uam_trajopt_ros gtest_main)
  endif()
  find_package(rostest REQUIRED)
  add_rostest(test/trajopt_service.test DEPENDENCIES uam_trajopt_node)
  add_rostest(test/trajopt_workers.test DEPENDENCIES uam_trajopt_node)
  add_rostest(test/trajopt_battery.test DEPENDENCIES uam_trajopt_node)
  add_rostest(test/trajopt_route.test DEPENDENCIES uam_trajopt_node)
endif()
