#include "common/next_row.hpp"

#include "common/footprint_output.hpp"
#include "common/guidance.hpp"
#include "common/target_motion.hpp"
#include "common/vehicle_step.hpp"

namespace swarm {

std::optional<DistanceReport> predict_next_row(int uav_id, const StateVector& x,
                                               const InputVector& u, const Scenario& scenario,
                                               std::int64_t k) {
  const ScenarioParams& p = scenario.params;
  const VehicleStepResult next = step_vehicle(x, u, p.dt, VehicleParams{p.m, p.J}, p.rz_min,
                                              limits_of(scenario, uav_id));
  if (next.status != VehicleStatus::kActive) return std::nullopt;
  // t_{k+1} = (k + 1) dt, formed as the plant forms it (never accumulated).
  const double t_next = static_cast<double>(k + 1) * p.dt;
  const TargetField field = evaluate_targets(scenario, t_next);
  const SensorGeometry sensor = SensorGeometry::from_phi_deg(p.phi_deg);
  return make_distance_report(uav_id, footprint_output(next.x, sensor), field);
}

}  // namespace swarm
