#include "report/paper_findings.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

#include "report/charts.h"

namespace millopt::report {

namespace {

using Where = std::vector<std::pair<std::string, std::string>>;

// The paper's words, from its Results (reference/ball-mill-dem-paper.txt).
const char* fig3 = "when the coefficient of friction changes without fins, there is also a large change in E_W";
const char* fig4_flat = "when the tumbling rotational speed is 0.8 Nc or less, E_W has substantially the same value";
const char* fig4_change = "when the tumbling rotational speed is 1.0 Nc when there are fins, there is a tendency for E_W to change "
                          "with changes in the coefficient of friction";
const char* fig8_tumbling = "With the tumbling mill, there was an extremely large value in the neighborhood of 0.8 Nc";
const char* fig8_rocking = "with the rocking mill, there was a trend that exhibited an extremely large value in the neighborhood of 1.0 Nc";
const char* fig7 = "at a tumbling rotational speed of 0.8 Nc, the tumbling mill and the rocking mill have a Kp of substantially the "
                   "same value";
const char* fig7_reading = "Fig. 9 puts both mills on one Kp(E_W) line, so their E_W agree";
const char* fig10 = "There was a tendency for E_W to be larger with smaller diameter balls";
const char* fig11_fins = "E_W becomes somewhat higher with the installation of the fins";
const char* fig11_flat = "even if the height of the fins is increased, no large difference was found in the value for E_W";
const char* fig11_max = "In the case of 0.8 Nc, the trend was for E_W to reach a maximum when the fin height was 5 mm";

Finding finding(const char* figure, const char* quote, Claim claim, const char* axis, Where curve) {
  Finding f;
  f.figure = figure;
  f.quote = quote;
  f.claim = claim;
  f.axis = axis;
  f.curve = std::move(curve);
  return f;
}

bool same_label(const std::string& a, const std::string& b) {
  char* end_a = nullptr;
  char* end_b = nullptr;
  const double x = std::strtod(a.c_str(), &end_a), y = std::strtod(b.c_str(), &end_b);
  if (end_a != a.c_str() && *end_a == '\0' && end_b != b.c_str() && *end_b == '\0') return std::abs(x - y) < 1e-9 * (1 + std::abs(x));
  return a == b;
}

bool on(const SweepPoint& p, const Where& where) {
  for (const auto& w : where) {
    const auto it = std::find_if(p.at.begin(), p.at.end(), [&](const auto& c) { return c.first == w.first; });
    if (it == p.at.end() || !same_label(it->second, w.second)) return false;
  }
  return true;
}

std::vector<SweepPoint> curve_of(const std::vector<SweepPoint>& points, const Where& where) {
  std::vector<SweepPoint> c;
  for (const auto& p : points)
    if (on(p, where)) c.push_back(p);
  std::stable_sort(c.begin(), c.end(), [](const auto& a, const auto& b) { return a.x < b.x; });
  return c;
}

// The axis value as the text shows it (lengths in mm).
std::string x_text(const std::string& axis, double x) {
  if (axis == "fin_height" || axis == "ball_diameter") return number(x * 1e3, 3) + " mm";
  if (axis == "speed_fraction") return number(x, 3) + " Nc";
  if (axis == "friction") return "mu " + number(x, 3);
  return number(x, 3);
}

std::string point_text(const std::string& axis, const SweepPoint& p) {
  return value_pm(p.ew, p.ew_error, 1) + " at " + x_text(axis, p.x);
}

double sd_of(const SweepPoint& a, const SweepPoint& b) { return std::hypot(a.ew_error, b.ew_error); }

// A ratio or a percentage to two digits, whole from 99.5 (not 1.9e+03, nor 99.7 as 1e+02).
std::string short_number(double v) {
  if (std::abs(v) < 99.5) return number(v, 2);
  char s[32];
  std::snprintf(s, sizeof s, "%.0f", v);
  return s;
}

const SweepPoint* at_value(const std::vector<SweepPoint>& c, double v) {
  for (const auto& p : c)
    if (std::abs(p.x - v) < 1e-9 * (1 + std::abs(v))) return &p;
  return nullptr;
}

Assessment trend(const Finding& f, const std::vector<SweepPoint>& c, double direction) {
  Assessment a;
  std::string steps;
  for (const auto& p : c) steps += (steps.empty() ? "" : ", ") + point_text(f.axis, p);
  const double d = direction * (c.back().ew - c.front().ew), sd = sd_of(c.front(), c.back());
  std::string against;
  for (std::size_t i = 0; i + 1 < c.size(); ++i) {
    const double step = direction * (c[i + 1].ew - c[i].ew), s = sd_of(c[i], c[i + 1]);
    if (step < -2 * s)
      against += (against.empty() ? "" : "; ") + std::string(direction > 0 ? "falls" : "rises") + " from " + x_text(f.axis, c[i].x) +
                 " to " + x_text(f.axis, c[i + 1].x) + " by " + short_number(-step / s) + " sd";
  }
  a.verdict = !against.empty() ? Verdict::not_reproduced : d > 2 * sd ? Verdict::reproduced : d < -2 * sd ? Verdict::not_reproduced
                                                                                                      : Verdict::within_noise;
  const double change = c.back().ew / c.front().ew - 1;
  a.ours = steps + ": first to last " + (change >= 0 ? "+" : "") + short_number(100 * change) + " % (" + short_number(d / sd) +
           " sd in the paper's direction)" + (against.empty() ? "" : "; but it " + against);
  return a;
}

}  // namespace

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::reproduced: return "reproduced";
    case Verdict::not_reproduced: return "not reproduced";
    case Verdict::within_noise: return "within noise";
  }
  return "?";
}

