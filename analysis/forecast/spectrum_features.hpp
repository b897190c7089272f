#pragma once
// The spectral inputs of the reference study's forecast (SI, "Machine learning model"), one
// row per sample (an analysed configuration), aligned across samples whose spectra differ in
// length (the number of beads changes):
//
//   lambda      the ordered spectrum with zeros between its unstable (lambda < 0) and stable
//               parts: [lambda_1 .. lambda_a, 0 .. 0, lambda_(a+1) .. lambda_n], every row of
//               the longest spectrum's length, so that the unstable modes align at the start
//               and the stiffest at the end (the study's padding);
//   soft        0 <= lambda < lambda_T, in order, zeros at the end;
//   stiff       lambda >= lambda_T, in order, zeros at the end;
//   ipr         with lambda: each eigenvalue followed by its IPR r_k (the same padding, 0
//               for both in a padded slot);
//   lambda_min  the smallest positive eigenvalue (the study's single-feature baseline).
#include <cstddef>
#include <string>
#include <vector>

#include "analysis/feature_matrix.hpp"

namespace cytoquake::analysis {

struct SampleSpectrum {
  std::vector<double> eigenvalues;  ///< pN/nm, ascending
  std::vector<double> ipr;          ///< r_k in the same order (may be empty when not asked for)
};

enum class SpectralInput { Lambda, LambdaIpr, Soft, Stiff, LambdaMin };

/// The rows of one input for every sample. Throws std::invalid_argument for unsorted
/// eigenvalues, IPRs of another length when asked for, or lambda_T <= 0.
FeatureMatrix spectral_features(const std::vector<SampleSpectrum>& samples, SpectralInput input, double lambda_t);

/// "lambda", "ipr" (lambda with IPRs), "soft", "stiff", "lambda_min"; std::invalid_argument
/// naming the valid ones otherwise.
SpectralInput spectral_input_from_string(const std::string& name);

}  // namespace cytoquake::analysis
