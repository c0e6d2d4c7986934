#include "common/rk4.hpp"

#include "common/vehicle_model.hpp"

namespace swarm {

StateVector rk4_step(const StateVector& x, const InputVector& u, double dt,
                     const VehicleParams& p) {
  const StateVector k1 = vehicle_dynamics(x, u, p);
  const StateVector k2 = vehicle_dynamics(x + (0.5 * dt) * k1, u, p);
  const StateVector k3 = vehicle_dynamics(x + (0.5 * dt) * k2, u, p);
  const StateVector k4 = vehicle_dynamics(x + dt * k3, u, p);
  return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace swarm
