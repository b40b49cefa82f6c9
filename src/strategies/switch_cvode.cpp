// switch-cvode: Leine's switch model (Leine, van Campen, de Kraker and van den
// Steen, Nonlinear Dynamics 16, 1998) on CVODE. The slip speed s = v - v_surface
// and the active force FA split the state space into three smooth regions,
// each an ODE of its own, with root finding on their boundaries:
//   slip        |s| > eta:                 FF = FDJ sgn(s)
//   stick       |s| <= eta, |FA| <= FSJ:   FF = FA + M s / tau (the contact
//               holds FA and its residual speed decays, s' = -s / tau)
//   transition  |s| <= eta, |FA| > FSJ:    FF = FSJ sgn(FA) (breaking loose)
// with tau = M eta / FSJ, the time the static force takes to stop a band-edge
// speed. The band eta (switch_band_m_per_s) is the method's knob: a contact
// that slows below it sticks, up to eta early.
#include <cmath>

#include "event_loop.hpp"
#include "frictionlab/stroke_stops.hpp"
#include "frictionlab/parameters.hpp"

namespace frictionlab {
namespace {

enum class Region { slip_forward, slip_backward, stick, transition };

class SwitchModel : public HybridProblem {
 public:
  SwitchModel(const FrictionSystem& system, double band)
      : system_(system),
        coulomb_(system.friction()),
        band_(band),
        tau_(system.mass_kg() * band / std::max(system.friction().static_N, 1e-300)),
        stops_(system),
        iv_(system.velocity_index()) {}

  std::size_t size() const override { return system_.state_size(); }
  void rhs(double t, const double* y, double* dydt) override { system_.rates(at(t), y, friction(t, y), dydt); }

  void set_input_segment(int segment) override { segment_ = segment; }
  void start(double t, double* y) override {
    system_.initial_state(y);
    const double s = slip(y);
    if (s > band_) enter(Region::slip_forward, 0);
    else if (s < -band_) enter(Region::slip_backward, 0);
    else enter(at_rest(t, y, stop_side_of(y)), stop_side_of(y));
  }
  const std::vector<int>& guard_directions() const override { return directions_; }
  int guard_priority(std::size_t k) const override { return guards_.at(k).priority; }

  void roots(double t, const double* y, double* g) override {
    const double active = system_.active_force_N(at(t), y);
    for (std::size_t k = 0; k < guards_.size(); ++k) {
      switch (guards_[k].kind) {
        case Kind::band: g[k] = slip(y) - guards_[k].sign * band_; break;
        case Kind::force: g[k] = active - guards_[k].sign * coulomb_.static_N; break;
        case Kind::stop: g[k] = stops_.reach_guard(guards_[k].sign, y); break;
        case Kind::kink: break;
      }
    }
    if (kinks_ > 0) system_.kink_values(at(t), y, friction(t, y), g + guards_.size() - kinks_);
  }

  Jump fire(std::size_t index, double t, double* y) override {
    const Guard guard = guards_.at(index);
    const FrictionMode before = view(t, y).mode;
    Region next = region_;
    int side = 0;
    const char* cause = "kink";
    switch (guard.kind) {
      case Kind::band:
        if (region_ == Region::transition) {
          next = guard.sign > 0 ? Region::slip_forward : Region::slip_backward;  // out of the band
        } else {
          next = at_rest(t, y, 0);  // slowed into the band
          cause = "velocity_zero";
        }
        break;
      case Kind::force:
        // stick -> transition when |FA| rises past FSJ; transition -> stick when it falls back.
        next = region_ == Region::stick ? Region::transition : Region::stick;
        if (next == Region::transition) cause = "breakaway";
        break;
      case Kind::stop:
        stops_.land(guard.sign, at(t), y);
        side = guard.sign;
        next = at_rest(t, y, side);
        cause = StrokeStops::cause;
        break;
      case Kind::kink: break;
    }
    if (next == region_ && side == stop_side_ && guard.kind == Kind::kink) return {false, false, {t, before, before, cause}};
    enter(next, side);
    const FrictionMode after = view(t, y).mode;
    return {true, after != before, {t, before, after, cause}};
  }

