<?xml version="1.0"?>
<package format="2">
  <name>uam_scheduler</name>
  <version>0.1.0</version>
  <description>Arrival sequencing and scheduling (FCFS+TA, ILS-TA, ILS-MILP, exact DP/MILP) for vertiport landing pads, as a ROS-free library, a CLI and a ROS node.</description>
  <maintainer email="uam@example.org">UAM arrival management team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>uam_msgs</depend>
  <depend>uam_vehicle_models</depend>
  <depend>diagnostic_updater</depend>
  <depend>diagnostic_msgs</depend>
  <depend>yaml-cpp</depend>
  <build_depend>pkg-config</build_depend>
  <depend>coinor-libcbc-dev</depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
</package>
