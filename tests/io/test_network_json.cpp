// The network file: the documented example, soft-wall penetration, bead ids, monomers from
// lengths, exact round trip, malformed inputs named by element.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "io/atomic_file.hpp"
#include "io/format_error.hpp"
#include "io/network_json.hpp"
#include "sim/core/network_builder.hpp"
#include "support/expect.hpp"

using namespace cytoquake;
using namespace cytoquake::io;
namespace fs = std::filesystem;

namespace {

const char* kValid = R"({
  "box_nm": [1000, 1000, 1000],
  "filaments": [
    {"beads_nm": [[100, 100, 100], [154, 100, 100], [208, 100, 100]], "cylinder_monomers": [20, 20]},
    {"beads_nm": [[100, 140, 100], [154, 140, 100]]}
  ],
  "linkers": [{"a": {"filament": 0, "cylinder": 1, "position": 0.25},
               "b": {"filament": 1, "cylinder": 0, "position": 0.75}, "rest_length_nm": 35.0}],
  "motors": [{"a": {"filament": 0, "cylinder": 0, "position": 0.5},
              "b": {"filament": 1, "cylinder": 0, "position": 0.5}, "rest_length_nm": 40.0,
              "heads_total": 20, "heads_bound": 6.3}],
  "meta": {"note": "anything goes here", "n": [1, 2]}
})";

// Replaces the first occurrence of `from` in the valid document.
std::string variant(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    parse_network(text, {}, "net.json");
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& text, std::initializer_list<const char*> fragments) {
  const std::string msg = error_of(text);
  cqtest::expect_contains(msg, fragments, text);
  EXPECT_EQ(msg.rfind("net.json: ", 0), 0u) << msg;
}

}  // namespace

TEST(NetworkJson, ParsesTheDocumentedExample) {
  const auto doc = parse_network(kValid, {}, "net.json");
  const auto& n = doc.network;
  ASSERT_EQ(n.filaments.size(), 2u);
  EXPECT_EQ(n.filaments[0].cylinder_monomers, (std::vector<std::int64_t>{20, 20}));
  EXPECT_EQ(n.filaments[1].cylinder_monomers, (std::vector<std::int64_t>{20}));  // rounded from 54 nm
  EXPECT_EQ(n.linkers[0].a.cylinder, 1u);
  EXPECT_EQ(n.linkers[0].b.position, 0.75);
  EXPECT_EQ(n.motors[0].heads_bound, 6.3);
  EXPECT_EQ(doc.meta["note"], "anything goes here");
}

TEST(NetworkJson, SoftWallPenetrationIsAccepted) {
  // A minimised bead may sit just outside a soft wall; 10 screening lengths (27 nm) is the limit.
  EXPECT_NO_THROW(parse_network(variant("[208, 100, 100]", "[208, 100, 1003]"), {}, "net.json"));
  EXPECT_NO_THROW(parse_network(variant("[100, 100, 100], [154", "[-26.9, 100, 100], [27.1"), {}, "net.json"));
  expect_error(variant("[100, 100, 100], [154", "[-27.1, 100, 100], [26.9"), {"filaments[0].beads_nm[0]", "outside"});
}

TEST(NetworkJson, BeadIds) {
  // Absent: 0, 1, ... in file order.
  const auto doc = parse_network(kValid, {}, "net.json");
  EXPECT_EQ(doc.network.filaments[0].bead_ids, (std::vector<std::uint64_t>{0, 1, 2}));
  EXPECT_EQ(doc.network.filaments[1].bead_ids, (std::vector<std::uint64_t>{3, 4}));
  EXPECT_EQ(doc.network.next_bead_id, 5u);
  // Given: kept, next_bead_id defaults to max + 1 or is read.
  const std::string ids =
      variant("\"cylinder_monomers\": [20, 20]}", "\"cylinder_monomers\": [20, 20], \"bead_ids\": [7, 3, 11]}");
  const std::string both = ids.substr(0, ids.find("[154, 140, 100]]") + 16) + ", \"bead_ids\": [40, 2]" +
                           ids.substr(ids.find("[154, 140, 100]]") + 16);
  const auto d2 = parse_network(both, {}, "net.json");
  EXPECT_EQ(d2.network.filaments[0].bead_ids, (std::vector<std::uint64_t>{7, 3, 11}));
  EXPECT_EQ(d2.network.next_bead_id, 41u);
  const auto d3 = parse_network(variant("\"meta\"", "\"next_bead_id\": 100, \"meta\""), {}, "n");
  EXPECT_EQ(d3.network.next_bead_id, 100u);
  const auto back = parse_network(format_network(d2), {}, "rt");
  EXPECT_TRUE(back.network == d2.network);
  // Errors.
  expect_error(ids, {"bead_ids are given for 1 of 2 filaments", "filaments[1] has none"});
  std::string dup = both;
  dup.replace(dup.find("[40, 2]"), 7, "[40, 3]");
  expect_error(dup, {"filaments[1].bead_ids[1] = 3", "repeats filaments[0].bead_ids[1]"});
  expect_error(both.substr(0, both.find("\"meta\"")) + "\"next_bead_id\": 40, " + both.substr(both.find("\"meta\"")),
               {"filaments[1].bead_ids[0] = 40", "next_bead_id = 40"});
  std::string shortids = both;
  shortids.replace(shortids.find("[40, 2]"), 7, "[40]");
  expect_error(shortids, {"filaments[1].bead_ids has 1 entries for 2 beads"});
}

