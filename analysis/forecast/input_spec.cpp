#include "analysis/forecast/input_spec.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace cytoquake::analysis {

namespace {

constexpr const char* kValid = "lambda, ipr (with lambda), soft, stiff, lambda_min, U; joined by '+'";

const char* block_name(SpectralInput s) {
  switch (s) {
    case SpectralInput::Lambda: return "lambda";
    case SpectralInput::LambdaIpr: return "lambda+ipr";
    case SpectralInput::Soft: return "soft";
    case SpectralInput::Stiff: return "stiff";
    case SpectralInput::LambdaMin: return "lambda_min";
  }
  return "?";
}

}  // namespace

std::string ForecastInputs::name() const {
  std::string s;
  for (SpectralInput b : spectral) s += (s.empty() ? "" : "+") + std::string(block_name(b));
  if (energy) s += s.empty() ? "U" : "+U";
  return s;
}

bool ForecastInputs::logistic_by_default() const {
  return std::all_of(spectral.begin(), spectral.end(), [](SpectralInput s) { return s == SpectralInput::LambdaMin; });
}

ForecastInputs parse_forecast_inputs(const std::string& spec) {
  std::vector<std::string> parts;
  std::stringstream ss(spec);
  for (std::string p; std::getline(ss, p, '+');) parts.push_back(p);
  if (spec.empty() || spec.back() == '+') parts.emplace_back();
  ForecastInputs in;
  bool ipr = false;
  std::vector<std::string> seen;
  for (const std::string& p : parts) {
    if (p.empty()) throw std::invalid_argument("inputs '" + spec + "': an empty part (valid: " + kValid + ")");
    if (std::find(seen.begin(), seen.end(), p) != seen.end())
      throw std::invalid_argument("inputs '" + spec + "': '" + p + "' appears twice");
    seen.push_back(p);
    if (p == "U") {
      in.energy = true;
    } else if (p == "ipr") {
      ipr = true;
    } else if (p == "lambda" || p == "soft" || p == "stiff" || p == "lambda_min") {
      in.spectral.push_back(spectral_input_from_string(p));
    } else {
      throw std::invalid_argument("inputs '" + spec + "': unknown input '" + p + "' (valid: " + kValid + ")");
    }
  }
  if (ipr) {
    const auto it = std::find(in.spectral.begin(), in.spectral.end(), SpectralInput::Lambda);
    if (it == in.spectral.end())
      throw std::invalid_argument("inputs '" + spec + "': 'ipr' goes with 'lambda' (each eigenvalue followed by its IPR)");
    *it = SpectralInput::LambdaIpr;
  }
  return in;
}

}  // namespace cytoquake::analysis
