#pragma once
// The report's pictures, built from journal records: each one readable on its own (title, axis
// names with units, legend). Drawn by gnuplot into DIR/figures; none drawn without gnuplot.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "grinding/kp_relation.h"
#include "io/plot.h"
#include "io/snapshot_writer.h"
#include "mill/convergence.h"
#include "study/record.h"
#include "study/study.h"

namespace millopt::report {

using Records = std::vector<nlohmann::json>;

// "13.595 ± 0.027": the error to `digits` significant digits (a leading 1 keeps two), the value
// to the same decimal place; a shared power of ten below 1e-3 and from 1e6.
std::string value_pm(double mean, double error, int digits = 2);
// The digits a standard error from `batches` batch means supports: its own relative error is
// about 1 / sqrt(2 (batches - 1)), 71 % for two batches, so one digit below ten batches (0:
// unknown, two).
int error_digits(int batches);
std::string number(double v, int significant = 4);
// The exponent of the last digit value_pm shows for this error: -2 for 0.027 at two digits.
int last_digit(double error, int digits);
// A 95 % interval "3.10-3.75", its bounds to the digits its width supports (its standard
// deviation, a quarter of the width nearly, at `digits` as value_pm would show it).
std::string interval_text(double lower, double upper, int digits);

// A record's figure as the tables show it, with its standard error (NaN: none).
struct Shown {
  double value = NAN, error = NAN;
};
Shown ew_of(const study::Record& r);     // E_W [J/(kg s)]
Shown power_of(const study::Record& r);  // drive power [W]
Shown grinding_hours(const study::Record& r);
// Power x time / powder mass; its error from the time's and the power's relative errors.
Shown specific_energy_of(const study::Record& r);
Shown throughput_of(const study::Record& r);  // [kg/h]; its error the time's relative error
// value_pm at the digits the record's batches support.
std::string shown(const study::Record& r, const Shown& s);
// "#12": a record by its journal index.
std::string record_name(int index);
// "10 mm balls, fin 6 mm, J 0.363, 0.725 Nc", and ", rocking" for a rocking mill, ", friction
// 0.3" where the record's sweep varies the friction.
std::string design_label(const study::Record& r);
// The objective of a record in the units the report shows (grinding time in hours; throughput
// a positive kg/h), with its error; and the unit's label ("grinding time [h]").
Shown objective_shown(const study::Study& st, const study::Record& r);
std::string objective_label(const study::Study& st);

class Figures {
 public:
  explicit Figures(std::string dir);
  bool enabled() const { return enabled_; }
  // Draws figures/<name>.png; returns that relative path, or "" when not drawn.
  std::string draw(const std::string& name, const io::PlotSpec& spec);

 private:
  std::string dir_;
  bool enabled_;
};

// A quantity of the records with its error bars against `x` (record -> x value), one series per
// group (record -> group name, in first-seen order), its points joined in record order when
// `connect` (a sweep's curves; not an optimiser's scatter). Failed records are left out.
io::PlotSpec quantity_plot(const Records& records, const std::function<double(const nlohmann::json&)>& x,
                           const std::function<std::string(const nlohmann::json&)>& group, const std::string& key,
                           const std::string& error_key, double scale, bool connect);

// Eq. 12 D50(t) curves of the given records, D50 in um against hours.
io::PlotSpec grinding_curves(const Records& best, const std::vector<std::string>& names, double initial_d50,
                             double limit_ratio, double target_d50);

// Collision-energy spectra (collisions per second per bin) of the given records, log-log.
io::PlotSpec spectra(const Records& records, const std::vector<std::string>& names);

// The charge seen along the pot axis (all balls projected), coloured by speed, with the shell
// and the fins (count, radial height and width [m]) where the pot had turned to.
struct FinOutline {
  int count = 0;
  double height = 0, width = 0;
};
io::PlotSpec cross_section(const io::ChargeSnapshot& charge, double pot_diameter, double ball_diameter, const FinOutline& fins,
                           const std::string& title);

// The trade-off between grinding time and specific energy: every evaluated design with both
// errors, coloured by drive power (specific energy = power x time / powder mass, so designs of
// one power lie on one line through the origin), infeasible ones apart, and the non-dominated
// designs `front` (record indices) ringed, joined and labelled with their record names (the
// report's table beside it gives their parameters).
io::PlotSpec pareto_plot(const std::vector<study::Record>& records, const std::vector<int>& front);

// The objective of each evaluation in the report's units against its index, one series per ball
// size, the confirmation runs apart, and the best feasible value so far.
io::PlotSpec history_plot(const study::Study& st, const std::vector<study::Record>& records);

// Kp(E_W): the calibration's relation with its 95 % confidence band, the calibrated E_W range
// shaded, the calibration's experiments where known, and the study's designs where their E_W
// falls (on the relation, with E_W's and Kp's errors).
struct KpPoint {
  double ew = 0, ew_error = 0, kp = 0, kp_error = 0;
  std::string group;  // the series it belongs to
};
io::PlotSpec kp_plot(const grinding::KpRelation& relation, const std::vector<KpPoint>& designs,
                     const std::vector<KpPoint>& experiments, bool illustrative);

// Relative error of E_W and power against wall time, by ladder axis (rungs with a standard error).
io::PlotSpec error_against_wall_time(const std::vector<mill::Rung>& rungs);

}  // namespace millopt::report
