#pragma once
// The checks a PLY or OFF file passes before assimp reads it, private to libshape/src. assimp trusts a
// PLY file's numbers: a garbled header line corrupts its heap, a missing end_header makes it read
// for ever, and each list's count is allocated before its items are read (a face line
// "88888888888 0 1 2" asks for 34 GB). Found by fuzzing: fuzz/corpus/mesh/ply-*.ply.
#include <cstdint>
#include <filesystem>

namespace clumpkit::shape {

// Throws clumpkit::Error naming the line or byte and the problem when the header breaks the PLY
// grammar, or the body is not the elements the header states: every instance on a line of its
// own (ASCII) holding all its properties, each a number of its type, each list no longer than
// what follows it on its line (ASCII) or in the file (binary).
void check_ply(const std::filesystem::path& path, std::uintmax_t size);

// Throws when the counts a mesh header states need more than the file's `size` bytes
// (`least_bytes`: the fewest they can take); assimp trusts them, and a header claiming 1e8
// vertices takes minutes. PLY and OFF.
void check_stated_counts(const std::filesystem::path& path, double vertices, double faces, double least_bytes,
                         std::uintmax_t size);

// Throws when an OFF file's header is not what assimp reads as one (its counts are read where
// assimp reads them: "OFF8 6 0" is the keyword and the counts 8 6 0), when the counts are no
// whole numbers or need more than the file's `size` bytes, or when a face names a vertex the
// file lacks. off_check.cpp.
void check_off(const std::filesystem::path& path, std::uintmax_t size);

}  // namespace clumpkit::shape
