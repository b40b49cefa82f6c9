#include "frictionlab/tracking.hpp"

#include "frictionlab/stroke_stops.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace frictionlab {

TrackingMetrics tracking_metrics(const std::vector<InputSignal::Reversal>& reversals,
                                 const std::vector<ModeEvent>& events) {
  TrackingMetrics m;
  m.reversals = reversals;
  for (const ModeEvent& e : events)
    if ((e.from == FrictionMode::stuck || e.to == FrictionMode::stuck) && e.cause != StrokeStops::cause)
      ++m.stick_slip_transitions;
  for (std::size_t r = 0; r < reversals.size(); ++r) {
    const double from = reversals[r].t_s;
    const double until = r + 1 < reversals.size() ? reversals[r + 1].t_s : std::numeric_limits<double>::infinity();
    const FrictionMode wanted = reversals[r].direction > 0 ? FrictionMode::slip_forward : FrictionMode::slip_backward;
    double lost = NAN;
    for (const ModeEvent& e : events)
      if (e.t_s >= from && e.t_s < until && e.to == wanted) {
        lost = e.t_s - from;
        break;
      }
    m.lost_motion_s.push_back(lost);
  }
  return m;
}

double mean_lost_motion_s(const TrackingMetrics& m) {
  double sum = 0.0;
  long n = 0;
  for (double lost : m.lost_motion_s)
    if (std::isfinite(lost)) sum += lost, ++n;
  return n ? sum / static_cast<double>(n) : NAN;
}

double lost_motion_error_s(const TrackingMetrics& run, const TrackingMetrics& reference) {
  const std::size_t n = std::min(run.lost_motion_s.size(), reference.lost_motion_s.size());
  if (n == 0) return NAN;
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = run.lost_motion_s[i], b = reference.lost_motion_s[i];
    if (std::isnan(a) && std::isnan(b)) continue;
    worst = std::max(worst, std::isnan(a) || std::isnan(b) ? std::numeric_limits<double>::infinity() : std::abs(a - b));
  }
  return worst;
}

}  // namespace frictionlab
