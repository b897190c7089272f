#pragma once
// Records by column name: a table's record filled field by field (so that the order of a
// schema's columns lives in the schema alone), and a field read back by name.
#include <cstdint>
#include <string>
#include <vector>

#include "io/trajectory.hpp"

namespace cytoquake::io {

/// Builds a record of one table. Every setter names a column of that table with its type;
/// build() throws std::logic_error naming a column that was not set (or for a wrong name or
/// type at the setter), so a schema change cannot leave a field silently empty.
class RecordBuilder {
 public:
  explicit RecordBuilder(const TableSchema& table);
  RecordBuilder& f64(const std::string& name, double value);
  RecordBuilder& i64(const std::string& name, std::int64_t value);
  RecordBuilder& f64_array(const std::string& name, std::vector<double> values);
  RecordBuilder& i64_array(const std::string& name, std::vector<std::int64_t> values);
  Record build() const;

 private:
  std::size_t slot(const std::string& name, bool array, ColumnType type);
  const TableSchema& table_;
  Record record_;
  std::vector<bool> set_scalar_, set_array_;
};

/// The scalar `name` of record r of `table`, as a double (ints converted). Throws
/// std::invalid_argument for a column the table does not have.
double scalar_field(const TableSchema& table, const Record& r, const std::string& name);

}  // namespace cytoquake::io
