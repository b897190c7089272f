#pragma once
// A file's own checksum in its HDF5 user block: the first kSealBytes of every trajectory file
// cytoquake writes (masters and segments) are a user block, which HDF5 skips, holding
//
//   "cytoquake-seal 1 size=<bytes after the block> crc32=<8 hex digits>\n"
//
// padded with NULs: zlib's CRC-32 of everything after the block. A reader checks it before
// the HDF5 library sees the file, so a damaged file is an error naming it, never a crash in
// the library; a file without a seal (written before seals existed) is read as before.
#include <cstdint>
#include <optional>
#include <string>

namespace cytoquake::io {

/// The 8 bytes that start an HDF5 superblock (at offset 0, or 512, 1024, ... after a user block).
inline constexpr char kHdf5Signature[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};

/// Size of the user block holding the seal (HDF5 needs a power of two >= 512).
inline constexpr std::uint64_t kSealBytes = 512;

struct Seal {
  std::uint64_t size = 0;  ///< bytes after the user block
  std::uint32_t crc32 = 0;
  bool operator==(const Seal&) const = default;
};

/// Computes the seal of the closed file at `path` (created with a kSealBytes user block) and
/// writes it into the block; returns it. Throws FormatError naming the file on I/O errors.
Seal seal_file(const std::string& path);

/// The seal recorded in the file open as `fd` (named `path` in errors), or nullopt for a file
/// without one: an HDF5 file whose superblock is at offset 0 (written before seals). Any
/// other start is a FormatError (a damaged seal or no trajectory).
std::optional<Seal> read_seal(int fd, const std::string& path);

/// The seal the file's contents have now (CRC of everything after the user block).
Seal compute_seal(int fd, const std::string& path);

/// Checks the file open as `fd` against its recorded seal, and against `expected` when given
/// (the seal a master records for its segment). Throws FormatError naming `path` and what
/// differs. Returns false (checking nothing) for a file without a seal and no expectation.
bool verify_seal(int fd, const std::string& path, const std::optional<Seal>& expected = std::nullopt);

}  // namespace cytoquake::io
