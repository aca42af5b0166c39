// Benchmarks (Google Benchmark): a camera snapshot through decoding and AprilTag detection, at
// the demo room's 640x360 and at 1920x1080, decimation 1 and 2, one and two detector threads.
// The snapshot is camsim's render of the demo room from cam2's start pose (both tags in view),
// JPEG-encoded as camsim serves it. BM_Decode is the decoding alone, grayscale (detection) and
// colour (annotated snapshots), beside BM_DecodeImdecode, OpenCV's decoder on the same bytes.
#include <benchmark/benchmark.h>

#include <map>

#include <opencv2/imgcodecs.hpp>

#include "ptzcov/camsim/render.hpp"
#include "ptzcov/camsim/scene.hpp"
#include "ptzcov/vision/detector.hpp"
#include "ptzcov/vision/image.hpp"

namespace {

const std::vector<std::uint8_t>& snapshot(int width, int height) {
  static std::map<std::pair<int, int>, std::vector<std::uint8_t>> cache;
  auto& bytes = cache[{width, height}];
  if (bytes.empty()) {
    auto scene = ptzcov::camsim::load_scene(PTZCOV_DEMO_SCENE);
    auto cam = scene.cameras[1];
    cam.width = width;
    cam.height = height;
    bytes = ptzcov::camsim::encode_jpeg(ptzcov::camsim::render(scene, cam, cam.initial));
  }
  return bytes;
}

// Arguments: width, height, decimate, threads, decode (1: from JPEG bytes, 0: detection alone).
void BM_Snapshot(benchmark::State& state) {
  const auto& jpeg = snapshot(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  ptzcov::vision::DetectorOptions options;
  options.decimate = static_cast<double>(state.range(2));
  options.threads = static_cast<int>(state.range(3));
  const bool decode = state.range(4) != 0;
  ptzcov::vision::Detector detector(options);
  const cv::Mat gray = ptzcov::vision::decode_gray(jpeg).gray;
  std::size_t tags = 0;
  for (auto _ : state) {
    const cv::Mat image = decode ? ptzcov::vision::decode_gray(jpeg).gray : gray;
    tags = detector.detect(image).size();
    benchmark::DoNotOptimize(tags);
  }
  state.counters["tags"] = static_cast<double>(tags);
  state.SetLabel(decode ? "decode+detect" : "detect");
}

void Args(benchmark::internal::Benchmark* b) {
  for (auto [w, h] : {std::pair{640, 360}, std::pair{1920, 1080}}) {
    for (int decimate : {1, 2}) {
      for (int threads : {1, 2}) b->Args({w, h, decimate, threads, 1});
      b->Args({w, h, decimate, 1, 0});
    }
  }
}

BENCHMARK(BM_Snapshot)->Apply(Args)->Unit(benchmark::kMillisecond)->UseRealTime();

// Arguments: width, height, colour (1: cv::IMREAD_COLOR, 0: grayscale).
void BM_Decode(benchmark::State& state) {
  const auto& jpeg = snapshot(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const int flags = state.range(2) != 0 ? cv::IMREAD_COLOR : cv::IMREAD_GRAYSCALE;
  ptzcov::vision::ImageInfo info;
  std::string error;
  for (auto _ : state) {
    const cv::Mat image = ptzcov::vision::decode_checked(jpeg, {}, flags, info, error);
    benchmark::DoNotOptimize(image.data);
  }
  state.counters["bytes"] = static_cast<double>(jpeg.size());
  state.SetLabel(flags == cv::IMREAD_COLOR ? "colour" : "gray");
}

// The same bytes through cv::imdecode alone: OpenCV's reader on the same libjpeg-turbo, which
// decode_checked used for JPEGs before it went to libjpeg directly (strict about corrupt data).
void BM_DecodeImdecode(benchmark::State& state) {
  const auto& jpeg = snapshot(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const int flags = state.range(2) != 0 ? cv::IMREAD_COLOR : cv::IMREAD_GRAYSCALE;
  const cv::Mat raw(1, static_cast<int>(jpeg.size()), CV_8UC1,
                    const_cast<std::uint8_t*>(jpeg.data()));
  for (auto _ : state) {
    const cv::Mat image = cv::imdecode(raw, flags);
    benchmark::DoNotOptimize(image.data);
  }
  state.SetLabel(flags == cv::IMREAD_COLOR ? "colour" : "gray");
}

void DecodeArgs(benchmark::internal::Benchmark* b) {
  for (auto [w, h] : {std::pair{640, 360}, std::pair{1920, 1080}}) {
    for (int colour : {0, 1}) b->Args({w, h, colour});
  }
}

BENCHMARK(BM_Decode)->Apply(DecodeArgs)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_DecodeImdecode)->Apply(DecodeArgs)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