std::vector<Finding> paper_findings(const std::string& study_name) {
  const std::string key = study_name.substr(0, study_name.find(" ("));
  const Where v06 = {{"speed_fraction", "0.6"}}, v08 = {{"speed_fraction", "0.8"}}, v10 = {{"speed_fraction", "1"}};
  std::vector<Finding> out;
  if (key == "paper-60L-friction without fins") {
    for (const auto& w : {v06, v08, v10}) out.push_back(finding("Fig. 3", fig3, Claim::rises, "friction", w));
  } else if (key == "paper-60L-friction with fins") {
    for (const auto& w : {v06, v08}) out.push_back(finding("Fig. 4", fig4_flat, Claim::flat, "friction", w));
    out.push_back(finding("Fig. 4", fig4_change, Claim::spread_larger, "friction", v10));
  } else if (key == "paper-60L-speed-motion") {
    Finding t = finding("Fig. 8", fig8_tumbling, Claim::maximum_at, "speed_fraction", {{"motion", "tumbling"}});
    t.value = 0.8;
    Finding r = finding("Fig. 8", fig8_rocking, Claim::maximum_at, "speed_fraction", {{"motion", "rocking"}});
    r.value = 1.0;
    Finding e = finding("Figs. 7, 9", fig7, Claim::equal_between, "speed_fraction", {{"motion", "tumbling"}});
    e.versus = {{"motion", "rocking"}};
    e.reading = fig7_reading;
    e.value = 0.8;
    out = {t, r, e};
  } else if (key == "paper-60L-ball-size") {
    out.push_back(finding("Fig. 10", fig10, Claim::falls, "ball_diameter", {}));
  } else if (key == "paper-60L-fin-height") {
    for (const auto& w : {v06, v08}) out.push_back(finding("Fig. 11", fig11_fins, Claim::above_first, "fin_height", w));
    for (const auto& w : {v06, v08}) {
      Finding f = finding("Fig. 11", fig11_flat, Claim::flat, "fin_height", w);
      f.above = 0;
      out.push_back(f);
    }
    Finding m = finding("Fig. 11", fig11_max, Claim::maximum_at, "fin_height", v08);
    m.value = 0.005;
    out.push_back(m);
  }
  return out;
}

