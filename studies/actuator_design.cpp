// actuator_design: the bogie-actuator sub-mechanism and the 0.3 m step climb
// of thesis Section 4.6.5 (Figs. 4.21-4.26, Tables 4.2-4.3).
//
// Two kinds of points (column `case`):
//   mechanism  the sub-mechanism of Fig. 4.21a solved by the engine's
//              position and velocity problems (chapter4/ActuatorDesign.hpp)
//              at bogie angle `bogie_angle_set_deg`, for each column offset
//              d of `d_values` (Fig. 4.22: d near a reaches the singular
//              configuration, dL/dtheta = 0, at a smaller rotation than d << a);
//   climb      the RCP (data/rovers/rcp.toml, its actuator's Table 4.2
//              geometry) climbing a step of `step_height` with both sides at
//              once, quasi-static rigid geometry, at `progress_m` (mean path
//              travelled by the three wheel centres), and the sub-mechanism
//              at the bogie angle of that pose with the constant actuator
//              force `actuator_force` (Figs. 4.24, 4.26).
// Report: Fig. 4.22 (length and torque vs bogie angle per d, singular angles
// and stroke ends), Fig. 4.23 (side-view snapshots of the climb), Fig. 4.24
// (actuator length during the climb), Fig. 4.26 (bogie torque during the
// climb), thesis_comparison.csv.
//
// Choices where the thesis is silent (each a parameter): the step's distance
// ahead of the front wheel (0.05 m), the end of the climb (the rear wheel
// 0.05 m past the corner arc), the d values of Fig. 4.22 (0.05 m of the
// text, 0.106 m of Table 4.2, 0.189 m = a), the bogie-angle range (+-70 deg).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>

#include "rover/core/Error.hpp"
#include "rover/rovers/description/RoverDescriptionFile.hpp"
#include "rover/studies/Study.hpp"
#include "rover/studies/ThesisComparison.hpp"
#include "rover/studies/chapter4/ActuatorDesign.hpp"

using namespace rover;
namespace ch4 = rover::study::chapter4;

// Named after the file: the predefined studies compile as unity batches
// (studies/CMakeLists.txt), so each file keeps its helpers to itself.
namespace actuator_design_study {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

struct Setup {
  ch4::ActuatorGeometry actuator;  // from the description
  ch4::ClimbGeometry climb;
  double climb_end = 0.0;
  std::filesystem::path file;
};

Setup load(const study::Parameters& p) {
  Setup s;
  s.file = study::dataFile("rovers", p.text("rover"), ".toml");
  const description::RoverDescription d = description::readRoverDescription(s.file);
  s.actuator = ch4::actuatorFromDescription(d, p.text("actuator"));
  const std::string& placement = p.text("placement");
  if (placement == "mirrored") {
    // The other reading of Fig. 4.21a: C and B on the front side of the pivot
    // (C towards the front bogie-arm joint), a, b, c, d unchanged.
    s.actuator.C.x() = -s.actuator.C.x();
    s.actuator.B.x() = -s.actuator.B.x();
  } else if (placement != "rcp") {
    throw InputError("parameter 'placement': '" + placement + "' is neither 'rcp' nor 'mirrored'");
  }
  s.climb = ch4::climbFromDescription(d, p.number("step_height"), p.number("approach"));
  s.climb_end = ch4::climbEndProgress(s.climb, p.number("beyond"));
  return s;
}

// +1 when an extending force turns the bogie front up (dL/dtheta > 0 at the
// design pose), -1 otherwise: the sign of the force command for the step climb.
double climbSense(const ch4::ActuatorGeometry& g) { return ch4::closedFormTransmission(g, 0.0) > 0 ? 1.0 : -1.0; }

struct ActuatorDesign : study::Study {
  study::StudyInfo info() const override {
    return {"actuator_design",
            "Bogie-actuator sub-mechanism (engine loop closure) over the bogie rotation range and the RCP's 0.3 m "
            "step climb with a constant actuator force: actuator length, bogie torque, singularity",
            "Figs. 4.21-4.26, Tables 4.2-4.3"};
  }

