#pragma once
// Crash-safe HDF5 trajectories (layout and guarantees: docs/trajectory-format.md).
//
// The file that readers open, RUN.h5, is never written in place. Every flush writes the
// records since the previous flush to a new segment file RUN.h5.seg/NNNNNNNN.h5 (complete,
// closed and fsync'd before it is used), then replaces RUN.h5 atomically (temporary file,
// fsync, rename, fsync of the directory) by a small master whose datasets are HDF5 virtual
// datasets mapping the segments in order, together with the writer's state and an optional
// checkpoint blob. A kill -9 at any moment leaves the previous master and every segment it
// refers to intact, so `h5py.File("RUN.h5", "r")` always opens a complete trajectory that
// holds every record up to the last flush. A reader never blocks the writer (which never
// opens a file a reader may hold) and the writer never disturbs an open reader (a rename
// keeps the old inode alive).
//
// Segments are merged as the run goes (kMergeFanIn segments of one level become one of the
// next level), so a run of F flushes has O(kMergeFanIn log F) segments and rewrites each
// record O(log F) times. Merged segments are deleted kRetireSeconds after the master that
// stopped referring to them replaced the previous one, which leaves readers that opened an
// older master that long to read it.
//
// Data are organised in tables: /<table>/<scalar> holds one value per record;
// /<table>/<array> holds every record's ragged array back to back, with the record's slice
// at /<table>/<array>_start and /<table>/<array>_count.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "io/file_seal.hpp"

namespace cytoquake::io {

enum class ColumnType { Float64, Int64 };

struct Column {
  std::string name;
  ColumnType type = ColumnType::Float64;
  std::string unit;  ///< stored as the dataset attribute "unit" (absent for "")
};

struct TableSchema {
  std::string name;              ///< group name, e.g. "cycles"
  std::vector<Column> scalars;   ///< one value per record
  std::vector<Column> arrays;    ///< one ragged array per record
};

struct TrajectorySchema {
  std::vector<TableSchema> tables;
  const TableSchema& table(const std::string& name) const;
  std::size_t index(const std::string& name) const;
};

/// A root attribute of a trajectory: text or an integer.
using AttributeValue = std::variant<std::string, std::int64_t>;
using Attributes = std::map<std::string, AttributeValue>;

/// One record of a table: float scalars in `f` and int scalars in `i` (each in schema
/// order among the scalars of that type); float arrays in `af`, int arrays in `ai`.
struct Record {
  std::vector<double> f;
  std::vector<std::int64_t> i;
  std::vector<std::vector<double>> af;
  std::vector<std::vector<std::int64_t>> ai;
};

/// Call first in main(), before MPI is initialised: HDF5 then skips its own clean-up at exit
/// and at MPI_Finalize. Every file is closed by its owner before; after a write failure (a
/// full disk) HDF5 1.10 keeps a file it could not close, and closing it again in its clean-up
/// crashes inside the library (H5F__close_cb). The parallel HDF5 runs that clean-up from an
/// attribute it puts on MPI_COMM_SELF when it starts after MPI_Init; started here, before,
/// it puts none.
void hdf5_no_cleanup_at_exit();

/// Removes a trajectory (its master and segment directory), ignoring errors: for an output a
/// command created and could not complete.
void remove_trajectory(const std::string& path);

/// Writes a whole file at once (a report): creates `path` with `records[t]` in table t and
/// flushes it. An output that could not be completed is removed before the error propagates,
/// so a failed report never leaves a partial file behind.
void write_complete_trajectory(const std::string& path, const TrajectorySchema& schema, const Attributes& attributes,
                               const std::vector<std::vector<Record>>& records, bool overwrite);

inline constexpr std::size_t kMergeFanIn = 8;
inline constexpr double kRetireSeconds = 120.0;

/// The record r of table `from` with only the columns of table `to` (matched by name and
/// type; every column of `to` must be in `from`): for writing into a file of an older schema.
/// `source` maps a column of `to` to the column of `from` that fills it when the names differ.
Record project_record(const TableSchema& from, const TableSchema& to, const Record& r,
                      const std::map<std::string, std::string>& source = {});

class TrajectoryWriter {
 public:
  /// Creates RUN.h5 (an empty master) and RUN.h5.seg/. Refuses an existing path unless
  /// `overwrite`, and always a trajectory another process is writing (an exclusive flock on
  /// RUN.h5.seg/, released by the kernel when the writer dies). `attributes` become root
  /// attributes (the format's own names are reserved: format, format_version, num_*,
  /// next_segment).
  TrajectoryWriter(std::string path, TrajectorySchema schema, Attributes attributes, bool overwrite = false);
  /// Continues the trajectory at `path` as of its last complete flush (after a crash or a
  /// normal end): the schema must be the one it was written with. Segment files that no
  /// master refers to (a flush cut short) are removed.
  static TrajectoryWriter reopen(std::string path, TrajectorySchema schema);
  ~TrajectoryWriter();
  TrajectoryWriter(TrajectoryWriter&&) noexcept;
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  void append(std::size_t table, const Record& r);
  /// Makes every appended record durable and visible (a new segment and master). With a
  /// checkpoint, the master stores it (replacing the previous one) in the same atomic step,
  /// so that the checkpoint and the records always agree. A flush with neither new records
  /// nor a checkpoint is a no-op.
  void flush(const std::optional<std::string>& checkpoint = std::nullopt);

