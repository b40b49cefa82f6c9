#include <optional>

#include <arkode/arkode_arkstep.h>

#include "integrator.hpp"
#include "sundials_integrator.hpp"
#include "sundials_support.hpp"

namespace frictionlab {
namespace {

using sundials::check;
using sundials::Package;

PackageCalls arkode_calls() {
  using C = SundialsCounts;
  return {Package::arkode, "ARKStepEvolve", ARK_TOO_MUCH_WORK, ARKStepGetDky, "ARKStepGetDky", ARKStepGetRootInfo,
          "ARKStepGetRootInfo",
          nullptr, nullptr, nullptr, nullptr,  // its interpolant's degree is not reported: every sample asks ARKStepGetDky
          {{ARKStepGetNumSteps, "ARKStepGetNumSteps", &C::steps},
           // The whole right-hand side is treated implicitly: its evaluations are fi's.
           {[](void* m, long* n) { long explicit_evals = 0; return ARKStepGetNumRhsEvals(m, &explicit_evals, n); },
            "ARKStepGetNumRhsEvals", &C::rhs_evals},
           {ARKStepGetNumLinRhsEvals, "ARKStepGetNumLinRhsEvals", &C::rhs_evals_jacobian},
           {ARKStepGetNumJacEvals, "ARKStepGetNumJacEvals", &C::jacobian_evals},
           {ARKStepGetNumNonlinSolvIters, "ARKStepGetNumNonlinSolvIters", &C::nonlinear_iterations},
           {ARKStepGetNumGEvals, "ARKStepGetNumGEvals", &C::root_evals},
           {ARKStepGetNumErrTestFails, "ARKStepGetNumErrTestFails", &C::error_test_failures}}};
}

// ARKStep with the whole right-hand side implicit, integrated by a stiffly
// accurate, L-stable DIRK (ARK4(3)6L[2]SA's implicit table, order 4): a
// one-step method, so a restart needs no order ramp.
class ArkodeIntegrator : public SundialsIntegrator {
 public:
  ArkodeIntegrator(IntegrableProblem& problem, const IntegratorSettings& settings)
      : SundialsIntegrator(problem, settings, arkode_calls()),
        n_(problem.size()),
        y_(n_, context_),
        abstol_(n_, context_),
        matrix_(n_, context_),
        solver_(y_, matrix_, context_),
        rtol_(settings.rtol),
        max_steps_(settings.max_steps),
        max_error_test_failures_(settings.max_error_test_failures),
        max_convergence_failures_(settings.max_convergence_failures) {
    absolute_tolerances(settings, abstol_);
  }

  void restart(double t, const double* y, const std::vector<int>& directions, double stop_time) override {
    for (std::size_t i = 0; i < n_; ++i) y_.data()[i] = y[i];
    if (!memory_) {
      memory_.emplace(ARKStepCreate(nullptr, ode_rhs, t, y_, context_), ARKStepFree);
      void* mem = memory();
      check(ARKStepSetTableNum(mem, ARKODE_ARK436L2SA_DIRK_6_3_4, ARKODE_ERK_NONE), "ARKStepSetTableNum", Package::arkode, t);
      check(ARKStepSVtolerances(mem, rtol_, abstol_), "ARKStepSVtolerances", Package::arkode, t);
      // The output grid and root finding read the dense output: Lagrange
      // interpolation through recent step values, which ARKODE recommends for
      // stiff problems (its default Hermite interpolant lost 2e-7 m between
      // the long steps of a creeping 0.1 kg jack at rtol 1e-10).
      check(ARKStepSetInterpolantType(mem, ARK_INTERP_LAGRANGE), "ARKStepSetInterpolantType", Package::arkode, t);
      check(ARKStepSetUserData(mem, &data_), "ARKStepSetUserData", Package::arkode, t);
      check(ARKStepSetErrHandlerFn(mem, sundials::capture_error, &data_.solver_message), "ARKStepSetErrHandlerFn", Package::arkode, t);
      check(ARKStepSetLinearSolver(mem, solver_, matrix_), "ARKStepSetLinearSolver", Package::arkode, t);
      check(ARKStepSetMaxNumSteps(mem, max_steps_), "ARKStepSetMaxNumSteps", Package::arkode, t);
      check(ARKStepSetMaxErrTestFails(mem, max_error_test_failures_), "ARKStepSetMaxErrTestFails", Package::arkode, t);
      check(ARKStepSetMaxConvFails(mem, max_convergence_failures_), "ARKStepSetMaxConvFails", Package::arkode, t);
    } else {
      carry_counters();
      check(ARKStepReInit(memory(), nullptr, ode_rhs, t, y_), "ARKStepReInit", Package::arkode, t);
    }
    void* mem = memory();
    directions_ = directions;
    check(ARKStepRootInit(mem, static_cast<int>(directions_.size()), ode_roots), "ARKStepRootInit", Package::arkode, t);
    if (!directions_.empty()) {
      // (ARKODE keeps this setting in its root memory, which RootInit makes.)
      check(ARKStepSetNoInactiveRootWarn(mem), "ARKStepSetNoInactiveRootWarn", Package::arkode, t);
      check(ARKStepSetRootDirection(mem, directions_.data()), "ARKStepSetRootDirection", Package::arkode, t);
    }
    check(ARKStepSetStopTime(mem, stop_time), "ARKStepSetStopTime", Package::arkode, t);
    t_ = t;
  }

  Stop step(double next_output, double& t_reached) override {
    const int flag = ARKStepEvolve(memory(), next_output, y_, &t_, ARK_ONE_STEP);
    counted_ = true;
    throw_callback_error("ARKStepEvolve", t_);
    check(flag, "ARKStepEvolve", Package::arkode, t_, &data_.solver_message);
    t_reached = t_;
    if (flag == ARK_ROOT_RETURN) return Stop::root;
    if (flag == ARK_TSTOP_RETURN) return Stop::stop_time;
    return Stop::step;
  }

  const double* state() const override { return y_.data(); }

 private:
  void* memory() const override { return memory_->get(); }

  std::size_t n_;
  sundials::Vector y_, abstol_;
  sundials::DenseMatrix matrix_;
  sundials::DenseLinearSolver solver_;
  std::optional<sundials::SolverMemory> memory_;  // ARKStepCreate needs the first state
  double rtol_;
  long max_steps_;
  int max_error_test_failures_, max_convergence_failures_;
};

}  // namespace

std::unique_ptr<Integrator> make_arkode_integrator(IntegrableProblem& problem, const IntegratorSettings& settings) {
  return std::make_unique<ArkodeIntegrator>(problem, settings);
}

}  // namespace frictionlab