TEST(NetworkJson, MissingMonomersRoundToWholeMonomers) {
  // 40 nm / 2.7 nm = 14.8 -> 15 monomers.
  const auto doc = parse_network(
      R"({"box_nm": [500, 500, 500], "filaments": [{"beads_nm": [[100, 100, 100], [140, 100, 100]]}]})", {}, "x");
  EXPECT_EQ(doc.network.filaments[0].cylinder_monomers[0], 15);
}

TEST(NetworkJson, RoundTripIsExact) {
  std::mt19937_64 rng(77);
  sim::RandomNetworkSpec spec;
  spec.box = {500.0, 500.0, 500.0};
  spec.cylinders_per_filament = 5;
  spec.filaments = 20;
  spec.linkers = 10;
  spec.motors = 4;
  NetworkDocument doc;
  doc.network = sim::random_network(spec, {}, rng);
  // Awkward doubles: beads displaced by values with long decimal expansions.
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  for (auto& f : doc.network.filaments)
    for (auto& b : f.beads) b += sim::Vec3{u(rng), u(rng), u(rng)};
  doc.meta = {{"k", 0.1 + 0.2}};
  const std::string text = format_network(doc);
  const auto back = parse_network(text, {}, "roundtrip");
  EXPECT_TRUE(back.network == doc.network);
  EXPECT_EQ(back.meta, doc.meta);
  EXPECT_EQ(format_network(back), text);
}

TEST(NetworkJson, MalformedInputsNameTheElement) {
  expect_error("{\"box_nm\": [1000, 1000, 1000], \"filaments\": [", {"invalid JSON"});
  expect_error("[1, 2]", {"top level", "must be an object"});
  expect_error(R"({"filaments": []})", {"missing required key 'box_nm'"});
  expect_error(R"({"box_nm": [1000, 1000, 1000]})", {"missing required key 'filaments'"});
  expect_error(variant("\"meta\"", "\"extra\""), {"unknown key 'extra'", "meta"});
  expect_error(variant("[1000, 1000, 1000]", "[1000, 1000]"), {"box_nm", "3 components"});
  expect_error(variant("[1000, 1000, 1000]", "[1000, -5, 1000]"), {"box_nm[1]"});
  expect_error(variant("[208, 100, 100]", "[208, 100, 1100]"), {"filaments[0].beads_nm[2]", "outside the box"});
  expect_error(variant("[154, 140, 100]", "[154, NaN, 100]"), {"invalid JSON"});
  expect_error(variant("[154, 140, 100]", "[154, \"nan\", 100]"), {"filaments[1].beads_nm[1][1]", "must be a number"});
  expect_error(variant("[154, 140, 100]", "[154, 1e999, 100]"), {"invalid JSON"});
  expect_error(variant("\"filament\": 1, \"cylinder\": 0, \"position\": 0.75",
                       "\"filament\": 2, \"cylinder\": 0, \"position\": 0.75"),
               {"linkers[0].b.filament = 2", "[0, 2)"});
  expect_error(variant("\"filament\": 0, \"cylinder\": 1", "\"filament\": 0, \"cylinder\": 2"),
               {"linkers[0].a.cylinder = 2", "[0, 2)"});
  expect_error(variant("\"position\": 0.25", "\"position\": 1.25"), {"linkers[0].a.position", "[0, 1]"});
  expect_error(variant("\"position\": 0.25", "\"position\": -0.1"), {"linkers[0].a.position"});
  expect_error(variant(", \"rest_length_nm\": 35.0", ""), {"linkers[0]", "missing required key 'rest_length_nm'"});
  expect_error(variant("\"heads_bound\": 6.3", "\"heads_bound\": 26"), {"motors[0].heads_bound", "heads_total"});
  expect_error(variant("\"heads_total\": 20", "\"heads_total\": 20.5"), {"motors[0].heads_total", "integer"});
  expect_error(variant("\"cylinder_monomers\": [20, 20]", "\"cylinder_monomers\": [20]"),
               {"filaments[0].cylinder_monomers", "2 cylinders"});
  expect_error(variant("\"cylinder_monomers\": [20, 20]", "\"cylinder_monomers\": [20, 25]"),
               {"filaments[0].cylinder_monomers[1] = 25", "[1, 20]"});
  expect_error(variant("[[100, 140, 100], [154, 140, 100]]", "[[100, 140, 100]]"), {"filaments[1]", "at least 2"});
  expect_error(variant("[[100, 140, 100], [154, 140, 100]]", "[[100, 140, 100], [100.1, 140, 100]]"),
               {"filaments[1]", "cylinder 0", "monomers"});
  expect_error(variant("\"a\": {\"filament\": 0, \"cylinder\": 1, \"position\": 0.25}",
                       "\"a\": {\"filament\": 0, \"cylinder\": 1, \"position\": 0.25, \"x\": 1}"),
               {"linkers[0].a", "unknown key 'x'"});
}

