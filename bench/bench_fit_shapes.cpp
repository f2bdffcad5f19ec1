// The fitter on shapes the seeds never show it (issue 15): a long bone, a torus, a rough rock, a
// 2 : 1.2 : 1 ellipsoid and the shipped sesame, at N = 10, 20 and 30, inside and free, scored by
// an evaluator that shares no code with the fitter or libshape's metrics: a 200-cell grid of
// (y, z) lines, each line's inside intervals from its own ray-triangle crossings (Möller-Trumbore
// over every triangle) against the spheres' chords; inertia by the same line integrals.
// (The exact mesh volume it is checked against is libshape's signed_volume.)
// Usage: bench_fit_shapes [SESAME.stl] [options below main's Args]
#include "clumpkit/shape/fit_clump.hpp"
#include "clumpkit/shape/mesh_io.hpp"
#include "clumpkit/shape/mesh_properties.hpp"
#include "clumpkit/shape/seed_shapes.hpp"

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

using namespace clumpkit::shape;
using Clock = std::chrono::steady_clock;
constexpr double mm = 1e-3, pi = std::numbers::pi;

namespace {

// ---- shapes (mm, then metres) ----

// pole_to_pole_mesh with p(u, v), u in [0, 1] pole to pole, v in [0, 1) around.
template <class F>
Mesh pole_to_pole(int rings, int segments, F point) {
  return pole_to_pole_mesh(rings, segments, [&](int k, int j) {
    return point(double(k) / rings, double(j) / segments);
  });
}

Mesh outward(Mesh m) {
  if (signed_volume(m) < 0)
    for (auto& f : m.faces) std::swap(f[1], f[2]);
  for (auto& v : m.vertices) v *= mm;
  return m;
}

// A long bone: a surface of revolution along x, length 6 mm, a shaft of radius 0.35 mm between
// two knobs of radius 0.8 mm (smooth maximum of the profiles).
Mesh bone() {
  const auto radius = [](double x) {
    const double shaft = 0.35, knob = 0.8, c = 2.2;
    const auto cap = [&](double d) { return d < knob ? std::sqrt(knob * knob - d * d) : 0.0; };
    const double k = std::max(cap(std::abs(x - c)), cap(std::abs(x + c)));
    const double s = std::abs(x) <= c ? shaft : 0.0;
    return std::sqrt(k * k + s * s);  // smooth-ish union of shaft and knobs
  };
  return outward(pole_to_pole(160, 48, [&](double u, double v) {
    const double x = -3.0 + 6.0 * u, r = radius(x);
    return Eigen::Vector3d(x, r * std::cos(2 * pi * v), r * std::sin(2 * pi * v));
  }));
}

// A torus, R 1.5 mm, tube radius 0.6 mm.
Mesh torus() {
  Mesh m;
  const int nu = 96, nv = 40;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double a = 2 * pi * i / nu, b = 2 * pi * j / nv, r = 1.5 + 0.6 * std::cos(b);
      m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), 0.6 * std::sin(b));
    }
  const auto at = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return outward(m);
}

// A rough rock: a star-shaped surface r(dir) = 1.2 mm (1 + low-order random harmonics, +-25 %)
// with a fine random roughness (+-4 %), squashed to 1 : 0.8 : 0.6.
Mesh rock() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  struct Wave { Eigen::Vector3d k; double a, phase; };
  std::vector<Wave> waves;
  for (int i = 0; i < 12; ++i) waves.push_back({Eigen::Vector3d(u(rng), u(rng), u(rng)) * 2.5, 0.05 * u(rng), pi * u(rng)});
  for (int i = 0; i < 40; ++i) waves.push_back({Eigen::Vector3d(u(rng), u(rng), u(rng)) * 12, 0.008 * u(rng), pi * u(rng)});
  return outward(pole_to_pole(90, 120, [&](double s, double t) {
    const double th = pi * s, ph = 2 * pi * t;
    const Eigen::Vector3d d(std::cos(th), std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph));
    double r = 1;
    for (const auto& w : waves) r += w.a * std::sin(w.k.dot(d) + w.phase);
    return Eigen::Vector3d(1.2 * r * d.x(), 0.96 * r * d.y(), 0.72 * r * d.z());
  }));
}

