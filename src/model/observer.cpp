#include "frictionlab/observer.hpp"

#include <cmath>


namespace frictionlab {

const char* to_string(FrictionMode mode) {
  switch (mode) {
    case FrictionMode::slip_forward: return "slip_forward";
    case FrictionMode::stuck: return "stuck";
    case FrictionMode::slip_backward: return "slip_backward";
  }
  return "unknown";
}

std::vector<double> output_grid(double t_end_s, double dt_out_s) {
  std::vector<double> grid;
  if (dt_out_s <= 0.0) return grid;
  // Grid points are i * dt (not accumulated); a point within 1e-9 dt of the end
  // is the end, so that t_end_s appears once and exactly.
  for (long i = 0;; ++i) {
    const double t = static_cast<double>(i) * dt_out_s;
    if (t >= t_end_s - 1e-9 * dt_out_s) break;
    grid.push_back(t);
  }
  grid.push_back(t_end_s);
  return grid;
}

std::vector<double> TrajectoryRecorder::positions() const {
  std::vector<double> x;
  x.reserve(rows.size());
  for (const auto& row : rows) x.push_back(row.state.at(layout.position_index));
  return x;
}

// Rows for the whole grid at once: growing the table row by row moved every
// row at each reallocation and was most of the cost of a run on a fine grid.
void TrajectoryRecorder::begin(const StateLayout& layout) {
  this->layout = layout;
  rows.reserve(rows.size() + times_.size());
}

void TrajectoryRecorder::record(const Sample& sample) {
  rows.push_back(Row{sample.t_s, StateValues(sample.state, sample.state_size),
                  sample.velocity_m_per_s, sample.mode, sample.friction_N});
}

}  // namespace frictionlab
