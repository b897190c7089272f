// Truncation versus round-off study for the finite-difference step of the Hessian.
// For each step h it assembles the colored Hessian of a network and reports the
// antisymmetric-part norm ||(H - H^T)/2||_2, the distance ||H_h - H_ref||_F / ||H_ref||_F
// to a reference Hessian (Richardson extrapolation of steps h0 and h0/2, which cancels the
// h^2 truncation term), and the largest eigenvalue change against the reference spectrum.
// Usage: hessian_step_study NETWORK.json
#include <cmath>
#include <cstdio>
#include <vector>

#include "io/network_json.hpp"
#include "sim/mechanics/force_field.hpp"
#include "stability/hessian.hpp"
#include "stability/modes.hpp"
#include "stability/slepc_session.hpp"

using namespace cytoquake;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s NETWORK.json\n", argv[0]);
    return 2;
  }
  stability::SlepcSession session;
  const auto doc = io::read_network(argv[1], {});
  sim::ForceField ff(doc.network, {});
  const auto x = doc.network.positions();
  // Reference: Richardson extrapolation (4 H(h0/2) - H(h0)) / 3 at h0 = 1e-3 nm.
  const double h0 = 1e-3;
  const auto a = stability::assemble_hessian(ff, x, {stability::HessianMethod::Colored, h0});
  const auto b = stability::assemble_hessian(ff, x, {stability::HessianMethod::Colored, h0 / 2});
  stability::BlockHessian ref = b;
  for (std::size_t k = 0; k < ref.blocks.size(); ++k) ref.blocks[k] = (4.0 * b.blocks[k] - a.blocks[k]) / 3.0;
  double rn = 0.0;
  for (double v : ref.blocks) rn += v * v;
  rn = std::sqrt(rn);
  const auto ref_modes = stability::full_modes(ref);
  std::printf("%s: %zu dofs\n", argv[1], ref.dofs());
  std::printf("%10s %14s %14s %14s %14s\n", "h_nm", "antisym_2norm", "rel_F_err", "max_dlambda", "min_lambda");
  for (double h : {1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 1e-7}) {
    const auto H = stability::assemble_hessian(ff, x, {stability::HessianMethod::Colored, h});
    double d2 = 0.0;
    for (std::size_t k = 0; k < H.blocks.size(); ++k)
      d2 += (H.blocks[k] - ref.blocks[k]) * (H.blocks[k] - ref.blocks[k]);
    const auto m = stability::full_modes(H);
    double dl = 0.0;
    for (std::size_t k = 0; k < m.eigenvalues.size(); ++k)
      dl = std::max(dl, std::abs(m.eigenvalues[k] - ref_modes.eigenvalues[k]));
    std::printf("%10.1e %14.3e %14.3e %14.3e %14.6e\n", h, H.antisymmetric_norm, std::sqrt(d2) / rn, dl,
                m.eigenvalues.front());
  }
  return 0;
}
