#include "analysis/forecast/model.hpp"

#include <torch/torch.h>

#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

namespace cytoquake::analysis {

namespace {

torch::Tensor rows_of(const FeatureMatrix& x, std::span<const std::size_t> rows) {
  auto t = torch::empty({static_cast<std::int64_t>(rows.size()), static_cast<std::int64_t>(x.cols)}, torch::kFloat64);
  auto a = t.accessor<double, 2>();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i] >= x.rows) throw std::invalid_argument("forecast model: row " + std::to_string(rows[i]) + " is out of range");
    for (std::size_t c = 0; c < x.cols; ++c) {
      const double v = x.at(rows[i], c);
      if (!std::isfinite(v))
        throw std::invalid_argument("forecast model: a non-finite input at row " + std::to_string(rows[i]));
      a[static_cast<std::int64_t>(i)][static_cast<std::int64_t>(c)] = v;
    }
  }
  return t;
}

// The feed-forward network: hidden ReLU layers and two outputs (the logits of the softmax).
struct FeedForwardImpl : torch::nn::Module {
  std::vector<torch::nn::Linear> layers;
  FeedForwardImpl(std::int64_t in, const std::vector<std::int64_t>& hidden) {
    std::int64_t from = in;
    for (std::size_t k = 0; k <= hidden.size(); ++k) {
      const std::int64_t to = k < hidden.size() ? hidden[k] : 2;
      layers.push_back(register_module("layer" + std::to_string(k), torch::nn::Linear(from, to)));
      from = to;
    }
  }
  torch::Tensor forward(torch::Tensor x) {
    for (std::size_t k = 0; k + 1 < layers.size(); ++k) x = torch::relu(layers[k]->forward(x));
    return layers.back()->forward(x);
  }
  torch::Tensor weight_penalty() {
    torch::Tensor s = torch::zeros({}, torch::kFloat64);
    for (auto& l : layers) s = s + l->weight.pow(2).sum();
    return s;
  }
};
TORCH_MODULE(FeedForward);

}  // namespace

std::vector<double> fit_and_predict(const FeatureMatrix& x, std::span<const std::uint8_t> y,
                                    std::span<const std::size_t> train, std::span<const std::size_t> predict,
                                    const ModelOptions& o) {
  std::size_t events = 0;
  for (std::size_t i : train) {
    if (i >= y.size()) throw std::invalid_argument("forecast model: training row " + std::to_string(i) + " has no label");
    events += y[i] ? 1 : 0;
  }
  if (events == 0 || events == train.size())
    throw std::invalid_argument("forecast model: the training set holds one class only (" + std::to_string(events) +
                                " events of " + std::to_string(train.size()) + " samples)");
  torch::set_num_threads(1);
  torch::manual_seed(o.seed);
  const torch::Tensor xt = rows_of(x, train), xp = rows_of(x, predict);
  auto yt = torch::empty({static_cast<std::int64_t>(train.size())}, torch::kLong);
  auto wt = torch::empty({static_cast<std::int64_t>(train.size())}, torch::kFloat64);
  for (std::size_t i = 0; i < train.size(); ++i) {
    yt[static_cast<std::int64_t>(i)] = static_cast<std::int64_t>(y[train[i]] ? 1 : 0);
    wt[static_cast<std::int64_t>(i)] = y[train[i]] ? o.event_weight : 1.0;
  }
  std::vector<double> out(predict.size());
  if (o.kind == ModelKind::Logistic) {
    torch::nn::Linear lin(static_cast<std::int64_t>(x.cols), 1);
    lin->to(torch::kFloat64);
    torch::nn::init::zeros_(lin->weight);
    torch::nn::init::zeros_(lin->bias);
    torch::optim::LBFGS opt(lin->parameters(),
                            torch::optim::LBFGSOptions(1.0).max_iter(500).line_search_fn("strong_wolfe")
                                .tolerance_grad(1e-10).tolerance_change(1e-14));
    const torch::Tensor target = yt.to(torch::kFloat64);
    auto closure = [&] {
      opt.zero_grad();
      const torch::Tensor score = lin->forward(xt).squeeze(1);
      const torch::Tensor loss =
          (wt * torch::binary_cross_entropy_with_logits(score, target, {}, {}, at::Reduction::None)).sum() +
          lin->weight.pow(2).sum() / (2.0 * o.logistic_c);
      loss.backward();
      return loss;
    };
    opt.step(closure);
    torch::NoGradGuard no_grad;
    const torch::Tensor p = torch::sigmoid(lin->forward(xp).squeeze(1));
    for (std::size_t i = 0; i < predict.size(); ++i) out[i] = p[static_cast<std::int64_t>(i)].item<double>();
    return out;
  }
  FeedForward net(static_cast<std::int64_t>(x.cols), o.hidden);
  net->to(torch::kFloat64);
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(o.learning_rate));
  std::mt19937_64 rng(o.seed);
  std::vector<std::int64_t> order(train.size());
  std::iota(order.begin(), order.end(), std::int64_t{0});
  for (std::int64_t epoch = 0; epoch < o.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    for (std::size_t at = 0; at < order.size(); at += static_cast<std::size_t>(o.batch)) {
      const std::size_t end = std::min(order.size(), at + static_cast<std::size_t>(o.batch));
      const torch::Tensor idx =
          torch::from_blob(order.data() + at, {static_cast<std::int64_t>(end - at)}, torch::kLong).clone();
      opt.zero_grad();
      const torch::Tensor logits = net->forward(xt.index_select(0, idx));
      const torch::Tensor ce =
          torch::nn::functional::cross_entropy(logits, yt.index_select(0, idx),
                                               torch::nn::functional::CrossEntropyFuncOptions().reduction(torch::kNone));
      const torch::Tensor loss = (wt.index_select(0, idx) * ce).mean() + o.l2 * net->weight_penalty();
      loss.backward();
      opt.step();
    }
  }
  torch::NoGradGuard no_grad;
  const torch::Tensor p = torch::softmax(net->forward(xp), 1).select(1, 1);
  for (std::size_t i = 0; i < predict.size(); ++i) out[i] = p[static_cast<std::int64_t>(i)].item<double>();
  return out;
}

}  // namespace cytoquake::analysis
