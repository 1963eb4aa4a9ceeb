#pragma once
// A resolved mill scene: everything one DEM evaluation needs, in SI units, defaults filled in.
// Built and validated by the scene reader (src/io); the physics below never sees JSON.
#include <cstdint>
#include <optional>
#include <vector>

#include "dem/contact_params.h"
#include "mill/impact_ledger.h"
#include "mill/pot_geometry.h"
#include "mill/pot_motion.h"

namespace millopt::mill {

struct BallCharge {
  double diameter = 0.015;        // [m]
  int count = 0;                  // number of balls
  double density = 3452.0;        // [kg/m^3] (paper Table 1)
  dem::ElasticMaterial material;  // paper Table 1 defaults
  double friction = 0.8;          // ball-ball Coulomb coefficient (paper Table 1)
  double bed_porosity = 0.4;      // of the settled charge, for the filling fraction J
};

struct WallSurface {
  dem::ElasticMaterial material;
  double friction = 0.8;  // ball-wall (and ball-fin) Coulomb coefficient
};

struct RunSettings {
  double time_step = 1e-5;          // [s] (paper Table 1: 10 us)
  bool time_step_auto = false;      // chosen by analyse_stability (stability.h)
  double time_step_factor = 1.0;    // of the "auto" step (a fidelity picked by target error)
  double settle_time = 0.5;         // charge settles in the resting pot for this long [s]
  double warmup_revolutions = 1.0;  // discarded after spin-up
  int sample_revolutions = 3;       // sampled window (>= 2: the batches give the standard error)
  std::uint32_t seed = 1;           // initial placement
  int threads = 1;
  // Which speed E_W uses (all are recorded). The full relative speed once per collision by
  // default: the paper's wording, converged in the time step and insensitive to its rule, and
  // the definition that reproduces most of the paper's findings (docs/physics.md, "E_W: which
  // speed Eq. 10 counts").
  ImpactSpeed impact_speed = ImpactSpeed::full_once;
  // "full_once"'s rule (stability.h, collision_times): a re-contact within the hold time of a
  // parting, or an onset at a normal approach speed below the threshold, is not a new collision.
  // < 0: derived from the scene's contact duration.
  double collision_hold_time = -1.0;         // [s]
  double collision_min_normal_speed = -1.0;  // [m/s]
  // The contact law's arithmetic; the state and every sum stay double (contact_law.h).
  dem::LawPrecision law_precision = dem::LawPrecision::double_precision;
  double neighbour_skin = 0.0;      // [m]; 0 = 0.4 x ball radius
  // > 0: simulate a periodic axial slice of this length [m] instead of the whole pot (tumbling
  // mills only): the slice holds its share of the balls and powder, has no end plates, and the
  // power is scaled back to the whole pot. See run_mill.
  double periodic_slice = 0.0;
  // With periodic_slice: run the slice between two end plates as well and count the pot as that
  // capped slice plus periodic ones (pot_slice.h), so a smooth pot's end plates are not lost.
  bool end_correction = false;
  // Length of one sampling batch in revolutions (not a scene key: short probes and tests use
  // it); a rocking mill's batches are swing periods regardless.
  double batch_revolutions = 1.0;
  // Batches per sampled revolution (per swing period for a rocking mill), the scene key
  // run.batches_per_revolution: the sampled window stays sample_revolutions long and is cut into
  // sample_revolutions x this many batches, so that the standard error comes from more batch means.
  int batches_per_revolution = 1;
  // Set by run.target_relative_error: the relative error of E_W and power the convergence
  // table predicts for the fidelity it picked (0: not known). Not a key of its own.
  double predicted_relative_error = 0.0;
  // Set with it when the table picked a periodic slice: the slice in diameters of the table's
  // balls (studies apply it to each design's balls; a scene runs periodic_slice as it is).
  double periodic_slice_diameters = 0.0;
};

struct MillScene {
  PotGeometry pot;
  double speed_rpm = 0.0;          // tumbling speed N
  std::optional<Rocking> rocking;  // absent: a plain tumbling mill
  BallCharge balls;
  WallSurface wall;
  double powder_mass = 0.0;        // W of Eq. 10 [kg]
  dem::ContactLaw law = dem::ContactLaw::linear_voigt;
  double damping_ratio = 1.0;      // zeta, resolved from "critical" or a restitution
  RunSettings run;
  std::vector<double> snapshot_times;  // [s] after spin-up; empty: no snapshots

  double critical_speed() const { return critical_speed_rpm(pot.diameter); }  // [rpm]
  double revolution_period() const { return 60.0 / speed_rpm; }                // [s]
};

}  // namespace millopt::mill
