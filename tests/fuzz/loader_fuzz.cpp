// libFuzzer target for the scene, study and calibration loaders: any input must either load or
// be refused with an InputError (file, JSON path, value, expectation). Any other exception, a
// crash, a leak or undefined behaviour is a bug. The first byte picks the loader: '0' scene,
// '1' study, '2' calibration file (experiments), '3' calibration.json (a fitted relation).
// A scene that loads (alone or as an experiment of a calibration file) must also survive a write
// and a read: its resolved file (io::scene_to_json) reads back as the same scene for a run, and
// the wire codec (io::scene_wire_json, to MPI ranks) gives it back bit for bit
// (tests/io/scene_compare.h); else the target aborts with the fields that differ.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "../io/scene_compare.h"
#include "io/calibration_json.h"
#include "io/input_error.h"
#include "io/json_node.h"
#include "io/scene_json.h"
#include "io/scene_wire.h"
#include "io/study_json.h"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail, const std::string& text) {
  std::fprintf(stderr, "loader_fuzz: %s: %s\nresolved scene: %s\n", what, detail.c_str(), text.c_str());
  std::abort();
}

void check_round_trips(const millopt::mill::MillScene& s) {
  using namespace millopt;
  const std::string text = io::scene_to_json(s).dump();
  mill::MillScene back;
  try {
    back = io::read_scene(io::JsonNode::parse(text, "fuzz-resolved.json"));
  } catch (const io::InputError& e) {
    fail("the resolved scene of an accepted scene is refused", e.what(), text);
  }
  if (const std::string d = test::scene_differences(s, back, test::RoundTrip::file); !d.empty())
    fail("the resolved scene reads back to another scene", d, text);
  const mill::MillScene wire = io::scene_from_wire(nlohmann::json::parse(io::scene_wire_json(s).dump()));
  if (const std::string d = test::scene_differences(s, wire, test::RoundTrip::exact); !d.empty())
    fail("the wire codec changes the scene", d, text);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int loader = data[0] % 4;
  static const char* names[] = {"fuzz-scene.json", "fuzz-study.json", "fuzz-calibration-input.json", "fuzz-calibration.json"};
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const auto node = millopt::io::JsonNode::parse(text, names[loader]);
    switch (loader) {
      case 0: check_round_trips(millopt::io::read_scene(node, {})); break;
      case 1: (void)millopt::io::read_study(node); break;
      case 2:
        for (const auto& e : millopt::io::read_calibration_input(node).experiments) check_round_trips(e.scene);
        break;
      default: (void)millopt::io::read_calibration(node); break;
    }
  } catch (const millopt::io::InputError&) {
    // refused with a message: the expected outcome for bad input
  }
  return 0;
}
