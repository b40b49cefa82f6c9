#include "event_loop.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>

#include "frictionlab/friction.hpp"
#include "frictionlab/solver_error.hpp"

namespace frictionlab {
namespace {

class ChatterGuard {
 public:
  ChatterGuard(long max_events, double window_s) : max_(max_events), window_(window_s) {}
  // steps: the integrator's steps since the previous event.
  void note(double t, const std::string& entering, long steps) {
    times_.push_back(t);
    steps_.push_back(steps);
    while (!times_.empty() && times_.front() < t - window_) times_.pop_front(), steps_.pop_front();
    if (static_cast<long>(times_.size()) > max_) {
      std::ostringstream s;
      s.precision(9);
      s << "chattering/Zeno: more than " << max_ << " events within " << window_ << " s, at t = " << t
        << " s entering " << entering << "; " << diagnosis() << " (raise --max-events or --event-window-s to allow it)";
      throw SolverError(s.str(), SolverError::Kind::chattering);
    }
  }

  // Which it saw, from the events in the window: a Zeno point has their
  // spacing collapse (each interval a fraction of the one before, towards an
  // accumulation point); a numerical chatter has them come within a step or
  // two of each other, so the integration makes no progress between them;
  // genuine hunting, a limit cycle through stick-slip, integrates the motion
  // between events (many steps) with a spacing set by the physics.
  std::string diagnosis() const {
    std::vector<double> gaps;
    for (std::size_t i = 1; i < times_.size(); ++i) gaps.push_back(times_[i] - times_[i - 1]);
    std::ostringstream s;
    s.precision(3);
    if (gaps.size() < 2) return "too few events to tell hunting from a Zeno point";
    const std::size_t quarter = std::max<std::size_t>(1, gaps.size() / 4);
    double early = 0.0, late = 0.0;
    for (std::size_t i = 0; i < quarter; ++i) early += gaps[i], late += gaps[gaps.size() - 1 - i];
    if (late < 0.1 * early) {
      const double last = gaps.back(), before = gaps[gaps.size() - 2];
      s << "a Zeno point: the event spacing collapsed from " << early / quarter << " s to " << late / quarter << " s";
      // Where they accumulate: the geometric series of the last two gaps, or,
      // once the gaps are down to round-off, where the events pile up.
      const double ratio = before > 0.0 ? last / before : 1.0;
      s.precision(9);
      s << ", converging on t = " << (ratio < 1.0 ? times_.back() + last * ratio / (1.0 - ratio) : times_.back())
        << " s";
      return s.str();
    }
    auto median = [](std::vector<double> values) {
      std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2), values.end());
      return values[values.size() / 2];
    };
    const double spacing = median(gaps);
    const double steps = median(std::vector<double>(steps_.begin() + 1, steps_.end()));
    if (steps <= 2.0) {
      s << "a numerical chatter: the events come " << steps << " integrator steps apart (median), about " << spacing
        << " s, so the solution makes no progress between them";
      return s.str();
    }
    s << "hunting: the events keep a spacing of about " << spacing << " s, " << steps
      << " integrator steps apart (medians), a sustained switching of the physics, not a numerical Zeno loop";
    return s.str();
  }

 private:
  long max_;
  double window_;
  std::deque<double> times_;
  std::deque<long> steps_;
};

// The first time not before t in the sorted [first, last): searched by
// doubling from first, then bisection, since a step usually holds the next few
// dozen of a grid's points (a scan cost 5 instructions a point on Figure 3's
// grid, a bisection over the whole grid 13 probes a step).
std::vector<double>::const_iterator first_not_before(std::vector<double>::const_iterator first,
                                                     std::vector<double>::const_iterator last, double t) {
  std::ptrdiff_t below = 0, span = 1;  // first[below] < t throughout
  const std::ptrdiff_t size = last - first;
  if (size == 0 || !(first[0] < t)) return first;
  while (span < size && first[span] < t) below = span, span *= 2;
  return std::lower_bound(first + below + 1, first + std::min(span, size), t);
}

// What the integrator sees of the problem: everything as it is, except that
// armed guards (exactly zero where the configuration started, see
// event_loop.hpp) are parked on their quiet side.
class ArmedRoots : public IntegrableProblem {
 public:
  explicit ArmedRoots(HybridProblem& problem) : p_(problem) {}

