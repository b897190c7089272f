// VTK output: the document of a known network, and the series file of a frame sequence.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "io/vtk.hpp"
#include "support/networks.hpp"

using namespace cytoquake;

TEST(Vtk, DocumentListsBeadsAndCylinders) {
  sim::Network net = cqtest::cubic_box(5000.0);
  net.filaments.push_back(cqtest::straight_filament({100.0, 2500.0, 2500.0}, {1.0, 0.0, 0.0}, 3));
  const std::string doc = io::format_vtk(net, {});
  std::istringstream in(doc);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "# vtk DataFile Version 3.0");
  EXPECT_NE(doc.find("POINTS 4 double"), std::string::npos) << doc.substr(0, 300);
  EXPECT_NE(doc.find("LINES 3 9"), std::string::npos);
}

TEST(Vtk, SeriesFileRoundTrips) {
  const std::vector<io::SeriesFrame> frames{{"run_0000.vtk", 0.05}, {"run_0001.vtk", 0.1}, {"run_0002.vtk", 1.0 / 3.0}};
  const auto j = nlohmann::json::parse(io::format_vtk_series(frames));
  EXPECT_EQ(j.at("file-series-version"), "1.0");
  ASSERT_EQ(j.at("files").size(), frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(j["files"][k].at("name"), frames[k].file);
    EXPECT_EQ(j["files"][k].at("time").get<double>(), frames[k].time);  // every bit
  }
  EXPECT_TRUE(nlohmann::json::parse(io::format_vtk_series({})).at("files").empty());
}
