// Mode solutions: inverse participation ratios, partial spectra against the full one.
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

TEST(Ipr, OneHotAndUniform) {
  std::vector<double> v(30, 0.0);
  v[7] = -2.5;
  EXPECT_DOUBLE_EQ(inverse_participation_ratio(v.data(), v.size()), 1.0);
  std::fill(v.begin(), v.end(), 0.3);
  EXPECT_NEAR(inverse_participation_ratio(v.data(), v.size()), 30.0, 1e-12);
}

TEST(PartialSpectra, AgreeWithTheFullSpectrum) {
  const auto doc = io::read_network(std::string(CYTOQUAKE_DATA_DIR) + "/networks/network50.json", {});
  ForceField ff(doc.network, {});
  const BlockHessian H = assemble_hessian(ff, doc.network.positions());
  const ModeSet full = full_modes(H);
  const auto& e = full.eigenvalues;
  const double tol = 1e-8 * std::abs(e.back());
  {
    const ModeSet m = solve_modes(H, SpectrumRequest::smallest(30));
    ASSERT_EQ(m.converged, 30);
    ASSERT_EQ(m.eigenvalues.size(), 30u);
    for (int k = 0; k < 30; ++k) EXPECT_NEAR(m.eigenvalues[k], e[k], tol) << k;
  }
  {
    const ModeSet m = solve_modes(H, SpectrumRequest::largest(25));
    ASSERT_EQ(m.converged, 25);
    for (int k = 0; k < 25; ++k) EXPECT_NEAR(m.eigenvalues[k], e[e.size() - 25 + k], tol) << k;
  }
  {
    const double target = 2.0;
    const ModeSet m = solve_modes(H, SpectrumRequest::nearest(15, target));
    ASSERT_EQ(m.converged, 15);
    std::vector<double> near = e;
    std::sort(near.begin(), near.end(),
              [&](double a, double b) { return std::abs(a - target) < std::abs(b - target); });
    near.resize(15);
    std::sort(near.begin(), near.end());
    for (int k = 0; k < 15; ++k) EXPECT_NEAR(m.eigenvalues[k], near[k], tol) << k;
  }
  {
    const double lo = 0.3, hi = 0.9;
    const ModeSet m = solve_modes(H, SpectrumRequest::interval(lo, hi));
    std::vector<double> inside;
    for (double v : e)
      if (v >= lo && v <= hi) inside.push_back(v);
    ASSERT_EQ(m.eigenvalues.size(), inside.size());
    EXPECT_EQ(m.converged, static_cast<std::int64_t>(inside.size()));
    for (std::size_t k = 0; k < inside.size(); ++k) EXPECT_NEAR(m.eigenvalues[k], inside[k], tol) << k;
  }
  for (double r : solve_modes(H, SpectrumRequest::smallest(10)).residuals) EXPECT_LT(r, 1e-8);
}

TEST(PartialSpectra, CountTheWholeSpectrumBelowEachShift) {
  // The network's largest component (over 600 dofs) is solved iteratively for a partial
  // request, so its counts come from inertia; they equal those of the full spectrum.
  const auto doc = io::read_network(std::string(CYTOQUAKE_DATA_DIR) + "/networks/network50.json", {});
  ForceField ff(doc.network, {});
  const BlockHessian H = assemble_hessian(ff, doc.network.positions());
  const std::vector<double> shifts{-1e-3, 0.5, 40.0};
  const ModeSet full = solve_modes(H, SpectrumRequest::full(), shifts);
  ASSERT_EQ(full.below.size(), shifts.size());
  for (std::size_t k = 0; k < shifts.size(); ++k) {
    const auto n = std::lower_bound(full.eigenvalues.begin(), full.eigenvalues.end(), shifts[k]) - full.eigenvalues.begin();
    EXPECT_EQ(full.below[k], n) << shifts[k];
  }
  ASSERT_GT(*std::max_element(full.component_dofs.begin(), full.component_dofs.end()),
            static_cast<std::size_t>(kDenseComponentDofs));
  for (const SpectrumRequest& req : {SpectrumRequest::smallest(10), SpectrumRequest::largest(5),
                                     SpectrumRequest::nearest(4, 2.0), SpectrumRequest::interval(0.3, 0.4)}) {
    SCOPED_TRACE(req.describe());
    const ModeSet m = solve_modes(H, req, shifts);
    ASSERT_LT(m.eigenvalues.size(), full.eigenvalues.size());
    EXPECT_EQ(m.below, full.below);
  }
  EXPECT_TRUE(solve_modes(H, SpectrumRequest::smallest(3)).below.empty());
}
