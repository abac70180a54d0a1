// libFuzzer target: a diagram's text, loaded with the standard registry and compiled (not run).
// A refusal (blockrun::Error) is the right answer to most inputs; any other exception, a crash, a
// leak or undefined behaviour is a bug. The text is loaded as if it were
// diagrams/scara/fuzz.json, so the relative paths of the shipped diagrams (data/circle.csv,
// ../robots/scara.json) resolve and the fuzzer reaches the CSV and robot readers through them.
#include <cstddef>
#include <cstdint>
#include <string>

#include "blocks/library.hpp"
#include "engine/error.hpp"
#include "engine/load/diagram.hpp"
#include "engine/compile/program.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const blockrun::Registry registry = blockrun::standard_registry();
  static const std::string file = std::string(BLOCKRUN_SOURCE_DIR) + "/diagrams/scara/fuzz.json";
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto diagram = blockrun::load_diagram_text(text, file, registry);
    const blockrun::Program program = blockrun::compile(*diagram, registry);
    (void)program;
  } catch (const blockrun::Error&) {
  }
  return 0;
}
