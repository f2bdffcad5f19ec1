#include "engine/neighbours.hpp"

#include "clumpkit/dem/engine/neighbour_list.hpp"
#include "clumpkit/error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

namespace clumpkit::dem {
namespace {

constexpr double default_skin_over_radius = 0.5;  // skin = 0.5 r_max unless set

// History records in (a, b) order: pairs by i then j, wall records after them.
bool by_key(const HistoryRecord& x, const HistoryRecord& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); }


// A dense grid of cells at least `reach` wide over the spheres' bounding box.
struct CellGrid {
  Eigen::Vector3d lo;
  double cell = 1;
  Eigen::Vector3i dims;
  std::vector<int> start, order;  // spheres of cell c: order[start[c] .. start[c+1])

  Eigen::Vector3i coord(const Eigen::Vector3d& p) const {
    return ((p - lo) / cell).array().floor().cast<int>().cwiseMax(0).min(dims.array() - 1);
  }
  int index(const Eigen::Vector3i& c) const { return (c.z() * dims.y() + c.y()) * dims.x() + c.x(); }
};

CellGrid make_grid(const std::vector<Eigen::Vector4d>& xr, double reach) {
  CellGrid g;
  Eigen::Vector3d lo = xr[0].head<3>(), hi = lo;
  for (const auto& x : xr) lo = lo.cwiseMin(x.head<3>()), hi = hi.cwiseMax(x.head<3>());
  g.lo = lo;
  g.cell = reach;
  const double limit = std::max<double>(8.0 * static_cast<double>(xr.size()), 64.0);  // cells per sphere bounded
  for (;;) {
    const Eigen::Vector3d d = ((hi - lo) / g.cell).array().floor() + 1;
    if (d.prod() <= limit) {
      g.dims = d.cast<int>();
      break;
    }
    g.cell *= 1.5;
  }
  const int nc = g.dims.prod();
  std::vector<int> cell_of(xr.size());
  g.start.assign(nc + 1, 0);
  for (std::size_t i = 0; i < xr.size(); ++i) ++g.start[(cell_of[i] = g.index(g.coord(xr[i].head<3>()))) + 1];
  std::partial_sum(g.start.begin(), g.start.end(), g.start.begin());
  g.order.resize(xr.size());
  std::vector<int> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t i = 0; i < xr.size(); ++i) g.order[fill[cell_of[i]]++] = static_cast<int>(i);
  return g;
}

