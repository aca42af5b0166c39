// The cameras' threads encode their first snapshots at the same moment (fake cameras rendering
// through camsim, as in the demo): every one gets the same JPEG, and under ThreadSanitizer no
// race is reported (scripts/test.sh --sanitize=thread fails on any report).
#include <latch>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "ptzcov/camsim/render.hpp"

namespace {

// Must run first in its process, as CTest runs it: the race is in OpenCV's first use (see
// ptzcov/codecs/imencode.hpp). Without the guard the sanitizer flags it only when a thread
// reads the registry in the short window after another built it and before anything else
// orders the two threads, so this test catches it now and then, as CI's scan test did.
TEST(JpegThreads, FirstEncodesOnManyThreadsAreTheSameBytes) {
  constexpr int kThreads = 4;
  const cv::Mat image(48, 64, CV_8UC3, cv::Scalar(30, 120, 210));
  std::vector<std::vector<std::uint8_t>> out(kThreads);
  std::latch start(kThreads);
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k) {
    threads.emplace_back([&, k] {
      start.arrive_and_wait();
      out[static_cast<std::size_t>(k)] = ptzcov::camsim::encode_jpeg(image);
    });
  }
  for (auto& t : threads) t.join();
  ASSERT_GE(out[0].size(), 4u);
  EXPECT_EQ(out[0][0], 0xFF);
  EXPECT_EQ(out[0][1], 0xD8);  // SOI
  for (int k = 1; k < kThreads; ++k) EXPECT_EQ(out[static_cast<std::size_t>(k)], out[0]) << k;
}

}  // namespace
