#include "clumpkit/dem/piling/piling_readout.hpp"

#include "clumpkit/error.hpp"
#include "piling/json_values.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace clumpkit::dem {
namespace {

// A side with no angle for a reason already said.
SlopeFit said_no_angle() {
  SlopeFit none;
  none.points = -1;
  return none;
}

}  // namespace

void measure_repose(const PilingConfig& c, const std::vector<Eigen::Vector4d>& spheres, double d_eq, ReposeResult& r) {
  const double bin = c.bin_diameters * d_eq;
  const double L = c.L(), a = c.plate(), z = c.divider(), below = z - c.panel_gap - 0.5 * d_eq;
  r.equivalent_diameter = d_eq;
  // The band of each fit runs from the lowest bin (the toe: the plate edge, the floor or a
  // wall) to the highest (the crest).
  const auto fit = [&](const std::vector<SurfacePoint>& p, double z0) { return fit_slope(p, profile_base(p, z0), c.band_trim); };
  // Upper compartment: the slopes left on the fixed plates (wall to plate edge). A surface that
  // drops less than a third of the fill height over the plate did not drain: no slope there.
  const auto drained = [&](double x0, double x1, const char* side) {
    const auto p = surface_profile(spheres, x0, x1, bin, z, INFINITY);
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& q : p) lo = std::min(lo, q.z), hi = std::max(hi, q.z);
    if (!p.empty() && hi - lo >= c.fill() / 3) return fit(p, z);
    r.notes.push_back(fmt::format("the fill on the {} plate did not drain (its surface drops {:.1f} mm of the {:.1f} mm fill): it "
                                  "stood as a cliff at the plate edge, seeds jammed between the walls; no internal angle there",
                                  side, p.empty() ? 0.0 : (hi - lo) * 1e3, c.fill() * 1e3));
    return said_no_angle();
  };
  r.internal.left = drained(0, a, "left");
  r.internal.right = drained(L - a, L, "right");
  // Lower compartment: both flanks of the pile on the floor.
  r.external.left = fit(surface_profile(spheres, 0, 0.5 * L, bin, 0, below), 0);
  r.external.right = fit(surface_profile(spheres, 0.5 * L, L, bin, 0, below), 0);
  r.upper_profile = surface_profile(spheres, 0, L, bin, z, INFINITY);
  r.lower_profile = surface_profile(spheres, 0, L, bin, 0, below);
  const auto check = [&](SlopeFit& f, const char* name) {
    if (f.points < 0) return;
    if (std::isfinite(f.r2) && f.r2 < 0.3) {  // scatter about a flat line: no slope to report
      r.notes.push_back(fmt::format("the {} surface is not a slope (R^2 = {:.2f} over {} bins); no angle there", name, f.r2, f.points));
      f.angle_deg = f.angle_se_deg = NAN;
      return;
    }
    if (!std::isfinite(f.angle_deg))
      r.notes.push_back(fmt::format("the {} surface has {} bins in the {:.0f}-{:.0f} % band between toe and crest, too few to "
                                    "fit: no slope formed (a cliff of seeds jammed between the walls, or a box too small); raise "
                                    "the box scale",
                                    name, f.points, 100 * c.band_trim, 100 * (1 - c.band_trim)));
    else if (f.r2 < 0.8)
      r.notes.push_back(fmt::format("the {} slope is not straight (R^2 = {:.2f} over {} bins)", name, f.r2, f.points));
  };
  check(r.internal.left, "internal left");
  check(r.internal.right, "internal right");
  check(r.external.left, "external left");
  check(r.external.right, "external right");
  // A pile capped by the plates is not a free slope.
  double top = 0;
  for (const auto& p : r.lower_profile) top = std::max(top, p.z);
  if (top > below - d_eq) r.notes.push_back("the pile below reaches the plates: its crest is cut off (fill less or raise the box)");
}

std::vector<ReadoutVariant> repose_sensitivity(const PilingConfig& c, const std::vector<Eigen::Vector4d>& spheres, double d_eq) {
  std::vector<ReadoutVariant> out;
  for (double bins : {0.5, 1.0, 2.0})
    for (double trim : {0.15, 0.2, 0.25}) {
      PilingConfig v = c;
      v.bin_diameters = bins, v.band_trim = trim;
      ReposeResult scratch;
      measure_repose(v, spheres, d_eq, scratch);
      out.push_back({bins, trim, scratch.internal.mean_deg(), scratch.external.mean_deg()});
    }
  return out;
}