  std::size_t size() const override { return p_.size(); }
  void rhs(double t, const double* y, double* dydt) override { p_.rhs(t, y, dydt); }
  void residual(double t, const double* y, const double* yp, double* r) override { p_.residual(t, y, yp, r); }
  void differential_mask(double* id) const override { p_.differential_mask(id); }
  bool has_iteration_matrix() const override { return p_.has_iteration_matrix(); }
  bool iteration_matrix(double t, const double* y, double cj, double* matrix) override {
    return p_.iteration_matrix(t, y, cj, matrix);
  }
  std::size_t root_count() const override { return p_.root_count(); }
  void roots(double t, const double* y, double* g) override {
    p_.roots(t, y, g);
    if (!any_armed_) return;
    const std::vector<int>& directions = p_.guard_directions();
    for (std::size_t k = 0; k < armed_.size(); ++k)
      if (armed_[k]) g[k] = -directions[k];
  }

  // Arms the directed guards whose true value g is exactly zero.
  void arm(const double* g) {
    const std::vector<int>& directions = p_.guard_directions();
    armed_.assign(directions.size(), 0);
    any_armed_ = false;
    for (std::size_t k = 0; k < directions.size(); ++k)
      if (directions[k] != 0 && g[k] == 0.0) armed_[k] = 1, any_armed_ = true;
  }
  bool any_armed() const { return any_armed_; }
  bool armed(std::size_t k) const { return armed_[k] != 0; }
  void disarm(std::size_t k) {
    armed_[k] = 0;
    any_armed_ = std::find(armed_.begin(), armed_.end(), 1) != armed_.end();
  }

 private:
  HybridProblem& p_;
  std::vector<char> armed_;
  bool any_armed_ = false;
};

}  // namespace

Horizon horizon_of(const FrictionSystem& system) {
  return {system.t_end_s(), system.input_discontinuities_s()};
}

IntegratorSettings integrator_settings(const StrategySettings& settings, std::vector<double> scales) {
  IntegratorSettings s;
  s.rtol = settings.rtol;
  s.atol_fraction = settings.atol;
  s.scales = std::move(scales);
  s.max_steps = settings.max_steps;
  s.analytic_jacobian = settings.analytic_jacobian;
  return s;
}

