#include "analysis/forecast/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include "analysis/forecast/splits.hpp"
#include "analysis/pca.hpp"
#include "analysis/sample_moments.hpp"

namespace cytoquake::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Streams of the experiment's random choices, one per purpose and index, so that changing the
// number of realisations does not move the splits (and so on).
enum class Stream : std::uint64_t { Split = 1, Shuffle = 2, Balance = 3, Model = 4 };

std::mt19937_64 stream(std::uint64_t seed, Stream s, std::uint64_t a = 0, std::uint64_t b = 0) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b)};
  return std::mt19937_64(seq);
}

void check_run(const ForecastRun& r) {
  const std::size_t n = r.labels.size();
  if (n == 0) throw std::invalid_argument(r.name + ": no sample to forecast");
  if (r.spectral.cols > 0 && r.spectral.rows != n)
    throw std::invalid_argument(r.name + ": " + std::to_string(r.spectral.rows) + " spectral rows for " +
                                std::to_string(n) + " labels");
  if (!r.energy.empty() && r.energy.size() != n)
    throw std::invalid_argument(r.name + ": " + std::to_string(r.energy.size()) + " energies for " +
                                std::to_string(n) + " labels");
  for (double v : r.spectral.values)
    if (!std::isfinite(v)) throw std::invalid_argument(r.name + ": a non-finite spectral input");
  for (double v : r.energy)
    if (!std::isfinite(v)) throw std::invalid_argument(r.name + ": a non-finite energy");
}

// One run's model inputs: its spectral columns standardised and projected onto their
// principal axes, U standardised, the bias; every fit over `fit` (local rows).
struct Reduced {
  FeatureMatrix x;
  std::size_t varying = 0;
  std::vector<double> explained;
};

Reduced reduce(const ForecastRun& r, const std::vector<std::size_t>& fit, const ExperimentOptions& o) {
  const std::size_t n = r.labels.size();
  Reduced out;
  FeatureMatrix spectral;
  if (r.spectral.cols > 0) {
    const Standardizer s = fit_standardizer(r.spectral, fit);
    out.varying = s.kept.size();
    if (out.varying == 0)
      throw std::invalid_argument(r.name + ": none of the " + std::to_string(r.spectral.cols) +
                                  " spectral columns varies over the fitted samples");
    spectral = standardize(r.spectral, s);
    if (o.pca_components > 0) {
      const Pca p = fit_pca(spectral, o.pca_components, fit);
      out.explained = p.explained_variance;
      spectral = project(spectral, p);
    }
  }
  double u_mean = 0.0, u_sd = 0.0;
  const bool energy = !r.energy.empty();
  if (energy) {
    double s = 0.0, s2 = 0.0;
    const std::size_t m = fit.empty() ? n : fit.size();
    for (std::size_t k = 0; k < m; ++k) s += r.energy[fit.empty() ? k : fit[k]];
    u_mean = s / static_cast<double>(m);
    for (std::size_t k = 0; k < m; ++k) {
      const double d = r.energy[fit.empty() ? k : fit[k]] - u_mean;
      s2 += d * d;
    }
    u_sd = std::sqrt(s2 / static_cast<double>(m));  // population sd, as the spectral columns
    if (!(u_sd > 0.0)) throw std::invalid_argument(r.name + ": U does not vary over the fitted samples");
  }
  const bool bias = o.bias_column;
  out.x.rows = n;
  out.x.cols = spectral.cols + (energy ? 1 : 0) + (bias ? 1 : 0);
  out.x.values.reserve(out.x.rows * out.x.cols);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < spectral.cols; ++c) out.x.values.push_back(spectral.at(i, c));
    if (energy) out.x.values.push_back((r.energy[i] - u_mean) / u_sd);
    if (bias) out.x.values.push_back(1.0);
  }
  return out;
}

