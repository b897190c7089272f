// The stability module's SLEPc path on a matrix with a known spectrum, and a check that
// LAPACK in this process is OpenBLAS's.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "support/slepc_environment.hpp"
#include "stability/slepc_session.hpp"
#include "stability/symmetric_eigen.hpp"

using namespace cytoquake::stability;

extern "C" void dsyev_(const char*, const char*, const int*, double*, const int*, double*, double*, const int*, int*);

TEST(Spectrum, PathGraphLaplacian) {
  // Free chain of n unit springs: eigenvalues 2 - 2 cos(pi m / n), m = 0..n-1.
  const int n = 40;
  std::vector<MatrixEntry> e;
  for (int i = 0; i < n; ++i) {
    e.push_back({i, i, (i == 0 || i == n - 1) ? 1.0 : 2.0});
    if (i + 1 < n) {
      e.push_back({i, i + 1, -1.0});
      e.push_back({i + 1, i, -1.0});
    }
  }
  const Spectrum s = full_spectrum(n, e);
  ASSERT_EQ(s.converged, n);
  ASSERT_EQ(s.eigenvalues.size(), static_cast<std::size_t>(n));
  for (int m = 0; m < n; ++m) {
    EXPECT_NEAR(s.eigenvalues[m], 2.0 - 2.0 * std::cos(std::numbers::pi * m / n), 1e-12) << m;
    EXPECT_LT(s.residuals[m], 1e-12);
  }
}

namespace {

// I + u u^T with u = (1, 1, 1) in the first three coordinates (eigenvalues 1, 1, 4), plus
// `eps` diag(1, 0, -1) there, and a diagonal 10, 20, ... on `extra` more coordinates.
std::vector<MatrixEntry> degenerate_pair_matrix(double eps, int extra) {
  std::vector<MatrixEntry> e;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e.push_back({i, j, (i == j ? 2.0 : 1.0) + (i == j ? eps * (1 - i) : 0.0)});
  for (int k = 0; k < extra; ++k) e.push_back({3 + k, 3 + k, 10.0 * (k + 1)});
  return e;
}

}  // namespace

TEST(Spectrum, DegenerateModesGetTheParticipationOfTheirSubspace) {
  // The eigenvalue 1 has the plane orthogonal to u: its projector P = I - u u^T / 3 has
  // P_ii = 2/3, so m / sum P_ii^2 = 2 / (4/3) = 1.5 for each of the two modes, whatever basis
  // the solver picks (single vectors of that plane have other r: the basis (1,-1,0)/sqrt2,
  // (1,1,-2)/sqrt6 has 2 and 2).
  for (const double eps : {0.0, 1e-14}) {
    SCOPED_TRACE(eps);
    for (const SpectrumRequest& req : {SpectrumRequest::full(), SpectrumRequest::smallest(2),
                                       SpectrumRequest::nearest(2, 0.9)}) {
      SCOPED_TRACE(req.describe());
      const Spectrum s = solve_spectrum(3 + 5, degenerate_pair_matrix(eps, 5), req);
      ASSERT_GE(s.eigenvalues.size(), 2u);
      EXPECT_NEAR(s.eigenvalues[0], 1.0, 1e-12);
      EXPECT_NEAR(s.eigenvalues[1], 1.0, 1e-12);
      EXPECT_NEAR(s.ipr[0], 1.5, 1e-12);
      EXPECT_NEAR(s.ipr[1], 1.5, 1e-12);
      if (s.eigenvalues.size() > 2) {
        EXPECT_NEAR(s.eigenvalues[2], 4.0, 1e-12);
        EXPECT_NEAR(s.ipr[2], 3.0, 1e-12);  // u / sqrt 3: uniform on three coordinates
        EXPECT_NEAR(s.ipr[3], 1.0, 1e-12);  // a single coordinate
      }
    }
  }
  // Split by more than the gap, each vector is its own mode again: (1,-1,0)/sqrt2 has r = 2.
  SpectrumRequest split = SpectrumRequest::full();
  const Spectrum s = solve_spectrum(3, degenerate_pair_matrix(1e-3, 0), split);
  EXPECT_NEAR(s.ipr[0] + s.ipr[1], 2.0 + 2.0, 0.05);
  // A gap wider than the split joins them (the perturbation tilts their plane by O(eps), so
  // its participation moves by O(eps^2)).
  split.degenerate_gap = 1e-2;
  const Spectrum joined = solve_spectrum(3, degenerate_pair_matrix(1e-3, 0), split);
  EXPECT_NEAR(joined.ipr[0], 1.5, 1e-6);
  EXPECT_EQ(joined.ipr[1], joined.ipr[0]);
}

TEST(Spectrum, BadInputIsAnError) {
  EXPECT_THROW(full_spectrum(0, {}), SolverError);
  EXPECT_THROW(full_spectrum(2, {{0, 2, 1.0}}), SolverError);
}

TEST(Spectrum, LapackIsOpenBlas) {
  Dl_info info{};
  ASSERT_NE(dladdr(reinterpret_cast<void*>(&dsyev_), &info), 0);
  ASSERT_NE(info.dli_fname, nullptr);
  const std::string lib = info.dli_fname;
  // Debian's alternatives link liblapack.so.3 to OpenBLAS's copy under openblas-*/.
  char resolved[4096];
  const std::string real = realpath(lib.c_str(), resolved) ? resolved : lib;
  EXPECT_NE(real.find("openblas"), std::string::npos) << "dsyev_ comes from " << real;
}