  /// Drops the records appended since the last flush (they will not be written, not even by
  /// the destructor): for a writer whose records must match the checkpoint of their flush.
  void discard_pending();

  std::int64_t rows_written(std::size_t table) const { return rows_flushed_.at(table); }
  std::int64_t rows_pending(std::size_t table) const;
  std::size_t segments() const { return segments_.size(); }
  const Attributes& attributes() const { return attrs_; }
  /// Adds or replaces a root attribute, stored with the next flush.
  void set_attribute(const std::string& name, AttributeValue value);

 private:
  TrajectoryWriter() = default;
  struct Segment {
    std::string file;  ///< name inside the segment directory
    std::int64_t level = 0;
    std::vector<std::int64_t> rows;    ///< per table
    std::vector<std::int64_t> values;  ///< per array of every table, in schema order
    std::optional<Seal> seal;          ///< nullopt: written before seals existed
  };
  std::string write_segment(const std::vector<std::vector<Record>>& recs, Segment& seg);
  void merge_tail();
  void write_master();
  void delete_retired(bool all);
  std::size_t num_arrays() const;

  std::string path_, seg_dir_;
  TrajectorySchema schema_;
  Attributes attrs_;
  std::vector<Segment> segments_;
  std::vector<std::vector<Record>> pending_;
  std::vector<std::int64_t> rows_flushed_;
  std::vector<std::int64_t> values_flushed_;  ///< per array
  std::int64_t next_segment_ = 0;
  std::string checkpoint_;
  struct Retired {
    std::string file;
    double since;  ///< steady-clock seconds
  };
  std::vector<Retired> retired_;
  bool moved_from_ = false;
  int lock_fd_ = -1;  ///< flock on the segment directory: one writer per trajectory
};

/// Reads a trajectory (any file with the documented layout).
class TrajectoryReader {
 public:
  explicit TrajectoryReader(const std::string& path);
  ~TrajectoryReader();
  TrajectoryReader(const TrajectoryReader&) = delete;
  TrajectoryReader& operator=(const TrajectoryReader&) = delete;

  const std::string& path() const { return path_; }
  bool has_table(const std::string& table) const;
  /// Records in a table (0 for an absent table).
  std::int64_t rows(const std::string& table) const;
  std::vector<double> column(const std::string& table, const std::string& name) const;
  std::vector<std::int64_t> int_column(const std::string& table, const std::string& name) const;
  /// One value of a scalar column (reads only that value).
  double value(const std::string& table, const std::string& name, std::int64_t record) const;
  std::int64_t int_value(const std::string& table, const std::string& name, std::int64_t record) const;
  std::vector<double> array(const std::string& table, const std::string& name, std::int64_t record) const;
  std::vector<std::int64_t> int_array(const std::string& table, const std::string& name, std::int64_t record) const;
  /// The arrays of records [first, last) of a ragged float column, read at once.
  std::vector<std::vector<double>> arrays(const std::string& table, const std::string& name, std::int64_t first,
                                          std::int64_t last) const;
  bool has_attribute(const std::string& name) const;
  /// A root attribute as text (an integer attribute in decimal); throws FormatError naming
  /// the file if it is missing.
  std::string attribute(const std::string& name) const;
  /// An integer root attribute, or nullopt if it is missing or not an integer.
  std::optional<std::int64_t> int_attribute(const std::string& name) const;
  /// Whether a table has this scalar or array column.
  bool has_column(const std::string& table, const std::string& name) const;
  /// The checkpoint stored by the last flush that had one, or nullopt.
  std::optional<std::string> checkpoint() const;

 private:
  std::string path_;
  long long file_ = -1;  // hid_t
};

}  // namespace cytoquake::io
