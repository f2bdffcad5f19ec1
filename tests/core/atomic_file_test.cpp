// libcore's files and progress: write_file_atomically's refusal to overwrite an input (held
// while the input is at its path with its identity, and only for the scope, the command, that
// read it), its sweep of stale temporaries, and the progress sinks of nested commands.
#include "clumpkit/atomic_file.hpp"
#include "clumpkit/input_file.hpp"
#include "clumpkit/progress.hpp"
#include "support/test_meshes.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <string>
#include <vector>

namespace clumpkit {
namespace {

ino_t inode_of(const std::filesystem::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_ino;
}

TEST(AtomicFile, AnInputIsRefusedAsAnOutputByAnyOfItsNames) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "in.toml", "a = 1\n");
  const InputScope command;
  read_input_file(dir / "in.toml", 1 << 20, "TOML file");
  test::expect_error([&] { write_file_atomically(dir / "in.toml", "x"); }, "is an input of this command");
  std::filesystem::create_hard_link(dir / "in.toml", dir / "other-name.toml");
  test::expect_error([&] { write_file_atomically(dir / "other-name.toml", "x"); }, "is an input of this command");
  test::expect_error([&] { write_file_atomically(dir / "." / "in.toml", "x"); }, "is an input of this command");
  EXPECT_EQ(test::read_text(dir / "in.toml"), "a = 1\n");
  write_file_atomically(dir / "out.toml", "b = 2\n");  // any other file is written
  EXPECT_EQ(test::read_text(dir / "out.toml"), "b = 2\n");
}

TEST(AtomicFile, ADeletedInputsInodeGivenToANewFileIsNotProtected) {
  // The filesystem may give a deleted input's inode to the next file created. Deterministically:
  // a second name of the input (same device and inode), then the input's own name removed: the
  // file left has the input's identity, but no input is at its path any more.
  const auto dir = test::scratch_dir();
  test::write_text(dir / "in.json", "{}");
  const InputScope command;
  read_input_file(dir / "in.json", 1 << 20, "clump file");
  std::filesystem::create_hard_link(dir / "in.json", dir / "series.csv");
  const ino_t inode = inode_of(dir / "in.json");
  std::filesystem::remove(dir / "in.json");
  ASSERT_EQ(inode_of(dir / "series.csv"), inode);
  write_file_atomically(dir / "series.csv", "t,e\n");
  EXPECT_EQ(test::read_text(dir / "series.csv"), "t,e\n");

  // And with the filesystem's own reuse: files created after a deleted input until one takes its
  // inode (ext4, tmpfs and overlayfs hand a freed inode out again at once), each written over.
  test::write_text(dir / "in2.json", "{}");
  read_input_file(dir / "in2.json", 1 << 20, "clump file");
  const ino_t freed = inode_of(dir / "in2.json");
  std::filesystem::remove(dir / "in2.json");
  for (int i = 0; i < 64; ++i) {
    const auto p = dir / ("new" + std::to_string(i));
    test::write_text(p, "");
    write_file_atomically(p, "written");  // never refused, whichever inode it got
    EXPECT_EQ(test::read_text(p), "written");
    if (inode_of(p) == freed) break;
  }
}

TEST(AtomicFile, AnInputReplacedAtItsPathIsNotProtected) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "in.json", "{}");
  const InputScope command;
  read_input_file(dir / "in.json", 1 << 20, "clump file");
  test::write_text(dir / "replacement", "[]");
  std::filesystem::rename(dir / "replacement", dir / "in.json");  // another file now has the name
  write_file_atomically(dir / "in.json", "{\"a\": 1}");
  EXPECT_EQ(test::read_text(dir / "in.json"), "{\"a\": 1}");
}

