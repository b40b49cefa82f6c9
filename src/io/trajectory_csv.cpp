#include <ostream>

#include "frictionlab/io.hpp"
#include "csv_number.hpp"

namespace frictionlab {

void write_trajectory_csv_header(std::ostream& out, const StateLayout& layout) {
  out << "t_s,x_m,v_m_per_s,mode,friction_N";
  for (std::size_t i = 0; i < layout.names.size(); ++i)
    if (layout.is_other_state(i)) out << ',' << layout.names[i];
  out << '\n';
}

void write_trajectory_csv_row(std::ostream& out, const StateLayout& layout, double t_s, const double* state,
                              double velocity_m_per_s, FrictionMode mode, double friction_N) {
  put_number(out, t_s);
  out << ',';
  put_number(out, state[layout.position_index]);
  out << ',';
  put_number(out, velocity_m_per_s);
  out << ',' << to_string(mode) << ',';
  put_number(out, friction_N);
  for (std::size_t i = 0; i < layout.names.size(); ++i) {
    if (!layout.is_other_state(i)) continue;
    out << ',';
    put_number(out, state[i]);
  }
  out << '\n';
}

void write_trajectory_csv(std::ostream& out, const TrajectoryRecorder& trajectory) {
  write_trajectory_csv_header(out, trajectory.layout);
  for (const auto& row : trajectory.rows)
    write_trajectory_csv_row(out, trajectory.layout, row.t_s, row.state.data(), row.velocity_m_per_s, row.mode,
                             row.friction_N);
}

}  // namespace frictionlab
