#pragma once
// The report's pictures, built from journal records: each one readable on its own (title, axis
// names with units, legend). Drawn by gnuplot into DIR/figures; none drawn without gnuplot.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/plot.h"
#include "io/snapshot_writer.h"
#include "mill/convergence.h"

namespace millopt::report {

using Records = std::vector<nlohmann::json>;

// "13.60 ± 0.03" with the error at two significant digits and the value to match.
std::string value_pm(double mean, double error);
std::string number(double v, int significant = 4);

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

// Relative error of E_W and power against wall time, by ladder axis (rungs with a standard error).
io::PlotSpec error_against_wall_time(const std::vector<mill::Rung>& rungs);

}  // namespace millopt::report
