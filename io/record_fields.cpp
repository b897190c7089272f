#include "io/record_fields.hpp"

#include <stdexcept>

namespace cytoquake::io {

namespace {

// Position of column k among the columns of its type before it.
std::size_t typed_index(const std::vector<Column>& cols, std::size_t k) {
  std::size_t n = 0;
  for (std::size_t j = 0; j < k; ++j) n += cols[j].type == cols[k].type;
  return n;
}

std::size_t count_type(const std::vector<Column>& cols, ColumnType t) {
  std::size_t n = 0;
  for (const auto& c : cols) n += c.type == t;
  return n;
}

}  // namespace

RecordBuilder::RecordBuilder(const TableSchema& table)
    : table_(table), set_scalar_(table.scalars.size(), false), set_array_(table.arrays.size(), false) {
  record_.f.resize(count_type(table.scalars, ColumnType::Float64));
  record_.i.resize(count_type(table.scalars, ColumnType::Int64));
  record_.af.resize(count_type(table.arrays, ColumnType::Float64));
  record_.ai.resize(count_type(table.arrays, ColumnType::Int64));
}

std::size_t RecordBuilder::slot(const std::string& name, bool array, ColumnType type) {
  const auto& cols = array ? table_.arrays : table_.scalars;
  auto& done = array ? set_array_ : set_scalar_;
  for (std::size_t k = 0; k < cols.size(); ++k) {
    if (cols[k].name != name) continue;
    if (cols[k].type != type)
      throw std::logic_error("RecordBuilder: " + table_.name + "/" + name + " has another type");
    done[k] = true;
    return typed_index(cols, k);
  }
  throw std::logic_error("RecordBuilder: table " + table_.name + " has no " + (array ? "array " : "scalar ") + name);
}

RecordBuilder& RecordBuilder::f64(const std::string& name, double value) {
  record_.f[slot(name, false, ColumnType::Float64)] = value;
  return *this;
}
RecordBuilder& RecordBuilder::i64(const std::string& name, std::int64_t value) {
  record_.i[slot(name, false, ColumnType::Int64)] = value;
  return *this;
}
RecordBuilder& RecordBuilder::f64_array(const std::string& name, std::vector<double> values) {
  record_.af[slot(name, true, ColumnType::Float64)] = std::move(values);
  return *this;
}
RecordBuilder& RecordBuilder::i64_array(const std::string& name, std::vector<std::int64_t> values) {
  record_.ai[slot(name, true, ColumnType::Int64)] = std::move(values);
  return *this;
}

Record RecordBuilder::build() const {
  for (std::size_t k = 0; k < table_.scalars.size(); ++k)
    if (!set_scalar_[k]) throw std::logic_error("RecordBuilder: " + table_.name + "/" + table_.scalars[k].name + " was not set");
  for (std::size_t k = 0; k < table_.arrays.size(); ++k)
    if (!set_array_[k]) throw std::logic_error("RecordBuilder: " + table_.name + "/" + table_.arrays[k].name + " was not set");
  return record_;
}

double scalar_field(const TableSchema& table, const Record& r, const std::string& name) {
  for (std::size_t k = 0; k < table.scalars.size(); ++k) {
    if (table.scalars[k].name != name) continue;
    const std::size_t j = typed_index(table.scalars, k);
    return table.scalars[k].type == ColumnType::Float64 ? r.f.at(j) : static_cast<double>(r.i.at(j));
  }
  throw std::invalid_argument("table " + table.name + " has no column " + name);
}

}  // namespace cytoquake::io
