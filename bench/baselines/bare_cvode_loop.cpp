// Written the way SUNDIALS' own C examples are: flat data, CVODE in normal
// mode to each output time, re-initialised at every event.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "bare_actuator.hpp"

namespace frictionlab::baseline {
namespace {

void check(int flag, const char* function) {
  if (flag < 0) throw std::runtime_error(std::string(function) + " failed with flag " + std::to_string(flag));
}

// mode: +1 slip forward, -1 slip backward, 0 stuck; stop_side: stuck on a stop.
struct Hybrid {
  const BareActuator* plant;
  int mode = 0, stop_side = 0;
  double command_m = 0.0;
  int directions[4];
  int guard_count = 0;
  int guard_kind[4];  // 0 slip stops, 1 reaches a stop, 2 breaks away forward, 3 backward, 4 kink

  double friction(const double* y, double active) const {
    return mode == 0 ? active : mode * plant->dynamic_friction_N;
  }
  void enter(int next_mode, int next_stop_side) {
    mode = next_mode, stop_side = next_stop_side, guard_count = 0;
    auto add = [&](int kind, int direction) { guard_kind[guard_count] = kind, directions[guard_count++] = direction; };
    if (mode != 0) {
      add(0, -mode);
      add(1, mode);
    } else {
      if (stop_side <= 0) add(2, +1);
      if (stop_side >= 0) add(3, -1);
    }
    add(4, 0);
    add(4, 0);
  }
  void at_rest(const double* y) {
    const double active = plant->active_force_N(y);
    if (stop_side != 0) {
      if (-active * stop_side > plant->static_friction_N) enter(-stop_side, 0);
      else enter(0, stop_side);
    } else if (std::abs(active) <= plant->static_friction_N) {
      enter(0, 0);
    } else {
      enter(active > 0.0 ? 1 : -1, 0);
    }
  }
};

int rhs(sunrealtype, N_Vector yv, N_Vector ydotv, void* data) {
  const Hybrid& h = *static_cast<Hybrid*>(data);
  const double* y = N_VGetArrayPointer(yv);
  const double active = h.plant->active_force_N(y);
  h.plant->rates(h.command_m, y, active, h.friction(y, active), N_VGetArrayPointer(ydotv));
  return 0;
}

int roots(sunrealtype, N_Vector yv, sunrealtype* g, void* data) {
  const Hybrid& h = *static_cast<Hybrid*>(data);
  const BareActuator& a = *h.plant;
  const double* y = N_VGetArrayPointer(yv);
  const double active = a.active_force_N(y);
  const double u = a.unsaturated_current_A(h.command_m, y);
  int kinks = 0;
  for (int k = 0; k < h.guard_count; ++k) {
    switch (h.guard_kind[k]) {
      case 0: g[k] = y[3]; break;
      case 1: g[k] = y[2] - h.mode * a.stroke_m; break;
      case 2: g[k] = active - a.static_friction_N; break;
      case 3: g[k] = active + a.static_friction_N; break;
      default: g[k] = kinks++ == 0 ? u - a.current_limit_A : u + a.current_limit_A;
    }
  }
  return 0;
}

}  // namespace

// (One function on purpose: the baseline is written the way SUNDIALS' own C
// examples are, as a careful engineer would write it by hand, with nothing of
// the library's structure.)
BareCvodeCounts bare_cvode_loop(const BareActuator& a, double rtol, double atol_fraction,
                                const std::vector<double>& output_times, std::vector<double>& out) {
  SUNContext ctx = nullptr;
  check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  N_Vector y = N_VNew_Serial(4, ctx), abstol = N_VNew_Serial(4, ctx);
  SUNMatrix A = SUNDenseMatrix(4, 4, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  void* mem = CVodeCreate(CV_BDF, ctx);
  double* state = N_VGetArrayPointer(y);
  for (int i = 0; i < 4; ++i) state[i] = 0.0, NV_Ith_S(abstol, i) = atol_fraction * a.scales[i];

  Hybrid h;
  h.plant = &a;
  h.at_rest(state);
  BareCvodeCounts counts;
  double t = 0.0;
  auto add_counts = [&] {
    long s = 0, f = 0, fl = 0, g = 0;
    check(CVodeGetNumSteps(mem, &s), "CVodeGetNumSteps");
    check(CVodeGetNumRhsEvals(mem, &f), "CVodeGetNumRhsEvals");
    check(CVodeGetNumLinRhsEvals(mem, &fl), "CVodeGetNumLinRhsEvals");
    check(CVodeGetNumGEvals(mem, &g), "CVodeGetNumGEvals");
    counts.steps += s, counts.rhs_evals += f + fl, counts.root_evals += g;
  };
  auto restart = [&](bool first) {
    if (first) {
      check(CVodeInit(mem, rhs, t, y), "CVodeInit");
      check(CVodeSVtolerances(mem, rtol, abstol), "CVodeSVtolerances");
      check(CVodeSetUserData(mem, &h), "CVodeSetUserData");
      check(CVodeSetLinearSolver(mem, LS, A), "CVodeSetLinearSolver");
      check(CVodeSetMaxNumSteps(mem, 200000), "CVodeSetMaxNumSteps");
      check(CVodeSetMaxErrTestFails(mem, 50), "CVodeSetMaxErrTestFails");
      check(CVodeSetMaxConvFails(mem, 50), "CVodeSetMaxConvFails");
      check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
    } else {
      add_counts();
      check(CVodeReInit(mem, t, y), "CVodeReInit");
    }
    check(CVodeRootInit(mem, h.guard_count, roots), "CVodeRootInit");
    check(CVodeSetRootDirection(mem, h.directions), "CVodeSetRootDirection");
    check(CVodeSetStopTime(mem, t < a.step_time_s ? a.step_time_s : a.t_end_s), "CVodeSetStopTime");
  };
  restart(true);

  out.clear();
  for (double tout : output_times) {
    // (An output within round-off of a restart is that restart's time: CVODE
    // refuses a tout too close to its initial time.)
    while (t < tout - 1e-12) {
      const int flag = CVode(mem, tout, y, &t, CV_NORMAL);
      check(flag, "CVode");
      if (flag == CV_TSTOP_RETURN && t < a.t_end_s) {
        h.command_m = a.step_m;  // the command step
        restart(false);
      } else if (flag == CV_ROOT_RETURN) {
        int found[4] = {0, 0, 0, 0};
        check(CVodeGetRootInfo(mem, found), "CVodeGetRootInfo");
        int fired = -1;  // a stop over a speed zero over a break-away over a kink
        const int priority[5] = {2, 3, 1, 1, 0};
        for (int k = 0; k < h.guard_count; ++k)
          if (found[k] != 0 && (fired < 0 || priority[h.guard_kind[k]] > priority[h.guard_kind[fired]])) fired = k;
        const int kind = h.guard_kind[fired];
        if (kind == 0) {
          state[3] = 0.0;
          h.stop_side = 0;
          h.at_rest(state);
          ++counts.events;
        } else if (kind == 1) {
          state[2] = h.mode * a.stroke_m, state[3] = 0.0;
          h.stop_side = h.mode;
          h.at_rest(state);
          ++counts.events;
        } else if (kind == 2 || kind == 3) {
          h.enter(kind == 2 ? 1 : -1, 0);
          ++counts.events;
        }
        restart(false);
      } else if (flag == CV_TSTOP_RETURN) {
        break;  // t_end_s
      }
    }
    out.push_back(t);
    out.insert(out.end(), state, state + 4);
  }
  add_counts();
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(abstol);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return counts;
}

}  // namespace frictionlab::baseline