// A kidney bean: an ellipsoid 3.0 x 1.7 x 1.3 mm bent along its length (the middle 0.35 mm off
// the ends' line), with a shallow dent on the inner side (the hilum).
Mesh bean() {
  return outward(pole_to_pole(90, 120, [&](double s, double t) {
    const double th = pi * s, ph = 2 * pi * t;
    const double x = 1.5 * std::cos(th), y = 0.85 * std::sin(th) * std::cos(ph), z = 0.65 * std::sin(th) * std::sin(ph);
    const double u = x / 1.5, dent = 0.12 * std::exp(-u * u / 0.08) * std::max(0.0, std::cos(ph));
    return Eigen::Vector3d(x, y - 0.35 * u * u - dent, z);
  }));
}

Mesh ellipsoid() {
  SeedShape e;
  e.length = 2 * mm, e.width = 1.2 * mm, e.thickness = 1 * mm;
  return make_seed(e);
}

// ---- the independent evaluator ----

// x of the crossings of the line (., y, z) with every triangle (Möller-Trumbore).
std::vector<double> crossings(const Mesh& m, double y, double z) {
  std::vector<double> xs;
  const Eigen::Vector3d o(0, y, z), d(1, 0, 0);
  for (const auto& f : m.faces) {
    const Eigen::Vector3d a = m.vertices[f[0]], e1 = m.vertices[f[1]] - a, e2 = m.vertices[f[2]] - a;
    const Eigen::Vector3d p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-30) continue;
    const Eigen::Vector3d s = o - a;
    const double bu = s.dot(p) / det;
    if (bu < 0 || bu > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double bv = d.dot(q) / det;
    if (bv < 0 || bu + bv > 1) continue;
    xs.push_back(e2.dot(q) / det);
  }
  std::sort(xs.begin(), xs.end());
  return xs;
}

using Intervals = std::vector<std::pair<double, double>>;

Intervals merged(Intervals v) {
  std::sort(v.begin(), v.end());
  Intervals out;
  for (const auto& iv : v)
    if (!out.empty() && iv.first <= out.back().second) out.back().second = std::max(out.back().second, iv.second);
    else out.push_back(iv);
  return out;
}

Intervals intersect(const Intervals& a, const Intervals& b) {
  Intervals out;
  for (const auto& p : a)
    for (const auto& q : b)
      if (const double lo = std::max(p.first, q.first), hi = std::min(p.second, q.second); hi > lo) out.emplace_back(lo, hi);
  return out;
}

// Volume and second moments (about the origin) of a solid given by its x-intervals on lines.
struct Moments {
  double v = 0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();  // integral of p p^T
  void add(const Intervals& iv, double y, double z, double area) {
    for (const auto& [a, b] : iv) {
      const double l = b - a, x1 = (b * b - a * a) / 2, x2 = (b * b * b - a * a * a) / 3;
      v += area * l;
      s += area * Eigen::Vector3d(x1, y * l, z * l);
      Eigen::Matrix3d m;
      m << x2, y * x1, z * x1, y * x1, y * y * l, y * z * l, z * x1, z * y * l, z * z * l;
      ss += area * m;
    }
  }
  // Principal moments of inertia about the centroid, unit density, ascending.
  Eigen::Vector3d principal() const {
    const Eigen::Vector3d c = s / v;
    const Eigen::Matrix3d second = ss - v * c * c.transpose();
    const Eigen::Matrix3d inertia = second.trace() * Eigen::Matrix3d::Identity() - second;
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues();
  }
};

struct Score {
  double precision = 0, worst_moment = 0;  // P = 1 - |C xor T| / |T|; max_k |I_k,C / I_k,T / (V_C/V_T) - 1|
  double mesh_volume = 0;                  // |T| on the grid, to check against the exact volume
};