// The pair list: every pair i < j of spheres of different bodies within r_i + r_j + skin,
// as rows per i ([first[i], first[i+1]) of other), partners ascending. Each pair is tested
// once: a cell against itself and its 13 forward neighbours, over cell-ordered copies of the
// centres (contiguous per cell). The rows are sorted, so the list does not depend on nt.
void pair_list(const World& w, const CellGrid& g, double skin, int nt, std::vector<int>& first, std::vector<int>& other) {
  const std::size_t n = w.spheres.size();
  const ContactState& cs = *w.contacts;
  std::vector<Eigen::Vector4d> xr(n);  // centre, r + skin / 2, in cell order
  std::vector<int> body(n);
  parallel_for(n, nt, [&](std::size_t k) {
    const int i = g.order[k];
    xr[k] = cs.sphere_xr[i];
    xr[k][3] += 0.5 * skin;
    body[k] = w.spheres[i].body;
  });
  static constexpr int forward[13][3] = {{1, 0, 0},  {-1, 1, 0}, {0, 1, 0},  {1, 1, 0},  {-1, -1, 1}, {0, -1, 1}, {1, -1, 1},
                                         {-1, 0, 1}, {0, 0, 1},  {1, 0, 1},  {-1, 1, 1}, {0, 1, 1},   {1, 1, 1}};
  const int nc = g.dims.prod();
  std::vector<std::vector<std::uint64_t>> found(std::max(nt, 1));  // (i << 32 | j) per thread
  const auto scan = [&](int c, std::vector<std::uint64_t>& out) {
    const Eigen::Vector3i q0(c % g.dims.x(), (c / g.dims.x()) % g.dims.y(), c / (g.dims.x() * g.dims.y()));
    const auto test = [&](int ka, int kb) {
      if (body[ka] == body[kb]) return;
      const double reach = xr[ka][3] + xr[kb][3];
      if ((xr[ka] - xr[kb]).head<3>().squaredNorm() >= reach * reach) return;
      const auto i = static_cast<std::uint64_t>(g.order[ka]), j = static_cast<std::uint64_t>(g.order[kb]);
      out.push_back(i < j ? i << 32 | j : j << 32 | i);
    };
    for (int ka = g.start[c]; ka < g.start[c + 1]; ++ka)
      for (int kb = ka + 1; kb < g.start[c + 1]; ++kb) test(ka, kb);
    for (const auto& d : forward) {
      const Eigen::Vector3i q = q0 + Eigen::Vector3i(d[0], d[1], d[2]);
      if ((q.array() < 0).any() || (q.array() >= g.dims.array()).any()) continue;
      const int cb = g.index(q);
      for (int ka = g.start[c]; ka < g.start[c + 1]; ++ka)
        for (int kb = g.start[cb]; kb < g.start[cb + 1]; ++kb) test(ka, kb);
    }
  };
  if (nt <= 1 || n < parallel_min) {
    for (int c = 0; c < nc; ++c) scan(c, found[0]);
  } else {
#pragma omp parallel num_threads(nt)
    {
      std::vector<std::uint64_t>& mine = found[omp_get_thread_num()];
#pragma omp for schedule(dynamic, 64)
      for (int c = 0; c < nc; ++c) scan(c, mine);
    }
  }
  first.assign(n + 1, 0);
  for (const auto& f : found)
    for (std::uint64_t p : f) ++first[(p >> 32) + 1];
  std::partial_sum(first.begin(), first.end(), first.begin());
  other.resize(first[n]);
  std::vector<int> fill(first.begin(), first.end() - 1);
  for (const auto& f : found)
    for (std::uint64_t p : f) other[fill[p >> 32]++] = static_cast<int>(p & 0xffffffffu);
  parallel_for(n, nt, [&](std::size_t i) { std::sort(other.begin() + first[i], other.begin() + first[i + 1]); });
}

// Triangle t of mesh k within `reach` of point c (by the triangle's box).
bool near_triangle(const MeshWall& m, int t, const Eigen::Vector3d& c, double reach) {
  const auto& T = m.triangles[t];
  const Eigen::Vector3d &A = m.vertices[T[0]], &B = m.vertices[T[1]], &C = m.vertices[T[2]];
  const Eigen::Vector3d lo = A.cwiseMin(B).cwiseMin(C), hi = A.cwiseMax(B).cwiseMax(C);
  return !((c.array() < lo.array() - reach).any() || (c.array() > hi.array() + reach).any());
}

}  // namespace

bool needs_rebuild(const World& w, double displacement2) {
  const ContactState& cs = *w.contacts;
  const std::size_t n = w.spheres.size();
  if (cs.built_for != n || cs.first.size() != n + 1 || cs.body_first.size() != w.bodies.size() + 1 ||
      cs.mesh_reference.size() != w.meshes.size() || !cs.pending.empty() || displacement2 < 0)
    return true;
  double dw2 = 0;
  for (std::size_t k = 0; k < w.meshes.size(); ++k)
    for (std::size_t v = 0; v < w.meshes[k].vertices.size(); ++v)
      dw2 = std::max(dw2, (w.meshes[k].vertices[v] - cs.mesh_reference[k][v]).squaredNorm());
  const double ds = std::sqrt(displacement2), dw = std::sqrt(dw2);
  return 2 * ds >= cs.skin || ds + dw >= cs.skin;  // a gap can have closed by at most this much
}

