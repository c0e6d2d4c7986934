#include "common/neighbour_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swarm {

NeighbourGrid::NeighbourGrid(double cell_size) : requested_cell_(cell_size) {
  if (!(cell_size > 0.0) || !std::isfinite(cell_size)) {
    throw std::invalid_argument("NeighbourGrid: cell_size must be finite and > 0");
  }
}

void NeighbourGrid::rebuild(std::span<const Eigen::Vector3d> positions) {
  const auto n = static_cast<std::int64_t>(positions.size());
  cell_of_.assign(positions.size(), 0);
  sorted_.resize(positions.size());
  if (n == 0) {
    nx_ = ny_ = 0;
    cell_start_.assign(1, 0);
    return;
  }
  double xmin = positions[0].x(), xmax = xmin, ymin = positions[0].y(), ymax = ymin;
  for (const auto& p : positions) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
      throw std::invalid_argument("NeighbourGrid: non-finite position");
    }
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  // Keep the dense grid at most ~4 cells per point: a sparse swarm gets bigger cells (more
  // candidates per query, still exact), never a huge allocation.
  cell_ = requested_cell_;
  const double max_cells = 4.0 * static_cast<double>(n) + 16.0;
  while (((xmax - xmin) / cell_ + 1.0) * ((ymax - ymin) / cell_ + 1.0) > max_cells) cell_ *= 2.0;
  x0_ = xmin;
  y0_ = ymin;
  nx_ = static_cast<std::int64_t>(std::floor((xmax - xmin) / cell_)) + 1;
  ny_ = static_cast<std::int64_t>(std::floor((ymax - ymin) / cell_)) + 1;
  cell_start_.assign(static_cast<std::size_t>(nx_ * ny_ + 1), 0);
  for (std::int64_t i = 0; i < n; ++i) {
    const auto& p = positions[static_cast<std::size_t>(i)];
    const auto cx = std::min(nx_ - 1, static_cast<std::int64_t>((p.x() - x0_) / cell_));
    const auto cy = std::min(ny_ - 1, static_cast<std::int64_t>((p.y() - y0_) / cell_));
    const auto c = static_cast<int>(cy * nx_ + cx);
    cell_of_[static_cast<std::size_t>(i)] = c;
    ++cell_start_[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::int64_t i = 0; i < n; ++i) {  // counting sort: stable, ascending within a cell
    const auto c = static_cast<std::size_t>(cell_of_[static_cast<std::size_t>(i)]);
    sorted_[static_cast<std::size_t>(fill[c]++)] = static_cast<int>(i);
  }
}

void NeighbourGrid::query(const Eigen::Vector3d& p, double radius, std::vector<int>& out) const {
  query_unsorted(p, radius, out);
  std::sort(out.begin(), out.end());
}

void NeighbourGrid::query_unsorted(const Eigen::Vector3d& p, double radius,
                                   std::vector<int>& out) const {
  out.clear();
  if (nx_ == 0 || !std::isfinite(p.x()) || !std::isfinite(p.y())) return;
  const auto clamp_x = [&](double v) {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((v - x0_) / cell_)), 0,
                                    nx_ - 1);
  };
  const auto clamp_y = [&](double v) {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((v - y0_) / cell_)), 0,
                                    ny_ - 1);
  };
  // A point beyond the grid's box is still clamped into the edge cells: the span of cells
  // covering [p - radius, p + radius] never misses an in-range point.
  const std::int64_t cx0 = clamp_x(p.x() - radius), cx1 = clamp_x(p.x() + radius);
  const std::int64_t cy0 = clamp_y(p.y() - radius), cy1 = clamp_y(p.y() + radius);
  for (std::int64_t cy = cy0; cy <= cy1; ++cy) {
    for (std::int64_t cx = cx0; cx <= cx1; ++cx) {
      const auto c = static_cast<std::size_t>(cy * nx_ + cx);
      out.insert(out.end(), sorted_.begin() + cell_start_[c], sorted_.begin() + cell_start_[c + 1]);
    }
  }
}

}  // namespace swarm
