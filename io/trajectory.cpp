#include "io/trajectory.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <filesystem>
#include <limits>
#include <set>
#include <stdexcept>

#include "io/file_seal.hpp"
#include "io/format_error.hpp"

namespace cytoquake::io {

namespace fs = std::filesystem;

namespace {

constexpr int kDeflateLevel = 4;
constexpr hsize_t kMaxChunk = 8192;
constexpr const char* kFormat = "cytoquake-trajectory";
// 1: masters over segments; 2: every file sealed (io/file_seal.hpp), HDF5 latest format.
constexpr std::int64_t kFormatVersion = 2;

[[noreturn]] void h5fail(const std::string& what) { throw std::runtime_error("HDF5: " + what); }

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <class T>
hid_t h5type() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, std::uint8_t>) return H5T_NATIVE_UINT8;
  else return H5T_NATIVE_INT64;
}

void fsync_path(const std::string& p, bool directory) {
  const int fd = ::open(p.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) throw std::runtime_error(p + ": cannot open for fsync: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw std::runtime_error(p + ": fsync failed: " + std::strerror(errno));
}

// Owning handle for an HDF5 identifier.
class H5 {
 public:
  H5(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~H5() {
    if (id_ >= 0) close_(id_);
  }
  H5(H5&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  H5(const H5&) = delete;
  H5& operator=(const H5&) = delete;
  operator hid_t() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// Every file written has a user block for its seal (io/file_seal.hpp) and uses the latest
// format HDF5 1.10 knows: superblock v3 and v2 object headers carry checksums, so that even a
// reader that skips the seal (h5py) meets a damaged header as an error, not as a crash.
H5 create_file(const std::string& path) {
  H5 fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  H5Pset_userblock(fcpl, kSealBytes);
  H5 fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  return H5(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, fapl), H5Fclose);
}

// Checks the file at `path` against its seal and the one its master recorded; a missing file
// is an error naming it.
void verify_file(const std::string& path, const std::optional<Seal>& expected, const std::string& master) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    throw FormatError(master + ": segment " + path + " " +
                      (errno == ENOENT ? std::string("is missing") : "cannot be opened: " + std::string(std::strerror(errno))));
  try {
    verify_seal(fd, path, expected);
  } catch (const FormatError& e) {
    ::close(fd);
    throw FormatError(master + ": " + e.what());
  }
  ::close(fd);
}

H5 link_props() {
  H5 lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl, 1);
  return lcpl;
}

void set_string_attribute(hid_t obj, const std::string& name, const std::string& value) {
  H5 type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type, std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  H5 space(H5Screate(H5S_SCALAR), H5Sclose);
  H5 attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) h5fail("cannot create attribute " + name);
  if (H5Awrite(attr, type, value.c_str()) < 0) h5fail("cannot write attribute " + name);
}