TEST(AtomicFile, InputsAreReleasedWhenTheCommandThatReadThemEnds) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "a.toml", "a = 1\n");
  test::write_text(dir / "b.toml", "b = 1\n");
  {
    const InputScope outer;
    read_input_file(dir / "a.toml", 1 << 20, "TOML file");
    {
      const InputScope inner;
      read_input_file(dir / "b.toml", 1 << 20, "TOML file");
      test::expect_error([&] { write_file_atomically(dir / "a.toml", "x"); }, "is an input of this command");
      test::expect_error([&] { write_file_atomically(dir / "b.toml", "x"); }, "is an input of this command");
    }
    write_file_atomically(dir / "b.toml", "b = 2\n");  // the inner command's input, released
    test::expect_error([&] { write_file_atomically(dir / "a.toml", "x"); }, "is an input of this command");
  }
  write_file_atomically(dir / "a.toml", "a = 2\n");
  EXPECT_EQ(test::read_text(dir / "a.toml"), "a = 2\n");
  EXPECT_EQ(test::read_text(dir / "b.toml"), "b = 2\n");
}

TEST(AtomicFile, ACallTwiceWithItsFilesDeletedAndRecreatedBetweenIsNeverRefused) {
  // A command as a library call: its scope, an input read, an output written; then both files
  // deleted and made again (the filesystem hands the freed inodes out again, so the new output
  // may get the old input's), and the call once more. Nothing of the first call is left to
  // refuse the second's output.
  const auto dir = test::scratch_dir();
  const auto call = [&](const std::string& text) {
    const InputScope command;
    const std::string in = read_input_file(dir / "in.toml", 1 << 20, "TOML file");
    write_file_atomically(dir / "out.toml", in + text);
  };
  for (int i = 0; i < 32; ++i) {
    test::write_text(dir / "in.toml", "a = " + std::to_string(i) + "\n");
    call("b = 1\n");
    EXPECT_EQ(test::read_text(dir / "out.toml"), "a = " + std::to_string(i) + "\nb = 1\n");
    std::filesystem::remove(dir / "in.toml");
    std::filesystem::remove(dir / "out.toml");
  }
}

TEST(AtomicFile, AFileReadOutsideEveryScopeIsNotRemembered) {
  const auto dir = test::scratch_dir();
  test::write_text(dir / "in.toml", "a = 1\n");
  read_input_file(dir / "in.toml", 1 << 20, "TOML file");  // no command: nothing to protect it for
  const InputScope command;
  write_file_atomically(dir / "in.toml", "a = 2\n");
  EXPECT_EQ(test::read_text(dir / "in.toml"), "a = 2\n");
}

TEST(AtomicFile, EachCommandSweepsItsOutputDirectoryOfStaleTemporaries) {
  // A temporary of a process that no longer exists (pid 4194305 is above Linux's pid_max) goes
  // at the first write into its directory of each command, outside a command at every write.
  const auto dir = test::scratch_dir();
  const auto stale = dir / "s.json.tmp.4194305";
  for (int i = 0; i < 2; ++i) {
    const InputScope command;
    test::write_text(stale, "half a file");
    write_file_atomically(dir / "a.json", "{}");
    EXPECT_FALSE(std::filesystem::exists(stale));
    test::write_text(stale, "half a file");
    write_file_atomically(dir / "b.json", "{}");  // swept once per command
    EXPECT_TRUE(std::filesystem::exists(stale));
  }
  write_file_atomically(dir / "c.json", "{}");
  EXPECT_FALSE(std::filesystem::exists(stale));
}

TEST(Progress, ReportsGoToTheLatestLiveSinkAndNowhereAfterIt) {
  std::vector<std::string> outer_seen, inner_seen;
  report_progress("before", 0.5);  // no sink: nowhere
  {
    const ProgressScope outer([&](std::string_view task, double) { outer_seen.emplace_back(task); });
    report_progress("a", 0.5);
    {
      const ProgressScope inner([&](std::string_view task, double) { inner_seen.emplace_back(task); });
      report_progress("b", 1);
    }
    report_progress("c", 1);
  }
  report_progress("after", 1);
  EXPECT_EQ(outer_seen, (std::vector<std::string>{"a", "c"}));
  EXPECT_EQ(inner_seen, (std::vector<std::string>{"b"}));
}

}  // namespace
}  // namespace clumpkit
