#include "common/vehicle_model.hpp"

#include <cmath>

namespace swarm {

StateVector vehicle_dynamics(const StateVector& x, const InputVector& u, const VehicleParams& p) {
  StateVector dx;
  dx[kRx] = x[kV] * std::cos(x[kTheta]);
  dx[kRy] = x[kV] * std::sin(x[kTheta]);
  dx[kTheta] = x[kOmega];
  dx[kV] = u[0] / p.m;
  dx[kOmega] = u[1] / p.J;
  dx[kRz] = x[kVz];
  dx[kVz] = u[2];
  return dx;
}

}  // namespace swarm