void set_int_attribute(hid_t obj, const std::string& name, std::int64_t value) {
  H5 space(H5Screate(H5S_SCALAR), H5Sclose);
  H5 attr(H5Acreate2(obj, name.c_str(), H5T_NATIVE_INT64, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.ok() || H5Awrite(attr, H5T_NATIVE_INT64, &value) < 0) h5fail("cannot write attribute " + name);
}

// An unwritten dataset of n values (n / dims2 rows of dims2 when dims2 > 0), chunked and
// compressed when 1-D and non-empty.
template <class T>
H5 create_dataset(hid_t file, const std::string& path, hsize_t n, const std::string& unit, hsize_t dims2 = 0) {
  const int rank = dims2 > 0 ? 2 : 1;
  const hsize_t dims[2] = {dims2 > 0 ? n / dims2 : n, dims2};
  H5 space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  H5 dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (n > 0 && rank == 1) {
    const hsize_t chunk = std::min<hsize_t>(n, kMaxChunk);
    H5Pset_chunk(dcpl, 1, &chunk);
    H5Pset_shuffle(dcpl);
    H5Pset_deflate(dcpl, kDeflateLevel);
  }
  H5 lcpl = link_props();
  H5 d(H5Dcreate2(file, path.c_str(), h5type<T>(), space, lcpl, dcpl, H5P_DEFAULT), H5Dclose);
  if (!d.ok()) h5fail("cannot create dataset " + path);
  if (!unit.empty()) set_string_attribute(d, "unit", unit);
  return d;
}

// A plain dataset (segments, writer state) written whole. dims2 > 0 makes it two-dimensional,
// data.size() / dims2 rows.
template <class T>
void write_dataset(hid_t file, const std::string& path, const std::vector<T>& data, const std::string& unit,
                   hsize_t dims2 = 0) {
  H5 d = create_dataset<T>(file, path, data.size(), unit, dims2);
  if (!data.empty() && H5Dwrite(d, h5type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    h5fail("cannot write dataset " + path);
}

// Reads a whole 1-D (or flattened 2-D) dataset; nullopt if it does not exist.
template <class T>
std::optional<std::vector<T>> read_all(hid_t file, const std::string& path, const std::string& dset) {
  if (H5Lexists(file, dset.c_str(), H5P_DEFAULT) <= 0) return std::nullopt;
  H5 d(H5Dopen2(file, dset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) return std::nullopt;
  H5 space(H5Dget_space(d), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<T> out(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  if (!out.empty() && H5Dread(d, h5type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw FormatError(path + ": cannot read " + dset + " (the file is damaged or a segment is missing)");
  return out;
}

// Reads [start, start + count) of a 1-D dataset, with errors that name the file.
template <class T>
std::vector<T> read_range(hid_t file, const std::string& path, const std::string& dset, hsize_t start,
                          std::optional<hsize_t> count) {
  if (H5Lexists(file, dset.c_str(), H5P_DEFAULT) <= 0) throw FormatError(path + ": no dataset " + dset);
  H5 d(H5Dopen2(file, dset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) throw FormatError(path + ": cannot open dataset " + dset);
  H5 space(H5Dget_space(d), H5Sclose);
  if (H5Sget_simple_extent_ndims(space) != 1) throw FormatError(path + ": " + dset + " is not one-dimensional");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  const hsize_t c = count.value_or(n - std::min(start, n));
  if (start + c > n)
    throw FormatError(path + ": " + dset + " has " + std::to_string(n) + " values, asked for [" +
                      std::to_string(start) + ", " + std::to_string(start + c) + ")");
  std::vector<T> out(c);
  if (c > 0) {
    H5Sselect_hyperslab(space, H5S_SELECT_SET, &start, nullptr, &c, nullptr);
    H5 mem(H5Screate_simple(1, &c, nullptr), H5Sclose);
    if (H5Dread(d, h5type<T>(), mem, space, H5P_DEFAULT, out.data()) < 0)
      throw FormatError(path + ": cannot read " + dset + " (a segment file may be missing)");
  }
  return out;
}

std::optional<std::string> read_string_attribute(hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) <= 0) return std::nullopt;
  H5 a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  H5 type(H5Aget_type(a), H5Tclose);
  if (H5Tget_class(type) != H5T_STRING) return std::nullopt;
  const std::size_t n = H5Tget_size(type);
  std::string s(n, '\0');
  H5 mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem, n);
  if (H5Aread(a, mem, s.data()) < 0) return std::nullopt;
  s.resize(std::strlen(s.c_str()));
  return s;
}

std::optional<std::int64_t> read_int_attribute(hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) <= 0) return std::nullopt;
  H5 a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  std::int64_t v = 0;
  if (H5Aread(a, H5T_NATIVE_INT64, &v) < 0) return std::nullopt;
  return v;
}

// The format's own root attributes (set by the writer, not by its users).
bool reserved_attribute(const std::string& name) {
  return name == "format" || name == "format_version" || name == "num_segments" || name == "next_segment" ||
         name.rfind("num_", 0) == 0;
}

// A master dataset: the concatenation of the same dataset in every segment (a virtual
// dataset), or an empty plain dataset when there is nothing yet. Source paths are relative
// (HDF5 resolves them against the master's directory), so a run directory can be moved.
void check_segment_names(hid_t file, const std::string& path);

void write_virtual(hid_t file, const std::string& path, hid_t type, const std::vector<std::string>& seg_files,
                   const std::vector<std::int64_t>& lengths, const std::string& unit) {
  hsize_t total = 0;
  for (auto l : lengths) total += static_cast<hsize_t>(l);
  H5 vspace(H5Screate_simple(1, &total, nullptr), H5Sclose);
  H5 dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (total > 0) {
    // Unmapped values (a missing segment) read as NaN / INT64_MIN, never as plausible data.
    if (H5Tequal(type, H5T_NATIVE_DOUBLE) > 0) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      H5Pset_fill_value(dcpl, H5T_NATIVE_DOUBLE, &nan);
    } else {
      const std::int64_t missing = std::numeric_limits<std::int64_t>::min();
      H5Pset_fill_value(dcpl, H5T_NATIVE_INT64, &missing);
    }
    hsize_t offset = 0;
    for (std::size_t s = 0; s < seg_files.size(); ++s) {
      const hsize_t len = static_cast<hsize_t>(lengths[s]);
      if (len == 0) continue;
      H5Sselect_hyperslab(vspace, H5S_SELECT_SET, &offset, nullptr, &len, nullptr);
      H5 src(H5Screate_simple(1, &len, nullptr), H5Sclose);
      if (H5Pset_virtual(dcpl, vspace, seg_files[s].c_str(), path.c_str(), src) < 0) h5fail("H5Pset_virtual " + path);
      offset += len;
    }
    H5Sselect_all(vspace);
  }
  H5 lcpl = link_props();
  H5 d(H5Dcreate2(file, path.c_str(), type, vspace, lcpl, dcpl, H5P_DEFAULT), H5Dclose);
  if (!d.ok()) h5fail("cannot create virtual dataset " + path);
  if (!unit.empty()) set_string_attribute(d, "unit", unit);
}

// One segment's contents, column by column (what a segment file holds).
struct TableData {
  std::vector<std::vector<double>> f;          // per float scalar
  std::vector<std::vector<std::int64_t>> i;    // per int scalar
  std::vector<std::vector<double>> af;         // per float array, flat
  std::vector<std::vector<std::int64_t>> ai;   // per int array, flat
  std::vector<std::vector<std::int64_t>> start, count;  // per array (schema order)
  std::int64_t rows = 0;
};

std::size_t count_type(const std::vector<Column>& cols, ColumnType t) {
  return static_cast<std::size_t>(std::count_if(cols.begin(), cols.end(), [&](const Column& c) { return c.type == t; }));
}

TableData empty_table(const TableSchema& t) {
  TableData d;
  d.f.resize(count_type(t.scalars, ColumnType::Float64));
  d.i.resize(count_type(t.scalars, ColumnType::Int64));
  d.af.resize(count_type(t.arrays, ColumnType::Float64));
  d.ai.resize(count_type(t.arrays, ColumnType::Int64));
  d.start.resize(t.arrays.size());
  d.count.resize(t.arrays.size());
  return d;
}

void write_table(hid_t file, const TableSchema& t, const TableData& d) {
  std::size_t kf = 0, ki = 0;
  for (const auto& c : t.scalars) {
    const std::string p = "/" + t.name + "/" + c.name;
    if (c.type == ColumnType::Float64) write_dataset(file, p, d.f[kf++], c.unit);
    else write_dataset(file, p, d.i[ki++], c.unit);
  }
  kf = ki = 0;
  for (std::size_t a = 0; a < t.arrays.size(); ++a) {
    const Column& c = t.arrays[a];
    const std::string p = "/" + t.name + "/" + c.name;
    if (c.type == ColumnType::Float64) write_dataset(file, p, d.af[kf++], c.unit);
    else write_dataset(file, p, d.ai[ki++], c.unit);
    write_dataset(file, p + "_start", d.start[a], "");
    write_dataset(file, p + "_count", d.count[a], "");
  }
}

template <class T>
void append_to(std::vector<T>& a, const std::vector<T>& b) {
  a.insert(a.end(), b.begin(), b.end());
}

// Makes `tmp` the file `final_path` atomically: write(file) fills the HDF5 file created at
// tmp; then it is closed, sealed, fsync'd, renamed and the directory fsync'd. On any failure
// before the rename the half-written temporary, which nothing refers to, is removed.
template <class Write>
Seal publish_file(const std::string& what, const std::string& tmp, const std::string& final_path, const std::string& dir,
                  Write&& write) {
  Seal seal;
  try {
    {
      H5 file = create_file(tmp);
      if (!file.ok()) h5fail("cannot create " + what + tmp);
      write(file);
      if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) h5fail("cannot flush " + what + tmp + " (is the disk full?)");
    }
    seal = seal_file(tmp);
    fsync_path(tmp, false);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, final_path);
  fsync_path(dir, true);
  return seal;
}

// A complete segment file, published atomically.
Seal write_segment_file(const std::string& dir, const std::string& name, const TrajectorySchema& s,
                        const std::vector<TableData>& data) {
  const std::string final_path = (fs::path(dir) / name).string();
  return publish_file("segment ", final_path + ".tmp", final_path, dir, [&](hid_t file) {
    for (std::size_t t = 0; t < s.tables.size(); ++t) write_table(file, s.tables[t], data[t]);
  });
}

// Values copied per read and write when segments are merged: the merge holds one block,
// not the segments (whose size grows with the run).
constexpr hsize_t kMergeBlock = hsize_t{1} << 18;

// Writes [offset, offset + values) of dataset `name` of the segment `in` into `out` at *at.
template <class T>
void copy_range(hid_t in, const std::string& in_path, const std::string& name, hsize_t values, hid_t out,
                hsize_t& at) {
  H5 space(H5Dget_space(out), H5Sclose);
  for (hsize_t done = 0; done < values;) {
    const hsize_t c = std::min(kMergeBlock, values - done);
    const std::vector<T> block = read_range<T>(in, in_path, name, done, c);
    H5Sselect_hyperslab(space, H5S_SELECT_SET, &at, nullptr, &c, nullptr);
    H5 mem(H5Screate_simple(1, &c, nullptr), H5Sclose);
    if (H5Dwrite(out, h5type<T>(), mem, space, H5P_DEFAULT, block.data()) < 0) h5fail("cannot write " + name);
    done += c;
    at += c;
  }
}

// The segments `inputs` (paths; rows per table and values per array, schema order) written
// one after the other as the segment `name`, atomically as write_segment_file, column by
// column in blocks. The array starts are global offsets, so they are copied as they are.
// Each input is checked against its seal first: a segment changed under the writer is an
// error, not data copied into the merged segment.
Seal merge_segment_files(const std::string& dir, const std::string& name, const TrajectorySchema& s,
                         const std::vector<std::string>& inputs, const std::vector<std::optional<Seal>>& seals,
                         const std::vector<std::vector<std::int64_t>>& rows,
                         const std::vector<std::vector<std::int64_t>>& values, const std::string& master) {
  const std::string final_path = (fs::path(dir) / name).string();
  for (std::size_t q = 0; q < inputs.size(); ++q) verify_file(inputs[q], seals[q], master);
  std::vector<H5> in;
  for (const auto& p : inputs) {
    in.emplace_back(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!in.back().ok()) h5fail("cannot open segment " + p + " for merging");
  }
  return publish_file("segment ", final_path + ".tmp", final_path, dir, [&](hid_t file) {
    auto total = [&](const std::vector<std::vector<std::int64_t>>& per_input, std::size_t k) {
      hsize_t n = 0;
      for (const auto& v : per_input) n += static_cast<hsize_t>(v[k]);
      return n;
    };
    auto copy_column = [&](const std::string& path, ColumnType type, const std::string& unit,
                           const std::vector<std::vector<std::int64_t>>& per_input, std::size_t k) {
      const bool f = type == ColumnType::Float64;
      H5 out = f ? create_dataset<double>(file, path, total(per_input, k), unit)
                 : create_dataset<std::int64_t>(file, path, total(per_input, k), unit);
      hsize_t at = 0;
      for (std::size_t q = 0; q < inputs.size(); ++q) {
        const auto n = static_cast<hsize_t>(per_input[q][k]);
        if (f) copy_range<double>(in[q], inputs[q], path, n, out, at);
        else copy_range<std::int64_t>(in[q], inputs[q], path, n, out, at);
      }
    };
    std::size_t global_array = 0;
    for (std::size_t t = 0; t < s.tables.size(); ++t) {
      const TableSchema& ts = s.tables[t];
      for (const auto& c : ts.scalars) copy_column("/" + ts.name + "/" + c.name, c.type, c.unit, rows, t);
      for (std::size_t a = 0; a < ts.arrays.size(); ++a) {
        const Column& c = ts.arrays[a];
        const std::string p = "/" + ts.name + "/" + c.name;
        copy_column(p, c.type, c.unit, values, global_array + a);
        copy_column(p + "_start", ColumnType::Int64, "", rows, t);
        copy_column(p + "_count", ColumnType::Int64, "", rows, t);
      }
      global_array += ts.arrays.size();
    }
  });
}

// The seal the master records for each of its n segments (nullopt where it records none: a
// file or segment written before seals).
std::vector<std::optional<Seal>> recorded_seals(hid_t file, const std::string& path, std::size_t n) {
  std::vector<std::optional<Seal>> out(n);
  const auto size = read_all<std::int64_t>(file, path, "/_writer/seal_size");
  const auto crc = read_all<std::int64_t>(file, path, "/_writer/seal_crc32");
  if (!size || !crc) return out;
  if (size->size() != n || crc->size() != n) throw FormatError(path + ": writer state /_writer/seal_* is damaged");
  for (std::size_t k = 0; k < n; ++k)
    if ((*size)[k] >= 0) out[k] = Seal{static_cast<std::uint64_t>((*size)[k]), static_cast<std::uint32_t>((*crc)[k])};
  return out;
}

// The master at `path` checked against its seal, then opened read-only by HDF5. The seal is
// checked on the file HDF5 opens: a writer may replace the master (rename) in between, so
// the two must be the same inode, or it starts again.
hid_t open_verified_master(const std::string& path) {
  for (int attempt = 0;; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw FormatError(path + ": cannot open: " + std::strerror(errno));
    struct stat verified {};
    try {
      verify_seal(fd, path);
      ::fstat(fd, &verified);
    } catch (...) {
      ::close(fd);
      throw;
    }
    ::close(fd);
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0) throw FormatError(path + ": not an HDF5 file (or unreadable)");
    void* handle = nullptr;
    struct stat opened {};
    if (H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) >= 0 && handle != nullptr &&
        ::fstat(*static_cast<int*>(handle), &opened) == 0 && opened.st_ino == verified.st_ino &&
        opened.st_dev == verified.st_dev)
      return file;
    H5Fclose(file);
    if (attempt >= 100) throw FormatError(path + ": keeps being replaced while it is opened");
  }
}