Score score(const Mesh& mesh, const std::vector<Sphere>& spheres, int cells = 200) {
  Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
  for (const auto& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  for (const auto& s : spheres)
    lo = lo.cwiseMin(s.centre - Eigen::Vector3d::Constant(s.radius)),
    hi = hi.cwiseMax(s.centre + Eigen::Vector3d::Constant(s.radius));
  const double h = (hi - lo).maxCoeff() / cells;
  Moments t, c, both;
  for (double y = lo.y() + h / 2; y < hi.y(); y += h)
    for (double z = lo.z() + h / 2; z < hi.z(); z += h) {
      const auto xs = crossings(mesh, y + 1e-9 * h, z + 0.7e-9 * h);
      Intervals ti;
      for (std::size_t k = 0; k + 1 < xs.size(); k += 2) ti.emplace_back(xs[k], xs[k + 1]);
      Intervals ci;
      for (const auto& s : spheres) {
        const double r2 = s.radius * s.radius - (y - s.centre.y()) * (y - s.centre.y()) - (z - s.centre.z()) * (z - s.centre.z());
        if (r2 > 0) ci.emplace_back(s.centre.x() - std::sqrt(r2), s.centre.x() + std::sqrt(r2));
      }
      ci = merged(ci);
      t.add(ti, y, z, h * h), c.add(ci, y, z, h * h), both.add(intersect(ti, ci), y, z, h * h);
    }
  Score out;
  out.precision = 1 - (t.v + c.v - 2 * both.v) / t.v;
  out.mesh_volume = t.v;
  const Eigen::Vector3d it = t.principal(), ic = c.principal();
  for (int k = 0; k < 3; ++k) out.worst_moment = std::max(out.worst_moment, std::abs(ic[k] / it[k] / (c.v / t.v) - 1));
  return out;
}


// Options (for the experiments behind bench/RESULTS.md): --counts 10,20,30 --shapes bone,sesame
// (substrings of the names) --containment inside|free|both --min-radius-factor F (the minimum
// radius given as F x the default's T/4, for every N) --volume-samples K --surface-samples K --max-evaluations K
// --waviness W --inertia W --relocation-rounds K --threads K (the fit's starts; 0: every core) --seed K (the fit's).
struct Args {
  std::string sesame;
  std::vector<int> counts{10, 20, 30};
  std::vector<std::string> shapes;
  std::vector<Containment> containments{Containment::inside, Containment::free};
  double min_radius_factor = 0;
  FitOptions options;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a <= s.size()) {
    const std::size_t b = std::min(s.find(',', a), s.size());
    if (b > a) out.push_back(s.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int k = 1; k < argc; ++k) {
    const std::string key = argv[k];
    if (key.rfind("--", 0) != 0) {
      a.sesame = key;
      continue;
    }
    if (k + 1 >= argc) throw std::runtime_error(key + " needs a value");
    const std::string v = argv[++k];
    if (key == "--counts") {
      a.counts.clear();
      for (const auto& c : split(v)) a.counts.push_back(std::stoi(c));
    } else if (key == "--shapes") a.shapes = split(v);
    else if (key == "--containment")
      a.containments = v == "inside" ? std::vector{Containment::inside}
                       : v == "free" ? std::vector{Containment::free}
                                     : std::vector{Containment::inside, Containment::free};
    else if (key == "--min-radius-factor") a.min_radius_factor = std::stod(v);
    else if (key == "--volume-samples") a.options.volume_samples = std::stoi(v);
    else if (key == "--surface-samples") a.options.surface_samples = std::stoi(v);
    else if (key == "--max-evaluations") a.options.max_evaluations = std::stoi(v);
    else if (key == "--waviness") a.options.waviness_weight = std::stod(v);
    else if (key == "--inertia") a.options.inertia_weight = std::stod(v);
    else if (key == "--relocation-rounds") a.options.relocation_rounds = std::stoi(v);
    else if (key == "--threads") a.options.threads = std::stoi(v);
    else if (key == "--seed") a.options.seed = std::stoull(v);
    else throw std::runtime_error("unknown option " + key);
  }
  return a;
}

std::string joined(const std::vector<double>& v, const char* format) {
  std::string out;
  for (std::size_t k = 0; k < v.size(); ++k) out += (k ? " / " : "") + fmt::format(fmt::runtime(format), v[k]);
  return out;
}

}  // namespace