TEST(NetworkJson, NestingIsBoundedAndMetaIsAnObject) {
  // 200,000 levels overflowed the stack when the value was destroyed; the reader stops at 256.
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  expect_error(variant("{\"note\": \"anything goes here\", \"n\": [1, 2]}", deep), {"nested deeper than 256"});
  const std::string ok = std::string(200, '[') + std::string(200, ']');
  EXPECT_EQ(error_of(variant("\"n\": [1, 2]", "\"n\": " + ok)), "");
  expect_error(variant("{\"note\": \"anything goes here\", \"n\": [1, 2]}", "[1, 2]"),
               {"meta", "must be a JSON object", "array"});
}

TEST(NetworkJson, CoincidentBeadsAndHugeBoxesAreRejectedAtInput) {
  // Both gave "non-finite energy ... element N" only at the first evaluation.
  expect_error(variant("[[100, 100, 100], [154, 100, 100]", "[[100, 100, 100], [100, 100, 100]"),
               {"filaments[0]", "cylinder 0", "beads 0 and 1 coincide"});
  expect_error(variant("[1000, 1000, 1000]", "[1e308, 1000, 1000]"), {"box_nm[0]", "outside (0, 1000000] nm"});
  // A linker from a site to itself has no direction.
  expect_error(variant("\"b\": {\"filament\": 1, \"cylinder\": 0, \"position\": 0.75}",
                       "\"b\": {\"filament\": 0, \"cylinder\": 1, \"position\": 0.25}"),
               {"linkers[0]", "both ends are on the same site"});
}

TEST(NetworkJson, CrossingCylindersAreRejectedAtInput) {
  // Once "non-finite energy ... element N" at the first evaluation: filament 1 moved to pass
  // through filament 0's first cylinder.
  expect_error(variant("[[100, 140, 100], [154, 140, 100]]", "[[120, 127, 100], [120, 73, 100]]"),
               {"filaments[0] cylinder 0 and filaments[1] cylinder 0 cross", "0 nm apart",
                "excluded-volume energy diverges"});
  // 1 nm apart is a (strained) configuration, not an error.
  EXPECT_EQ(error_of(variant("[[100, 140, 100], [154, 140, 100]]", "[[120, 127, 101], [120, 73, 101]]")), "");
  // A long cylinder crossing the middle of one of many short ones, far from both ends.
  std::string beads;
  for (int i = 0; i <= 20; ++i) beads += (i ? ", [" : "[") + std::to_string(100 + 5 * i) + ", 300, 300]";
  std::string monomers = "20";
  for (int i = 1; i < 20; ++i) monomers += ", 20";
  const std::string net = R"({"box_nm": [1000, 1000, 1000], "filaments": [{"beads_nm": [)" + beads +
                          R"(], "cylinder_monomers": [)" + monomers +
                          R"(]}, {"beads_nm": [[152.5, 50, 300], [152.5, 950, 300]], "cylinder_monomers": [20]}]})";
  expect_error(net, {"filaments[0] cylinder 10 and filaments[1] cylinder 0 cross"});
  // Without excluded volume nothing diverges: crossing is allowed.
  cytoquake::sim::MechanicsParams no_volume;
  no_volume.excluded_volume_k = 0.0;
  EXPECT_NO_THROW(parse_network(net, no_volume, "net.json"));
}

TEST(NetworkJson, UnreadableFileIsAFormatError) {
  EXPECT_THROW(read_network("/nonexistent/dir/net.json", {}), FormatError);
}
