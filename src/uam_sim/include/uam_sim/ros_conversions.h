/// @file ros_conversions.h
/// uam_msgs <-> simulator types, as the uam_sim node publishes and reads them (the headless run,
/// uam_headless, writes the same messages). Needs message headers, no master. No function here throws
/// on an out-of-range time: times are clamped to ROS time's range [0, 4294967295] s.
#pragma once

#include <string>
#include <vector>

#include <ros/time.h>
#include <sensor_msgs/BatteryState.h>
#include <uam_msgs/EtaRequest.h>
#include <uam_msgs/RtaAssignment.h>
#include <uam_msgs/Trajectory4D.h>
#include <uam_msgs/VehicleState.h>

#include "uam_sim/battery_telemetry.h"
#include "uam_sim/simulator.h"

namespace uam_sim {

/// ROS time of @p t_s clamped to ROS time's range (ros::Time(double) throws outside it); NaN and t <= 0 -> 0.
ros::Time safeRosTime(double t_s);

/// Why an incoming time is unusable ("" if fine): zero, or more than @p window_s away from @p now_s.
std::string badTime(const char* field, double t_s, double now_s, double window_s);

/// VehicleState of a snapshot (frame `vertiport`, the reported SoC and the onboard filter's cell state).
uam_msgs::VehicleState toVehicleState(const AircraftSnapshot& snapshot);

/// The EtaRequest of an EtaRequest, Withdraw or Commit event of aircraft @p record (its state at the event
/// time; an entry request carries the exact entry state).
uam_msgs::EtaRequest toEtaRequest(const TrafficSimulator& sim, const AircraftRecord& record, const SimEvent& event);

/// The /uam/landings message of a Landed or Diverted event: the state at the event time with the pack's true
/// SoC (std 0, no cell state) and phase LANDED / DIVERTED.
uam_msgs::VehicleState toLandingMessage(const TrafficSimulator& sim, const AircraftRecord& record,
                                        const SimEvent& event);

/// Converts an assignment; "" when usable, else why not. Times further than @p max_time_offset_s from
/// @p now_s are rejected (withdrawn / rejected assignments are not checked).
std::string toAssignment(const uam_msgs::RtaAssignment& m, double now_s, double max_time_offset_s, Assignment* a);

/// Why a trajectory is unusable ("" if fine): empty id, stamp or RTA out of range, NaN / Inf in a point.
std::string checkTrajectory(const uam_msgs::Trajectory4D& m, double now_s, double max_time_offset_s);

/// The samples of a checked trajectory on absolute time (duplicate collocation times dropped).
std::vector<ProfileSample> trajectorySamples(const uam_msgs::Trajectory4D& m);

/// sensor_msgs/BatteryState of one telemetry sample (ROS convention: current < 0 discharging, degC):
/// measured values and the onboard estimate as percentage, or with @p truth the simulated pack's own
/// values (percentage = true SoC, no cell array).
sensor_msgs::BatteryState toBatteryState(const BatteryTelemetry& m, bool truth);

}  // namespace uam_sim