int main(int argc, char** argv) try {
  const Args args = parse(argc, argv);
  std::vector<std::pair<std::string, Mesh>> all{
      {"long bone (6 mm, knobs r 0.8, shaft r 0.35)", bone()},
      {"torus (R 1.5, r 0.6 mm)", torus()},
      {"rough rock (star-shaped, 2.9 x 2.3 x 1.7 mm)", rock()},
      {"ellipsoid 2 : 1.2 : 1 mm", ellipsoid()},
      {"kidney bean (3.0 x 1.7 x 1.3 mm, bent, dented)", bean()}};
  if (!args.sesame.empty()) all.emplace_back("sesame (" + args.sesame + ")", load_mesh(args.sesame));
  std::vector<std::pair<std::string, Mesh>> shapes;
  for (auto& s : all)
    if (args.shapes.empty() ||
        std::any_of(args.shapes.begin(), args.shapes.end(), [&](const std::string& k) { return s.first.find(k) != std::string::npos; }))
      shapes.push_back(std::move(s));
  const auto& n = args.counts;
  const std::string ns = fmt::format("{}", fmt::join(n, " / "));
  fmt::print("| shape | containment | P at N = {} | greedy start alone: P | P - greedy | decay of 1 - P: alpha per step | "
             "worst mass-matched moment % | r_min mm | fit s | grid V_T / exact V_T |\n"
             "|---|---|---|---|---|---|---|---|---|---|\n", ns);
  for (const auto& [name, mesh] : shapes)
    for (const Containment containment : args.containments) {
      FitOptions o = args.options;
      o.containment = containment;
      std::vector<double> p, m, r, sec, alpha, g, lead;
      double vt = 0;
      try {
        if (args.min_radius_factor > 0) o.min_radius = args.min_radius_factor * 0.25 * mesh_properties(mesh).dimensions.thickness;
        const ClumpFitter fitter(mesh, o);
        if (std::getenv("REACH")) {
          fmt::print("{}: reach of balls >= r: ", name);
          for (double f : {1.0, 0.9, 0.8, 0.7, 0.6, 0.5}) fmt::print(" {:.2f} T/4: {:.3f}", f, fitter.reach(f * fitter.min_radius_for(1)));
          fmt::print("\n");
          break;
        }
        for (const int count : n) {
          const auto t0 = Clock::now();
          const FitResult f = fitter.fit(count);
          sec.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
          const Score s = score(mesh, f.spheres);
          p.push_back(s.precision), m.push_back(100 * s.worst_moment), r.push_back(f.min_radius / mm);
          g.push_back(score(mesh, fitter.greedy(count).spheres).precision), lead.push_back(p.back() - g.back());
          vt = s.mesh_volume / signed_volume(mesh);
        }
      } catch (const std::exception& e) {
        fmt::print("| {} | {} | failed: {} |\n", name, containment == Containment::inside ? "inside" : "free", e.what());
        continue;
      }
      // 1 - P ~ N^-alpha between consecutive counts: alpha = ln((1 - P_a)/(1 - P_b)) / ln(N_b / N_a).
      for (std::size_t k = 1; k < p.size(); ++k)
        alpha.push_back(std::log((1 - p[k - 1]) / (1 - p[k])) / std::log(double(n[k]) / n[k - 1]));
      fmt::print("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.5f} |\n", name,
                 containment == Containment::inside ? "inside" : "free", joined(p, "{:.3f}"), joined(g, "{:.3f}"),
                 joined(lead, "{:+.3f}"), joined(alpha, "{:.2f}"),
                 joined(m, "{:.1f}"), joined(r, "{:.3f}"), joined(sec, "{:.1f}"), vt);
      std::fflush(stdout);
    }
} catch (const std::exception& e) {
  fmt::print(stderr, "bench_fit_shapes: {}\n", e.what());
  return 1;
}