// The runs' inputs one under the other. `fit_rows[k]`: run k's fitted rows (empty: all).
FeatureMatrix reduce_all(const std::vector<ForecastRun>& runs, const std::vector<std::vector<std::size_t>>& fit_rows,
                         const ExperimentOptions& o, std::vector<RunReduction>& red, bool accumulate) {
  FeatureMatrix all;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    Reduced r = reduce(runs[k], fit_rows[k], o);
    if (k == 0) {
      all.cols = r.x.cols;
    } else if (r.x.cols != all.cols) {
      throw std::invalid_argument(runs[k].name + ": its inputs reduce to " + std::to_string(r.x.cols) +
                                  " columns, those of " + runs[0].name + " to " + std::to_string(all.cols) +
                                  " (fewer varying spectral columns or samples than --pca components)");
    }
    all.rows += r.x.rows;
    all.values.insert(all.values.end(), r.x.values.begin(), r.x.values.end());
    RunReduction& rr = red[k];
    rr.varying_columns = r.varying;
    if (accumulate) {
      if (rr.explained_variance.empty()) rr.explained_variance.assign(r.explained.size(), 0.0);
      for (std::size_t c = 0; c < r.explained.size() && c < rr.explained_variance.size(); ++c)
        rr.explained_variance[c] += r.explained[c];
    } else {
      rr.explained_variance = r.explained;
    }
  }
  return all;
}

}  // namespace