// An exclusive, non-blocking flock on the segment directory, or an error naming the file.
int lock_directory(const std::string& dir, const std::string& path) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(dir + ": cannot open: " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    throw std::runtime_error(path + ": another process is writing this trajectory");
  }
  return fd;
}

std::string segment_name(std::int64_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "%08lld.h5", static_cast<long long>(k));
  return name;
}

}  // namespace

// ---------------------------------------------------------------------------------------

const TableSchema& TrajectorySchema::table(const std::string& name) const { return tables.at(index(name)); }

std::size_t TrajectorySchema::index(const std::string& name) const {
  for (std::size_t t = 0; t < tables.size(); ++t)
    if (tables[t].name == name) return t;
  throw std::invalid_argument("trajectory schema has no table '" + name + "'");
}

Record project_record(const TableSchema& from, const TableSchema& to, const Record& r,
                      const std::map<std::string, std::string>& source) {
  // Where each column of `from` sits in the record's vector of its type.
  auto positions = [](const std::vector<Column>& cols) {
    std::map<std::string, std::pair<ColumnType, std::size_t>> at;
    std::size_t nf = 0, ni = 0;
    for (const auto& c : cols) at[c.name] = {c.type, c.type == ColumnType::Float64 ? nf++ : ni++};
    return at;
  };
  const auto scalars = positions(from.scalars), arrays = positions(from.arrays);
  auto find = [&](const std::map<std::string, std::pair<ColumnType, std::size_t>>& at, const Column& c) {
    const auto renamed = source.find(c.name);
    const std::string& name = renamed == source.end() ? c.name : renamed->second;
    const auto it = at.find(name);
    if (it == at.end() || it->second.first != c.type)
      throw std::invalid_argument("project_record: column " + to.name + "/" + name + " is not in " + from.name);
    return it->second.second;
  };
  Record out;
  for (const auto& c : to.scalars) {
    const std::size_t k = find(scalars, c);
    if (c.type == ColumnType::Float64) out.f.push_back(r.f.at(k));
    else out.i.push_back(r.i.at(k));
  }
  for (const auto& c : to.arrays) {
    const std::size_t k = find(arrays, c);
    if (c.type == ColumnType::Float64) out.af.push_back(r.af.at(k));
    else out.ai.push_back(r.ai.at(k));
  }
  return out;
}

