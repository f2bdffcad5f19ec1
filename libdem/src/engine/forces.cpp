// The force evaluation of a step: each body's rotation and spin and its spheres' centres, the
// pair contacts of the neighbour list on threads with a fixed summation order, the wall
// contacts, and the sums per body and per wall.
#include "clumpkit/dem/engine/step.hpp"

#include "clumpkit/error.hpp"
#include "engine/contact_response.hpp"
#include "engine/forces.hpp"
#include "engine/neighbours.hpp"
#include "engine/wall_contacts.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace clumpkit::dem {

namespace {

// Each body's rotation and motion, then (when the list knows which spheres are whose) its
// spheres' centres in the same pass, and how far they have moved since the list's build: returns
// the largest squared distance, or -1 when the spheres were placed in a pass of their own.
double place_spheres(World& w, ContactState& cs, int nt) {
  const std::size_t n = w.spheres.size(), nb = w.bodies.size();
  cs.body_rotation.resize(nb);
  cs.body_motion.resize(nb);
  cs.sphere_xr.resize(n);
  cs.sphere_owner.resize(n);
  const bool grouped = body_spheres_known(w) && cs.reference.size() == n;
  const double moved2 = parallel_for_max(nb, nt, [&](std::size_t b) {
    const Body& body = w.bodies[b];
    const Eigen::Matrix3d R = body.q.toRotationMatrix();
    cs.body_rotation[b] = R;
    const Eigen::Vector3d omega = R * (R.transpose() * body.L).cwiseQuotient(body.inertia);  // w = R I^-1 R^T L
    cs.body_motion[b] = {body.x, body.v, omega, body.mass, body.fixed ? INFINITY : body.mass};
    double most = 0;
    if (grouped)
      for (int i = cs.body_first[b]; i < cs.body_first[b + 1]; ++i) {
        cs.sphere_xr[i] << body.x + R * w.spheres[i].offset, w.spheres[i].radius;
        cs.sphere_owner[i] = {w.spheres[i].body, w.spheres[i].material};
        most = std::max(most, (cs.centre(i) - cs.reference[i]).squaredNorm());
      }
    return most;
  });
  if (grouped) return moved2;
  parallel_for(n, nt, [&](std::size_t i) {
    const Sphere& s = w.spheres[i];
    cs.sphere_xr[i] << w.bodies[s.body].x + cs.body_rotation[s.body] * s.offset, s.radius;
    cs.sphere_owner[i] = {s.body, s.material};
  });
  return -1;
}

// The pair parameters of every two materials, looked up by the pair loop.
void fill_pair_table(const World& w, ContactState& cs) {
  const std::size_t nm = w.materials.size();
  std::vector<PairParameters>& table = cs.parameters;
  table.resize(nm * nm);
  for (std::size_t a = 0; a < nm; ++a)
    for (std::size_t b = 0; b < nm; ++b) table[a * nm + b] = pair_parameters(w, static_cast<int>(a), static_cast<int>(b));
}

// The pair contacts of the neighbour list. Each entry is evaluated once, histories on the
// entries. Per sphere the forces are summed in one fixed order: the entries where it is the
// partner (ascending i), then its own (ascending j), so the result never depends on the thread
// count. Each thread takes one run of rows [lo, hi) and scatters into its own spheres only.
// Entries reaching past their run ("cross" entries: the tail of their rows; found once a build)
// are evaluated first, each thread a share of all of them, their results kept; after a barrier
// each thread starts its spheres from the cross entries that reach them (rows below lo, which
// come first in that order), then walks its rows, scattering the rest and adding its own cross
// entries' kept results in their place. One thread: no cross entries.
struct PairPass {
  World& w;
  ContactState& cs;
  std::size_t n, nm;
  int entries_end;

  static constexpr int prefetch_ahead = 16;  // entries (bench/RESULTS.md: the loop waits on the partner's records)

  std::size_t row_begin(int t, int nts) const { return n * t / nts; }

