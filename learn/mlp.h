#pragma once
// Multilayer perceptrons on Eigen (float): ReLU hidden layers, a linear or
// tanh output, batched forward and backward passes with preallocated
// workspaces (no allocation once a batch size has been seen), Adam.
// Shapes: inputs are (in x B) column-per-sample matrices.

#include <Eigen/Core>
#include <random>
#include <vector>

namespace agrl::learn {

enum class Output { kLinear, kTanh };

class Mlp {
 public:
  /// sizes = {in, hidden..., out}. Weights ~ U(-1/sqrt(fan_in), 1/sqrt(fan_in))
  /// as PyTorch's nn.Linear; `final_scale` shrinks the last layer's init.
  Mlp(const std::vector<int>& sizes, Output output, std::mt19937_64& rng, float final_scale = 1.0f);

  int in() const { return sizes_.front(); }
  int out() const { return sizes_.back(); }
  int num_params() const { return static_cast<int>(params_.size()); }
  Eigen::VectorXf& params() { return params_; }
  const Eigen::VectorXf& params() const { return params_; }

  /// y = f(x); keeps the activations for Backward.
  const Eigen::MatrixXf& Forward(const Eigen::Ref<const Eigen::MatrixXf>& x);
  /// Given dL/dy of the last Forward: adds dL/dparams to `grad` (size
  /// num_params; null: parameter gradients are not needed) and, when `dx`
  /// is not null, writes dL/dx.
  void Backward(const Eigen::Ref<const Eigen::MatrixXf>& dy, Eigen::VectorXf* grad,
                Eigen::MatrixXf* dx = nullptr);
  /// One input (in) to one output (out), no workspace change.
  void Predict(const float* x, float* y) const;

 private:
  std::vector<int> sizes_;
  Output output_;
  Eigen::VectorXf params_;
  std::vector<int> w_offset_, b_offset_;
  std::vector<Eigen::MatrixXf> acts_;   // acts_[0] = input, acts_[l] = output of layer l
  std::vector<Eigen::MatrixXf> delta_;  // per layer
  mutable std::vector<Eigen::VectorXf> scratch_;
};

/// Adam (Kingma and Ba) on a flat parameter vector.
class Adam {
 public:
  explicit Adam(int n, float lr = 3e-4f, float beta1 = 0.9f, float beta2 = 0.999f,
                float eps = 1e-8f);
  void Step(Eigen::VectorXf* params, const Eigen::VectorXf& grad);
  float lr = 3e-4f;
  Eigen::VectorXf m, v;
  long long t = 0;

 private:
  float beta1_, beta2_, eps_;
};

/// target = (1 - tau) target + tau source.
void SoftUpdate(const Eigen::VectorXf& source, float tau, Eigen::VectorXf* target);

}  // namespace agrl::learn