  View view(double t, const double* y) const override {
    FrictionMode mode = FrictionMode::stuck;
    if (region_ == Region::slip_forward) mode = FrictionMode::slip_forward;
    if (region_ == Region::slip_backward) mode = FrictionMode::slip_backward;
    if (region_ == Region::transition) mode = slip_mode_for(system_.active_force_N(at(t), y));
    return {y[iv_], mode, friction(t, y)};
  }
  std::string configuration_name() const override {
    switch (region_) {
      case Region::slip_forward: return "slip forward";
      case Region::slip_backward: return "slip backward";
      case Region::stick: return stop_side_ ? "stick at a stop" : "stick";
      case Region::transition: return "transition";
    }
    return "";
  }

 private:
  enum class Kind { band, force, stop, kink };
  struct Guard {
    Kind kind;
    int direction, sign, priority;
  };

  Instant at(double t) const { return {t, segment_}; }
  double slip(const double* y) const { return y[iv_] - system_.surface_velocity_m_per_s(); }
  int stop_side_of(const double* y) const { return stops_.side_of(y); }

  double friction(double t, const double* y) const {
    switch (region_) {
      case Region::slip_forward: return coulomb_.dynamic_N;
      case Region::slip_backward: return -coulomb_.dynamic_N;
      case Region::stick: return system_.active_force_N(at(t), y) + system_.mass_kg() * slip(y) / tau_;
      case Region::transition: return coulomb_.static_N * sgn(system_.active_force_N(at(t), y));
    }
    return 0.0;
  }

  // Inside the band: stick if the contact holds FA (or a stop takes it), else transition.
  Region at_rest(double t, const double* y, int stop_side) const {
    return coulomb_.holds_at_rest(system_.active_force_N(at(t), y), stop_side) ? Region::stick : Region::transition;
  }

  void enter(Region region, int stop_side) {
    region_ = region;
    stop_side_ = stop_side;
    guards_.clear();
    switch (region) {
      case Region::slip_forward:
        guards_.push_back({Kind::band, -1, +1, 2});
        if (stops_.exist()) guards_.push_back({Kind::stop, +1, +1, 3});
        break;
      case Region::slip_backward:
        guards_.push_back({Kind::band, +1, -1, 2});
        if (stops_.exist()) guards_.push_back({Kind::stop, -1, -1, 3});
        break;
      case Region::stick:
        if (stop_side <= 0) guards_.push_back({Kind::force, +1, +1, 1});
        if (stop_side >= 0) guards_.push_back({Kind::force, -1, -1, 1});
        break;
      case Region::transition:
        guards_.push_back({Kind::band, +1, +1, 2});
        guards_.push_back({Kind::band, -1, -1, 2});
        guards_.push_back({Kind::force, -1, +1, 1});  // FA - FSJ falls back (pushing forward)
        guards_.push_back({Kind::force, +1, -1, 1});  // FA + FSJ rises back (pushing backward)
        if (stops_.exist()) {
          guards_.push_back({Kind::stop, +1, +1, 3});
          guards_.push_back({Kind::stop, -1, -1, 3});
        }
        break;
    }
    kinks_ = system_.kink_count();
    for (std::size_t k = 0; k < kinks_; ++k) guards_.push_back({Kind::kink, 0, 0, 0});
    directions_.clear();
    for (const Guard& g : guards_) directions_.push_back(g.direction);
  }

  const FrictionSystem& system_;
  CoulombFriction coulomb_;
  double band_, tau_;
  StrokeStops stops_;
  std::size_t iv_;
  Region region_ = Region::stick;
  int stop_side_ = 0;
  std::vector<Guard> guards_;
  std::vector<int> directions_;
  std::size_t kinks_ = 0;
  int segment_ = 0;
};

class SwitchCvode : public Strategy {
 public:
  explicit SwitchCvode(const StrategySettings& settings) : settings_(settings) {}
  std::string name() const override { return "switch-cvode"; }
  RunResult run(const FrictionSystem& system, Observer& observer) const override {
    require_speed_state(system, name());
    SwitchModel problem(system, settings_.method_parameter("switch_band_m_per_s"));
    const IntegratorSettings integration = integrator_settings(settings_, system.state_scales());
    return run_event_driven(
        problem, horizon_of(system), system.state_layout(),
        [&](IntegrableProblem& p) { return make_cvode_integrator(p, integration); }, settings_, observer);
  }

 private:
  StrategySettings settings_;
};

}  // namespace

std::unique_ptr<Strategy> make_switch_cvode(const StrategySettings& settings) {
  return std::make_unique<SwitchCvode>(settings);
}

}  // namespace frictionlab
