<?xml version="1.0"?>
<package format="2">
  <name>uam_trajopt</name>
  <version>0.1.0</version>
  <description>Energy-optimal RTA trajectory optimizer: multiphase direct collocation on Ipopt, ROS service and trajectory workers sharing the RTA stream.</description>
  <maintainer email="uam@example.org">UAM arrival management team</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nav_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>eigen</depend>
  <depend>coinor-libipopt-dev</depend>
  <depend>libnlopt-cxx-dev</depend>
  <depend>uam_msgs</depend>
  <depend>uam_vehicle_models</depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
</package>
