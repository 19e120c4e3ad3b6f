<?xml version="1.0"?>
<package format="2">
  <name>uam_sim</name>
  <version>0.1.0</version>
  <description>Poisson arrival traffic simulation, trajectory replay in simulated time, bag recording and analysis.</description>
  <maintainer email="uam@example.org">UAM arrival management team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>uam_msgs</depend>
  <depend>uam_vehicle_models</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>yaml-cpp</depend>
  <depend>diagnostic_updater</depend>
  <depend>diagnostic_msgs</depend>
  <depend>sensor_msgs</depend>
  <build_depend>nlohmann-json-dev</build_depend>
  <!-- the nodes that launch/pipeline.launch runs; uam_headless links their cores and writes its bag -->
  <depend>rosbag</depend>
  <depend>uam_scheduler</depend>
  <depend>uam_trajopt</depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
</package>
