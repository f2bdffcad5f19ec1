// The piling test: a pile of a clump (native engine, with or without its files), the read-out
// of a state held in arrays, and the comparison of two samples.
#include "bindings.hpp"
#include "call_guard.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/bounds.hpp"
#include "clumpkit/dem/piling/pile.hpp"
#include "clumpkit/dem/piling/piling.hpp"
#include "clumpkit/dem/piling/piling_readout.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/shape/clump_file.hpp"
#include "clumpkit/study/sample_comparison.hpp"

#include <pybind11/stl.h>

#include <fmt/format.h>

#include <cmath>
#include <optional>

namespace clumpkit::python {
namespace {

// The preset, then the caller's config (TOML text, the keys of a pile's config file), then the scale.
dem::PilingConfig config_of(const std::string& preset, const std::string& toml, std::optional<double> scale) {
  dem::PilingConfig c = dem::piling_preset(preset);
  if (!toml.empty()) c = dem::parse_piling_config(toml, "config", c);
  if (scale) dem::set_box_scale(c, *scale, "scale");
  return c;
}

Array profile_rows(const std::vector<dem::SurfacePoint>& profile) {
  Array a({static_cast<py::ssize_t>(profile.size()), py::ssize_t{2}});
  double* p = a.mutable_data();
  for (std::size_t i = 0; i < profile.size(); ++i) p[2 * i] = profile[i].x, p[2 * i + 1] = profile[i].z;
  return a;
}

// result.json's keys, and the surface profiles as (k, 2) arrays x, z.
py::dict result_dict(const dem::ReposeResult& r, const dem::PilingConfig& c) {
  py::dict d = py::module_::import("json").attr("loads")(dem::repose_json(r, c));
  d["upper_profile"] = profile_rows(r.upper_profile);
  d["lower_profile"] = profile_rows(r.lower_profile);
  return d;
}

}  // namespace

void bind_pile(py::module_& m) {
  m.def(
      "_pile",
      [](const shape::ClumpDocument& doc, const std::string& preset, const std::string& toml, std::optional<double> scale,
         std::optional<long long> seed, int threads, const std::string& directory, bool frames, bool resume, py::object progress) {
        dem::PilingConfig c = config_of(preset, toml, scale);
        if (seed) {
          if (*seed < 0) throw Error(fmt::format("seed {} is negative; give a whole number >= 0", *seed));
          c.seed = static_cast<std::uint64_t>(*seed);
        }
        checked(threads, thread_count_bound, "threads");
        if (threads > 0) c.threads = threads;
        dem::plan_piling(c, doc.clump);  // the box's errors before any work
        CallGuard guard(std::move(progress));
        const auto report = [&guard](const dem::PilingProgress& p) {
          // Stopped unwinds the run from its progress hook, between steps: the last checkpoint stays whole.
          if (guard.report(p.phase, p.time, p.expected, p.rms_speed, p.wall_seconds)) throw Stopped("the pile was stopped");
        };
        dem::ReposeResult r;
        try {
          py::gil_scoped_release release;
          if (directory.empty()) {
            if (resume) throw Error("resume needs the pile's directory");
            r = dem::run_piling(c, doc.clump, {.dir = {}, .frames = false, .resume = false, .progress = report});
          } else {
            dem::PileRequest request;
            request.dir = directory;
            request.resume = resume;
            request.frames = frames;
            request.progress = report;
            r = dem::run_pile(c, doc.clump, request);
          }
        } catch (const Stopped&) {
          guard.raise_if_stopped();
          throw;
        }
        return result_dict(r, c);
      },
      py::arg("clump"), py::arg("preset"), py::arg("config"), py::arg("scale"), py::arg("seed"), py::arg("threads"),
      py::arg("directory"), py::arg("frames"), py::arg("resume"), py::arg("progress"));

  m.def(
      "_repose",
      [](const py::handle& positions, const py::handle& radii, const py::handle& bodies, const py::object& velocities,
         const std::string& preset, const std::string& toml, std::optional<double> scale, std::optional<double> d_eq, bool check) {
        const Array p = checked_rows(positions, 3, "positions");
        const auto n = p.shape(0);
        const auto r = Array::ensure(radii);
        const auto b = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(bodies);
        if (!r || r.ndim() != 1 || r.shape(0) != n) throw Error(fmt::format("radii must be a 1-d array of {} numbers, one a position", n));
        if (!b || b.ndim() != 1 || b.shape(0) != n) throw Error(fmt::format("body_ids must be a 1-d array of {} whole numbers, one a position", n));
        std::optional<Array> v, speeds;  // velocities (n, 3), or speeds (n,)
        if (!velocities.is_none()) {
          const auto given = Array::ensure(velocities);
          if (given && given.ndim() == 1) speeds = given;
          else v = checked_rows(velocities, 3, "velocities");
        }
        if (v && v->shape(0) != n) throw Error(fmt::format("velocities has {} rows for {} positions", v->shape(0), n));
        if (speeds && speeds->shape(0) != n) throw Error(fmt::format("speeds has {} values for {} positions", speeds->shape(0), n));
        if (n == 0) throw Error("the state holds no spheres");
        std::vector<dem::SeedSphere> state(static_cast<std::size_t>(n));
        for (py::ssize_t i = 0; i < n; ++i) {
          const double radius = r.data()[i];
          if (!(radius > 0 && std::isfinite(radius))) throw Error(fmt::format("radius {:g} at row {}; radii must be positive", radius, i));
          state[i].xyzr = {p.data()[3 * i], p.data()[3 * i + 1], p.data()[3 * i + 2], radius};
          state[i].body = static_cast<long>(b.data()[i]);
          if (v) state[i].speed = Eigen::Vector3d(v->data()[3 * i], v->data()[3 * i + 1], v->data()[3 * i + 2]).norm();
          if (speeds) state[i].speed = speeds->data()[i];
        }
        const dem::PilingConfig c = config_of(preset, toml, scale);
        if (check) dem::check_state_is_a_pile_of(c, state, "the state");
        dem::ReposeResult out;
        {
          py::gil_scoped_release release;
          const double d = d_eq && *d_eq > 0 ? *d_eq : dem::state_equivalent_diameter(state);
          dem::read_out(c, state, d, out);
        }
        return result_dict(out, c);
      },
      py::arg("positions"), py::arg("radii"), py::arg("body_ids"), py::arg("velocities"), py::arg("preset"), py::arg("config"),
      py::arg("scale"), py::arg("d_eq"), py::arg("check"));

  m.def(
      "_read_state",
      [](const std::string& path) {
        const InputScope inputs;
        const auto state = dem::read_final_state(path);
        Array xyz({static_cast<py::ssize_t>(state.size()), py::ssize_t{3}}), radius(static_cast<py::ssize_t>(state.size())),
            speed(static_cast<py::ssize_t>(state.size()));
        py::array_t<long long> body(static_cast<py::ssize_t>(state.size()));
        for (std::size_t i = 0; i < state.size(); ++i) {
          for (int k = 0; k < 3; ++k) xyz.mutable_data()[3 * i + k] = state[i].xyzr[k];
          radius.mutable_data()[i] = state[i].xyzr[3];
          body.mutable_data()[i] = state[i].body;
          speed.mutable_data()[i] = state[i].speed;
        }
        return py::make_tuple(xyz, radius, body, speed);
      },
      py::arg("path"));

  m.def(
      "_compare",
      [](const std::vector<double>& a, const std::vector<double>& b, double alpha, int bins, const std::string& name_a,
         const std::string& name_b) {
        const auto c = study::compare_samples(study::sample_of(name_a, a), study::sample_of(name_b, b), alpha, bins);
        return py::make_tuple(py::module_::import("json").attr("loads")(study::comparison_json(c)), study::comparison_text(c));
      },
      py::arg("a"), py::arg("b"), py::arg("alpha"), py::arg("bins"), py::arg("name_a"), py::arg("name_b"));
}

}  // namespace clumpkit::python