void TrajectoryWriter::set_attribute(const std::string& name, AttributeValue value) {
  if (reserved_attribute(name)) throw std::invalid_argument("attribute name '" + name + "' is reserved");
  attrs_[name] = std::move(value);
}

std::size_t TrajectoryWriter::num_arrays() const {
  std::size_t n = 0;
  for (const auto& t : schema_.tables) n += t.arrays.size();
  return n;
}

TrajectoryWriter::TrajectoryWriter(std::string path, TrajectorySchema schema, Attributes attributes, bool overwrite)
    : path_(std::move(path)), schema_(std::move(schema)), attrs_(std::move(attributes)) {
  const fs::path p(path_);
  const fs::path seg = p.string() + ".seg";
  if (!overwrite && (fs::exists(p) || fs::exists(seg)))
    throw std::runtime_error(path_ + ": output exists (use --force to overwrite)");
  if (p.has_parent_path() && !fs::is_directory(p.parent_path()))
    throw std::runtime_error(path_ + ": directory " + p.parent_path().string() + " does not exist");
  const std::string parent = p.has_parent_path() ? p.parent_path().string() : ".";
  if (::access(parent.c_str(), W_OK) != 0)
    throw std::runtime_error(path_ + ": cannot create files in " + parent + ": " + std::strerror(errno));
  for (const auto& [name, value] : attrs_)
    if (reserved_attribute(name)) throw std::invalid_argument("attribute name '" + name + "' is reserved");
  if (fs::is_directory(seg)) ::close(lock_directory(seg.string(), path_));  // not in use: may go
  if (fs::exists(p)) fs::remove(p);
  if (fs::exists(seg)) fs::remove_all(seg);
  fs::create_directory(seg);
  seg_dir_ = seg.string();
  lock_fd_ = lock_directory(seg_dir_, path_);
  pending_.resize(schema_.tables.size());
  rows_flushed_.assign(schema_.tables.size(), 0);
  values_flushed_.assign(num_arrays(), 0);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions, not stderr dumps
  write_master();
}

