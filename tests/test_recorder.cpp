// The trajectory recorder's rows live in blocks that large grids take from
// the kernel pre-faulted and that are kept for reuse after a run; whatever the
// block's history, a row reads back what was recorded.
#include <gtest/gtest.h>

#include <cstring>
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

// A row keeps its state inline up to eight values and on the heap beyond;
// only the values it holds are copied, by every way a row is copied or moved.
TEST(Recorder, AStateOfAnySizeSurvivesCopiesMovesAndAssignments) {
  for (std::size_t size : {std::size_t{1}, std::size_t{4}, std::size_t{5}, std::size_t{6}, std::size_t{7},
                           std::size_t{8}, std::size_t{9}, std::size_t{13}}) {
    std::vector<double> values(size);
    for (std::size_t i = 0; i < size; ++i) values[i] = 0.5 + static_cast<double>(i) * (i % 2 ? -1.0 : 1.0);
    auto holds = [&](const StateValues& s) {
      ASSERT_EQ(s.size(), size);
      for (std::size_t i = 0; i < size; ++i) EXPECT_EQ(s[i], values[i]) << "size " << size << ", value " << i;
      EXPECT_EQ(s.end() - s.begin(), static_cast<long>(size));
    };
    const StateValues original(values.data(), size);
    holds(original);
    StateValues copied(original);
    holds(copied);
    StateValues moved(std::move(copied));
    holds(moved);
    const double other[2] = {9.0, 9.0};
    StateValues assigned(other, 2);
    assigned = original;
    holds(assigned);
    StateValues move_assigned(other, 2);
    move_assigned = std::move(moved);
    holds(move_assigned);
    holds(original);
    // Rows move when the recorder's table grows.
    std::vector<StateValues> table;
    for (int k = 0; k < 40; ++k) table.emplace_back(values.data(), size);
    for (const StateValues& s : table) holds(s);
  }
}
