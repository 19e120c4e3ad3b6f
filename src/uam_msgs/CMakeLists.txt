cmake_minimum_required(VERSION 3.10)
project(uam_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs)

add_message_files(FILES
  VehicleState.msg
  EtaRequest.msg
  RtaAssignment.msg
  Schedule.msg
  Trajectory4DPoint.msg
  Trajectory4D.msg
  SchedulerEpoch.msg
  WorkerHeartbeat.msg
)
add_service_files(FILES OptimizeTrajectory.srv AssessArrival.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs)
