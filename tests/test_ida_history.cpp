// IDA's interpolant read from its own divided differences
// (src/solvers/ida_history) is IDAGetDky's to round-off, at every order IDA
// takes and across a re-initialisation, and asks the package once a step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <ida/ida.h>

#include "ida_history.hpp"
#include "sundials_support.hpp"

using namespace frictionlab;

namespace {

// The driven, damped oscillator of test_nordsieck_history.cpp as a residual
// y' - f(t, y): smooth and never settling, so IDA climbs to high order.
void driven_rates(double t, const double* x, double* dx) {
  dx[0] = x[1];
  dx[1] = -400.0 * x[0] - 0.5 * x[1] + std::sin(7.0 * t);
  dx[2] = x[0] - 0.1 * x[2];
}
int driven_residual(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void*) {
  double f[3];
  driven_rates(t, N_VGetArrayPointer(y), f);
  for (int i = 0; i < 3; ++i) N_VGetArrayPointer(r)[i] = N_VGetArrayPointer(yp)[i] - f[i];
  return 0;
}

}  // namespace

TEST(IdaHistory, SamplesFromIdasHistoryAreIDAGetDkysToRoundOffAtEveryOrderWithOneCallAStep) {
  frictionlab::sundials::Context context;
  frictionlab::sundials::Vector y(3, context), yp(3, context), asked(3, context);
  y.assign({0.1, 0.0, 0.0});
  driven_rates(0.0, y.data(), yp.data());
  frictionlab::sundials::DenseMatrix matrix(3, context);
  frictionlab::sundials::DenseLinearSolver solver(y, matrix, context);
  frictionlab::sundials::SolverMemory memory(IDACreate(context), IDAFree);
  void* mem = memory.get();
  ASSERT_EQ(IDAInit(mem, driven_residual, 0.0, y, yp), IDA_SUCCESS);
  ASSERT_EQ(IDASStolerances(mem, 1e-11, 1e-13), IDA_SUCCESS);
  ASSERT_EQ(IDASetLinearSolver(mem, solver, matrix), IDA_SUCCESS);
  ASSERT_EQ(IDASetMaxNumSteps(mem, 100000), IDA_SUCCESS);

  IdaHistory history(3, context);
  history.restart(0.0);
  bool orders_seen[6] = {};
  long samples = 0, steps = 0;
  double worst = 0.0, t = 0.0;
  for (int segment = 0; segment < 2; ++segment) {
    if (segment == 1) {  // a restart, as at an event: the history starts again
      driven_rates(t, y.data(), yp.data());
      ASSERT_EQ(IDAReInit(mem, t, y, yp), IDA_SUCCESS);
      history.restart(t);
    }
    const double t_end = t + 0.5;
    while (t < t_end) {
      const double t_before = t;
      ASSERT_GE(IDASolve(mem, t_end, &t, y, yp, IDA_ONE_STEP), 0);
      history.stepped(mem);
      ++steps;
      int order = 0;
      ASSERT_EQ(IDAGetLastOrder(mem, &order), IDA_SUCCESS);
      orders_seen[std::min(order, 5)] = true;
      // A lone sample is the package's to give.
      const double lone = t_before + 0.4 * (t - t_before);
      double alone[3];
      history.expect(1);
      EXPECT_FALSE(history.evaluate(mem, &lone, 1, alone));
      const double times[5] = {t_before, t_before + 0.13 * (t - t_before), t_before + 0.5 * (t - t_before),
                               t_before + 0.77 * (t - t_before), t};
      double mine[5 * 3];
      history.expect(5);
      ASSERT_TRUE(history.evaluate(mem, times, 5, mine)) << "at t = " << t << " refused " << history.steps_refused() << " read " << history.steps_read() << " order " << order << " steps " << steps;
      for (int k = 0; k < 5; ++k) {
        ASSERT_EQ(IDAGetDky(mem, times[k], 0, asked), IDA_SUCCESS);
        for (int i = 0; i < 3; ++i)
          worst = std::max(worst, std::abs(mine[3 * k + i] - asked.data()[i]) / (1e-3 + std::abs(asked.data()[i])));
        ++samples;
      }
    }
  }
  EXPECT_LT(worst, 1e-11) << "over " << samples << " samples";
  // Different arithmetic: exactly equal everywhere would mean the package was asked every time.
  EXPECT_GT(worst, 0.0);
  for (int q = 1; q <= 5; ++q) EXPECT_TRUE(orders_seen[q]) << "order " << q << " never taken";
  EXPECT_GT(steps, 200);
  EXPECT_EQ(history.steps_refused(), 0);
  EXPECT_EQ(history.steps_read(), steps);
  EXPECT_EQ(history.package_calls(), steps);  // one a step, the step's first sample
}