  // Evaluates entry e of row i: false when the spheres do not touch (the history then ends).
  bool evaluate(std::size_t i, int e, ContactResponse& r, double& worst) __attribute__((always_inline)) {
    const int j = cs.other[e];
    const Eigen::Vector4d d4 = cs.sphere_xr[i] - cs.sphere_xr[j];
    const double reach = cs.sphere_xr[i][3] + cs.sphere_xr[j][3];
    const double dist2 = d4.head<3>().squaredNorm();
    if (dist2 >= reach * reach || dist2 == 0) {
      if (cs.touching[e]) cs.shear[e].setZero(), cs.roll[e].setZero(), cs.touching[e] = 0;
      return false;
    }
    const SphereOwner oi = cs.sphere_owner[i], oj = cs.sphere_owner[j];
    const double ri = cs.sphere_xr[i][3], rj = cs.sphere_xr[j][3];
    const double dist = std::sqrt(dist2);
    ContactGeometry g;
    g.delta = reach - dist;
    g.n = d4.head<3>() / dist;
    g.point = cs.centre(j) + g.n * (rj - 0.5 * g.delta);
    g.r_eff = harmonic(ri, rj);
    g.r_i = ri, g.r_j = rj;
    const BodyMotion& bi = cs.body_motion[oi.body];
    const BodyMotion& bj = cs.body_motion[oj.body];
    g.m_eff = harmonic(bi.contact_mass, bj.contact_mass);
    g.v_rel = point_velocity(bi, g.point) - point_velocity(bj, g.point);
    r = respond(w, g, cs.parameters[oi.material * nm + oj.material], cs.shear[e], cs.roll[e], BodySide{&bi}, BodySide{&bj});
    cs.touching[e] = 1;
    worst = std::max(worst, g.delta / std::min(ri, rj));
    return true;
  }

  void prefetch_partner(int e) const __attribute__((always_inline)) {
    if (e + prefetch_ahead >= entries_end) return;
    const int j = cs.other[e + prefetch_ahead];
    __builtin_prefetch(&cs.sphere_xr[j]);
    __builtin_prefetch(&cs.sphere_owner[j]);
    __builtin_prefetch(&cs.sphere_load[j], 1);
  }

  // The cross entries of nts runs, found when the list or the thread count has changed (the
  // last run reaches past nothing).
  void find_cross_entries(int nts) {
    CrossEntries& c = cs.cross;
    if (c.builds == cs.builds && c.threads == nts) return;
    c.entry.clear(), c.row.clear();
    for (int t = 0; t + 1 < nts; ++t) {
      const std::size_t hi = row_begin(t + 1, nts);
      for (std::size_t i = row_begin(t, nts); i < hi; ++i) {
        int e = cs.first[i + 1];
        while (e > cs.first[i] && static_cast<std::size_t>(cs.other[e - 1]) >= hi) --e;
        for (; e < cs.first[i + 1]; ++e) c.entry.push_back(e), c.row.push_back(static_cast<int>(i));
      }
    }
    c.result.resize(c.entry.size());
    c.builds = cs.builds, c.threads = nts;
  }

  // The kept result of cross entry e (touching).
  const PairResult& cross_result(int e) const {
    const std::vector<int>& entries = cs.cross.entry;
    return cs.cross.result[std::lower_bound(entries.begin(), entries.end(), e) - entries.begin()];
  }

  // Thread t's share of all the cross entries.
  void evaluate_cross_entries(int t, int nts, double& worst) {
    CrossEntries& c = cs.cross;
    const std::size_t m = c.entry.size();
    ContactResponse r;
    for (std::size_t k = m * t / nts; k < m * (t + 1) / nts; ++k)
      if (evaluate(static_cast<std::size_t>(c.row[k]), c.entry[k], r, worst)) c.result[k] = {r.f, r.torque_i, r.torque_j};
  }

  // Each sphere of [lo, hi) starts from the cross entries of lower rows that reach it.
  void start_from_lower_cross_entries(std::size_t lo, std::size_t hi) {
    for (std::size_t j = lo; j < hi; ++j) {
      Eigen::Vector3d f = Eigen::Vector3d::Zero(), tq = Eigen::Vector3d::Zero();
      for (int k = cs.rev_first[j]; k < cs.rev_first[j + 1] && static_cast<std::size_t>(cs.rev_row[k]) < lo; ++k) {
        const int e = cs.rev_entry[k];
        if (!cs.touching[e]) continue;
        const PairResult& c = cross_result(e);
        f -= c.force, tq += c.torque_j;
      }
      cs.sphere_load[j] = {f, tq};
    }
  }

  void walk_rows(std::size_t lo, std::size_t hi, double& worst) {
    ContactResponse r;
    const std::vector<int>& cross = cs.cross.entry;
    // this run's cross entries, in entry order
    std::size_t own = static_cast<std::size_t>(std::lower_bound(cross.begin(), cross.end(), cs.first[lo]) - cross.begin());
    for (std::size_t i = lo; i < hi; ++i)
      for (int e = cs.first[i]; e < cs.first[i + 1]; ++e) {
        prefetch_partner(e);
        const auto j = static_cast<std::size_t>(cs.other[e]);
        if (j >= hi) {
          if (!cs.touching[e]) continue;
          while (cross[own] < e) ++own;
          const PairResult& c = cs.cross.result[own];
          cs.sphere_load[i].force += c.force, cs.sphere_load[i].torque += c.torque_i;
        } else if (evaluate(i, e, r, worst)) {
          SphereLoad &li = cs.sphere_load[i], &lj = cs.sphere_load[j];
          li.force += r.f, li.torque += r.torque_i;
          lj.force -= r.f, lj.torque += r.torque_j;
        }
      }
  }