void check_state_is_a_pile_of(const PilingConfig& c, const std::vector<SeedSphere>& state, const std::string& what) {
  if (state.empty()) throw Error(fmt::format("{}: no seeds in the state", what));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  double r_max = 0;
  int on_plates = 0;
  for (const SeedSphere& s : state) {
    const Eigen::Vector3d x = s.xyzr.head<3>();
    lo = lo.cwiseMin(x), hi = hi.cwiseMax(x), r_max = std::max(r_max, s.xyzr[3]);
    if (x.z() > c.divider() && (x.x() < c.plate() || x.x() > c.L() - c.plate())) ++on_plates;
  }
  const double strike = c.divider() + c.fill();  // no sphere centre stays above it after the strike-off
  const std::string box = fmt::format("the box {:.1f} x {:.1f} x {:.1f} mm (scale {:g})", c.L() * 1e3, c.H() * 1e3, c.W() * 1e3, c.scale);
  const std::string fix = "give the preset, config and scale the pile ran with (--preset, --config, --scale), or the pile's directory";
  const double tol = 2 * r_max;
  if ((lo.array() < -tol).any() || hi.x() > c.L() + tol || hi.y() > c.W() + tol)
    throw Error(fmt::format("{}: seeds lie outside {} (centres x {:.1f} to {:.1f} mm, y {:.1f} to {:.1f} mm): it is not this box's pile; {}",
                            what, box, lo.x() * 1e3, hi.x() * 1e3, lo.y() * 1e3, hi.y() * 1e3, fix));
  if (hi.x() - lo.x() < 0.5 * c.L() || hi.y() - lo.y() < 0.5 * c.W())
    throw Error(fmt::format("{}: the seeds fill only x {:.1f} to {:.1f} mm, y {:.1f} to {:.1f} mm of {}: a smaller box's pile; {}", what,
                            lo.x() * 1e3, hi.x() * 1e3, lo.y() * 1e3, hi.y() * 1e3, box, fix));
  if (hi.z() > strike + tol)
    throw Error(fmt::format("{}: seeds stand up to {:.1f} mm, above the strike-off level {:.1f} mm of {}: a state from before the "
                            "strike-off (the fill), not a drained pile; give the pile's final state (final.vtp, or its last frame), or {}",
                            what, hi.z() * 1e3, strike * 1e3, box, fix));
  if (on_plates == 0)
    throw Error(fmt::format("{}: no seed rests on either plate (above z = {:.1f} mm, within {:.1f} mm of an end wall) of {}: not a drained "
                            "pile (a pour), so there is no internal slope to measure",
                            what, c.divider() * 1e3, c.plate() * 1e3, box));
}

void read_out(const PilingConfig& c, const std::vector<SeedSphere>& state, double d_eq, ReposeResult& r) {
  RestingSpheres rest = resting_spheres(state, c.moving_speed);
  r.seeds_in_state = rest.seeds;
  r.moving_seeds = rest.moving;
  if (rest.moving > 0)
    r.notes.push_back(fmt::format("{} of {} seeds still moved faster than {:g} m/s and were left out of the read-out", rest.moving,
                                  rest.seeds, c.moving_speed));
  measure_repose(c, rest.spheres, d_eq, r);
  r.sensitivity = repose_sensitivity(c, rest.spheres, d_eq);
  r.final_spheres = std::move(rest.spheres);
}

