// Run output (output.hpp): a VTP frame reads back, through the same reader `clumpkit repose`
// uses, as the world's spheres (centres, radii, bodies, speeds); the .pvd index lists every
// frame at its time; a time-series row has a value under each header column, and the values
// are the world's.
#include "clumpkit/dem/engine/output.hpp"
#include "clumpkit/dem/engine/neighbour_list.hpp"
#include "clumpkit/dem/piling/piling_readout.hpp"
#include "clumpkit/dem/engine/step.hpp"
#include "clumpkit/dem/engine/world_measures.hpp"
#include "support/clump_pour.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <sstream>

using namespace clumpkit;
using namespace clumpkit::dem;

namespace {

World moving_bed() { return test::stepped_pour(120, 3, 10e-3, 8000); }

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line.substr(0, line.find('\n')));
  for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
  return f;
}

}  // namespace

TEST(Output, AFrameReadsBackAsTheWorldsSpheres) {
  const World w = moving_bed();
  const auto dir = test::scratch_dir();
  FrameSeries frames(dir, "frame");
  frames.write(w);
  const std::vector<SeedSphere> back = read_final_state(dir / "frame_00000.vtp");
  ASSERT_EQ(back.size(), w.spheres.size());
  double fastest = 0;
  for (std::size_t i = 0; i < back.size(); ++i) {
    const Sphere& s = w.spheres[i];
    const Body& b = w.bodies[s.body];
    const Eigen::Vector3d c = b.x + b.q * s.offset;
    const Eigen::Vector3d v = b.v + b.omega().cross(b.q * s.offset);  // the sphere centre's velocity
    EXPECT_LT((back[i].xyzr.head<3>() - c).norm(), 1e-9 * 0.01) << i;  // 9 digits of a 1 cm box
    EXPECT_NEAR(back[i].xyzr[3], s.radius, 1e-9 * s.radius) << i;
    EXPECT_EQ(back[i].body, s.body) << i;
    EXPECT_NEAR(back[i].speed, v.norm(), 1e-5 * v.norm() + 1e-12) << i;  // 6 digits per component
    fastest = std::max(fastest, v.norm());
  }
  EXPECT_GT(fastest, 0.01);  // a moving state: the speeds were read, not zeros
}

TEST(Output, TheIndexListsEveryFrameAtItsTime) {
  World w = moving_bed();
  const auto dir = test::scratch_dir();
  FrameSeries frames(dir, "run");
  for (int k = 0; k < 3; ++k) {
    frames.write(w);
    for (int s = 0; s < 100; ++s) step(w);
  }
  EXPECT_EQ(frames.frames(), 3u);
  const std::string pvd = test::read_text(dir / "run.pvd");
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_TRUE(std::filesystem::exists(dir / fmt::format("run_{:05d}.vtp", k)));
    EXPECT_NE(pvd.find(fmt::format("<DataSet timestep=\"{:.9g}\" file=\"run_{:05d}.vtp\"/>", frames.times()[k], k)),
              std::string::npos) << pvd;
  }
  EXPECT_LT(frames.times()[0], frames.times()[1]);
  // A series resumed with the frames already written goes on numbering after them.
  FrameSeries resumed(dir, "run", frames.times());
  resumed.write(w);
  EXPECT_TRUE(std::filesystem::exists(dir / "run_00003.vtp"));
  EXPECT_NE(test::read_text(dir / "run.pvd").find("file=\"run_00000.vtp\""), std::string::npos);
}

TEST(Output, ATimeSeriesRowIsTheWorldUnderItsHeader) {
  const World w = moving_bed();
  const std::vector<std::string> header = fields(time_series_header(w)), row = fields(time_series_row(w));
  ASSERT_EQ(row.size(), header.size());
  ASSERT_EQ(header.size(), 4 + 3 * w.planes.size());
  EXPECT_EQ(header[0], "time_s");
  EXPECT_NEAR(std::stod(row[0]), w.time, 1e-9 * w.time);
  EXPECT_NEAR(std::stod(row[1]), kinetic_energy(w), 5e-9 * kinetic_energy(w));  // 9 digits
  EXPECT_EQ(std::stoul(row[2]), contact_count(w));
  EXPECT_NEAR(std::stod(row[3]), w.max_overlap_ratio, 5e-6 * w.max_overlap_ratio);  // 6 digits
  // The floor (plane 4: z = 0) carries the bed's weight, less what the side walls hold by friction.
  EXPECT_EQ(header[4 + 3 * 4 + 2], "wall4_fz_N");
  const double fz = std::stod(row[4 + 3 * 4 + 2]);
  const double floor_fz = wall_reactions(w).planes[4].z();
  EXPECT_NEAR(fz, floor_fz, 5e-6 * std::abs(floor_fz));
  EXPECT_LT(fz, 0);  // the reaction on the floor points down
}
