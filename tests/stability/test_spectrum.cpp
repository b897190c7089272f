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
