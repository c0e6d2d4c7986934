#pragma once
// What summary.json reports of the vehicle limits and obstacles (MODEL.md §11-§12), fed tick
// by tick by RunMetrics from the same records in every path: the largest |v|, |ω|, |vz| and
// |u_i| seen against their bounds, each obstacle's smallest clearance margin, and the
// `stuck` rule of §12.4. Active only when the scenario has limits or obstacles.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/obstacles.hpp"
#include "common/scenario.hpp"
#include "common/vehicle_limits.hpp"
#include "common/vehicle_state.hpp"

namespace swarm {

/// One UAV's input to the metrics at tick k (the record's fields that matter here).
struct EnvelopeSample {
  int id = 0;
  bool active = false;
  StateVector x = StateVector::Zero();
  InputVector u = InputVector::Zero();          ///< control held over [t_k, t_k+1)
  double error_xy = 0.0;                        ///< [m] ‖Γ_xy − R_xy‖
  int target_index = 0;                         ///< the assignment (kCentroid = −1)
};

struct EnvelopeEvent {
  double t = 0.0;
  int uav_id = 0;
  std::string what;  ///< "stuck", "unstuck" or "obstacle_breach"
};

class EnvelopeMetrics {
 public:
  /// Throws nothing; `active()` is false for a scenario without limits and obstacles.
  explicit EnvelopeMetrics(const Scenario& scenario);
  bool active() const { return active_; }

  /// Feed every tick in order; `samples` index-aligned with the scenario's UAVs (id order).
  /// `final_tick`: its u is not applied, so it is not counted. Appends events to `events`.
  void observe(double t, bool final_tick, const std::vector<EnvelopeSample>& samples,
               std::vector<EnvelopeEvent>& events);

  /// The summary.json "envelope" object (docs/outputs.md).
  nlohmann::json summary() const;

 private:
  struct Tracker {
    double best = 0.0;
    double since = 0.0;  ///< [s] time of the last progress
    int target = 0;
    bool seen = false, stuck = false;
    int stuck_count = 0;
  };
  struct Clearance {
    double margin = VehicleLimits::kInf;  ///< smallest h_o over the run [m]
    double t = 0.0;
    int uav_id = -1;
    bool breached = false;
  };
  void observe_stuck(double t, const EnvelopeSample& s, Tracker& tr,
                     std::vector<EnvelopeEvent>& events) const;

  /// The extremes seen over the UAVs that fly one limit set.
  struct Extremes {
    double max_v = 0.0, min_v = 0.0, max_omega = 0.0, max_vz = 0.0;
    InputVector max_u = InputVector::Zero();
    bool seen = false;
    void observe(const EnvelopeSample& s, bool final_tick);
    nlohmann::json summary(const VehicleLimits& l) const;
  };

  const Scenario& scenario_;
  bool active_ = false;
  VehicleLimits limits_;                    ///< the swarm-wide set (params.limits)
  std::vector<Tracker> trackers_;
  std::vector<Clearance> clearance_;  ///< by obstacle (id order)
  Extremes swarm_;                          ///< over the UAVs that fly limits_
  /// By UAV (scenario order): its own set when it differs from limits_, else nullopt.
  std::vector<std::optional<VehicleLimits>> own_;
  std::vector<Extremes> own_extremes_;      ///< by UAV, used where own_ is set
  bool any_own_ = false;
};

}  // namespace swarm