RunResult run_event_driven(HybridProblem& problem, const Horizon& horizon, const StateLayout& layout,
                           const IntegratorFactory& make_integrator, const StrategySettings& settings,
                           Observer& observer) {
  const std::size_t n = problem.size();
  const double t_end = horizon.t_end_s;
  std::vector<double> discontinuities = horizon.input_discontinuities_s;
  std::sort(discontinuities.begin(), discontinuities.end());
  auto segment_at = [&](double t) {
    return static_cast<int>(std::upper_bound(discontinuities.begin(), discontinuities.end(), t) -
                            discontinuities.begin());
  };
  auto next_stop_after = [&](double t) {
    auto next = std::upper_bound(discontinuities.begin(), discontinuities.end(), t);
    return next != discontinuities.end() && *next < t_end ? *next : t_end;
  };

  ArmedRoots integrated(problem);
  const std::unique_ptr<Integrator> integrator = make_integrator(integrated);

  std::vector<double> y(n), y_event(n), y_probe(n), g, g_probe, g_start, g_end, g_mid;
  std::vector<double> grid_states;  // a step's samples
  std::vector<HybridProblem::View> grid_contacts;
  double t = 0.0;
  int segment = segment_at(t);
  problem.set_input_segment(segment);
  problem.start(t, y.data());
  double stop_time = next_stop_after(t);

  const std::vector<double>& wanted = observer.output_times();
  const bool every_step = wanted.empty();
  std::size_t next_output = 0;
  auto record = [&](double at_t, const double* state) {
    const HybridProblem::View v = problem.view(at_t, state);
    observer.record({at_t, state, n, v.velocity_m_per_s, v.mode, v.friction_N});
  };

  observer.begin(layout);
  RunResult result;
  ChatterGuard chatter(settings.max_events, settings.event_window_s);
  long restarts = 0, loop_root_evals = 0, steps_without_output = 0, total_steps = 0, steps_since_event = 0;

  auto true_guards = [&](double at_t, const double* state, std::vector<double>& out) {
    out.resize(problem.root_count());
    problem.roots(at_t, state, out.data());
    ++loop_root_evals;
  };
  bool any_directed = false;  // a guard with a firing direction exists in this segment (kinks have none)
  auto restart = [&] {
    problem.set_input_segment(segment);
    integrator->restart(t, y.data(), problem.guard_directions(), stop_time);
    true_guards(t, integrator->state(), g);
    integrated.arm(g.data());
    g_start = g;
    const std::vector<int>& directions = problem.guard_directions();
    any_directed = std::any_of(directions.begin(), directions.end(), [](int d) { return d != 0; });
    steps_without_output = 0;
  };
  restart();
  if (every_step) record(t, y.data());
  for (; next_output < wanted.size() && wanted[next_output] <= t; ++next_output) record(t, y.data());

  // An event closer than this to the stop time is taken as happening at it: a
  // solver cannot restart on an interval of zero length.
  auto at_stop_time = [&] { return stop_time - t <= 1e-12 * std::max(1.0, std::abs(stop_time)); };
  for (;;) {
    if (at_stop_time()) {
      // The stop time: an input discontinuity or the end of the run.
      for (; next_output < wanted.size() && wanted[next_output] <= stop_time; ++next_output) record(stop_time, y.data());
      if (stop_time >= t_end) break;
      t = stop_time;
      segment = segment_at(t);
      stop_time = next_stop_after(t);
      restart();
      ++restarts;
      continue;
    }

    const double t_previous = t;
    double t_step = t;
    // (An output within round-off of t, left by an event just before it, is no
    // size for a first step: CVODE would refuse it as too close.)
    std::size_t ahead = next_output;
    while (ahead < wanted.size() && wanted[ahead] - t <= 1e-12 * std::max(1.0, std::abs(t))) ++ahead;
    const double next_wanted = every_step || ahead >= wanted.size() ? stop_time : std::min(wanted[ahead], stop_time);
    const Integrator::Stop stop = integrator->step(next_wanted, t_step);
    if (++steps_without_output > settings.max_steps) throw integrator->too_much_work(settings.max_steps, t_step);
    // The whole run's work is bounded too: restarts (a kink crossed again and
    // again) reset the count above.
    ++steps_since_event;
    if (static_cast<double>(++total_steps) > settings.max_work_steps) {
      std::ostringstream s;
      s.precision(9);
      s << "more than --max-work-steps = " << settings.max_work_steps << " internal steps over the run, at t = "
        << t_step << " s (" << restarts << " restarts so far; raise --max-work-steps to allow it)";
      throw SolverError(s.str());
    }
    // The samples this step will take: the grid's points up to its end and
    // the midpoint guard read (reused below unless an event cuts the step).
    const auto grid_left = wanted.begin() + static_cast<long>(next_output);
    auto before_step_end = first_not_before(grid_left, wanted.end(), t_step);
    auto through_step_end = before_step_end;
    while (through_step_end != wanted.end() && *through_step_end == t_step) ++through_step_end;
    integrator->expect_samples(static_cast<std::size_t>(through_step_end - grid_left) + (any_directed ? 1 : 0));

    // Which guard fires first in this step, if any: an armed guard leaving
    // zero in its firing direction, or a root the integrator located.
    long fired = -1;
    double t_event = t_step;
    bool end_read = false;  // g holds the guards at t_step
    const std::vector<int>& directions = problem.guard_directions();
    // Guard k, quiet at `quiet` and firing at `firing` within this step, fires
    // at the first instant it shows its firing sign (bisection on the
    // interpolant); the earliest such guard wins, ties by priority.
    auto fire_first_crossing = [&](std::size_t k, double quiet, double firing) {
      for (int i = 0; i < 200; ++i) {
        const double probe = 0.5 * (quiet + firing);
        if (!(probe > quiet && probe < firing)) break;
        integrator->interpolate(probe, y_probe.data());
        true_guards(probe, y_probe.data(), g_probe);
        (sgn(g_probe[k]) == directions[k] ? firing : quiet) = probe;
      }
      if (fired < 0 || firing < t_event ||
          (firing == t_event && problem.guard_priority(k) > problem.guard_priority(static_cast<std::size_t>(fired)))) {
        fired = static_cast<long>(k);
        t_event = firing;
      }
    };
    if (integrated.any_armed()) {
      true_guards(t_step, integrator->state(), g);
      end_read = true;
      for (std::size_t k = 0; k < g.size(); ++k) {
        if (!integrated.armed(k) || g[k] == 0.0) continue;
        if (sgn(g[k]) != directions[k]) {
          integrated.disarm(k);  // left zero on its quiet side: SUNDIALS watches it from here
          continue;
        }
        fire_first_crossing(k, t_previous, t_step);
      }
      if (fired >= 0) integrator->interpolate(t_event, y_event.data());
    }
    // A guard that crosses zero and comes back within one step changes no sign
    // between the step's ends, so root finding never sees it: a force that
    // exceeds FSJ for less than a step leaves the contact stuck (measured: the
    // chirp on 1e9 Pa oil at 1 kg, FA above FSJ by 0.026 N for 86 us, missed
    // by CVODE at rtol 1e-8 to 1e-10). So every directed guard is also read at
    // the step's midpoint; one quiet at both ends but firing there fires at the
    // first instant it does, located by bisection as an armed guard is.
    //
    // A guard that touches its firing side for a small part of a step can be
    // quiet at the midpoint too (a break-away that grazes FSJ: the chirp's,
    // above by 0.026 N for 86 us, missed by ARKODE's millisecond steps at
    // rtol 1e-6 and 1e-8). Where the three readings of a guard curve towards
    // its firing side, the parabola through them peaks inside the step, and
    // the guard is read there too: a smooth peak shorter than the step is
    // found where the step is short against the guard's own time scale.
    if (fired < 0 && stop != Integrator::Stop::root && any_directed) {
      if (end_read) g_end = g;
      else true_guards(t_step, integrator->state(), g_end);
      const double half = 0.5 * (t_step - t_previous), mid = t_previous + half;
      integrator->interpolate(mid, y_probe.data());
      true_guards(mid, y_probe.data(), g_mid);
      for (std::size_t k = 0; k < g_mid.size(); ++k) {
        const int d = directions[k];
        if (d == 0 || integrated.armed(k) || sgn(g_start[k]) == d || sgn(g_end[k]) == d) continue;
        if (sgn(g_mid[k]) == d) {
          fire_first_crossing(k, t_previous, mid);
          continue;
        }
        // d g towards firing, at t = mid + u half, u = -1, 0, 1: a u^2 + b u + c.
        const double a = 0.5 * d * (g_start[k] + g_end[k]) - d * g_mid[k], b = 0.5 * d * (g_end[k] - g_start[k]);
        if (!(a < 0.0)) continue;
        const double u = -b / (2.0 * a);
        if (!(std::abs(u) < 1.0)) continue;
        const double peak = mid + u * half;
        if (!(peak > t_previous && peak < t_step)) continue;
        integrator->interpolate(peak, y_probe.data());
        true_guards(peak, y_probe.data(), g_probe);
        if (sgn(g_probe[k]) == d) fire_first_crossing(k, t_previous, peak);
      }
      if (fired >= 0) integrator->interpolate(t_event, y_event.data());
      g_start = g_end;
    }
    if (fired < 0 && stop == Integrator::Stop::root) {
      const std::vector<std::size_t> found = integrator->roots_found();
      if (found.empty()) throw SolverError("root return without a root at t = " + std::to_string(t_step));
      fired = static_cast<long>(found.front());
      for (std::size_t k : found)
        if (problem.guard_priority(k) > problem.guard_priority(static_cast<std::size_t>(fired))) fired = static_cast<long>(k);
      std::copy(integrator->state(), integrator->state() + n, y_event.begin());
    }
    const double t_reached = fired >= 0 ? t_event : t_step;
    const double* state_reached = fired >= 0 ? y_event.data() : integrator->state();

    // The output grid from the integrator's interpolant, the step's points
    // asked in one call; a sample exactly at an event is its left limit.
    auto inside = before_step_end, reached = through_step_end;
    if (fired >= 0) {  // the step ends at the event: scanned again up to it
      for (inside = grid_left; inside != wanted.end() && *inside < t_reached;) ++inside;
      for (reached = inside; reached != wanted.end() && *reached == t_reached;) ++reached;
    }
    if (inside > grid_left) {
      const auto count = static_cast<std::size_t>(inside - grid_left);
      // Grown, never shrunk: resizing down and up again zero-filled the rows
      // each time (9 instructions a sample on Figure 3's grid).
      if (grid_states.size() < count * n) grid_states.resize(count * n);
      if (grid_contacts.size() < count) grid_contacts.resize(count);
      integrator->interpolate_many(&*grid_left, count, n, grid_states.data());
      problem.view_block(&*grid_left, grid_states.data(), count, grid_contacts.data());
      observer.record_block({count, n, &*grid_left, grid_states.data(), grid_contacts.data()});
    }
    for (auto at = inside; at < reached; ++at) record(t_reached, state_reached);
    if (reached > grid_left) steps_without_output = 0;
    next_output = static_cast<std::size_t>(reached - wanted.begin());
    if (every_step) record(t_reached, state_reached), steps_without_output = 0;
    std::copy(state_reached, state_reached + n, y.begin());
    t = t_reached;
    if (fired < 0) continue;

    const HybridProblem::Jump jump = problem.fire(static_cast<std::size_t>(fired), t, y.data());
    if (jump.logged) {
      observer.on_event(jump.event);
      ++result.stats.events;
    }
    // Every guard that fires counts, kinks included: a kink crossed at a Zeno
    // rate stalls a run as surely as a mode that chatters.
    chatter.note(t, problem.configuration_name(), steps_since_event);
    steps_since_event = 0;
    if (!at_stop_time()) {
      restart();
      ++restarts;
    }
  }

  const long events = result.stats.events;
  result.stats = integrator->counters();
  result.stats.events = events;
  result.stats.restarts = restarts;
  result.stats.root_evals += loop_root_evals;
  result.final_state = y;
  const HybridProblem::View last = problem.view(t, y.data());
  result.final_mode = last.mode;
  result.final_velocity_m_per_s = last.velocity_m_per_s;
  return result;
}

}  // namespace frictionlab
