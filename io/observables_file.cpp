#include "io/observables_file.hpp"

namespace cytoquake::io {

TrajectorySchema observables_file_schema() {
  auto f = [](const char* name, const char* unit = "") { return Column{name, ColumnType::Float64, unit}; };
  auto i = [](const char* name) { return Column{name, ColumnType::Int64, ""}; };
  TableSchema t{kObservablesTable, {}, {}};
  t.scalars = {f("t", "s"),
               f("displacement_nm", "nm"),
               f("mean_filament_speed_nm_s", "nm/s"),
               f("tension_entropy", "nats"),
               f("dH", "nats"),
               f("mean_node_connectivity"),
               i("cycle"),
               i("cycles_spanned"),
               i("graph_components")};
  t.arrays = {f("filament_displacement_nm", "nm")};
  return {{t}};
}

Record observables_record(std::int64_t cycle, double t, std::int64_t cycles_spanned,
                          const analysis::CycleObservables& o) {
  Record r;
  r.f = {t, o.displacement_nm, o.mean_filament_speed_nm_s, o.tension_entropy, o.dH, o.mean_node_connectivity};
  r.i = {cycle, cycles_spanned, o.graph_components};
  r.af = {o.filament_displacement_nm};
  return r;
}

}  // namespace cytoquake::io
