// LatestWorker: the node's worker thread works on the newest input only, in order, none lost once started.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "rgbd/latest_worker.hpp"

namespace {

template <class Pred>
bool waitFor(Pred pred) {
  for (int i = 0; i < 5000; ++i) {  // up to ~5 s on a loaded machine
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

}  // namespace

TEST(LatestWorker, ANewerInputReplacesTheOneWaitingAndResultsComeInOrder) {
  std::atomic<bool> release{false};
  std::atomic<int> started{0};
  rgbd::LatestWorker<int, int> worker([&](const int& x) {
    ++started;
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));  // a slow stage
    return x * 10;
  });
  EXPECT_FALSE(worker.busy());
  EXPECT_FALSE(worker.offer(1));  // starts at once
  ASSERT_TRUE(waitFor([&] { return started == 1; }));
  EXPECT_FALSE(worker.offer(2));  // waits
  EXPECT_TRUE(worker.offer(3));   // replaces 2: the caller counts a drop
  EXPECT_TRUE(worker.offer(4));   // replaces 3
  EXPECT_TRUE(worker.busy());
  release = true;
  std::vector<int> out;
  ASSERT_TRUE(waitFor([&] {
    while (auto r = worker.takeResult()) out.push_back(r->out);
    return out.size() == 2;
  }));
  EXPECT_EQ(out, (std::vector<int>{10, 40}));
  ASSERT_TRUE(waitFor([&] { return !worker.busy(); }));
  EXPECT_EQ(started, 2);
}

TEST(LatestWorker, AnExceptionBecomesTheResultsError) {
  rgbd::LatestWorker<int, int> worker([](const int& x) -> int {
    if (x < 0) throw std::runtime_error("negative input");
    return x;
  });
  worker.offer(-1);
  std::optional<rgbd::LatestWorker<int, int>::Result> r;
  ASSERT_TRUE(waitFor([&] { return (r = worker.takeResult()).has_value(); }));
  EXPECT_EQ(r->error, "negative input");
  worker.offer(5);
  ASSERT_TRUE(waitFor([&] { return (r = worker.takeResult()).has_value(); }));
  EXPECT_EQ(r->error, "");
  EXPECT_EQ(r->out, 5);
}
