#pragma once
// The simulated plant: every vehicle's state, stepped with held controls by RK4 (MODEL.md §6).
// Used by the in-process simulator and by the swarm-sim process alike.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "common/scenario.hpp"
#include "common/vehicle_limits.hpp"
#include "common/vehicle_state.hpp"
#include "common/worker_pool.hpp"
#include "sim/failsafe.hpp"

namespace swarm {

struct PlantVehicle {
  int id = 0;
  double altitude_cmd = 0.0;  ///< [m]
  StateVector x = StateVector::Zero();
  VehicleStatus status = VehicleStatus::kActive;
  ControlWatch watch;  ///< ticks without a fresh control, failsafe flag (MODEL.md §8)
  InputVector applied_u = InputVector::Zero();  ///< the control held over the last step
                                                ///< (clamped into the limits, MODEL.md §11)
};

/// Fault policy (docs/faults.md): a vehicle whose altitude reaches rz <= rz_min after a step
/// becomes kFaultMinAltitude and is frozen at that state for the rest of the run; it leaves
/// the assignment table and the repulsion of the others and is not stepped again.
/// A kLost vehicle (distributed mode) is frozen likewise until set back to kActive.
class Plant {
 public:
  /// Initial states from the scenario's UAVs (sorted by id); tick 0.
  explicit Plant(const Scenario& scenario);

  std::int64_t tick() const { return tick_; }
  /// t_k = k dt (never accumulated).
  double time() const { return static_cast<double>(tick_) * dt_; }
  std::span<const PlantVehicle> vehicles() const { return vehicles_; }
  std::span<PlantVehicle> vehicles() { return vehicles_; }

  /// Advances every kActive vehicle by dt with controls[i] held (index-aligned with
  /// vehicles()), then applies the fault policy, then tick += 1. Throws
  /// std::invalid_argument if controls.size() != vehicles().size(). With a `pool` the
  /// vehicles are split across its threads (each vehicle's step is independent: identical
  /// results for every pool size).
  void step(std::span<const InputVector> controls, WorkerPool* pool = nullptr);

  /// As step(controls), but controls[i] empty means no control reached vehicle i for this
  /// tick: the plant then applies the failsafe of MODEL.md §8 (sim/failsafe.hpp) with the
  /// vehicle's altitude_cmd as the altitude to hold. Every control present: identical to
  /// step() bit for bit. Same throw as step().
  void step(std::span<const std::optional<InputVector>> controls);

  /// The control step(controls) would apply to vehicle i (plant order) with controls[i] =
  /// `control`, without changing anything: `control` itself when set, else the stale or safe
  /// law of MODEL.md §8 from the vehicle's current watch and state. Throws std::out_of_range
  /// for i >= vehicles().size().
  InputVector control_for(std::size_t i, const std::optional<InputVector>& control) const;

 private:
  /// Steps vehicles_[i] with u held, inside limits_[i].
  void advance(std::size_t i, const InputVector& u);

  std::vector<PlantVehicle> vehicles_;
  VehicleParams params_;
  FailsafeParams failsafe_;
  std::int64_t failsafe_ticks_;
  double dt_;
  double rz_min_;
  std::vector<VehicleLimits> limits_;  ///< each vehicle's resolved limits (MODEL.md §11)
  std::int64_t tick_ = 0;
};

}  // namespace swarm