  double run(int t, int nts) {  // thread t of nts
    const std::size_t lo = row_begin(t, nts), hi = row_begin(t + 1, nts);
    double worst = 0;
    if (nts > 1) {
      evaluate_cross_entries(t, nts, worst);
#pragma omp barrier
    }
    start_from_lower_cross_entries(lo, hi);
    walk_rows(lo, hi, worst);
    return worst;
  }
};

// The pair contacts; returns the largest overlap over radius.
double pair_forces(World& w, ContactState& cs, int nt) {
  const std::size_t n = w.spheres.size();
  cs.sphere_load.resize(n);
  const int pair_threads = (nt <= 1 || n < parallel_min) ? 1 : nt;
  PairPass pass{w, cs, n, w.materials.size(), cs.first[n]};
  pass.find_cross_entries(pair_threads);
  if (pair_threads == 1) return pass.run(0, 1);
  double max_overlap = 0;
#pragma omp parallel num_threads(pair_threads) reduction(max : max_overlap)
  {
    const int nts = omp_get_num_threads();
    if (nts != cs.cross.threads) {  // OpenMP gave fewer threads than asked (the whole team takes this branch)
#pragma omp single
      pass.find_cross_entries(nts);
    }
    max_overlap = std::max(max_overlap, pass.run(omp_get_thread_num(), nts));
  }
  return max_overlap;
}

// The wall contacts of the spheres near walls; returns the largest overlap over radius.
double wall_forces(World& w, const ContactState& cs, int nt) {
  const std::vector<PairParameters>& table = cs.parameters;
  std::string failure;  // an exception may not leave an OpenMP region
  const std::vector<int>& near_walls = cs.wall_spheres;
  const double max_overlap = parallel_for_max(near_walls.size(), nt, [&](std::size_t k) {
    double worst = 0;
    try {
      wall_contacts(w, table, near_walls[k], worst);
    } catch (const Error& e) {
#pragma omp critical(clumpkit_wall_failure)
      if (failure.empty()) failure = e.what();
    }
    return worst;
  });
  if (!failure.empty()) throw Error(failure);
  return max_overlap;
}

// Per body, per sphere: its pair forces, then its wall contacts in slot order; spheres in order.
// Then, with `half_dt` > 0, each free body's half kick by them in the same pass.
void sum_body_loads(World& w, const ContactState& cs, int nt, double half_dt) {
  const std::size_t nb = w.bodies.size();
  parallel_for(nb, nt, [&](std::size_t b) {
    Body& body = w.bodies[b];
    body.force = body.mass * w.gravity;
    body.torque.setZero();
    for (int i = cs.body_first[b]; i < cs.body_first[b + 1]; ++i) {
      Eigen::Vector3d f = cs.sphere_load[i].force, t = cs.sphere_load[i].torque;
      for (int k = 0; k < cs.wall_count[i]; ++k) f += cs.wall_slots_of(i)[k].force, t += cs.wall_slots_of(i)[k].torque;
      body.force += f, body.torque += t;
    }
    if (half_dt > 0 && !body.fixed) {
      body.v += half_dt * body.force / body.mass;  // v += h/2 F / m
      body.L += half_dt * body.torque;             // L += h/2 T
    }
  });
}

}  // namespace

void compute_forces(World& w) { compute_forces_then_kick(w, 0); }

void compute_forces_then_kick(World& w, double half_dt) {
  ContactState& cs = *w.contacts;
  const int nt = thread_count(w);
  if (needs_rebuild(w, place_spheres(w, cs, nt))) build_neighbours(w);
  fill_pair_table(w, cs);
  const double pair_overlap = pair_forces(w, cs, nt);
  w.max_overlap_ratio = std::max(pair_overlap, wall_forces(w, cs, nt));
  sum_body_loads(w, cs, nt, half_dt);
  w.forces_ready = true;
}

WallReactions wall_reactions(const World& w) {
  const ContactState& cs = *w.contacts;
  WallReactions r{std::vector<Eigen::Vector3d>(w.planes.size(), Eigen::Vector3d::Zero()),
                  std::vector<Eigen::Vector3d>(w.meshes.size(), Eigen::Vector3d::Zero())};
  if (!w.forces_ready) return r;
  const std::size_t np = w.planes.size();
  for (int i : cs.wall_spheres)  // ascending; the other spheres have no wall contact
    for (int s = 0; s < cs.wall_count[i]; ++s) {
      const WallContact& c = cs.wall_slots_of(i)[s];
      (static_cast<std::size_t>(c.wall) < np ? r.planes[c.wall] : r.meshes[c.wall - np]) -= c.force;
    }
  return r;
}

}  // namespace clumpkit::dem
