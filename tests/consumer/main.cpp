// Runs the Figure 3 step at 1 kg with event-cvode through the installed
// library and checks it settles at the friction's static error FDJ / K.
#include <cmath>
#include <cstdio>

#include "frictionlab/actuator.hpp"
#include "frictionlab/observer.hpp"
#include "frictionlab/strategy.hpp"

int main() {
  const frictionlab::ActuatorParameters p;  // the defaults
  const frictionlab::Actuator actuator(p, frictionlab::JackModel::second_order);
  frictionlab::StrategySettings settings;
  settings.rtol = settings.atol = 1e-10;
  const auto strategy = frictionlab::make_strategy("event-cvode", settings);
  frictionlab::TrajectoryRecorder recorder(frictionlab::output_grid(actuator.t_end_s(), 1e-3));
  strategy->run(actuator, recorder);
  const double final_x = recorder.positions().back();
  std::printf("final x = %.12f m after %zu samples and %zu events\n", final_x, recorder.rows.size(),
              recorder.events.size());
  // K = A GQ Ksv Kp / GP = 2.1e6 N/m, FDJ = 600 N: the creep ends 0.2857 mm short.
  return std::abs(p.command_step_m - final_x - 600.0 / 2.1e6) < 1e-6 ? 0 : 1;
}
