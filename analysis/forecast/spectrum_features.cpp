#include "analysis/forecast/spectrum_features.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace cytoquake::analysis {

namespace {

void check(const SampleSpectrum& s, bool need_ipr, std::size_t row) {
  if (!std::is_sorted(s.eigenvalues.begin(), s.eigenvalues.end()))
    throw std::invalid_argument("spectral features: the eigenvalues of sample " + std::to_string(row) +
                                " are not in ascending order");
  if (need_ipr && s.ipr.size() != s.eigenvalues.size())
    throw std::invalid_argument("spectral features: sample " + std::to_string(row) + " has " +
                                std::to_string(s.eigenvalues.size()) + " eigenvalues but " +
                                std::to_string(s.ipr.size()) + " IPRs");
}

}  // namespace

SpectralInput spectral_input_from_string(const std::string& name) {
  if (name == "lambda") return SpectralInput::Lambda;
  if (name == "ipr") return SpectralInput::LambdaIpr;
  if (name == "soft") return SpectralInput::Soft;
  if (name == "stiff") return SpectralInput::Stiff;
  if (name == "lambda_min") return SpectralInput::LambdaMin;
  throw std::invalid_argument("unknown spectral input '" + name + "' (valid: lambda, ipr, soft, stiff, lambda_min)");
}

FeatureMatrix spectral_features(const std::vector<SampleSpectrum>& samples, SpectralInput input, double lambda_t) {
  if (!(lambda_t > 0.0)) throw std::invalid_argument("spectral features: lambda_T must be > 0");
  const bool ipr = input == SpectralInput::LambdaIpr;
  for (std::size_t r = 0; r < samples.size(); ++r) check(samples[r], ipr, r);
  FeatureMatrix m;
  m.rows = samples.size();
  if (input == SpectralInput::LambdaMin) {
    m.cols = 1;
    for (const auto& s : samples) {
      const auto it = std::upper_bound(s.eigenvalues.begin(), s.eigenvalues.end(), 0.0);
      m.values.push_back(it == s.eigenvalues.end() ? std::numeric_limits<double>::quiet_NaN() : *it);
    }
    return m;
  }
  if (input == SpectralInput::Soft || input == SpectralInput::Stiff) {
    const bool soft = input == SpectralInput::Soft;
    std::vector<std::vector<double>> part;
    for (const auto& s : samples) {
      std::vector<double> v;
      for (double l : s.eigenvalues)
        if (soft ? (l >= 0.0 && l < lambda_t) : l >= lambda_t) v.push_back(l);
      m.cols = std::max(m.cols, v.size());
      part.push_back(std::move(v));
    }
    m.values.assign(m.rows * m.cols, 0.0);
    for (std::size_t r = 0; r < m.rows; ++r) std::copy(part[r].begin(), part[r].end(), m.values.begin() + r * m.cols);
    return m;
  }
  std::size_t longest = 0;
  for (const auto& s : samples) longest = std::max(longest, s.eigenvalues.size());
  const std::size_t per = ipr ? 2 : 1;
  m.cols = per * longest;
  m.values.assign(m.rows * m.cols, 0.0);
  for (std::size_t r = 0; r < m.rows; ++r) {
    const auto& s = samples[r];
    const std::size_t n = s.eigenvalues.size();
    const auto unstable = static_cast<std::size_t>(
        std::lower_bound(s.eigenvalues.begin(), s.eigenvalues.end(), 0.0) - s.eigenvalues.begin());
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t slot = k < unstable ? k : k + (longest - n);  // zeros between the parts
      m.values[r * m.cols + per * slot] = s.eigenvalues[k];
      if (ipr) m.values[r * m.cols + per * slot + 1] = s.ipr[k];
    }
  }
  return m;
}

}  // namespace cytoquake::analysis