TrajectoryWriter::TrajectoryWriter(TrajectoryWriter&& o) noexcept
    : path_(std::move(o.path_)),
      seg_dir_(std::move(o.seg_dir_)),
      schema_(std::move(o.schema_)),
      attrs_(std::move(o.attrs_)),
      segments_(std::move(o.segments_)),
      pending_(std::move(o.pending_)),
      rows_flushed_(std::move(o.rows_flushed_)),
      values_flushed_(std::move(o.values_flushed_)),
      next_segment_(o.next_segment_),
      checkpoint_(std::move(o.checkpoint_)),
      retired_(std::move(o.retired_)),
      lock_fd_(o.lock_fd_) {
  o.moved_from_ = true;
  o.lock_fd_ = -1;
}

TrajectoryWriter TrajectoryWriter::reopen(std::string path, TrajectorySchema schema) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (!fs::exists(path)) throw FormatError(path + ": no such trajectory");
  TrajectoryWriter w;
  w.path_ = path;
  w.seg_dir_ = path + ".seg";
  if (!fs::is_directory(w.seg_dir_)) throw FormatError(path + ": segment directory " + w.seg_dir_ + " is missing");
  w.lock_fd_ = lock_directory(w.seg_dir_, path);
  w.schema_ = std::move(schema);
  const std::size_t nt = w.schema_.tables.size(), na = w.num_arrays();
  std::vector<std::optional<Seal>> seals;
  {
    H5 file(open_verified_master(path), H5Fclose);
    if (read_string_attribute(file, "format") != std::string(kFormat))
      throw FormatError(path + ": not a cytoquake trajectory (root attribute 'format')");
    check_segment_names(file, path);
    // User attributes: every attribute but the format's own.
    std::vector<std::string> names;
    hsize_t idx = 0;
    H5Aiterate2(
        file, H5_INDEX_NAME, H5_ITER_INC, &idx,
        [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
          static_cast<std::vector<std::string>*>(data)->push_back(name);
          return 0;
        },
        &names);
    for (const auto& name : names) {
      if (reserved_attribute(name)) continue;
      if (auto v = read_string_attribute(file, name)) w.attrs_[name] = *v;
      else if (auto i = read_int_attribute(file, name)) w.attrs_[name] = *i;
    }
    w.next_segment_ = read_int_attribute(file, "next_segment").value_or(0);
    const auto levels = read_all<std::int64_t>(file, path, "/_writer/level").value_or(std::vector<std::int64_t>{});
    const auto rows = read_all<std::int64_t>(file, path, "/_writer/rows").value_or(std::vector<std::int64_t>{});
    const auto values = read_all<std::int64_t>(file, path, "/_writer/values").value_or(std::vector<std::int64_t>{});
    const std::size_t nseg = levels.size();
    if (rows.size() != nseg * nt || values.size() != nseg * na)
      throw FormatError(path + ": writer state does not match this program's trajectory schema");
    for (std::size_t s = 0; s < nseg; ++s) {
      Segment seg;
      seg.file = segment_name(0);
      seg.level = levels[s];
      seg.rows.assign(rows.begin() + s * nt, rows.begin() + (s + 1) * nt);
      seg.values.assign(values.begin() + s * na, values.begin() + (s + 1) * na);
      w.segments_.push_back(seg);
    }
    const auto ids = read_all<std::int64_t>(file, path, "/_writer/segment").value_or(std::vector<std::int64_t>{});
    if (ids.size() != nseg) throw FormatError(path + ": writer state lacks /_writer/segment");
    for (std::size_t s = 0; s < nseg; ++s) w.segments_[s].file = segment_name(ids[s]);
    seals = recorded_seals(file, path, nseg);
    for (std::size_t s = 0; s < nseg; ++s) w.segments_[s].seal = seals[s];
    if (auto cp = read_all<std::uint8_t>(file, path, "/_checkpoint/state")) w.checkpoint_.assign(cp->begin(), cp->end());
  }
  w.pending_.resize(nt);
  w.rows_flushed_.assign(nt, 0);
  w.values_flushed_.assign(na, 0);
  // The run continues from these records: every segment must be the one the master wrote.
  for (const auto& s : w.segments_) {
    verify_file((fs::path(w.seg_dir_) / s.file).string(), s.seal, path);
    for (std::size_t t = 0; t < nt; ++t) w.rows_flushed_[t] += s.rows[t];
    for (std::size_t a = 0; a < na; ++a) w.values_flushed_[a] += s.values[a];
  }
  // Files no master refers to: a flush or merge cut short, or retired segments.
  std::set<std::string> live;
  for (const auto& s : w.segments_) live.insert(s.file);
  for (const auto& e : fs::directory_iterator(w.seg_dir_))
    if (!live.count(e.path().filename().string())) fs::remove(e.path());
  return w;
}

