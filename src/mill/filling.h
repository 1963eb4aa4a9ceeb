#pragma once
// Charging the pot: how many balls a filling fraction means, and where they start.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/vec3.h"
#include "mill/pot_geometry.h"

namespace millopt::mill {

// Ball filling fraction J: the bulk volume of the charge (balls plus the voids of a bed of
// porosity `porosity`) over the free volume of the pot. Returns the nearest ball count.
int ball_count_for_fill(const PotGeometry& pot, double ball_diameter, double fill, double porosity);
double fill_of_ball_count(const PotGeometry& pot, double ball_diameter, int count, double porosity);

class ChargeDoesNotFit : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Starting positions in the pot frame for `count` balls: the lowest sites (world -y, the pot at
// rest) of a jittered cubic lattice that clear the shell, the end plates and the fins, with the
// jitter and the tie order drawn from `seed`. Throws ChargeDoesNotFit when there are too few.
// Memory for the charge only: the lattice is walked, never stored whole.
std::vector<dem::Vec3> place_balls(const PotGeometry& pot, double ball_diameter, int count, std::uint32_t seed);
// Whether place_balls would find room for `count` balls; `sites` gets the lattice's sites, counted
// up to `count` (the walk stops there, so a large pot is checked as fast as a small one).
bool charge_fits(const PotGeometry& pot, double ball_diameter, int count, long& sites);
// The message of a charge that does not fit: `count` balls against the lattice's `sites`.
std::string charge_does_not_fit(double ball_diameter, int count, long sites);

}  // namespace millopt::mill
