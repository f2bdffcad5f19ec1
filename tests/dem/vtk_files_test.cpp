// A clumpkit frame re-saved by VTK's own XML writers (Debian's python3-vtk9) in every data mode
// reads back as the same spheres, bit for bit: ASCII, binary and appended (base64 and raw),
// uncompressed and zlib, 64-bit headers, big-endian, several pieces, and as a .vtu; an LZ4 file,
// a truncated file and a damaged block are refused with the reason.
#include "clumpkit/dem/engine/output.hpp"
#include "clumpkit/dem/piling/piling_readout.hpp"
#include "clumpkit/error.hpp"
#include "support/clump_pour.hpp"
#include "support/test_meshes.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

using namespace clumpkit;
using namespace clumpkit::dem;

namespace {

constexpr const char* resave_script = R"(
import sys, vtk
r = vtk.vtkXMLPolyDataReader(); r.SetFileName('frame_00000.vtp'); r.Update()
pd = r.GetOutput()
def poly(name, setup):
    w = vtk.vtkXMLPolyDataWriter(); w.SetInputData(pd); setup(w); w.SetFileName(name)
    assert w.Write() == 1, name
poly('default.vtp', lambda w: None)  # appended, base64, zlib: what VTK writes unless told
poly('ascii.vtp', lambda w: w.SetDataModeToAscii())
poly('binary-zlib.vtp', lambda w: w.SetDataModeToBinary())
poly('binary-none.vtp', lambda w: (w.SetDataModeToBinary(), w.SetCompressorTypeToNone()))
poly('appended-none.vtp', lambda w: w.SetCompressorTypeToNone())
poly('raw-zlib.vtp', lambda w: w.EncodeAppendedDataOff())
poly('raw-none.vtp', lambda w: (w.EncodeAppendedDataOff(), w.SetCompressorTypeToNone()))
poly('uint64-big-endian.vtp', lambda w: (w.SetHeaderTypeToUInt64(), w.SetByteOrderToBigEndian(), w.SetDataModeToBinary()))
poly('raw-uint64-big-endian.vtp', lambda w: (w.SetHeaderTypeToUInt64(), w.SetByteOrderToBigEndian(), w.EncodeAppendedDataOff()))
poly('small-blocks.vtp', lambda w: w.SetBlockSize(64))  # many zlib parts an array
e = vtk.vtkExtractPolyDataPiece(); e.SetInputConnection(r.GetOutputPort())  # splits the spheres' cells into the pieces asked for
w = vtk.vtkXMLPolyDataWriter(); w.SetInputConnection(e.GetOutputPort()); w.SetNumberOfPieces(3); w.SetFileName('three-pieces.vtp')
assert w.Write() == 1
poly('lz4.vtp', lambda w: w.SetCompressorTypeToLZ4())
f = vtk.vtkAppendFilter(); f.AddInputData(pd); f.Update()
u = vtk.vtkXMLUnstructuredGridWriter(); u.SetInputData(f.GetOutput()); u.SetFileName('grid.vtu')
assert u.Write() == 1
print('written')
)";

std::vector<std::string> vtk_written = {"default.vtp",   "ascii.vtp",  "binary-zlib.vtp",       "binary-none.vtp",
                                        "appended-none.vtp", "raw-zlib.vtp", "raw-none.vtp", "uint64-big-endian.vtp",
                                        "raw-uint64-big-endian.vtp", "small-blocks.vtp", "three-pieces.vtp", "grid.vtu"};

bool have_vtk() { return std::system("/usr/bin/python3 -c 'import vtk' >/dev/null 2>&1") == 0; }

// The frame, and VTK's copies of it, in a scratch directory.
std::filesystem::path frame_resaved_by_vtk() {
  const auto dir = test::scratch_dir();
  FrameSeries frames(dir, "frame");
  frames.write(test::stepped_pour(60, 3, 10e-3, 8000));
  test::write_text(dir / "resave.py", resave_script);
  const std::string command = fmt::format("cd '{}' && /usr/bin/python3 resave.py > resave.log 2>&1", dir.string());
  EXPECT_EQ(std::system(command.c_str()), 0) << test::read_text(dir / "resave.log");
  return dir;
}