TrajectoryWriter::~TrajectoryWriter() {
  if (!moved_from_) {
    try {
      flush();
      delete_retired(true);
    } catch (...) {
      // A destructor must not throw; the last flushed state stays valid on disk.
    }
  }
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void TrajectoryWriter::append(std::size_t table, const Record& r) {
  const TableSchema& t = schema_.tables.at(table);
  if (r.f.size() != count_type(t.scalars, ColumnType::Float64) || r.i.size() != count_type(t.scalars, ColumnType::Int64) ||
      r.af.size() != count_type(t.arrays, ColumnType::Float64) || r.ai.size() != count_type(t.arrays, ColumnType::Int64))
    throw std::invalid_argument("trajectory: a record of table '" + t.name + "' does not match its schema");
  pending_[table].push_back(r);
}

void TrajectoryWriter::discard_pending() {
  for (auto& p : pending_) p.clear();
}

std::int64_t TrajectoryWriter::rows_pending(std::size_t table) const {
  return static_cast<std::int64_t>(pending_.at(table).size());
}

void TrajectoryWriter::flush(const std::optional<std::string>& checkpoint) {
  const bool any = std::any_of(pending_.begin(), pending_.end(), [](const auto& v) { return !v.empty(); });
  if (!any && !checkpoint) return;
  if (checkpoint) checkpoint_ = *checkpoint;
  if (any) {
    Segment seg;
    seg.file = segment_name(next_segment_++);
    std::vector<TableData> data;
    std::size_t global_array = 0;
    for (std::size_t t = 0; t < schema_.tables.size(); ++t) {
      const TableSchema& ts = schema_.tables[t];
      TableData d = empty_table(ts);
      d.rows = static_cast<std::int64_t>(pending_[t].size());
      for (const Record& r : pending_[t]) {
        for (std::size_t k = 0; k < d.f.size(); ++k) d.f[k].push_back(r.f[k]);
        for (std::size_t k = 0; k < d.i.size(); ++k) d.i[k].push_back(r.i[k]);
      }
      std::size_t kf = 0, ki = 0;
      for (std::size_t a = 0; a < ts.arrays.size(); ++a) {
        std::int64_t offset = values_flushed_[global_array + a];
        const std::int64_t first = offset;
        for (const Record& r : pending_[t]) {
          const std::size_t n = ts.arrays[a].type == ColumnType::Float64 ? r.af[kf].size() : r.ai[ki].size();
          d.start[a].push_back(offset);
          d.count[a].push_back(static_cast<std::int64_t>(n));
          if (ts.arrays[a].type == ColumnType::Float64) append_to(d.af[kf], r.af[kf]);
          else append_to(d.ai[ki], r.ai[ki]);
          offset += static_cast<std::int64_t>(n);
        }
        seg.values.push_back(offset - first);
        (ts.arrays[a].type == ColumnType::Float64 ? kf : ki)++;
      }
      global_array += ts.arrays.size();
      seg.rows.push_back(d.rows);
      data.push_back(std::move(d));
    }
    seg.seal = write_segment_file(seg_dir_, seg.file, schema_, data);
    segments_.push_back(seg);
    for (std::size_t t = 0; t < schema_.tables.size(); ++t) {
      rows_flushed_[t] += seg.rows[t];
      pending_[t].clear();
    }
    for (std::size_t a = 0; a < seg.values.size(); ++a) values_flushed_[a] += seg.values[a];
    merge_tail();
  }
  write_master();
  delete_retired(false);
}

void TrajectoryWriter::merge_tail() {
  // While the last kMergeFanIn segments share a level, merge them into one of the next level.
  for (;;) {
    const std::size_t n = segments_.size();
    if (n < kMergeFanIn) return;
    const std::int64_t level = segments_[n - 1].level;
    for (std::size_t k = n - kMergeFanIn; k < n; ++k)
      if (segments_[k].level != level) return;
    Segment out;
    out.level = level + 1;
    out.rows.assign(schema_.tables.size(), 0);
    out.values.assign(num_arrays(), 0);
    std::vector<std::string> inputs;
    std::vector<std::optional<Seal>> seals;
    std::vector<std::vector<std::int64_t>> rows, values;
    for (std::size_t k = n - kMergeFanIn; k < n; ++k) {
      inputs.push_back((fs::path(seg_dir_) / segments_[k].file).string());
      seals.push_back(segments_[k].seal);
      rows.push_back(segments_[k].rows);
      values.push_back(segments_[k].values);
      for (std::size_t t = 0; t < out.rows.size(); ++t) out.rows[t] += segments_[k].rows[t];
      for (std::size_t a = 0; a < out.values.size(); ++a) out.values[a] += segments_[k].values[a];
    }
    out.file = segment_name(next_segment_++);
    out.seal = merge_segment_files(seg_dir_, out.file, schema_, inputs, seals, rows, values, path_);
    const double t = now_seconds();
    for (std::size_t k = n - kMergeFanIn; k < n; ++k) retired_.push_back({segments_[k].file, t});
    segments_.resize(n - kMergeFanIn);
    segments_.push_back(out);
  }
}

void TrajectoryWriter::delete_retired(bool all) {
  // Only files retired before the current master was written are ever listed here, so the
  // current master never refers to them.
  const double t = now_seconds();
  std::vector<Retired> keep;
  for (const auto& r : retired_) {
    if (all || t - r.since >= kRetireSeconds) {
      std::error_code ec;
      fs::remove(fs::path(seg_dir_) / r.file, ec);
    } else {
      keep.push_back(r);
    }
  }
  retired_ = std::move(keep);
}

void TrajectoryWriter::write_master() {
  const fs::path p(path_);
  const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
  const std::string tmp = dir + "/." + p.filename().string() + ".tmp." + std::to_string(::getpid());
  publish_file("", tmp, p.string(), dir, [&](hid_t file) {
    for (const auto& [k, v] : attrs_) {
      if (const auto* s = std::get_if<std::string>(&v)) set_string_attribute(file, k, *s);
      else set_int_attribute(file, k, std::get<std::int64_t>(v));
    }
    set_string_attribute(file, "format", kFormat);
    set_int_attribute(file, "format_version", kFormatVersion);
    set_int_attribute(file, "num_segments", static_cast<std::int64_t>(segments_.size()));
    set_int_attribute(file, "next_segment", next_segment_);
    std::vector<std::string> files;
    std::vector<std::int64_t> levels, ids, rows, values, seal_size, seal_crc;
    const std::string seg_rel = p.filename().string() + ".seg/";
    for (const auto& s : segments_) {
      files.push_back(seg_rel + s.file);
      levels.push_back(s.level);
      seal_size.push_back(s.seal ? static_cast<std::int64_t>(s.seal->size) : -1);
      seal_crc.push_back(s.seal ? static_cast<std::int64_t>(s.seal->crc32) : -1);
      ids.push_back(std::stoll(s.file.substr(0, s.file.find('.'))));
      append_to(rows, s.rows);
      append_to(values, s.values);
    }
    std::size_t global_array = 0;
    for (std::size_t t = 0; t < schema_.tables.size(); ++t) {
      const TableSchema& ts = schema_.tables[t];
      set_int_attribute(file, "num_" + ts.name, rows_flushed_[t]);
      std::vector<std::int64_t> nrows;
      for (const auto& s : segments_) nrows.push_back(s.rows[t]);
      for (const auto& c : ts.scalars)
        write_virtual(file, "/" + ts.name + "/" + c.name,
                      c.type == ColumnType::Float64 ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, files, nrows, c.unit);
      for (std::size_t a = 0; a < ts.arrays.size(); ++a) {
        const Column& c = ts.arrays[a];
        const std::string base = "/" + ts.name + "/" + c.name;
        std::vector<std::int64_t> nvals;
        for (const auto& s : segments_) nvals.push_back(s.values[global_array + a]);
        write_virtual(file, base, c.type == ColumnType::Float64 ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, files, nvals,
                      c.unit);
        write_virtual(file, base + "_start", H5T_NATIVE_INT64, files, nrows, "");
        write_virtual(file, base + "_count", H5T_NATIVE_INT64, files, nrows, "");
      }
      global_array += ts.arrays.size();
    }
    write_dataset(file, "/_writer/segment", ids, "");
    write_dataset(file, "/_writer/level", levels, "");
    // Each segment's seal (-1: a segment written before seals), checked before it is used.
    write_dataset(file, "/_writer/seal_size", seal_size, "");
    write_dataset(file, "/_writer/seal_crc32", seal_crc, "");
    write_dataset(file, "/_writer/rows", rows, "", schema_.tables.size());
    write_dataset(file, "/_writer/values", values, "", std::max<std::size_t>(1, num_arrays()));
    if (!checkpoint_.empty())
      write_dataset(file, "/_checkpoint/state", std::vector<std::uint8_t>(checkpoint_.begin(), checkpoint_.end()), "");
  });
}

// ---------------------------------------------------------------------------------------

void remove_trajectory(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
  fs::remove_all(path + ".seg", ec);
}

void write_complete_trajectory(const std::string& path, const TrajectorySchema& schema, const Attributes& attributes,
                               const std::vector<std::vector<Record>>& records, bool overwrite) {
  std::optional<TrajectoryWriter> w;
  try {
    w.emplace(path, schema, attributes, overwrite);
    for (std::size_t t = 0; t < records.size(); ++t)
      for (const Record& r : records[t]) w->append(t, r);
    w->flush();
  } catch (...) {
    if (w) {
      w->discard_pending();
      w.reset();
      remove_trajectory(path);
    }
    throw;
  }
}

void hdf5_no_cleanup_at_exit() {
  H5dont_atexit();
  H5open();
}

namespace {

// The virtual datasets name their segments FILE.seg/NNN.h5 by the name the writer gave the
// file. A trajectory renamed or copied under another name would read its data from segments
// that are not there (fill values) or from a FILE.seg of the old name elsewhere (HDF5 also
// looks in the working directory): refused, naming both names.
void check_segment_names(hid_t file, const std::string& path) {
  const std::string expected = fs::path(path).filename().string() + ".seg/";
  // A dataset every table of its kind has (run files, modes, observables and stats files).
  for (const char* dataset : {"/cycles/t", "/stability/t", "/observables/t", "/runs/input"}) {
    if (H5Lexists(file, dataset, H5P_DEFAULT) <= 0) continue;
    H5 d(H5Dopen2(file, dataset, H5P_DEFAULT), H5Dclose);
    H5 dcpl(H5Dget_create_plist(d), H5Pclose);
    if (H5Pget_layout(dcpl) != H5D_VIRTUAL) continue;
    size_t count = 0;
    H5Pget_virtual_count(dcpl, &count);
    for (size_t k = 0; k < count; ++k) {
      const ssize_t len = H5Pget_virtual_filename(dcpl, k, nullptr, 0);
      if (len <= 0) continue;
      std::string source(static_cast<std::size_t>(len) + 1, '\0');
      H5Pget_virtual_filename(dcpl, k, source.data(), source.size());
      source.resize(static_cast<std::size_t>(len));
      if (source.rfind(expected, 0) != 0) {
        const std::string old_name = source.substr(0, source.find(".seg/"));
        throw FormatError(path + ": its segments are named for a file called '" + old_name +
                          "' (the trajectory was renamed or copied under another name): give the file and its " +
                          "segment directory their original names '" + old_name + "' and '" + old_name + ".seg'");
      }
    }
    return;  // every virtual dataset of a file maps the same segments
  }
}

}  // namespace

TrajectoryReader::TrajectoryReader(const std::string& path) : path_(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (!fs::exists(path)) throw FormatError(path + ": no such trajectory");
  std::error_code ec;
  if (fs::is_regular_file(path, ec) && fs::file_size(path, ec) == 0)
    throw FormatError(path + ": is empty (0 bytes), not an HDF5 trajectory");
  file_ = open_verified_master(path);
  try {
    if (read_string_attribute(file_, "format") != std::string(kFormat))
      throw FormatError(path + ": not a cytoquake trajectory (root attribute 'format' is not '" + kFormat + "')");
    // A segment that is missing or damaged would read as fill values (NaN) through the
    // virtual datasets: every segment is checked against its seal before anything is read.
    if (H5Lexists(file_, "/_writer", H5P_DEFAULT) > 0 && H5Lexists(file_, "/_writer/segment", H5P_DEFAULT) > 0) {
      const auto ids = read_all<std::int64_t>(file_, path, "/_writer/segment").value_or(std::vector<std::int64_t>{});
      const auto seals = recorded_seals(file_, path, ids.size());
      for (std::size_t k = 0; k < ids.size(); ++k)
        verify_file(path + ".seg/" + segment_name(ids[k]), seals[k], path);
      if (!ids.empty()) check_segment_names(file_, path);
    }
  } catch (...) {
    H5Fclose(file_);
    file_ = -1;
    throw;
  }
}

TrajectoryReader::~TrajectoryReader() {
  if (file_ >= 0) H5Fclose(file_);
}

bool TrajectoryReader::has_table(const std::string& table) const {
  return H5Lexists(file_, ("/" + table).c_str(), H5P_DEFAULT) > 0;
}

std::int64_t TrajectoryReader::rows(const std::string& table) const {
  return read_int_attribute(file_, "num_" + table).value_or(0);
}

std::vector<double> TrajectoryReader::column(const std::string& table, const std::string& name) const {
  return read_range<double>(file_, path_, "/" + table + "/" + name, 0, std::nullopt);
}
std::vector<std::int64_t> TrajectoryReader::int_column(const std::string& table, const std::string& name) const {
  return read_range<std::int64_t>(file_, path_, "/" + table + "/" + name, 0, std::nullopt);
}

double TrajectoryReader::value(const std::string& table, const std::string& name, std::int64_t record) const {
  if (record < 0) throw FormatError(path_ + ": negative record index " + std::to_string(record));
  return read_range<double>(file_, path_, "/" + table + "/" + name, static_cast<hsize_t>(record), 1)[0];
}
std::int64_t TrajectoryReader::int_value(const std::string& table, const std::string& name,
                                         std::int64_t record) const {
  if (record < 0) throw FormatError(path_ + ": negative record index " + std::to_string(record));
  return read_range<std::int64_t>(file_, path_, "/" + table + "/" + name, static_cast<hsize_t>(record), 1)[0];
}

namespace {
std::pair<hsize_t, hsize_t> record_slice(hid_t file, const std::string& path, const std::string& base, std::int64_t i,
                                         std::int64_t n) {
  if (i < 0 || i >= n)
    throw FormatError(path + ": record " + std::to_string(i) + " of " + base + " is out of range [0, " +
                      std::to_string(n) + ")");
  const auto s = read_range<std::int64_t>(file, path, base + "_start", static_cast<hsize_t>(i), 1);
  const auto c = read_range<std::int64_t>(file, path, base + "_count", static_cast<hsize_t>(i), 1);
  if (s[0] < 0 || c[0] < 0) throw FormatError(path + ": " + base + " has no slice for record " + std::to_string(i));
  return {static_cast<hsize_t>(s[0]), static_cast<hsize_t>(c[0])};
}
}  // namespace

std::vector<double> TrajectoryReader::array(const std::string& table, const std::string& name,
                                            std::int64_t record) const {
  const std::string base = "/" + table + "/" + name;
  const auto [s, c] = record_slice(file_, path_, base, record, rows(table));
  return read_range<double>(file_, path_, base, s, c);
}
std::vector<std::vector<double>> TrajectoryReader::arrays(const std::string& table, const std::string& name,
                                                          std::int64_t first, std::int64_t last) const {
  const std::string base = "/" + table + "/" + name;
  const std::int64_t n = rows(table);
  if (first < 0 || last > n || first > last)
    throw FormatError(path_ + ": records [" + std::to_string(first) + ", " + std::to_string(last) + ") of " + base +
                      " are out of range [0, " + std::to_string(n) + ")");
  std::vector<std::vector<double>> out(static_cast<std::size_t>(last - first));
  if (first == last) return out;
  const auto count = static_cast<hsize_t>(last - first);
  const auto starts = read_range<std::int64_t>(file_, path_, base + "_start", static_cast<hsize_t>(first), count);
  const auto counts = read_range<std::int64_t>(file_, path_, base + "_count", static_cast<hsize_t>(first), count);
  std::int64_t lo = std::numeric_limits<std::int64_t>::max(), hi = 0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (starts[k] < 0 || counts[k] < 0)
      throw FormatError(path_ + ": " + base + " has no slice for record " + std::to_string(first + static_cast<std::int64_t>(k)));
    if (counts[k] == 0) continue;
    lo = std::min(lo, starts[k]);
    hi = std::max(hi, starts[k] + counts[k]);
  }
  if (hi == 0) return out;
  // One read of the values the records span, instead of one (and one chunk decompression) per record.
  const auto values = read_range<double>(file_, path_, base, static_cast<hsize_t>(lo), static_cast<hsize_t>(hi - lo));
  for (std::size_t k = 0; k < out.size(); ++k)
    out[k].assign(values.begin() + (starts[k] - lo), values.begin() + (starts[k] - lo + counts[k]));
  return out;
}

