// libFuzzer target for the scene, study and calibration loaders: any input must either load or
// be refused with an InputError (file, JSON path, value, expectation). Any other exception, a
// crash, a leak or undefined behaviour is a bug. The first byte picks the loader: '0' scene,
// '1' study, '2' calibration file (experiments), '3' calibration.json (a fitted relation).
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/calibration_json.h"
#include "io/input_error.h"
#include "io/json_node.h"
#include "io/scene_json.h"
#include "io/study_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int loader = data[0] % 4;
  static const char* names[] = {"fuzz-scene.json", "fuzz-study.json", "fuzz-calibration-input.json", "fuzz-calibration.json"};
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const auto node = millopt::io::JsonNode::parse(text, names[loader]);
    switch (loader) {
      case 0: (void)millopt::io::read_scene(node, {}); break;
      case 1: (void)millopt::io::read_study(node); break;
      case 2: (void)millopt::io::read_calibration_input(node); break;
      default: (void)millopt::io::read_calibration(node); break;
    }
  } catch (const millopt::io::InputError&) {
    // refused with a message: the expected outcome for bad input
  }
  return 0;
}
