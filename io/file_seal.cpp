#include "io/file_seal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <vector>

#include "io/format_error.hpp"

namespace cytoquake::io {

namespace {

constexpr const char* kMagic = "cytoquake-seal 1 ";
constexpr std::size_t kReadBlock = std::size_t{1} << 20;

std::string errno_text() { return std::strerror(errno); }

std::string describe(const Seal& s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%" PRIu64 " bytes, crc32 %08" PRIx32, s.size, s.crc32);
  return buf;
}

}  // namespace

Seal compute_seal(int fd, const std::string& path) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw FormatError(path + ": cannot stat: " + errno_text());
  const auto total = static_cast<std::uint64_t>(st.st_size);
  if (total < kSealBytes) throw FormatError(path + ": is " + std::to_string(total) + " bytes, shorter than its header");
  Seal s;
  s.size = total - kSealBytes;
  uLong crc = crc32(0L, Z_NULL, 0);
  std::vector<unsigned char> buf(kReadBlock);
  for (std::uint64_t off = kSealBytes; off < total;) {
    const ssize_t n = ::pread(fd, buf.data(), buf.size(), static_cast<off_t>(off));
    if (n < 0) {
      if (errno == EINTR) continue;
      throw FormatError(path + ": cannot read: " + errno_text());
    }
    if (n == 0) break;
    crc = crc32(crc, buf.data(), static_cast<uInt>(n));
    off += static_cast<std::uint64_t>(n);
  }
  s.crc32 = static_cast<std::uint32_t>(crc);
  return s;
}

Seal seal_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) throw FormatError(path + ": cannot open to seal: " + errno_text());
  try {
    const Seal s = compute_seal(fd, path);
    char block[kSealBytes] = {};
    std::snprintf(block, sizeof block, "%ssize=%" PRIu64 " crc32=%08" PRIx32 "\n", kMagic, s.size, s.crc32);
    if (::pwrite(fd, block, sizeof block, 0) != static_cast<ssize_t>(sizeof block))
      throw FormatError(path + ": cannot write its checksum (is the disk full?): " + errno_text());
    ::close(fd);
    return s;
  } catch (...) {
    ::close(fd);
    throw;
  }
}

std::optional<Seal> read_seal(int fd, const std::string& path) {
  char block[kSealBytes + 1] = {};
  const ssize_t n = ::pread(fd, block, kSealBytes, 0);
  if (n < 0) throw FormatError(path + ": cannot read: " + errno_text());
  if (static_cast<std::size_t>(n) < std::strlen(kMagic) || std::strncmp(block, kMagic, std::strlen(kMagic)) != 0) {
    // Only a file that starts with HDF5's signature has no user block, hence no seal (a file
    // written before seals). Anything else would reach the HDF5 library unchecked.
    if (n >= 8 && std::memcmp(block, kHdf5Signature, 8) == 0) return std::nullopt;
    throw FormatError(path + ": not a cytoquake trajectory file, or its checksum header is damaged (it starts "
                             "neither with a cytoquake seal nor with the HDF5 signature)");
  }
  Seal s;
  unsigned long long size = 0;
  unsigned int crc = 0;
  if (std::sscanf(block + std::strlen(kMagic), "size=%llu crc32=%8x", &size, &crc) != 2)
    throw FormatError(path + ": its checksum header is damaged");
  s.size = size;
  s.crc32 = crc;
  return s;
}

bool verify_seal(int fd, const std::string& path, const std::optional<Seal>& expected) {
  const auto recorded = read_seal(fd, path);
  if (!recorded && !expected) return false;
  if (recorded && expected && !(*recorded == *expected))
    throw FormatError(path + ": is not the file its master recorded (" + describe(*recorded) + ", the master says " +
                      describe(*expected) + "): replaced or damaged");
  const Seal want = recorded ? *recorded : *expected;
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw FormatError(path + ": cannot stat: " + errno_text());
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size != want.size + kSealBytes)
    throw FormatError(path + ": is " + std::to_string(size) + " bytes, its checksum covers " +
                      std::to_string(want.size + kSealBytes) + ": truncated or extended (damaged)");
  const Seal now = compute_seal(fd, path);
  if (now.crc32 != want.crc32)
    throw FormatError(path + ": its contents do not match its checksum (" + describe(now) + ", recorded " +
                      describe(want) + "): damaged");
  return true;
}

}  // namespace cytoquake::io
