// What a tracking run did at the command's reversals: how often the contact
// stuck and slipped, and the lost motion at each reversal (from the command
// reversing to the jack breaking away in the new direction).
#pragma once

#include <vector>

#include "frictionlab/inputs.hpp"
#include "frictionlab/observer.hpp"

namespace frictionlab {

struct TrackingMetrics {
  // Mode changes into or out of stuck, stops at an end of stroke excluded.
  long stick_slip_transitions = 0;
  std::vector<InputSignal::Reversal> reversals;
  // One per reversal: the time from it to the first entry into slip in the
  // new direction before the next reversal; NaN when the jack never moved
  // (the whole half-cycle in the dead band).
  std::vector<double> lost_motion_s;
};

TrackingMetrics tracking_metrics(const std::vector<InputSignal::Reversal>& reversals,
                                 const std::vector<ModeEvent>& events);

// The mean of the finite lost motions (NaN when none), and the largest
// difference to a reference's: infinite where one moved and the other did not.
double mean_lost_motion_s(const TrackingMetrics& m);
double lost_motion_error_s(const TrackingMetrics& run, const TrackingMetrics& reference);

}  // namespace frictionlab
