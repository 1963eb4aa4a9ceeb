#pragma once
// Axial slices of a tumbling pot: a fraction of the work for the same E_W and power.
//
// A periodic slice (run.periodic_slice) stands for the middle of the pot: it holds round(N s / L)
// of the N balls and the matching share of the powder, so E_W (per kg of powder) needs no
// scaling and the power is scaled by N / n. It leaves the end plates out, which matters for a
// smooth pot (the plates help drag the charge).
//
// With run.end_correction the end plates are put back: a capped slice (the same length and balls
// between two end plates) is run as well, and the pot counts as that capped slice plus
// (N - n) / n periodic ones. With f = n / N, every whole-pot figure X (E_W, power scaled to the
// whole pot) is X = (1 - f) X_periodic + f X_capped, batch by batch, so the standard error
// follows from the batches as for any run. It holds while the zone each end plate disturbs is
// shorter than half the slice (the plates' zones must not meet in the capped slice).
#include "mill/mill_run.h"
#include "mill/mill_scene.h"

namespace millopt::mill {

inline constexpr double min_slice_diameters = 7.0;  // 3 neighbour cells

// The scene a periodic-slice run simulates. Throws std::invalid_argument for a rocking mill, a
// slice longer than the pot or shorter than min_slice_diameters ball diameters.
MillScene periodic_slice_of(const MillScene& scene);
// The same slice between two end plates.
MillScene capped_slice_of(const MillScene& scene);

// The whole pot from its slices' results (power of each already scaled to the whole pot), as
// above: batches, estimates, warnings and bookkeeping (counts, spectra and energy balance become
// those of both slices together).
MillResult whole_pot_from_slices(const MillResult& periodic, const MillResult& capped);

}  // namespace millopt::mill
