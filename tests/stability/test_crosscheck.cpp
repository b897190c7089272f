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
  const Crosscheck cc = crosscheck(H, 12, {"slicing", "krylovschur", "lapack", "no_such_solver"});
  ASSERT_EQ(cc.runs.size(), 4u);
  for (int r = 0; r < 3; ++r) {
    EXPECT_TRUE(cc.runs[r].error.empty()) << cc.runs[r].name << ": " << cc.runs[r].error;
    EXPECT_EQ(cc.runs[r].converged, 12) << cc.runs[r].name;
  }
  EXPECT_FALSE(cc.runs[3].error.empty());  // reported, not dropped
  ASSERT_EQ(cc.pairs.size(), 6u);
  for (const auto& p : cc.pairs) {
    if (p.b == 3) {
      EXPECT_EQ(p.compared, 0u);
      continue;
    }
    EXPECT_EQ(p.compared, 12u);
    EXPECT_LT(p.max_rel_diff, 1e-9) << cc.runs[p.a].name << " vs " << cc.runs[p.b].name;
  }
}
