// libFuzzer target for the scene and study loaders: any input must either load or be refused
// with an InputError (file, JSON path, value, expectation). Any other exception, a crash, a
// leak or undefined behaviour is a bug. The first byte picks the loader.
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/input_error.h"
#include "io/json_node.h"
#include "io/scene_json.h"
#include "io/study_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool study = data[0] & 1;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const auto node = millopt::io::JsonNode::parse(text, study ? "fuzz-study.json" : "fuzz-scene.json");
    if (study) {
      (void)millopt::io::read_study(node);
    } else {
      (void)millopt::io::read_scene(node, {});
    }
  } catch (const millopt::io::InputError&) {
    // refused with a message: the expected outcome for bad input
  }
  return 0;
}