Assessment assess(const Finding& f, const std::vector<SweepPoint>& points) {
  Assessment a;
  std::vector<SweepPoint> c = curve_of(points, f.curve);
  if (f.claim == Claim::flat) c.erase(std::remove_if(c.begin(), c.end(), [&](const auto& p) { return !(p.x > f.above); }), c.end());
  if (c.size() < 2 && f.claim != Claim::equal_between) {
    a.ours = "too few points on this curve (" + std::to_string(c.size()) + ")";
    return a;
  }
  switch (f.claim) {
    case Claim::rises: return trend(f, c, 1);
    case Claim::falls: return trend(f, c, -1);
    case Claim::flat: {
      double mean = 0;
      for (const auto& p : c) mean += p.ew / static_cast<double>(c.size());
      const SweepPoint* far = &c.front();
      for (const auto& p : c)
        if (std::abs(p.ew - mean) > std::abs(far->ew - mean)) far = &p;
      const double deviation = std::abs(far->ew - mean) / mean, beyond = std::abs(far->ew - mean) - f.tolerance * mean;
      a.verdict = deviation <= f.tolerance ? Verdict::reproduced : beyond > 2 * far->ew_error ? Verdict::not_reproduced : Verdict::within_noise;
      a.ours = "mean " + number(mean, 3) + " J/(kg s); farthest " + point_text(f.axis, *far) + ", " + short_number(100 * deviation) +
               " % from the mean (\"substantially the same\" read as within " + number(100 * f.tolerance, 2) + " %)";
      return a;
    }
    case Claim::maximum_at: {
      const SweepPoint* p = at_value(c, f.value);
      if (!p) {
        a.ours = "no point at " + x_text(f.axis, f.value);
        return a;
      }
      const SweepPoint* top = &*std::max_element(c.begin(), c.end(), [](const auto& x, const auto& y) { return x.ew < y.ew; });
      bool above_all = true, below_one = false;
      for (const auto& o : c) {
        if (&o == p) continue;
        above_all = above_all && p->ew - o.ew > 2 * sd_of(*p, o);
        below_one = below_one || o.ew - p->ew > 2 * sd_of(*p, o);
      }
      a.verdict = above_all ? Verdict::reproduced : below_one ? Verdict::not_reproduced : Verdict::within_noise;
      a.ours = "largest " + point_text(f.axis, *top) + (top == p ? "" : "; " + point_text(f.axis, *p)) +
               (top == p || below_one ? "" : " (" + short_number((top->ew - p->ew) / sd_of(*top, *p)) + " sd below the largest)");
      if (top == p && !above_all) {
        const SweepPoint* next = nullptr;
        for (const auto& o : c)
          if (&o != p && (!next || o.ew > next->ew)) next = &o;
        a.ours += "; next " + point_text(f.axis, *next) + ", " + short_number((p->ew - next->ew) / sd_of(*p, *next)) + " sd below";
      }
      return a;
    }
    case Claim::above_first: {
      bool all = true, any_below = false;
      double lowest = INFINITY;
      for (std::size_t i = 1; i < c.size(); ++i) {
        all = all && c[i].ew - c[0].ew > 2 * sd_of(c[0], c[i]);
        any_below = any_below || c[0].ew - c[i].ew > 2 * sd_of(c[0], c[i]);
        lowest = std::min(lowest, c[i].ew);
      }
      a.verdict = all ? Verdict::reproduced : any_below ? Verdict::not_reproduced : Verdict::within_noise;
      a.ours = point_text(f.axis, c[0]) + " against " + number(lowest, 3) + " to " +
               number(std::max_element(c.begin() + 1, c.end(), [](const auto& x, const auto& y) { return x.ew < y.ew; })->ew, 3) +
               " with it: at least +" + short_number(100 * (lowest / c[0].ew - 1)) + " %";
      return a;
    }
    case Claim::equal_between: {
      const SweepPoint* p = at_value(c, f.value);
      const auto other = curve_of(points, f.versus);
      const SweepPoint* q = at_value(other, f.value);
      if (!p || !q) {
        a.ours = "no pair of points at " + x_text(f.axis, f.value);
        return a;
      }
      const double mean = 0.5 * (p->ew + q->ew), gap = std::abs(p->ew - q->ew);
      a.verdict = gap <= f.tolerance * mean ? Verdict::reproduced
                  : gap - f.tolerance * mean > 2 * sd_of(*p, *q) ? Verdict::not_reproduced
                                                                 : Verdict::within_noise;
      a.ours = f.curve.front().second + " " + value_pm(p->ew, p->ew_error, 1) + ", " + f.versus.front().second + " " +
               value_pm(q->ew, q->ew_error, 1) + " at " + x_text(f.axis, f.value) + ": " + short_number(100 * gap / mean) +
               " % apart (\"substantially the same\" read as within " + number(100 * f.tolerance, 2) + " %)";
      return a;
    }
    case Claim::spread_larger: {
      const auto spread = [](const std::vector<SweepPoint>& k) {
        const auto [lo, hi] = std::minmax_element(k.begin(), k.end(), [](const auto& x, const auto& y) { return x.ew < y.ew; });
        return std::pair{hi->ew - lo->ew, sd_of(*lo, *hi)};
      };
      const auto [s, s_sd] = spread(c);
      // The other curves: every other combination of the curve's variables.
      std::map<std::string, std::vector<SweepPoint>> others;
      for (const auto& p : points) {
        if (on(p, f.curve)) continue;
        std::string key;
        for (const auto& [variable, label] : p.at)
          if (variable != f.axis) key += (key.empty() ? "" : ", ") + variable + " " + label;
        others[key].push_back(p);
      }
      double widest = 0, widest_sd = 0;
      std::string widest_name;
      for (const auto& [name, k] : others) {
        const auto [o, o_sd] = spread(k);
        if (o > widest) {
          widest = o;
          widest_sd = o_sd;
          widest_name = name;
        }
      }
      const double d = s - widest, sd = std::hypot(s_sd, widest_sd);
      a.verdict = d > 2 * sd ? Verdict::reproduced : d < -2 * sd ? Verdict::not_reproduced : Verdict::within_noise;
      a.ours = "spread over " + f.axis + " " + value_pm(s, s_sd, 1) + " J/(kg s) here against at most " + value_pm(widest, widest_sd, 1) +
               " elsewhere (" + widest_name + "): " + (d >= 0 ? "+" : "") + short_number(d / sd) + " sd";
      return a;
    }
  }
  return a;
}