namespace {

double largest_radius(const World& w) {
  double r_max = 0;
  for (const auto& s : w.spheres) r_max = std::max(r_max, s.radius);
  return r_max;
}

// Bodies own contiguous runs of spheres (add_body appends them so): each body's first sphere,
// and the skin (the world's, or from the largest radius) when none is set yet.
void index_body_spheres(const World& w, ContactState& cs) {
  const std::size_t n = w.spheres.size(), nb = w.bodies.size();
  cs.body_first.assign(nb + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int b = w.spheres[i].body;
    if (b < 0 || static_cast<std::size_t>(b) >= nb || (i > 0 && b < w.spheres[i - 1].body))
      throw Error("the spheres of each body must be stored together, bodies in order (add bodies with add_body)");
    ++cs.body_first[b + 1];
  }
  std::partial_sum(cs.body_first.begin(), cs.body_first.end(), cs.body_first.begin());
  if (cs.skin <= 0) cs.skin = w.neighbour_skin > 0 ? w.neighbour_skin : default_skin_over_radius * largest_radius(w);
}

// Pair entries, two passes (count, fill) over a grid of cells 2 r_max + skin wide, with the
// histories the old list had carried over, and those pending (a checkpoint's, a reorder's).
void build_pair_entries(const World& w, ContactState& cs, int nt) {
  const std::size_t n = w.spheres.size();
  const double r_max = largest_radius(w);
  std::vector<int> first, other;
  std::vector<Eigen::Vector3d> shear, roll;
  std::vector<std::uint8_t> touching;
  if (n > 1) {
    const CellGrid grid = make_grid(cs.sphere_xr, 2 * r_max + cs.skin);
    pair_list(w, grid, cs.skin, nt, first, other);
    shear.assign(first[n], Eigen::Vector3d::Zero());
    roll.assign(first[n], Eigen::Vector3d::Zero());
    touching.assign(first[n], 0);
    // Carry the history of entries the old list had (both rows ascending in j).
    parallel_for(n, nt, [&](std::size_t i) {
      if (i + 1 >= cs.first.size()) return;
      int o = cs.first[i];
      for (int e = first[i]; e < first[i + 1]; ++e) {
        while (o < cs.first[i + 1] && cs.other[o] < other[e]) ++o;
        if (o < cs.first[i + 1] && cs.other[o] == other[e])
          shear[e] = cs.shear[o], roll[e] = cs.roll[o], touching[e] = cs.touching[o];
      }
    });
  } else {
    first.assign(n + 1, 0);
  }
  // Pending pair histories: both they and the rows ascend in (i, j), so one merge finds them
  // (wall records, a with wall_bit, sort after every pair).
  const std::vector<HistoryRecord>& pend = cs.pending;
  for (std::size_t i = 0, k = 0; i < n && k < pend.size(); ++i) {
    while (k < pend.size() && pend[k].a < i) ++k;  // a pair no longer in reach: history ended
    for (int e = first[i]; e < first[i + 1] && k < pend.size() && pend[k].a == i; ++e) {
      const auto j = static_cast<std::uint64_t>(other[e]);
      while (k < pend.size() && pend[k].a == i && pend[k].b < j) ++k;
      if (k < pend.size() && pend[k].a == i && pend[k].b == j)
        shear[e] = pend[k].shear, roll[e] = pend[k].roll, touching[e] = 1, ++k;
    }
  }
  cs.first.swap(first);
  cs.other.swap(other);
  cs.shear.swap(shear);
  cs.roll.swap(roll);
  cs.touching.swap(touching);
}

// Partner index, for the parallel gather.
void index_partners(ContactState& cs, std::size_t n) {
  const std::size_t ne = cs.other.size();
  cs.rev_first.assign(n + 1, 0);
  for (int j : cs.other) ++cs.rev_first[j + 1];
  std::partial_sum(cs.rev_first.begin(), cs.rev_first.end(), cs.rev_first.begin());
  cs.rev_entry.resize(ne);
  cs.rev_row.resize(ne);
  {
    std::vector<int> fill(cs.rev_first.begin(), cs.rev_first.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      for (int e = cs.first[i]; e < cs.first[i + 1]; ++e) {
        const int k = fill[cs.other[e]]++;
        cs.rev_entry[k] = e, cs.rev_row[k] = static_cast<int>(i);
      }
  }
}

// Mesh-wall candidates: triangles within r + skin of the sphere's centre, grouped by mesh.
void find_mesh_candidates(const World& w, ContactState& cs, int nt) {
  const std::size_t n = w.spheres.size();
  cs.mesh_first.assign(n + 1, 0);
  cs.mesh_id.clear();
  cs.mesh_triangle.clear();
  if (!w.meshes.empty()) {
    std::vector<std::vector<std::pair<int, int>>> per(n);
    parallel_for(n, nt, [&](std::size_t i) {
      for (std::size_t k = 0; k < w.meshes.size(); ++k)
        for (std::size_t t = 0; t < w.meshes[k].triangles.size(); ++t)
          if (near_triangle(w.meshes[k], static_cast<int>(t), cs.centre(i), w.spheres[i].radius + cs.skin))
            per[i].emplace_back(static_cast<int>(k), static_cast<int>(t));
    });
    for (std::size_t i = 0; i < n; ++i) {
      for (const auto& [k, t] : per[i]) cs.mesh_id.push_back(k), cs.mesh_triangle.push_back(t);
      cs.mesh_first[i + 1] = static_cast<int>(cs.mesh_id.size());
    }
  }
}

// Planes within r + skin (planes do not move).
void find_plane_candidates(const World& w, ContactState& cs, int nt) {
  const std::size_t n = w.spheres.size();
  cs.plane_mask.assign(n, 0);
  parallel_for(n, nt, [&](std::size_t i) {
    for (std::size_t k = 0; k < w.planes.size(); ++k) {
      const Plane& pl = w.planes[k];
      if (k >= 64 || (cs.centre(i) - pl.point).dot(pl.normal) < w.spheres[i].radius + cs.skin)
        cs.plane_mask[i] |= std::uint64_t(1) << std::min<std::size_t>(k, 63);
    }
  });
}

// The spheres near any wall get wall slots, each keeping the contacts it had (in their order);
// the pending wall histories go into them. A sphere out of every wall's reach has none (its wall
// contacts have ended).
void fill_wall_slots(const World& w, ContactState& cs) {
  const std::size_t n = w.spheres.size();
  constexpr int slots = ContactState::wall_slots;
  std::vector<int> near, block(n, -1), count(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (cs.plane_mask[i] != 0 || cs.mesh_first[i] != cs.mesh_first[i + 1])
      block[i] = static_cast<int>(near.size()), near.push_back(static_cast<int>(i));
  std::vector<WallContact> wall(near.size() * slots);
  for (int i : near)
    if (static_cast<std::size_t>(i) < cs.wall_block.size() && cs.wall_block[i] >= 0) {
      count[i] = cs.wall_count[i];
      std::copy_n(cs.wall_slots_of(i), count[i], &wall[static_cast<std::size_t>(block[i]) * slots]);
    }
  for (const HistoryRecord& r : cs.pending) {
    if (!(r.a & HistoryRecord::wall_bit)) continue;
    const std::size_t i = r.a & ~HistoryRecord::wall_bit;
    if (i >= n || block[i] < 0 || count[i] == slots) continue;
    WallContact& c = wall[static_cast<std::size_t>(block[i]) * slots + count[i]++];
    c.key = r.b, c.wall = 0, c.shear = r.shear, c.roll = r.roll, c.force.setZero(), c.torque.setZero();
  }
  cs.pending.clear();
  cs.wall_spheres.swap(near);
  cs.wall.swap(wall);
  cs.wall_block.swap(block);
  cs.wall_count.swap(count);
}

}  // namespace

void build_neighbours(World& w) {
  ContactState& cs = *w.contacts;
  const std::size_t n = w.spheres.size();
  const int nt = thread_count(w);
  index_body_spheres(w, cs);
  build_pair_entries(w, cs, nt);
  index_partners(cs, n);
  find_mesh_candidates(w, cs, nt);
  find_plane_candidates(w, cs, nt);
  fill_wall_slots(w, cs);
  cs.reference.resize(n);
  for (std::size_t i = 0; i < n; ++i) cs.reference[i] = cs.centre(i);
  cs.mesh_reference.resize(w.meshes.size());
  for (std::size_t k = 0; k < w.meshes.size(); ++k) cs.mesh_reference[k] = w.meshes[k].vertices;
  cs.built_for = n;
  ++cs.builds;
}

std::size_t contact_count(const World& w) {
  const ContactState& cs = *w.contacts;
  std::size_t c = 0;
  for (auto t : cs.touching) c += t;
  for (int k : cs.wall_count) c += static_cast<std::size_t>(k);
  return c;
}

NeighbourListStats neighbour_list_stats(const World& w) {
  return {.builds = w.contacts->builds, .entries = w.contacts->other.size(), .skin = w.contacts->skin};
}

std::vector<DeepOverlap> overlaps_beyond(const World& w, double ratio) {
  const ContactState& cs = *w.contacts;
  std::vector<DeepOverlap> out;
  if (!body_spheres_known(w) || cs.sphere_xr.size() != w.spheres.size()) return out;  // no evaluation since the last edit
  for (std::size_t i = 0; i + 1 < cs.first.size(); ++i)
    for (int e = cs.first[i]; e < cs.first[i + 1]; ++e) {
      if (!cs.touching[e]) continue;
      const int j = cs.other[e];
      const double ri = cs.sphere_xr[i][3], rj = cs.sphere_xr[j][3];
      const double delta = ri + rj - (cs.centre(i) - cs.centre(j)).norm();  // as forces.cpp measures it
      if (delta / std::min(ri, rj) > ratio) out.push_back({.sphere = static_cast<int>(i), .partner = j, .ratio = delta / std::min(ri, rj)});
    }
  for (int i : cs.wall_spheres)
    for (int s = 0; s < cs.wall_count[i]; ++s) {
      const WallContact& c = cs.wall_slots_of(i)[s];
      if (c.overlap > ratio) out.push_back({.sphere = i, .wall = c.wall, .ratio = c.overlap});
    }
  return out;
}

std::vector<HistoryRecord> contact_histories(const World& w) {
  const ContactState& cs = *w.contacts;
  std::vector<HistoryRecord> out;
  for (std::size_t i = 0; i + 1 < cs.first.size(); ++i)
    for (int e = cs.first[i]; e < cs.first[i + 1]; ++e)
      if (cs.touching[e]) out.push_back({i, static_cast<std::uint64_t>(cs.other[e]), cs.shear[e], cs.roll[e]});
  for (std::size_t i = 0; i < cs.wall_count.size(); ++i)
    for (int s = 0; s < cs.wall_count[i]; ++s) {
      const WallContact& c = cs.wall_slots_of(i)[s];
      out.push_back({i | HistoryRecord::wall_bit, c.key, c.shear, c.roll});
    }
  out.insert(out.end(), cs.pending.begin(), cs.pending.end());  // not yet picked up by a build
  std::sort(out.begin(), out.end(), by_key);
  return out;
}

void restore_contact_histories(World& w, const std::vector<HistoryRecord>& records) {
  const double skin = w.contacts->skin;  // a setting, not state
  const long builds = w.contacts->builds;  // a diagnostic count
  *w.contacts = ContactState{};
  w.contacts->skin = skin;
  w.contacts->builds = builds;
  w.contacts->pending = records;
  std::sort(w.contacts->pending.begin(), w.contacts->pending.end(), by_key);
}

std::size_t memory_bytes(const World& w) {
  const ContactState& cs = *w.contacts;
  const auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t m = bytes(w.bodies) + bytes(w.spheres);
  m += bytes(cs.reference) + bytes(cs.first) + bytes(cs.other) + bytes(cs.shear) + bytes(cs.roll) + bytes(cs.touching) + bytes(cs.sphere_xr) +
       bytes(cs.mesh_first) + bytes(cs.plane_mask) + bytes(cs.rev_first) + bytes(cs.rev_entry) + bytes(cs.rev_row) + bytes(cs.mesh_id) + bytes(cs.mesh_triangle) + bytes(cs.wall) + bytes(cs.wall_block) + bytes(cs.wall_count) + bytes(cs.wall_spheres) +
       bytes(cs.sphere_load) + bytes(cs.body_rotation) +
       bytes(cs.body_motion) + bytes(cs.sphere_owner) + bytes(cs.body_first);
  m += bytes(cs.cross.entry) + bytes(cs.cross.row) + bytes(cs.cross.result);
  return m;
}

}  // namespace clumpkit::dem

namespace clumpkit::dem {

namespace {

// Keeps the bodies order[0], order[1], ... (old indices, each at most once) in that order, with
// their spheres and contact histories. A pair whose spheres change places is stored the other
// way round, its springs negated (they are displacements of i relative to j).
void keep_bodies(World& w, const std::vector<int>& order) {
  std::vector<HistoryRecord> histories = contact_histories(w);
  std::vector<int> body_map(w.bodies.size(), -1), sphere_map(w.spheres.size(), -1);
  std::vector<Body> bodies;
  bodies.reserve(order.size());
  for (int b : order) body_map[b] = static_cast<int>(bodies.size()), bodies.push_back(w.bodies[b]);
  std::vector<Sphere> spheres;
  spheres.reserve(w.spheres.size());
  const ContactState& cs = *w.contacts;
  std::vector<int> first(w.bodies.size() + 1, 0);
  if (body_spheres_known(w)) {
    first = cs.body_first;
  } else {
    for (const auto& sp : w.spheres) ++first[sp.body + 1];
    std::partial_sum(first.begin(), first.end(), first.begin());
  }
  for (int b : order)
    for (int i = first[b]; i < first[b + 1]; ++i) {
      sphere_map[i] = static_cast<int>(spheres.size());
      spheres.push_back(w.spheres[i]);
      spheres.back().body = body_map[b];
    }
  std::vector<HistoryRecord> kept;
  kept.reserve(histories.size());
  for (HistoryRecord h : histories) {
    const bool wall = h.a & HistoryRecord::wall_bit;
    const int a = sphere_map[h.a & ~HistoryRecord::wall_bit];
    if (a < 0) continue;
    if (wall) {
      h.a = static_cast<std::uint64_t>(a) | HistoryRecord::wall_bit;
    } else {
      const int b = sphere_map[h.b];
      if (b < 0) continue;
      h.a = static_cast<std::uint64_t>(std::min(a, b)), h.b = static_cast<std::uint64_t>(std::max(a, b));
      if (a > b) h.shear = -h.shear, h.roll = -h.roll;
    }
    kept.push_back(h);
  }
  w.bodies.swap(bodies);
  w.spheres.swap(spheres);
  restore_contact_histories(w, kept);
}

}  // namespace

void remove_bodies(World& w, const std::vector<char>& drop) {
  if (drop.size() != w.bodies.size()) throw Error("remove_bodies: one flag per body is needed");
  std::vector<int> order;
  for (std::size_t b = 0; b < w.bodies.size(); ++b)
    if (!drop[b]) order.push_back(static_cast<int>(b));
  keep_bodies(w, order);
  w.forces_ready = false;
}

void sort_bodies(World& w) {
  const std::size_t nb = w.bodies.size();
  if (nb < 2) return;
  // Cells about two clump sizes wide (by the spheres' reach from their centres of mass), x slowest:
  // threads take contiguous runs of bodies, so each works on slabs across x.
  double reach = 0;
  for (const auto& sp : w.spheres) reach = std::max(reach, sp.offset.norm() + sp.radius);
  Eigen::Vector3d lo = w.bodies[0].x, hi = lo;
  for (const auto& b : w.bodies) lo = lo.cwiseMin(b.x), hi = hi.cwiseMax(b.x);
  const double cell = std::max(4 * reach, 1e-300);
  const Eigen::Vector3d span = (hi - lo) / cell;
  const long ny = static_cast<long>(span.y()) + 1, nz = static_cast<long>(span.z()) + 1;
  std::vector<std::pair<long, int>> key(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const Eigen::Vector3d c = (w.bodies[b].x - lo) / cell;
    if (!c.allFinite()) return;  // a broken state is reported by the caller's checks, not reordered
    key[b] = {(static_cast<long>(c.x()) * ny + static_cast<long>(c.y())) * nz + static_cast<long>(c.z()), static_cast<int>(b)};
  }
  std::sort(key.begin(), key.end());
  std::vector<int> order(nb);
  bool same = true;
  for (std::size_t k = 0; k < nb; ++k) order[k] = key[k].second, same = same && order[k] == static_cast<int>(k);
  if (!same) keep_bodies(w, order);  // forces and torques travel with their bodies: still valid
}

}  // namespace clumpkit::dem