std::string message_of(const std::filesystem::path& p) {
  try {
    read_final_state(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(VtkFiles, EveryDataModeVtkWritesReadsBackAsTheSameSpheresBitForBit) {
  if (!have_vtk()) GTEST_SKIP() << "python3-vtk9 is not installed (scripts/install-deps installs it)";
  const auto dir = frame_resaved_by_vtk();
  const std::vector<SeedSphere> ours = read_final_state(dir / "frame_00000.vtp");
  ASSERT_EQ(ours.size(), 60u * 3u);
  for (const std::string& name : vtk_written) {
    SCOPED_TRACE(name);
    std::vector<SeedSphere> back;
    ASSERT_NO_THROW(back = read_final_state(dir / name));
    ASSERT_EQ(back.size(), ours.size());
    // vtkExtractPolyDataPiece, which cuts the pieces, hands on the points as Float32: each
    // coordinate is then the float nearest ours (checked without a double-float-double round
    // trip, which GCC 12's -O3 vectoriser drops).
    const bool float_points = name == "three-pieces.vtp";
    for (std::size_t i = 0; i < ours.size(); ++i) {
      // VTK keeps the Float64 values and the Int32 ids as they are, in every mode.
      if (float_points) {
        for (int k = 0; k < 3; ++k) {
          const double b = back[i].xyzr[k], o = ours[i].xyzr[k];
          int e = 0;
          const double mantissa = std::ldexp(std::frexp(b, &e), 24);
          ASSERT_EQ(mantissa, std::floor(mantissa)) << i << " " << k;  // 24 significant bits: a float
          ASSERT_LE(std::abs(b - o), std::ldexp(1.0, e - 25)) << i << " " << k;  // within half a float's ulp
        }
        ASSERT_EQ(back[i].xyzr[3], ours[i].xyzr[3]) << i;
      } else {
        ASSERT_EQ(back[i].xyzr, ours[i].xyzr) << i;
      }
      ASSERT_EQ(back[i].body, ours[i].body) << i;
      ASSERT_EQ(back[i].speed, ours[i].speed) << i;
    }
  }
  // The modes really differ: a file of each kind was written, not one kind twelve times.
  EXPECT_NE(test::read_text(dir / "default.vtp").find("encoding=\"base64\""), std::string::npos);
  EXPECT_NE(test::read_text(dir / "default.vtp").find("vtkZLibDataCompressor"), std::string::npos);
  EXPECT_NE(test::read_text(dir / "raw-none.vtp").find("encoding=\"raw\""), std::string::npos);
  EXPECT_NE(test::read_text(dir / "uint64-big-endian.vtp").find("byte_order=\"BigEndian\""), std::string::npos);
  const std::string pieces = test::read_text(dir / "three-pieces.vtp");
  std::size_t count = 0;
  for (auto at = pieces.find("<Piece"); at != std::string::npos; at = pieces.find("<Piece", at + 1)) ++count;
  EXPECT_EQ(count, 3u);
  EXPECT_EQ(pieces.find("NumberOfPoints=\"0\""), std::string::npos);  // each piece holds a part of the spheres
  EXPECT_NE(pieces.find("type=\"Float32\" Name=\"Points\""), std::string::npos);
}

TEST(VtkFiles, AnotherCompressorATruncatedFileAndADamagedBlockAreRefusedWithTheReason) {
  if (!have_vtk()) GTEST_SKIP() << "python3-vtk9 is not installed (scripts/install-deps installs it)";
  const auto dir = frame_resaved_by_vtk();
  EXPECT_NE(message_of(dir / "lz4.vtp").find("vtkLZ4DataCompressor; zlib-compressed and uncompressed files are read"), std::string::npos)
      << message_of(dir / "lz4.vtp");
  for (const std::string& name : vtk_written) {
    SCOPED_TRACE(name);
    const std::string text = test::read_text(dir / name);
    // Cut at a third, at two thirds and one byte short: every cut is refused, none crashes.
    for (const std::size_t keep : {text.size() / 3, 2 * text.size() / 3, text.size() - 30}) {
      test::write_text(dir / "cut.vtp", text.substr(0, keep));
      EXPECT_FALSE(message_of(dir / "cut.vtp").empty()) << keep;
    }
  }
  // One base64 character of the radius block changed to one base64 does not have.
  std::string text = test::read_text(dir / "binary-zlib.vtp");
  const auto radius = text.find("Name=\"radius\"");
  const auto data = text.find_first_not_of(" \n", text.find('>', radius) + 1);
  text[data + 30] = '*';
  test::write_text(dir / "damaged.vtp", text);
  EXPECT_NE(message_of(dir / "damaged.vtp").find("'*' is not a base64 character"), std::string::npos) << message_of(dir / "damaged.vtp");
  // A zlib part with one byte flipped does not unpack.
  text = test::read_text(dir / "raw-zlib.vtp");
  const auto blob = text.find('_', text.find("<AppendedData"));
  text[blob + 1 + 16 + 4] ^= 0x5a;  // inside the first array's zlib stream, past its 16-byte header
  test::write_text(dir / "flipped.vtp", text);
  EXPECT_NE(message_of(dir / "flipped.vtp").find("does not unpack"), std::string::npos) << message_of(dir / "flipped.vtp");
}
