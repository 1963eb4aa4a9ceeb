#pragma once
// The tangential history of ball-surface contacts. Every boundary (plane walls here, the mill pot
// in src/mill) keeps one and passes its contacts through surface_batch.h, so ball-wall contacts
// obey exactly the law that ball-ball contacts do (paper Eq. 1-2, 4).
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "dem/state_stream.h"

namespace millopt::dem {

// Per-(ball, surface) history in flat arrays: slot = ball * slots_per_ball + surface.
struct WallHistory {
  int slots_per_ball = 0;
  std::vector<double> spring;          // 3 per slot [m]
  std::vector<std::uint8_t> touching;  // 1 per slot
  std::vector<std::uint8_t> contacts;  // per ball: how many of its slots are touching
  // Per slot: the stamp of the step at which the ball last left that surface (impact_sink.h; 0:
  // not since the history began), to tell a re-contact from a new collision.
  std::vector<std::uint32_t> parted;
  std::uint32_t now = 1;  // the current step's stamp, which the boundary sets before each evaluation

  void resize(std::size_t balls, int slots) {
    if (slots > 255) throw std::invalid_argument("at most 255 surfaces per ball");  // `contacts` is a byte
    slots_per_ball = slots;
    spring.assign(balls * slots * 3, 0.0);
    touching.assign(balls * slots, 0);
    contacts.assign(balls, 0);
    parted.assign(balls * slots, 0);
  }
  // Follows a particle reordering (new ball k is old ball order[k]), in place, one cycle of the
  // permutation at a time: a copy of the arrays (3 doubles, a stamp and a byte a slot, 0.2 kB a
  // ball in a pot with 3 fins) was the largest allocation of a neighbour rebuild.
  void permute(const std::vector<std::uint32_t>& order) {
    const std::size_t w = static_cast<std::size_t>(slots_per_ball), balls = order.size();
    moved_.assign(balls, 0);
    held_spring_.resize(3 * w);
    held_touching_.resize(w);
    held_parted_.resize(w);
    const auto move = [&](std::size_t from, std::size_t to) {
      std::copy_n(spring.begin() + from * w * 3, w * 3, spring.begin() + to * w * 3);
      std::copy_n(touching.begin() + from * w, w, touching.begin() + to * w);
      std::copy_n(parted.begin() + from * w, w, parted.begin() + to * w);
      contacts[to] = contacts[from];
    };
    for (std::size_t start = 0; start < balls; ++start) {
      if (moved_[start] || order[start] == start) continue;
      std::copy_n(spring.begin() + start * w * 3, w * 3, held_spring_.begin());
      std::copy_n(touching.begin() + start * w, w, held_touching_.begin());
      std::copy_n(parted.begin() + start * w, w, held_parted_.begin());
      const std::uint8_t held_contacts = contacts[start];
      std::size_t k = start;
      for (;;) {
        moved_[k] = 1;
        const std::size_t from = order[k];
        if (from == start) break;
        move(from, k);
        k = from;
      }
      std::copy_n(held_spring_.begin(), w * 3, spring.begin() + k * w * 3);
      std::copy_n(held_touching_.begin(), w, touching.begin() + k * w);
      std::copy_n(held_parted_.begin(), w, parted.begin() + k * w);
      contacts[k] = held_contacts;
    }
  }
  // Ball `ball` has come into contact with the surface of `slot` (one of its own).
  void touch(std::size_t ball, std::size_t slot) {
    touching[slot] = 1;
    ++contacts[ball];
  }
  // For a checkpoint; load() refuses another ball or surface count.
  void save(StateWriter& w) const {
    w.value(slots_per_ball);
    w.array(spring);
    w.array(touching);
    w.array(contacts);
    w.array(parted);
  }
  void load(StateReader& r) {
    r.expect(slots_per_ball, "surfaces per ball");
    const std::size_t balls = contacts.size();
    r.array(spring);
    r.array(touching);
    r.array(contacts);
    r.array(parted);
    if (contacts.size() != balls || touching.size() != balls * slots_per_ball || spring.size() != 3 * touching.size() ||
        parted.size() != touching.size())
      throw StateMismatch("saved wall history of another ball count");
  }
  // Called when the surface of `slot` is not in contact with ball `ball`: forget the spring and
  // note the step of the parting.
  void release(std::size_t ball, std::size_t slot) {
    if (touching[slot]) {
      touching[slot] = 0;
      parted[slot] = now;
      --contacts[ball];
      spring[3 * slot] = spring[3 * slot + 1] = spring[3 * slot + 2] = 0.0;
    }
  }

 private:
  std::vector<std::uint8_t> moved_;  // permute's marks, kept between calls with the three below
  std::vector<double> held_spring_;
  std::vector<std::uint8_t> held_touching_;
  std::vector<std::uint32_t> held_parted_;
};

}  // namespace millopt::dem
