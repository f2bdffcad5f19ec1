#include "clumpkit/dem/engine/checkpoint.hpp"

#include "clumpkit/atomic_file.hpp"
#include "clumpkit/dem/engine/neighbour_list.hpp"
#include "clumpkit/error.hpp"
#include "clumpkit/hash.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string_view>
#include <fstream>
#include <map>
#include <sstream>

namespace clumpkit::dem {
namespace {

constexpr char magic[8] = {'C', 'K', 'D', 'E', 'M', 'C', 'P', '6'};
constexpr char older_magic[7] = {'C', 'K', 'D', 'E', 'M', 'C', 'P'};

struct Out {
  std::string bytes;
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void vec(const Eigen::Vector3d& v) { put(v.x()), put(v.y()), put(v.z()); }
};

struct In {
  const std::string& bytes;
  std::size_t at = 0;
  std::string name;
  template <class T>
  T get() {
    if (at + sizeof(T) > bytes.size())
      throw Error(fmt::format("checkpoint '{}' is truncated; rerun from the start or from an older checkpoint", name));
    T v;
    std::memcpy(&v, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  Eigen::Vector3d vec() {
    const double x = get<double>(), y = get<double>(), z = get<double>();
    return {x, y, z};
  }
  std::size_t count(std::size_t limit) {
    const auto n = get<std::uint64_t>();
    if (n > limit) throw Error(fmt::format("checkpoint '{}' is corrupt (a count of {})", name, n));
    return static_cast<std::size_t>(n);
  }
};

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const World& w, const RunCursor& c, const std::string& owner) {
  Out o;
  o.bytes.append(magic, sizeof magic);
  o.put(fnv1a(owner));
  o.put(w.time), o.put(w.dt), o.put(static_cast<int>(w.rolling)), o.put(static_cast<int>(w.forces_ready));
  o.vec(w.gravity);
  o.put(static_cast<std::uint64_t>(w.bodies.size()));
  for (const auto& b : w.bodies) {
    o.vec(b.x), o.vec(b.v), o.put(b.q.w()), o.put(b.q.x()), o.put(b.q.y()), o.put(b.q.z()), o.vec(b.L);
    o.put(b.mass), o.vec(b.inertia), o.put(static_cast<int>(b.fixed)), o.vec(b.force), o.vec(b.torque), o.put(b.id);
  }
  o.put(w.next_body_id);
  // Contact histories in key order, so the file itself is deterministic.
  const std::vector<HistoryRecord> histories = contact_histories(w);
  o.put(static_cast<std::uint64_t>(histories.size()));
  for (const auto& h : histories) o.put(h.a), o.put(h.b), o.vec(h.shear), o.vec(h.roll);
  o.put(c.next_output);
  o.put(static_cast<std::uint64_t>(c.frame_times.size()));
  for (double t : c.frame_times) o.put(t);
  o.put(static_cast<std::uint64_t>(c.batches_done.size()));
  for (int b : c.batches_done) o.put(b);
  o.put(static_cast<std::uint64_t>(c.counters.seen.size()));
  for (const auto& seen : c.counters.seen) {
    o.put(static_cast<std::uint64_t>(seen.size()));
    o.bytes.append(reinterpret_cast<const char*>(seen.data()), seen.size());
  }
  o.put(static_cast<std::uint64_t>(c.counters.events.size()));
  for (const auto& e : c.counters.events) o.put(e.time), o.put(e.counter), o.put(e.body);
  o.put(static_cast<std::uint64_t>(w.spheres.size()));
  for (const auto& s : w.spheres) o.put(s.body), o.vec(s.offset), o.put(s.radius), o.put(s.material);
  o.put(fnv1a(o.bytes));
  write_file_atomically(path, o.bytes);
}

bool checkpoint_is_current(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  char tag[sizeof magic] = {};
  return f.read(tag, sizeof tag) && std::memcmp(tag, magic, sizeof magic) == 0;
}

namespace {

// The checkpoint's bytes, its tag and checksum checked (the checksum cut off).
std::string checked_bytes(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(fmt::format("no checkpoint '{}' to resume from; start the run afresh first", path.string()));
  std::stringstream ss;
  ss << f.rdbuf();
  std::string bytes = ss.str();
  if (bytes.size() >= sizeof magic && std::memcmp(bytes.data(), older_magic, sizeof older_magic) == 0 &&
      std::memcmp(bytes.data(), magic, sizeof magic) != 0)
    throw Error(fmt::format("checkpoint '{}' was written by an older clumpkit; rerun from the start", path.string()));
  if (bytes.size() < sizeof magic + 2 * sizeof(std::uint64_t) || std::memcmp(bytes.data(), magic, sizeof magic) != 0)
    throw Error(fmt::format("'{}' is not a clumpkit checkpoint", path.string()));
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof stored, sizeof stored);
  bytes.resize(bytes.size() - sizeof stored);
  if (stored != fnv1a(bytes))
    throw Error(fmt::format("checkpoint '{}' is damaged (its checksum does not match); rerun from the start or from "
                            "a copy", path.string()));
  return bytes;
}

void read_bodies(In& in, World& w, const std::filesystem::path& path) {
  const std::size_t nb = in.count(100000000);
  w.bodies.assign(nb, Body{});
  for (auto& b : w.bodies) {
    b.x = in.vec(), b.v = in.vec();
    const double qw = in.get<double>(), qx = in.get<double>(), qy = in.get<double>(), qz = in.get<double>();
    b.q = Eigen::Quaterniond(qw, qx, qy, qz);
    b.L = in.vec(), b.mass = in.get<double>(), b.inertia = in.vec(), b.fixed = in.get<int>() != 0;
    b.force = in.vec(), b.torque = in.vec(), b.id = in.get<std::uint64_t>();
  }
  w.next_body_id = in.get<std::uint64_t>();
  for (const auto& b : w.bodies)
    if (b.id >= w.next_body_id) throw Error(fmt::format("checkpoint '{}' is corrupt (a body id beyond the ids given)", path.string()));
}

// The run's cursor: the next output time, the frames written, the batches placed, the counters.
void read_cursor(In& in, const World& w, RunCursor& c, const std::filesystem::path& path) {
  c.next_output = in.get<double>();
  c.frame_times.resize(in.count(100000000));
  for (double& t : c.frame_times) t = in.get<double>();
  c.batches_done.resize(in.count(100000000));
  for (int& b : c.batches_done) b = in.get<int>();
  c.counters.seen.resize(in.count(10000));
  for (auto& seen : c.counters.seen) {
    seen.resize(in.count(w.next_body_id));
    for (auto& s : seen) s = in.get<std::uint8_t>();
  }
  c.counters.events.resize(in.count(w.next_body_id * c.counters.seen.size()));
  for (auto& e : c.counters.events) {
    e.time = in.get<double>(), e.counter = in.get<int>(), e.body = in.get<std::uint64_t>();
    if (e.counter < 0 || e.counter >= static_cast<int>(c.counters.seen.size()))
      throw Error(fmt::format("checkpoint '{}' is corrupt (a count of an unknown counter)", path.string()));
  }
}

void read_spheres(In& in, World& w, const std::filesystem::path& path) {
  w.spheres.resize(in.count(1000000000));
  for (auto& s : w.spheres) {
    s.body = in.get<int>(), s.offset = in.vec(), s.radius = in.get<double>(), s.material = in.get<int>();
    if (s.body < 0 || s.body >= static_cast<int>(w.bodies.size()) || s.material < 0 ||
        s.material >= static_cast<int>(w.materials.size()))
      throw Error(fmt::format("checkpoint '{}' does not fit the scenario (materials or bodies differ); resume with the "
                              "scenario that wrote it", path.string()));
  }
}

// Physics too: a checksum proves the bytes are as written, not that an edit before it was sane.
void check_state(const World& w, double end_time, const std::filesystem::path& path) {
  const auto finite = [](const Eigen::Vector3d& v) { return v.allFinite(); };
  bool ok = std::isfinite(w.time) && std::isfinite(w.dt) && w.dt > 0;
  for (const auto& b : w.bodies) ok = ok && finite(b.x) && finite(b.v) && finite(b.L) && std::isfinite(b.q.w()) &&
                                       std::isfinite(b.q.x()) && std::isfinite(b.q.y()) && std::isfinite(b.q.z());
  if (!ok) throw Error(fmt::format("checkpoint '{}' holds a non-finite time, position or velocity; rerun from the start", path.string()));
  const auto refuse = [&](const std::string& what) {
    return Error(fmt::format("checkpoint '{}' holds {}: it was edited or written by a broken run; rerun from the start",
                             path.string(), what));
  };
  if (!(w.time >= 0 && w.time <= end_time + w.dt))
    throw refuse(fmt::format("the time {:g} s, outside the run's 0 to {:g} s", w.time, end_time));
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    const Body& b = w.bodies[i];
    if (!(std::isfinite(b.mass) && b.mass > 0 && b.inertia.allFinite() && b.inertia.minCoeff() > 0))
      throw refuse(fmt::format("body {} with mass {:g} kg and principal moments ({:g}, {:g}, {:g}) kg m^2 (each must be "
                               "positive)", i, b.mass, b.inertia.x(), b.inertia.y(), b.inertia.z()));
    if (!(std::abs(b.q.norm() - 1) < 1e-6)) throw refuse(fmt::format("body {} with an orientation that is not a rotation", i));
    if (!b.force.allFinite() || !b.torque.allFinite()) throw refuse(fmt::format("body {} with a non-finite force", i));
  }
  for (std::size_t i = 0; i < w.spheres.size(); ++i)
    if (!(std::isfinite(w.spheres[i].radius) && w.spheres[i].radius > 0 && w.spheres[i].offset.allFinite()))
      throw refuse(fmt::format("sphere {} with radius {:g} m", i, w.spheres[i].radius));
}

}  // namespace

void read_checkpoint(const std::filesystem::path& path, World& w, RunCursor& c, const std::string& owner, double end_time) {
  const std::string bytes = checked_bytes(path);
  In in{bytes, sizeof magic, path.string()};
  if (in.get<std::uint64_t>() != fnv1a(owner))
    throw Error(fmt::format("checkpoint '{}' belongs to another run (a different scenario, config or clump); resume "
                            "with the inputs that wrote it, or start afresh", path.string()));
  w.time = in.get<double>();
  w.dt = in.get<double>();
  w.rolling = static_cast<RollingModel>(in.get<int>());
  w.forces_ready = in.get<int>() != 0;
  w.gravity = in.vec();
  read_bodies(in, w, path);
  std::vector<HistoryRecord> histories(in.count(1000000000));
  for (auto& h : histories) h.a = in.get<std::uint64_t>(), h.b = in.get<std::uint64_t>(), h.shear = in.vec(), h.roll = in.vec();
  read_cursor(in, w, c, path);
  read_spheres(in, w, path);
  if (in.at != bytes.size())
    throw Error(fmt::format("checkpoint '{}' has {} bytes after its end; it is corrupt", path.string(), bytes.size() - in.at));
  check_state(w, end_time, path);
  for (auto& m : w.meshes) move_wall(m, w.time);
  restore_contact_histories(w, histories);
}

}  // namespace clumpkit::dem
