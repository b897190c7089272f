// Eigensolvers cross-checked against dense LAPACK on the bundled network.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "io/network_json.hpp"
#include "sim/mechanics/force_field.hpp"
#include "support/slepc_environment.hpp"
#include "stability/crosscheck.hpp"
#include "stability/hessian.hpp"
#include "stability/modes.hpp"
#include "stability/slepc_session.hpp"
#include "support/networks.hpp"

using namespace cytoquake;
using namespace cytoquake::sim;
using namespace cytoquake::stability;

TEST(Crosscheck, SolversAgreeWithDenseLapack) {
  const auto doc = io::read_network(std::string(CYTOQUAKE_DATA_DIR) + "/networks/network50.json", {});
  ForceField ff(doc.network, {});
  const BlockHessian H = assemble_hessian(ff, doc.network.positions());
  EXPECT_THROW(crosscheck(H, 12, {"slicing", "no_such_solver"}), std::invalid_argument);
  const Crosscheck cc = crosscheck(H, 12, {"slicing", "krylovschur", "lapack"});
  ASSERT_EQ(cc.runs.size(), 3u);
  ASSERT_GT(cc.num_components, 1u);
  for (const auto& run : cc.runs) {
    EXPECT_TRUE(run.error.empty()) << run.name << ": " << run.error;
    EXPECT_EQ(run.converged, 12) << run.name;
    // The solver named ran on every component, the small ones included.
    ASSERT_EQ(run.components.size(), cc.num_components);
    for (const auto& c : run.components) {
      EXPECT_EQ(c.converged, std::min<std::int64_t>(12, c.dofs));
      EXPECT_EQ(c.solver.substr(0, c.solver.find('/')), run.name == "lapack" ? "lapack" : "krylovschur") << c.solver;
    }
  }
  ASSERT_EQ(cc.pairs.size(), 3u);
  for (const auto& p : cc.pairs) {
    EXPECT_EQ(p.compared, 12u);
    EXPECT_LT(p.max_rel_diff, 1e-9) << cc.runs[p.a].name << " vs " << cc.runs[p.b].name;
  }
  // The merged 12 smallest are the full spectrum's.
  const ModeSet full = full_modes(H);
  for (std::size_t k = 0; k < 12; ++k) EXPECT_NEAR(cc.runs[1].eigenvalues[k], full.eigenvalues[k], 1e-9);
}

TEST(Crosscheck, AFailingSolverIsReportedAndNotCompared) {
  const auto doc = io::read_network(std::string(CYTOQUAKE_DATA_DIR) + "/networks/network50.json", {});
  ForceField ff(doc.network, {});
  const BlockHessian H = assemble_hessian(ff, doc.network.positions());
  const Crosscheck cc = crosscheck(H, 3, {"slicing", "lobpcg"});
  ASSERT_EQ(cc.runs.size(), 2u);
  EXPECT_LT(cc.runs[1].converged, cc.runs[1].requested);
  EXPECT_EQ(cc.pairs[0].compared, 0u);
  EXPECT_TRUE(std::isnan(cc.pairs[0].max_abs_diff));
  EXPECT_TRUE(std::isnan(cc.pairs[0].max_rel_diff));
}
