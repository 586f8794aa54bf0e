#include "learn/mlp.h"

#include <cmath>

#include "base/check.h"

namespace agrl::learn {

Mlp::Mlp(const std::vector<int>& sizes, Output output, std::mt19937_64& rng, float final_scale)
    : sizes_(sizes), output_(output) {
  AGRL_CHECK(sizes.size() >= 2, "an MLP has an input and an output size");
  int n = 0;
  for (size_t l = 0; l + 1 < sizes.size(); ++l) {
    w_offset_.push_back(n);
    n += sizes[l] * sizes[l + 1];
    b_offset_.push_back(n);
    n += sizes[l + 1];
  }
  params_.resize(n);
  for (size_t l = 0; l + 1 < sizes.size(); ++l) {
    float bound = 1.0f / std::sqrt(static_cast<float>(sizes[l]));
    if (l + 2 == sizes.size()) bound *= final_scale;
    std::uniform_real_distribution<float> u(-bound, bound);
    for (int k = w_offset_[l]; k < b_offset_[l] + sizes[l + 1]; ++k) params_[k] = u(rng);
  }
  acts_.resize(sizes.size());
  delta_.resize(sizes.size());
  scratch_.resize(sizes.size());
  for (size_t l = 0; l < sizes.size(); ++l) scratch_[l].resize(sizes[l]);
}

const Eigen::MatrixXf& Mlp::Forward(const Eigen::Ref<const Eigen::MatrixXf>& x) {
  const int L = static_cast<int>(sizes_.size()) - 1;
  AGRL_CHECK(x.rows() == sizes_[0], "MLP input size");
  acts_[0] = x;  // reuses storage for an equal batch size
  for (int l = 0; l < L; ++l) {
    Eigen::Map<const Eigen::MatrixXf> W(params_.data() + w_offset_[l], sizes_[l + 1], sizes_[l]);
    Eigen::Map<const Eigen::VectorXf> b(params_.data() + b_offset_[l], sizes_[l + 1]);
    Eigen::MatrixXf& y = acts_[l + 1];
    y.resize(sizes_[l + 1], x.cols());
    y.noalias() = W * acts_[l];
    y.colwise() += b;
    if (l + 1 < L) {
      y = y.cwiseMax(0.0f);
    } else if (output_ == Output::kTanh) {
      y = y.array().tanh();
    }
  }
  return acts_[L];
}

void Mlp::Backward(const Eigen::Ref<const Eigen::MatrixXf>& dy, Eigen::VectorXf* grad,
                   Eigen::MatrixXf* dx) {
  const int L = static_cast<int>(sizes_.size()) - 1;
  AGRL_CHECK(grad == nullptr || grad->size() == params_.size(), "gradient size");
  Eigen::MatrixXf& d = delta_[L];
  d = dy;
  if (output_ == Output::kTanh) d.array() *= 1.0f - acts_[L].array().square();
  for (int l = L - 1; l >= 0; --l) {
    Eigen::Map<const Eigen::MatrixXf> W(params_.data() + w_offset_[l], sizes_[l + 1], sizes_[l]);
    const Eigen::MatrixXf& dl = delta_[l + 1];
    if (grad != nullptr) {
      Eigen::Map<Eigen::MatrixXf> gW(grad->data() + w_offset_[l], sizes_[l + 1], sizes_[l]);
      Eigen::Map<Eigen::VectorXf> gb(grad->data() + b_offset_[l], sizes_[l + 1]);
      gW.noalias() += dl * acts_[l].transpose();
      gb += dl.rowwise().sum();
    }
    if (l > 0 || dx != nullptr) {
      Eigen::MatrixXf& prev = delta_[l];
      prev.resize(sizes_[l], dl.cols());
      prev.noalias() = W.transpose() * dl;
      if (l > 0) prev.array() *= (acts_[l].array() > 0.0f).cast<float>();  // ReLU'
    }
  }
  if (dx != nullptr) *dx = delta_[0];
}

void Mlp::Predict(const float* x, float* y) const {
  const int L = static_cast<int>(sizes_.size()) - 1;
  scratch_[0] = Eigen::Map<const Eigen::VectorXf>(x, sizes_[0]);
  for (int l = 0; l < L; ++l) {
    Eigen::Map<const Eigen::MatrixXf> W(params_.data() + w_offset_[l], sizes_[l + 1], sizes_[l]);
    Eigen::Map<const Eigen::VectorXf> b(params_.data() + b_offset_[l], sizes_[l + 1]);
    scratch_[l + 1].noalias() = W * scratch_[l];
    scratch_[l + 1] += b;
    if (l + 1 < L) {
      scratch_[l + 1] = scratch_[l + 1].cwiseMax(0.0f);
    } else if (output_ == Output::kTanh) {
      scratch_[l + 1] = scratch_[l + 1].array().tanh();
    }
  }
  Eigen::Map<Eigen::VectorXf>(y, sizes_[L]) = scratch_[L];
}

Adam::Adam(int n, float lr_, float b1, float b2, float eps)
    : lr(lr_),
      m(Eigen::VectorXf::Zero(n)),
      v(Eigen::VectorXf::Zero(n)),
      beta1_(b1),
      beta2_(b2),
      eps_(eps) {}

void Adam::Step(Eigen::VectorXf* p, const Eigen::VectorXf& g) {
  ++t;
  m = beta1_ * m + (1 - beta1_) * g;
  v = beta2_ * v + (1 - beta2_) * g.cwiseProduct(g);
  float c1 = 1 - std::pow(beta1_, static_cast<float>(t)),
        c2 = 1 - std::pow(beta2_, static_cast<float>(t));
  float step = lr * std::sqrt(c2) / c1;
  p->array() -= step * m.array() / (v.array().sqrt() + eps_ * std::sqrt(c2));
}

void SoftUpdate(const Eigen::VectorXf& s, float tau, Eigen::VectorXf* t) {
  *t = (1 - tau) * *t + tau * s;
}

}  // namespace agrl::learn