void add_paper_comparison(ReportDocument& doc, const std::string& study_name, const std::vector<study::Record>& records) {
  const auto findings = paper_findings(study_name);
  if (findings.empty()) return;
  std::vector<std::vector<std::string>> rows;
  for (const auto& f : findings) {
    std::vector<SweepPoint> points;
    for (const auto& r : records) {
      if (!r.measured) continue;
      SweepPoint p;
      for (const auto& c : r.point) {
        p.at.emplace_back(c.variable, c.label.empty() ? number(c.value, 4) : c.label);
        if (c.variable == f.axis) p.x = c.value;
      }
      p.ew = r.measured->specific_impact_energy.mean;
      p.ew_error = r.measured->specific_impact_energy.stderr_;
      points.push_back(std::move(p));
    }
    std::string curve;
    for (const auto& [variable, label] : f.curve) curve += (curve.empty() ? "" : ", ") + variable + " " + label;
    const Assessment a = assess(f, points);
    rows.push_back({f.figure, "\"" + f.quote + "\"" + (f.reading.empty() ? "" : " (read as: " + f.reading + ")"), curve.empty() ? "all points" : curve, a.ours, verdict_name(a.verdict)});
  }
  doc.heading("The paper's findings and ours");
  doc.paragraph("Each finding of the paper for this figure, in its words, beside what our E_W shows (J/(kg s), ± standard error). "
                "Reproduced: our points show it beyond 2 standard deviations of the differences (or, for \"substantially the "
                "same\", within the stated tolerance); not reproduced: they show the opposite beyond 2 standard deviations; "
                "within noise: they cannot tell. The measured curves, with their error bars, are the E_W figure above.");
  doc.table({"figure", "the paper", "curve", "ours", "verdict"}, rows);
}

}  // namespace millopt::report
