// libFuzzer target: a CSV file read by FromWorkspace (the block's constructor reads and checks
// it), then played back at a few times. The first byte picks the options (bit 0: zoh, bit 1:
// columns ["x", "y"], bits 2-3: after_final); the rest is the file. A refusal (blockrun::Error)
// is fine; any other exception, a crash or undefined behaviour is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "blocks/library.hpp"
#include "engine/error.hpp"
#include "engine/testing/block_harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const blockrun::Registry registry = blockrun::standard_registry();
  static const std::string path = "/tmp/blockrun_fuzz_csv_" + std::to_string(getpid()) + ".csv";
  if (size == 0) return 0;
  const std::uint8_t options = data[0];
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  blockrun::Json params = {{"file", path}, {"interpolation", options & 1 ? "zoh" : "linear"}};
  if (options & 2) params["columns"] = {"x", "y"};
  static const char* const after[] = {"hold", "extrapolate", "zero", "hold"};
  params["after_final"] = after[(options >> 2) & 3];
  try {
    blockrun::BlockHarness h(registry, "FromWorkspace", params, {}, 0.25, 0.25);
    for (int k = 0; k < 8; ++k) h.step();
  } catch (const blockrun::Error&) {
  }
  return 0;
}
