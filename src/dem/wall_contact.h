#pragma once
// The tangential history of ball-surface contacts. Every boundary (plane walls here, the mill pot
// in src/mill) keeps one and passes its contacts through surface_batch.h, so ball-wall contacts
// obey exactly the law that ball-ball contacts do (paper Eq. 1-2, 4).
#include <cstdint>
#include <vector>

namespace millopt::dem {

// Per-(ball, surface) history in flat arrays: slot = ball * slots_per_ball + surface.
struct WallHistory {
  int slots_per_ball = 0;
  std::vector<double> spring;          // 3 per slot [m]
  std::vector<std::uint8_t> touching;  // 1 per slot

  void resize(std::size_t balls, int slots) {
    slots_per_ball = slots;
    spring.assign(balls * slots * 3, 0.0);
    touching.assign(balls * slots, 0);
  }
  // Follows a particle reordering (new ball k is old ball order[k]).
  void permute(const std::vector<std::uint32_t>& order) {
    std::vector<double> s(spring.size());
    std::vector<std::uint8_t> c(touching.size());
    const std::size_t w = static_cast<std::size_t>(slots_per_ball);
    for (std::size_t k = 0; k < order.size(); ++k)
      for (std::size_t q = 0; q < w; ++q) {
        c[k * w + q] = touching[order[k] * w + q];
        for (int d = 0; d < 3; ++d) s[(k * w + q) * 3 + d] = spring[(order[k] * w + q) * 3 + d];
      }
    spring.swap(s);
    touching.swap(c);
  }
  // True when any surface of the ball whose slots start at `base` is in contact.
  bool any_touching(std::size_t base) const {
    std::uint8_t any = 0;
    for (int q = 0; q < slots_per_ball; ++q) any |= touching[base + q];
    return any != 0;
  }
  // Called when the surface is not in contact: forget the spring.
  void release(std::size_t slot) {
    if (touching[slot]) {
      touching[slot] = 0;
      spring[3 * slot] = spring[3 * slot + 1] = spring[3 * slot + 2] = 0.0;
    }
  }
};

}  // namespace millopt::dem