std::string repose_json(const ReposeResult& r, const PilingConfig& c) {
  const auto num = finite_or_null;
  const auto fit = [&](const SlopeFit& f) {
    return nlohmann::json{{"angle_deg", num(f.angle_deg)},
                          {"angle_se_deg", num(f.angle_se_deg)},
                          {"r2", num(f.r2)},
                          {"bins", f.points},
                          {"x_from_mm", num(f.x_from * 1e3)},
                          {"x_to_mm", num(f.x_to * 1e3)}};
  };
  nlohmann::json sens = nlohmann::json::array();
  for (const auto& v : r.sensitivity)
    sens.push_back({{"bin_diameters", v.bin_diameters},
                    {"band", {v.trim, 1 - v.trim}},
                    {"internal_angle_deg", num(v.internal_deg)},
                    {"external_angle_deg", num(v.external_deg)}});
  nlohmann::json j{{"internal_angle_deg", num(r.internal.mean_deg())},
                   {"internal_angle_se_deg", num(r.internal.se_deg())},
                   {"external_angle_deg", num(r.external.mean_deg())},
                   {"external_angle_se_deg", num(r.external.se_deg())},
                   {"internal", {{"left", fit(r.internal.left)}, {"right", fit(r.internal.right)}}},
                   {"external", {{"left", fit(r.external.left)}, {"right", fit(r.external.right)}}},
                   {"readout",
                    {{"equivalent_diameter_mm", r.equivalent_diameter * 1e3},
                     {"bin_mm", c.bin_diameters * r.equivalent_diameter * 1e3},
                     {"band", {c.band_trim, 1 - c.band_trim}},
                     {"moving_speed", c.moving_speed},
                     {"seeds_in_state", r.seeds_in_state},
                     {"moving_seeds_left_out", r.moving_seeds}}},
                   {"sensitivity", sens},
                   {"drain_readouts", drain_readouts_json(r.drain_readouts)},
                   {"bulk_density", r.bulk_density},
                   {"solid_fraction", r.solid_fraction},
                   {"particles", r.particles},
                   {"spheres", r.spheres},
                   {"simulated_seconds", r.simulated_seconds},
                   {"wall_seconds", r.wall_seconds},
                   {"time_step", r.time_step},
                   {"open_time", r.open_time},
                   {"max_overlap_over_radius", r.max_overlap},
                   {"came_to_rest", r.came_to_rest},
                   {"drain_end", r.drain_end},
                   {"scale", c.scale},
                   {"box_mm", {c.L() * 1e3, c.H() * 1e3, c.W() * 1e3}},
                   {"notes", r.notes},
                   {"failed", r.failed},
                   {"fingerprint", r.fingerprint}};
  return j.dump(2) + "\n";
}

ReposeResult repose_from_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("cannot read '{}'", path.string()));
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    const auto num = number_or_nan;
    const auto fit = [&](const nlohmann::json& f) {
      SlopeFit s;
      s.angle_deg = num(f.at("angle_deg")), s.angle_se_deg = num(f.at("angle_se_deg")), s.r2 = num(f.at("r2"));
      s.points = f.at("bins").get<int>();
      s.x_from = num(f.at("x_from_mm")) * 1e-3, s.x_to = num(f.at("x_to_mm")) * 1e-3;
      return s;
    };
    ReposeResult r;
    r.internal.left = fit(j.at("internal").at("left")), r.internal.right = fit(j.at("internal").at("right"));
    r.external.left = fit(j.at("external").at("left")), r.external.right = fit(j.at("external").at("right"));
    for (const auto& v : j.at("sensitivity"))
      r.sensitivity.push_back({v.at("bin_diameters").get<double>(), v.at("band").at(0).get<double>(), num(v.at("internal_angle_deg")),
                               num(v.at("external_angle_deg"))});
    const auto& ro = j.at("readout");
    r.equivalent_diameter = ro.at("equivalent_diameter_mm").get<double>() * 1e-3;
    r.seeds_in_state = ro.at("seeds_in_state").get<int>(), r.moving_seeds = ro.at("moving_seeds_left_out").get<int>();
    r.drain_readouts = drain_readouts_from_json(j.at("drain_readouts"));
    r.bulk_density = num(j.at("bulk_density")), r.solid_fraction = num(j.at("solid_fraction"));
    r.particles = j.at("particles").get<int>(), r.spheres = j.at("spheres").get<int>();
    r.simulated_seconds = j.at("simulated_seconds").get<double>(), r.wall_seconds = j.at("wall_seconds").get<double>();
    r.time_step = j.at("time_step").get<double>(), r.open_time = j.at("open_time").get<double>();
    r.came_to_rest = j.at("came_to_rest").get<bool>();
    r.max_overlap = j.value("max_overlap_over_radius", 0.0);
    r.drain_end = j.at("drain_end").get<std::string>();
    r.notes = j.at("notes").get<std::vector<std::string>>();
    r.failed = j.value("failed", false);
    r.fingerprint = j.value("fingerprint", std::string());
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("'{}' is not a pile's result.json ({}); delete it to run the pile again", path.string(), e.what()));
  }
}

}  // namespace clumpkit::dem