std::vector<std::int64_t> TrajectoryReader::int_array(const std::string& table, const std::string& name,
                                                      std::int64_t record) const {
  const std::string base = "/" + table + "/" + name;
  const auto [s, c] = record_slice(file_, path_, base, record, rows(table));
  return read_range<std::int64_t>(file_, path_, base, s, c);
}

bool TrajectoryReader::has_attribute(const std::string& name) const { return H5Aexists(file_, name.c_str()) > 0; }

std::optional<std::int64_t> TrajectoryReader::int_attribute(const std::string& name) const {
  if (H5Aexists(file_, name.c_str()) <= 0) return std::nullopt;
  H5 a(H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose);
  H5 type(H5Aget_type(a), H5Tclose);
  if (H5Tget_class(type) != H5T_INTEGER) return std::nullopt;
  return read_int_attribute(file_, name);
}

bool TrajectoryReader::has_column(const std::string& table, const std::string& name) const {
  return has_table(table) && H5Lexists(file_, ("/" + table + "/" + name).c_str(), H5P_DEFAULT) > 0;
}

std::string TrajectoryReader::attribute(const std::string& name) const {
  if (auto v = read_string_attribute(file_, name)) return *v;
  if (auto v = read_int_attribute(file_, name)) return std::to_string(*v);
  throw FormatError(path_ + ": missing root attribute '" + name + "'");
}

std::optional<std::string> TrajectoryReader::checkpoint() const {
  auto v = read_all<std::uint8_t>(file_, path_, "/_checkpoint/state");
  if (!v) return std::nullopt;
  return std::string(v->begin(), v->end());
}

}  // namespace cytoquake::io
