// The arm's animation: the SCARA Part 1 diagram's ArmAnimation (diagrams/scara/jacobian_inverse.json,
// 151 frames of 640 x 540) written as a GIF, its frames drawn with cairo and encoded with giflib
// (pictures/animation), the way a run writes it after its last step; and the GIF encoding alone
// of the same number of frames. Figures: ms per GIF, the file's bytes.
//
//   build/benchmarks/animation_benchmark --benchmark_repetitions=10 --benchmark_enable_random_interleaving=true
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "blocks/library.hpp"
#include "blocks/pictures/animation.hpp"
#include "blocks/pictures/gif.hpp"
#include "engine/compile/program.hpp"
#include "engine/load/diagram.hpp"
#include "engine/run/simulator.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path& scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("blockrun-animation-benchmark-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// The motion the diagram's ArmAnimation records in a run (with an out dir: without one it
// records nothing).
const blockrun::pictures::ArmMotion& scara_motion() {
  static const blockrun::pictures::ArmMotion motion = [] {
    const blockrun::Registry registry = blockrun::standard_registry();
    auto model = blockrun::load_diagram(std::string(BLOCKRUN_SOURCE_DIR) + "/diagrams/scara/jacobian_inverse.json", registry);
    blockrun::Simulator sim(blockrun::compile(*model, registry));
    blockrun::RunOptions options;
    options.out_dir = scratch() / "run";
    sim.run(options);
    for (const blockrun::ProgramBlock& pb : sim.program().blocks())
      if (const auto* source = dynamic_cast<const blockrun::pictures::ArmMotionSource*>(pb.block.get()))
        return source->arm_motion();
    std::abort();
  }();
  return motion;
}

void ScaraAnimationGif(benchmark::State& state) {
  const auto& motion = scara_motion();
  const fs::path file = scratch() / "arm.gif";
  for (auto _ : state) blockrun::pictures::write_gif(motion, blockrun::pictures::AnimationStyle{}, file);
  state.counters["frames"] = static_cast<double>(motion.poses.size());
  state.counters["bytes"] = static_cast<double>(fs::file_size(file));
}
BENCHMARK(ScaraAnimationGif)->Unit(benchmark::kMillisecond);

// 151 frames of 640 x 540 in which a 100 x 100 square moves and changes colour: giflib's LZW on
// a changed rectangle a frame, with the unchanged pixels transparent.
void GifEncoding(benchmark::State& state) {
  const int width = 640, height = 540, frames = 151;
  std::vector<blockrun::pictures::Rgb> palette(200);
  for (int i = 0; i < 200; ++i) palette[i] = {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(255 - i), 128};
  std::vector<blockrun::pictures::IndexedFrame> pictures(frames, blockrun::pictures::IndexedFrame(width * height, 0));
  for (int f = 0; f < frames; ++f)
    for (int y = 100; y < 200; ++y)
      for (int x = 0; x < 100; ++x) pictures[f][y * width + 3 * f + x] = static_cast<std::uint8_t>(1 + (x * y + f) % 199);
  const fs::path file = scratch() / "encoded.gif";
  for (auto _ : state) {
    blockrun::pictures::GifWriter gif(file, width, height, palette);
    for (const auto& picture : pictures) gif.add_frame(picture, 3);
    gif.finish();
  }
  state.counters["bytes"] = static_cast<double>(fs::file_size(file));
}
BENCHMARK(GifEncoding)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  fs::remove_all(scratch());
}
