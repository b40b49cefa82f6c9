// CVODE's interpolant read from its own history (src/solvers/nordsieck_history)
// is CVodeGetDky's to the bit, at every order CVODE takes and across a
// re-initialisation, and asks the package only to find the history.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include <cvode/cvode.h>

#include "nordsieck_history.hpp"
#include "sundials_support.hpp"

using namespace frictionlab;

namespace {

// A damped oscillator driven at another frequency: smooth, never settling, so
// CVODE climbs to high order and keeps changing its step.
int driven_oscillator(sunrealtype t, N_Vector y, N_Vector ydot, void*) {
  const double* x = N_VGetArrayPointer(y);
  double* dx = N_VGetArrayPointer(ydot);
  dx[0] = x[1];
  dx[1] = -400.0 * x[0] - 0.5 * x[1] + std::sin(7.0 * t);
  dx[2] = x[0] - 0.1 * x[2];
  return 0;
}

}  // namespace

TEST(NordsieckHistory, SamplesFromCvodesHistoryAreCVodeGetDkysToTheBitAtEveryOrder) {
  frictionlab::sundials::Context context;
  frictionlab::sundials::Vector y(3, context), asked(3, context);
  y.assign({0.1, 0.0, 0.0});
  frictionlab::sundials::DenseMatrix matrix(3, context);
  frictionlab::sundials::DenseLinearSolver solver(y, matrix, context);
  frictionlab::sundials::SolverMemory memory(CVodeCreate(CV_BDF, context), CVodeFree);
  void* mem = memory.get();
  ASSERT_EQ(CVodeInit(mem, driven_oscillator, 0.0, y), CV_SUCCESS);
  ASSERT_EQ(CVodeSStolerances(mem, 1e-11, 1e-13), CV_SUCCESS);
  ASSERT_EQ(CVodeSetLinearSolver(mem, solver, matrix), CV_SUCCESS);
  ASSERT_EQ(CVodeSetMaxNumSteps(mem, 100000), CV_SUCCESS);

  NordsieckHistory history(3, context);
  bool orders_seen[6] = {};
  long samples = 0, steps = 0, mismatches = 0;
  double t = 0.0;
  for (int segment = 0; segment < 2; ++segment) {
    if (segment == 1) {  // a restart, as at an event: the history is found again
      ASSERT_EQ(CVodeReInit(mem, t, y), CV_SUCCESS);
      history.forget();
    }
    const double t_end = t + 0.5;
    while (t < t_end) {
      const double t_before = t;
      ASSERT_GE(CVode(mem, t_end, y, &t, CV_ONE_STEP), 0);
      history.new_step();
      ++steps;
      int order = 0;
      ASSERT_EQ(CVodeGetLastOrder(mem, &order), CV_SUCCESS);
      orders_seen[std::min(order, 5)] = true;
      for (double theta : {0.0, 0.13, 0.5, 0.77, 1.0}) {
        const double at = t_before + theta * (t - t_before);
        double mine[3];
        ASSERT_TRUE(history.evaluate(mem, &at, 1, mine)) << "at t = " << at;
        ASSERT_EQ(CVodeGetDky(mem, at, 0, asked), CV_SUCCESS);
        mismatches += std::memcmp(mine, asked.data(), sizeof mine) != 0;
        ++samples;
      }
    }
  }
  EXPECT_EQ(mismatches, 0) << "of " << samples << " samples";
  for (int q = 1; q <= 5; ++q) EXPECT_TRUE(orders_seen[q]) << "order " << q << " never taken";
  EXPECT_GT(steps, 200);
  EXPECT_TRUE(history.usable());
  // Two calls each time the history grows by an order (find, check), per
  // (re)initialisation: nothing per sample.
  EXPECT_LE(history.package_calls(), 2 * 2 * 5);

  // Outside the last step it declines, and CVodeGetDky says why.
  double outside[3];
  const double later = t + 1.0;
  EXPECT_FALSE(history.evaluate(mem, &later, 1, outside));
  EXPECT_TRUE(history.usable());
}