  void declare(study::Parameters& p) const override {
    p.addText("rover", "rcp", "-", "rover file (name in data/rovers/ or path) with the actuator and the RCP's wheel names");
    p.addText("actuator", "actuator_starboard", "-", "actuator of the rover file whose geometry (Table 4.2) is used");
    p.addText("placement", "rcp", "-",
              "'rcp': the actuator ends as rcp.toml places them (C and B behind the pivot, towards the middle "
              "bogie-arm joint: an assumption, the thesis's Fig. 4.21a is not in the text); 'mirrored': both ends "
              "reflected to the front side of the pivot");
    p.addNumber("actuator_force", 400.0, "N",
                "constant actuator force (L1143, L1157: 400 N), applied in the sense that turns the bogie front up "
                "relative to the body, moving load from the front to the middle wheel as the step climb needs "
                "(L1394): extending for placement 'rcp', retracting for 'mirrored'")
        .atLeast(0)
        .atMost(1e4);
    p.addNumber("required_torque", 60.0, "N*m", "bogie torque the actuator must give everywhere (L1102)")
        .above(0)
        .atMost(1e4);
    p.addNumbers("d_values", {0.05, 0.106, 0.189}, "m",
                 "column offsets d of Fig. 4.22 (thesis silent on the values shown: 0.05 m of the text L1132, "
                 "0.106 m of Table 4.2, 0.189 m = a, B above C)")
        .atLeast(0)
        .atMost(1);
    p.addNumber("angle_min", -70.0, "deg", "first bogie angle of the mechanism sweep (thesis silent)")
        .atLeast(-170)
        .atMost(170);
    p.addNumber("angle_max", 70.0, "deg", "last bogie angle of the mechanism sweep (thesis silent)")
        .atLeast(-170)
        .atMost(170);
    p.addInteger("angle_points", 141, "-", "bogie angles of the mechanism sweep").atLeast(2).atMost(100000);
    p.addNumber("continuation_step", 2.0, "deg", "largest bogie-angle step between two position problems")
        .atLeast(0.01)
        .atMost(30);
    p.addNumber("step_height", 0.3, "m", "step height (L1098: 0.3 m)").atLeast(0.01).atMost(1);
    p.addNumber("approach", 0.05, "m",
                "distance of the step's wall ahead of the front wheel at the start (thesis silent)")
        .atLeast(0)
        .atMost(5);
    p.addNumber("beyond", 0.05, "m", "the climb ends with the rear wheel this far past the corner arc (thesis silent)")
        .atLeast(0)
        .atMost(5);
    p.addInteger("climb_points", 121, "-", "poses of the climb, evenly spaced in progress").atLeast(2).atMost(100000);
  }