ExperimentResult run_forecast_experiment(const std::vector<ForecastRun>& runs, const ExperimentOptions& o) {
  if (runs.empty()) throw std::invalid_argument("forecast: no run");
  if (o.repeats == 0 || o.realisations == 0) throw std::invalid_argument("forecast: repeats and realisations must be >= 1");
  if (o.split == SplitKind::Blocked && o.blocks < 2) throw std::invalid_argument("forecast: blocked splits need >= 2 blocks");
  ExperimentResult res;
  std::vector<std::size_t> offset;
  std::vector<std::uint8_t> labels;
  for (const ForecastRun& r : runs) {
    check_run(r);
    if ((r.spectral.cols > 0) != (runs[0].spectral.cols > 0) || r.energy.empty() != runs[0].energy.empty())
      throw std::invalid_argument(r.name + ": other inputs than " + runs[0].name);
    offset.push_back(labels.size());
    labels.insert(labels.end(), r.labels.begin(), r.labels.end());
    RunReduction rr;
    rr.samples = r.labels.size();
    rr.events = static_cast<std::size_t>(std::count(r.labels.begin(), r.labels.end(), 1));
    rr.spectral_columns = r.spectral.cols;
    res.runs.push_back(rr);
  }
  if (runs[0].spectral.cols == 0 && runs[0].energy.empty()) throw std::invalid_argument("forecast: no input");
  const std::size_t n = labels.size();
  res.samples = n;
  res.events = static_cast<std::size_t>(std::count(labels.begin(), labels.end(), 1));
  res.base_rate = static_cast<double>(res.events) / static_cast<double>(n);
  if (res.events == 0 || res.events == n)
    throw std::invalid_argument("forecast: the samples hold " + std::to_string(res.events) + " events of " +
                                std::to_string(n) + " (both classes are needed; a lower --threshold or a longer window)");

  const std::vector<std::vector<std::size_t>> all_rows(runs.size());
  FeatureMatrix x;
  if (o.fit == FitScope::AllSamples) x = reduce_all(runs, all_rows, o, res.runs, false);

  auto run_of = [&](std::size_t i) {
    return static_cast<std::size_t>(std::upper_bound(offset.begin(), offset.end(), i) - offset.begin()) - 1;
  };
  std::mt19937_64 split_rng = stream(o.seed, Stream::Split);
  const std::size_t total = o.repeats * o.realisations;
  for (std::size_t rep = 0; rep < o.repeats; ++rep) {
    Split split;
    if (o.split == SplitKind::Random) {
      split = random_split(n, o.train_fraction, split_rng);
    } else {
      for (std::size_t k = 0; k < runs.size(); ++k) {
        const Split s = blocked_split(runs[k].labels.size(), rep % o.blocks, o.blocks);
        for (std::size_t i : s.train) split.train.push_back(offset[k] + i);
        for (std::size_t i : s.test) split.test.push_back(offset[k] + i);
      }
    }
    if (o.fit == FitScope::TrainingSamples) {
      std::vector<std::vector<std::size_t>> fit(runs.size());
      for (std::size_t i : split.train) fit[run_of(i)].push_back(i - offset[run_of(i)]);
      for (std::size_t k = 0; k < runs.size(); ++k)
        if (fit[k].empty())
          throw std::invalid_argument(runs[k].name + ": no training sample in split " + std::to_string(rep) +
                                      " to fit its standardisation on");
      x = reduce_all(runs, fit, o, res.runs, true);
    }
    std::vector<std::uint8_t> train_labels = labels;
    if (o.shuffle_labels) {
      std::mt19937_64 g = stream(o.seed, Stream::Shuffle, rep);
      std::vector<std::uint8_t> l;
      for (std::size_t i : split.train) l.push_back(labels[i]);
      std::shuffle(l.begin(), l.end(), g);
      for (std::size_t k = 0; k < split.train.size(); ++k) train_labels[split.train[k]] = l[k];
    }
    std::vector<std::uint8_t> test_labels;
    for (std::size_t i : split.test) test_labels.push_back(labels[i]);
    for (std::size_t real = 0; real < o.realisations; ++real) {
      ModelOptions mo = o.model;
      mo.seed = stream(o.seed, Stream::Model, rep, real)();
      Evaluation e;
      e.repeat = rep;
      e.realisation = real;
      e.train_samples = split.train.size();
      e.test_samples = split.test.size();
      e.test_events = static_cast<std::size_t>(std::count(test_labels.begin(), test_labels.end(), 1));
      e.test = split.test;
      try {
        e.scores = fit_and_predict(x, train_labels, split.train, split.test, mo);
      } catch (const std::invalid_argument& err) {
        throw std::invalid_argument("forecast, split " + std::to_string(rep) + ": " + err.what());
      }
      std::vector<double> score_of(n, kNaN);
      for (std::size_t k = 0; k < split.test.size(); ++k) score_of[split.test[k]] = e.scores[k];
      std::mt19937_64 g = stream(o.seed, Stream::Balance, rep, real);
      const std::vector<std::size_t> bal = balanced_subset(split.test, labels, g);
      std::vector<double> bs;
      std::vector<std::uint8_t> bl;
      for (std::size_t i : bal) bs.push_back(score_of[i]), bl.push_back(labels[i]);
      e.balanced_samples = bal.size();
      e.roc = roc_curve(bs, bl);
      e.roc_auc = e.roc.area;
      e.pr = precision_recall_curve(e.scores, test_labels);
      e.pr_auc_star = pr_auc_star(e.scores, test_labels);
      res.evaluations.push_back(std::move(e));
      if (o.progress) o.progress(res.evaluations.size(), total);
    }
  }
  if (o.fit == FitScope::TrainingSamples)
    for (RunReduction& rr : res.runs)
      for (double& v : rr.explained_variance) v /= static_cast<double>(o.repeats);
  for (RunReduction& rr : res.runs)
    rr.explained_total = rr.explained_variance.empty()
                             ? kNaN
                             : std::accumulate(rr.explained_variance.begin(), rr.explained_variance.end(), 0.0);
  res.inputs = x.cols;
  std::vector<double> roc, pr;
  for (const Evaluation& e : res.evaluations) roc.push_back(e.roc_auc), pr.push_back(e.pr_auc_star);
  const MeanSd r = mean_sd(roc), p = mean_sd(pr);
  res.roc_auc = r.mean;
  res.roc_auc_sd = r.sd;
  res.pr_auc_star = p.mean;
  res.pr_auc_star_sd = p.sd;
  return res;
}

}  // namespace cytoquake::analysis

extern "C" int cytoquake_forecast_experiment_v1(const std::vector<cytoquake::analysis::ForecastRun>& runs,
                                                const cytoquake::analysis::ExperimentOptions& options,
                                                cytoquake::analysis::ExperimentResult& result, std::string& error) {
  try {
    result = cytoquake::analysis::run_forecast_experiment(runs, options);
    return 0;
  } catch (const std::invalid_argument& e) {
    error = e.what();
    return 1;
  } catch (const std::exception& e) {
    error = e.what();
    return 2;
  }
}
