// The trajectory recorder's rows live in blocks that large grids take from
// the kernel pre-faulted and that are kept for reuse after a run; whatever the
// block's history, a row reads back what was recorded.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "frictionlab/observer.hpp"

using namespace frictionlab;

TEST(Recorder, LargeBlocksHoldWhatIsWrittenAcrossReuse) {
  for (int round = 0; round < 3; ++round) {
    std::vector<std::pair<unsigned char*, std::size_t>> blocks;
    for (std::size_t bytes : {std::size_t{1000}, std::size_t{200} << 10, std::size_t{1} << 20, std::size_t{900} << 10,
                              std::size_t{3} << 20}) {
      auto* block = static_cast<unsigned char*>(allocate_prefaulted(bytes));
      ASSERT_NE(block, nullptr);
      std::memset(block, round + 1, bytes);
      blocks.emplace_back(block, bytes);
    }
    for (auto [block, bytes] : blocks) {
      EXPECT_EQ(block[0], round + 1);
      EXPECT_EQ(block[bytes - 1], round + 1);
      deallocate_prefaulted(block, bytes);
    }
  }
}

TEST(Recorder, AFineGridRecordedTwiceReadsBackTheSamplesEachTime) {
  const std::vector<double> grid = output_grid(1.0, 1e-5);  // 100001 rows: a large block
  for (int run = 0; run < 2; ++run) {
    TrajectoryRecorder recorder(grid);
    recorder.begin(StateLayout{{"x_m", "v_m_per_s"}, 0, 1});
    for (double t : grid) {
      const double state[2] = {t * (run + 1), -t};
      recorder.record({t, state, 2, -t, FrictionMode::slip_forward, 1.0});
    }
    ASSERT_EQ(recorder.rows.size(), grid.size());
    for (std::size_t i = 0; i < grid.size(); i += 997) {
      EXPECT_EQ(recorder.rows[i].state[0], grid[i] * (run + 1));
      EXPECT_EQ(recorder.rows[i].state.at(1), -grid[i]);
    }
  }
}

// A step's grid points reach an observer as one block; the recorder takes it
// in one go. The rows must be those that recording each sample gives, for
// every state size, across blocks that make the table grow.
TEST(Recorder, ABlockOfSamplesIsRecordedAsTheSameRowsAsItsSamplesOneByOne) {
  for (std::size_t size : {std::size_t{2}, std::size_t{4}, std::size_t{5}, std::size_t{6}, std::size_t{9}}) {
    TrajectoryRecorder by_block, one_by_one;
    for (int block = 0; block < 7; ++block) {
      const std::size_t count = 3 + 5 * static_cast<std::size_t>(block);
      std::vector<double> t(count), states(count * size);
      std::vector<ContactSample> contact(count);
      for (std::size_t i = 0; i < count; ++i) {
        t[i] = block + 0.01 * static_cast<double>(i);
        for (std::size_t j = 0; j < size; ++j) states[i * size + j] = t[i] * 10.0 + static_cast<double>(j);
        contact[i] = {-t[i], i % 3 == 0 ? FrictionMode::stuck : FrictionMode::slip_backward, 0.5 * t[i]};
      }
      const SampleBlock samples{count, size, t.data(), states.data(), contact.data()};
      by_block.record_block(samples);
      for (std::size_t i = 0; i < count; ++i) one_by_one.record(samples[i]);
    }
    ASSERT_EQ(by_block.rows.size(), one_by_one.rows.size());
    for (std::size_t r = 0; r < by_block.rows.size(); ++r) {
      const auto &a = by_block.rows[r], &b = one_by_one.rows[r];
      ASSERT_EQ(a.state.size(), size);
      EXPECT_EQ(a.t_s, b.t_s);
      EXPECT_TRUE(std::equal(a.state.begin(), a.state.end(), b.state.begin(), b.state.end())) << "row " << r;
      EXPECT_EQ(a.velocity_m_per_s, b.velocity_m_per_s);
      EXPECT_EQ(a.mode, b.mode);
      EXPECT_EQ(a.friction_N, b.friction_N);
    }
  }
}

// The strategies search the output times for each step's points, so the times
// must be in order; a recorder refuses any other, naming the entry.
TEST(Recorder, OutputTimesOutOfOrderOrNotFiniteAreRefusedNamingTheEntry) {
  EXPECT_NO_THROW(TrajectoryRecorder({0.0, 0.1, 0.1, 0.3}));
  EXPECT_NO_THROW(TrajectoryRecorder(std::vector<double>{}));
  try {
    TrajectoryRecorder({0.0, 0.2, 0.1});
    ADD_FAILURE() << "accepted times out of order";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("entry 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(TrajectoryRecorder({0.0, std::nan(""), 0.3}), std::invalid_argument);
  EXPECT_THROW(TrajectoryRecorder({0.0, INFINITY}), std::invalid_argument);
}