  study::Plan plan(const study::Parameters& p) const override {
    if (!(p.number("angle_min") < p.number("angle_max")))
      throw InputError("parameter 'angle_min': must be below angle_max");
    const Setup s = load(p);
    const double force = climbSense(s.actuator) * p.number("actuator_force");
    const double cstep = p.number("continuation_step") * kDeg;
    std::vector<std::vector<opt::Value>> points;
    const long long na = p.integer("angle_points");
    for (double d : p.numbers("d_values"))
      for (long long k = 0; k < na; ++k) {
        const double a = p.number("angle_min") + (p.number("angle_max") - p.number("angle_min")) * k / (na - 1);
        points.push_back({std::string("mechanism"), d, std::round(a * 1e9) / 1e9, 0.0});
      }
    const long long nc = p.integer("climb_points");
    const double d_rover = std::abs(s.actuator.B.x());
    for (long long k = 0; k < nc; ++k)
      points.push_back({std::string("climb"), d_rover, 0.0, s.climb_end * k / (nc - 1)});

    study::Plan plan;
    plan.inputs = {s.file};
    plan.sweep = opt::Sweep::list({"case", "d_m", "bogie_angle_set_deg", "progress_m"}, std::move(points));
    plan.outputs = {"bogie_angle_deg",   "body_pitch_deg",     "actuator_length_m",   "transmission_m",
                    "bogie_torque_Nm",   "moment_about_D_Nm",  "length_closed_form_m", "transmission_closed_form_m",
                    "within_stroke",     "front_x_m",          "front_y_m",           "middle_x_m",
                    "middle_y_m",        "rear_x_m",           "rear_y_m",            "pivot_x_m",
                    "pivot_y_m",         "position_residual",  "rank",                "equations"};
    plan.evaluate = [s, force, cstep](const opt::Point& x) -> opt::Outputs {
      const bool climb = x.text("case") == "climb";
      const ch4::ActuatorGeometry g = ch4::withColumnOffset(s.actuator, x.number("d_m"));
      ch4::ClimbPose pose;
      double theta = x.number("bogie_angle_set_deg") * kDeg;
      if (climb) {
        pose = ch4::climbAt(s.climb, x.number("progress_m"));
        theta = pose.bogie_angle;
      }
      const ch4::MechanismPose m = ch4::solveMechanism(g, theta, force, cstep);
      opt::Outputs o = {{"bogie_angle_deg", theta / kDeg},
                        {"body_pitch_deg", pose.body_pitch / kDeg},
                        {"actuator_length_m", m.length},
                        {"transmission_m", m.transmission},
                        {"bogie_torque_Nm", m.torque},
                        {"moment_about_D_Nm", m.moment_about_D},
                        {"length_closed_form_m", ch4::closedFormLength(g, theta)},
                        {"transmission_closed_form_m", ch4::closedFormTransmission(g, theta)},
                        {"within_stroke", m.length >= g.min_length && m.length <= g.max_length ? 1.0 : 0.0},
                        {"position_residual", m.residual},
                        {"rank", static_cast<double>(m.rank)},
                        {"equations", static_cast<double>(m.equations)}};
      const std::pair<const char*, const ch4::Vec2*> pts[] = {
          {"front", &pose.front}, {"middle", &pose.middle}, {"rear", &pose.rear}, {"pivot", &pose.pivot}};
      for (const auto& [name, v] : pts) {
        o.emplace_back(std::string(name) + "_x_m", climb ? v->x() : 0.0);
        o.emplace_back(std::string(name) + "_y_m", climb ? v->y() : 0.0);
      }
      return o;
    };
    return plan;
  }

