#pragma once
// What the engine tells its boundary before each force evaluation about how far the balls may
// have moved, so that a boundary can screen the balls near its surfaces once and look only at
// those for several steps (src/mill/pot_walls.h), as the pair stage does with its candidates.

#include <cstdint>

namespace millopt::dem {

struct BallTravel {
  // The balls were reordered, set from outside the step, or the engine starts a new count: no
  // earlier screening holds.
  bool reset = true;
  // Otherwise: no ball has moved more than this since the count last started [m].
  double since_reset = 0.0;
  // The step's stamp (impact_sink.h), with which a boundary marks where a ball left a surface.
  std::uint32_t step = 1;
};

}  // namespace millopt::dem