  void report(study::Report& r) const override;
};

// Rows of one case (ok only), sorted by a column.
std::vector<const CsvRow*> rowsOf(const CsvTable& t, const std::string& kind, const std::string& d = "") {
  std::vector<const CsvRow*> out;
  const std::size_t st = t.column("status"), c = t.column("case"), dc = t.column("d_m");
  for (const CsvRow& row : t.rows())
    if (row.fields[st] == "ok" && row.fields[c] == kind && (d.empty() || row.fields[dc] == d)) out.push_back(&row);
  return out;
}

// Bogie angle nearest to 0 where dL/dtheta changes sign on the side where
// the actuator shortens (dL/dtheta < 0 beyond it... the first crossing met
// going from 0 in the direction of decreasing length), linearly interpolated.
double singularAngle(const CsvTable& t, const std::vector<const CsvRow*>& rows, double sense) {
  const std::size_t a = t.column("bogie_angle_deg"), tr = t.column("transmission_m");
  std::vector<std::pair<double, double>> xy;
  for (const CsvRow* row : rows) xy.emplace_back(t.number(*row, a), t.number(*row, tr));
  std::sort(xy.begin(), xy.end());
  if (sense < 0) {
    std::reverse(xy.begin(), xy.end());
  }
  for (std::size_t k = 1; k < xy.size(); ++k) {
    if (sense * xy[k].first < 0) continue;  // only the side of `sense` from 0
    const double y0 = xy[k - 1].second, y1 = xy[k].second;
    if ((y0 > 0) != (y1 > 0)) return xy[k - 1].first + (xy[k].first - xy[k - 1].first) * y0 / (y0 - y1);
  }
  return std::nan("");
}

void ActuatorDesign::report(study::Report& r) const {
  const CsvTable& t = r.results();
  const study::Parameters& p = r.params();
  const double force = p.number("actuator_force");
  const double required = p.number("required_torque");
  const Setup s = load(p);
  auto col = [&](const char* c) { return t.column(c); };

  // ---- Fig. 4.22: the sub-mechanism over the bogie rotation range.
  std::vector<std::string> ds;
  for (const CsvRow* row : rowsOf(t, "mechanism"))
    if (std::find(ds.begin(), ds.end(), row->fields[col("d_m")]) == ds.end()) ds.push_back(row->fields[col("d_m")]);
  // The sense of rotation that shortens the actuator from the design pose.
  const double shorten = ch4::closedFormTransmission(s.actuator, 0.0) > 0 ? -1.0 : 1.0;
  std::map<std::string, double> singular;
  {
    PlotSpec len, tor;
    len.title = "Fig. 4.22: actuator length vs bogie angle (engine loop closure); dashed: Table 4.3 stroke ends";
    len.xlabel = "Bogie angle relative to the body, front up > 0 [deg]";
    len.ylabel = "Actuator length |BC| [m]";
    tor.title = "Fig. 4.22: bogie torque of a " + formatNumber(force) +
                " N actuator vs bogie angle; zero = singular configuration (A, B, C collinear)";
    tor.xlabel = len.xlabel;
    tor.ylabel = "Bogie torque F dL/dtheta [N m]";
    double amin = 1e9, amax = -1e9;
    for (const auto& d : ds) {
      PlotSeries sl, st;
      sl.title = st.title = "d = " + d + " m";
      sl.style = st.style = "lines";
      auto rows = rowsOf(t, "mechanism", d);
      std::sort(rows.begin(), rows.end(), [&](auto* x, auto* y) {
        return t.number(*x, col("bogie_angle_deg")) < t.number(*y, col("bogie_angle_deg"));
      });
      for (const CsvRow* row : rows) {
        const double a = t.number(*row, col("bogie_angle_deg"));
        amin = std::min(amin, a);
        amax = std::max(amax, a);
        sl.x.push_back(a);
        sl.y.push_back(t.number(*row, col("actuator_length_m")));
        st.x.push_back(a);
        st.y.push_back(t.number(*row, col("bogie_torque_Nm")));
      }
      len.series.push_back(sl);
      tor.series.push_back(st);
      singular[d] = singularAngle(t, rows, shorten);
      if (std::isfinite(singular[d]))
        tor.extra.push_back("set arrow from " + formatNumber(singular[d]) + ", graph 0 to " +
                            formatNumber(singular[d]) + ", graph 1 nohead dt 3");
    }
    for (double L : {s.actuator.min_length, s.actuator.max_length}) {
      PlotSeries e;
      e.style = "lines";
      e.dash = 2;
      e.x = {amin, amax};
      e.y = {L, L};
      len.series.push_back(e);
    }
    tor.extra.push_back("set xzeroaxis");
    len.legend_position = tor.legend_position = "outside right";
    r.plot("fig4_22_length", len);
    r.plot("fig4_22_torque", tor);
  }

  // ---- Figs. 4.23, 4.24, 4.26: the climb.
  auto climb = rowsOf(t, "climb");
  std::sort(climb.begin(), climb.end(),
            [&](auto* x, auto* y) { return t.number(*x, col("progress_m")) < t.number(*y, col("progress_m")); });
  double lmin = std::nan(""), lmax = std::nan(""), tmin = std::nan(""), tmax = std::nan(""), amin = std::nan(""),
         amax = std::nan(""), arm_min = std::nan("");
  bool stroke_ok = !climb.empty(), sign_kept = !climb.empty();
  {
    PlotSeries L, T, A;
    L.title = "actuator length";
    T.title = "bogie torque";
    A.title = "bogie angle";
    L.style = T.style = A.style = "lines";
    double sign0 = 0.0;
    for (const CsvRow* row : climb) {
      const double x = t.number(*row, col("progress_m")), l = t.number(*row, col("actuator_length_m")),
                   tq = t.number(*row, col("bogie_torque_Nm")), a = t.number(*row, col("bogie_angle_deg")),
                   arm = std::abs(t.number(*row, col("transmission_m")));
      L.x.push_back(x);
      L.y.push_back(l);
      T.x.push_back(x);
      T.y.push_back(tq);
      A.x.push_back(x);
      A.y.push_back(a);
      lmin = std::isnan(lmin) ? l : std::min(lmin, l);
      lmax = std::isnan(lmax) ? l : std::max(lmax, l);
      tmin = std::isnan(tmin) ? tq : std::min(tmin, tq);
      tmax = std::isnan(tmax) ? tq : std::max(tmax, tq);
      amin = std::isnan(amin) ? a : std::min(amin, a);
      amax = std::isnan(amax) ? a : std::max(amax, a);
      arm_min = std::isnan(arm_min) ? arm : std::min(arm_min, arm);
      stroke_ok = stroke_ok && t.number(*row, col("within_stroke")) == 1.0;
      const double sg = t.number(*row, col("transmission_m")) > 0 ? 1.0 : -1.0;
      if (sign0 == 0.0) sign0 = sg;
      sign_kept = sign_kept && sg == sign0;
    }
    const double x0 = L.x.empty() ? 0.0 : L.x.front(), x1 = L.x.empty() ? 1.0 : L.x.back();
    auto hline = [&](double y, int dash, std::string title) {
      PlotSeries e;
      e.title = std::move(title);
      e.style = "lines";
      e.dash = dash;
      e.x = {x0, x1};
      e.y = {y, y};
      return e;
    };
    // Phases: where each wheel's centre leaves the ground (path 0) and gets on
    // top (the path coordinate of (x_s, h + r)): dotted lines with labels.
    std::vector<std::string> phases;
    {
      const double on_top =
          ch4::profileContact(s.climb, ch4::Vec2(s.climb.step_x, s.climb.step_height + s.climb.radius)).path;
      for (const char* wheel : {"front", "middle", "rear"}) {
        double start = std::nan(""), end = std::nan("");
        for (const CsvRow* row : climb) {
          const ch4::Vec2 c(t.number(*row, t.column(std::string(wheel) + "_x_m")),
                            t.number(*row, t.column(std::string(wheel) + "_y_m")));
          const double path = ch4::profileContact(s.climb, c).path, x = t.number(*row, col("progress_m"));
          if (std::isnan(start) && path > 1e-9) start = x;
          if (std::isnan(end) && path >= on_top - 1e-9) end = x;
        }
        for (double x : {start, end})
          if (std::isfinite(x))
            phases.push_back("set arrow from " + formatNumber(x) + ", graph 0 to " + formatNumber(x) +
                             ", graph 1 nohead dt 2 lw 1.5 lc rgb 'gray50'");
        if (std::isfinite(start))
          phases.push_back("set label '" + std::string(wheel) + "' at " + formatNumber(start) +
                           ", graph 0.97 offset 0.3, 0 font ',9' tc rgb 'gray40'");
      }
    }
    const std::string step = formatNumber(p.number("step_height"));
    PlotSpec fl;
    fl.title = "Fig. 4.24: actuator length while climbing a " + step + " m step (quasi-static geometry)";
    fl.xlabel = "Progress (mean wheel-centre path) [m]; gray: a wheel leaves the ground / gets on top";
    fl.ylabel = "Actuator length [m]";
    fl.series = {L, hline(s.actuator.min_length, 2, "Table 4.3 min / max"), hline(s.actuator.max_length, 2, ""),
                 hline(0.30, 3, "thesis range 0.30-0.39 m (L1134)"), hline(0.39, 3, "")};
    fl.legend_position = "outside right";
    fl.extra = phases;
    r.plot("fig4_24_actuator_length", fl);
    PlotSpec ft;
    ft.title = "Fig. 4.26: bogie torque of the " + formatNumber(force) + " N actuator while climbing a " + step +
               " m step";
    ft.xlabel = fl.xlabel;
    ft.ylabel = "Bogie torque [N m]";
    ft.series = {T, hline(required, 2, "required " + formatNumber(required) + " N m (L1102)")};
    ft.legend_position = "outside right";
    ft.extra = phases;
    ft.extra.push_back("set yrange [0:*]");
    r.plot("fig4_26_bogie_torque", ft);
    PlotSpec fa;
    fa.title = "Bogie angle relative to the body while climbing a " + step + " m step";
    fa.xlabel = fl.xlabel;
    fa.ylabel = "Bogie angle, front up > 0 [deg]";
    fa.series = {A};
    fa.extra = phases;
    r.plot("climb_bogie_angle", fa);
  }
  {
    // Fig. 4.23: side-view snapshots of the climb, one above the other (a
    // filmstrip: snapshot k drawn `gap` lower than the one before), each in
    // one colour: step profile, body line rear wheel -> pivot, bogie middle
    // -> pivot -> front, the three wheels (NaN breaks the line between pieces).
    PlotSpec f;
    f.title = "Fig. 4.23: " + formatNumber(p.number("step_height")) + " m step climb, side view, 1 m between snapshots";
    f.xlabel = "x [m]";
    f.ylabel = "y (snapshot k shifted by -k m) [m]";
    const double xs = s.climb.step_x, h = s.climb.step_height, rad = s.climb.radius, gap = 1.0;
    const double nan = std::nan("");
    const int shots = 6;
    for (int k = 0; k < shots && !climb.empty(); ++k) {
      const CsvRow& row = *climb[(climb.size() - 1) * k / (shots - 1)];
      PlotSeries frame;
      frame.title = "progress " + formatNumber(std::round(t.number(row, col("progress_m")) * 100) / 100) +
                    " m, bogie " + formatNumber(std::round(t.number(row, col("bogie_angle_deg")) * 10) / 10 + 0.0) +
                    " deg";
      frame.style = "lines";
      const double dy = -gap * k;
      auto add = [&](double x, double y) {
        frame.x.push_back(x);
        frame.y.push_back(std::isnan(y) ? y : y + dy);
      };
      auto pt = [&](const std::string& n) {
        return ch4::Vec2(t.number(row, t.column(n + "_x_m")), t.number(row, t.column(n + "_y_m")));
      };
      for (const auto& [x, y] : {std::pair{xs - 1.5, 0.0}, {xs, 0.0}, {xs, h}, {xs + 1.5, h}}) add(x, y);
      add(nan, nan);
      const ch4::Vec2 F = pt("front"), M = pt("middle"), R = pt("rear"), P = pt("pivot");
      for (const ch4::Vec2& v : {R, P, M, P, F}) add(v.x(), v.y());
      for (const ch4::Vec2& c : {F, M, R}) {
        add(nan, nan);
        for (int i = 0; i <= 36; ++i) add(c.x() + rad * std::cos(i * kPi / 18), c.y() + rad * std::sin(i * kPi / 18));
      }
      f.series.push_back(frame);
    }
    f.extra.push_back("set size ratio -1");
    f.legend_position = "outside right";
    r.plot("fig4_23_snapshots", f);
  }

  // ---- thesis_comparison.csv
  const std::string d_rover = formatNumber(std::abs(s.actuator.B.x()));
  std::vector<study::ThesisComparisonRow> rows;
  rows.push_back({"actuator length during the 0.3 m climb, minimum", 0.30, lmin, "m",
                  "thesis L1134, Fig. 4.24 (dynamic simulation); ours: quasi-static rigid geometry, placement " + p.text("placement")});
  rows.push_back({"actuator length during the 0.3 m climb, maximum", 0.39, lmax, "m", "thesis L1134, Fig. 4.24"});
  rows.push_back({"stroke used during the 0.3 m climb", 0.09, lmax - lmin, "m",
                  "thesis L1134 (stroke must be at least 0.09 m)"});
  rows.push_back({"minimum bogie torque during the 0.3 m climb, 400 N actuator", 60.0, tmin, "N*m",
                  "thesis L1157, Fig. 4.26: at least 60 N m maintained; ours with actuator_force = " +
                      formatNumber(force) + " N"});
  rows.push_back({"actuator force that gives the required torque over the whole climb", 400.0, required / arm_min, "N",
                  "thesis L1143 (400 N for 60 N m); ours: required_torque / smallest |dL/dtheta| over the climb"});
  rows.push_back(study::trendRow("the constant actuator force keeps the bogie torque at or above the requirement "
                                 "during the climb",
                                 tmin >= required, "min bogie torque over the climb >= required_torque (L1157)"));
  const auto [stroke_lo, stroke_hi] = ch4::strokeLimitedAngles(s.actuator);
  auto deg1 = [](double rad) { return formatNumber(std::round(rad / kDeg * 10) / 10); };
  rows.push_back(study::trendRow(
      "the climb stays within the Table 4.3 stroke (0.274-0.425 m)", stroke_ok,
      "every climb pose has min_length <= L <= max_length (L1134, L1162, L1164); the stroke allows bogie angles " +
          deg1(std::min(stroke_lo, stroke_hi)) + " .. " + deg1(std::max(stroke_lo, stroke_hi)) +
          " deg, the climb turns the bogie " + formatNumber(std::round(amin * 10) / 10) + " .. " +
          formatNumber(std::round(amax * 10) / 10) + " deg"));
  rows.push_back(study::trendRow("no singular configuration during the climb", sign_kept,
                                 "dL/dtheta keeps its sign over the climb (L1134, Fig. 4.23)"));
  rows.push_back(study::trendRow("the selected 0.152 m stroke covers the stroke the climb needs",
                                 lmax - lmin <= 0.152, "used stroke <= 0.152 m (L1143, L1157)"));
  {
    // Fig. 4.22: d near a meets the singular configuration at a smaller rotation than d << a.
    double small_d = 1e9, large_d = -1e9;
    for (const auto& d : ds) {
      small_d = std::min(small_d, std::stod(d));
      large_d = std::max(large_d, std::stod(d));
    }
    const double s_small = singular[formatNumber(small_d)], s_large = singular[formatNumber(large_d)];
    const bool holds = ds.size() >= 2 && std::isfinite(s_large) &&
                       (!std::isfinite(s_small) || std::abs(s_large) < std::abs(s_small));
    rows.push_back(study::trendRow("larger column offset d meets the singular configuration at a smaller bogie "
                                   "rotation",
                                   holds,
                                   "singular bogie angle |theta_s| for d = " + formatNumber(large_d) + " m (" +
                                       formatNumber(std::round(s_large * 100) / 100) + " deg) below d = " +
                                       formatNumber(small_d) + " m (" +
                                       formatNumber(std::round(s_small * 100) / 100) +
                                       " deg), shortening side (L1132, Fig. 4.22)"));
  }
  study::writeThesisComparison(r.dir() / "thesis_comparison.csv", rows);
  if (!r.quiet()) {
    const auto g4 = study::fourDigits;
    std::cout << "climb of a " << g4(p.number("step_height")) << " m step (placement " << p.text("placement")
              << ", d = " << d_rover << " m): bogie angle " << g4(amin) << " .. " << g4(amax)
              << " deg, actuator length " << g4(lmin) << " .. " << g4(lmax) << " m (thesis, 0.3 m step: 0.30 .. 0.39), bogie torque "
              << g4(tmin) << " .. " << g4(tmax) << " N m at " << g4(force) << " N (thesis, 0.3 m step: >= 60)\n";
    std::cout << "the Table 4.3 stroke " << g4(s.actuator.min_length) << " .. " << g4(s.actuator.max_length)
              << " m allows bogie angles " << deg1(stroke_lo) << " (shortest) and " << deg1(stroke_hi)
              << " (longest) deg\n";
    for (const auto& [d, a] : singular)
      std::cout << "d = " << d << " m: singular configuration (dL/dtheta = 0) at bogie angle " << g4(a) << " deg\n";
  }
}

}  // namespace

ROVER_STUDY(ActuatorDesign);

}  // namespace actuator_design_study
