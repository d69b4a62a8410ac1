// Seeded Gaussian noise with a given covariance, reproducible across
// standard libraries.
//
// std::normal_distribution (and std::uniform_real_distribution) are
// implementation-defined: the same seed gives different numbers under
// libstdc++ and libc++. std::mt19937_64 itself is fully specified, so we draw
// its raw 64-bit output and turn it into normals ourselves (Box-Muller). The
// only platform dependence left is the last-ulp behaviour of std::log,
// std::sqrt, std::cos and std::sin in the C math library.
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace gnep::tracker {

// Standard normal variates from a seeded std::mt19937_64.
class StandardNormalSource {
 public:
  explicit StandardNormalSource(std::uint64_t seed);

  // One N(0, 1) sample.
  double next();

 private:
  // Uniform on the open interval (0, 1) from the generator's top 53 bits.
  double next_open_uniform();

  std::mt19937_64 generator_;
  // Box-Muller makes two samples at a time; the second is kept for the next
  // call.
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// Samples W ~ N(0, covariance) in dimension Dim.
template <int Dim>
class GaussianNoise {
 public:
  using Vector = Eigen::Matrix<double, Dim, 1>;
  using Matrix = Eigen::Matrix<double, Dim, Dim>;

  // covariance must be symmetric positive semi-definite. A zero matrix gives
  // a noise-free source (and draws no random numbers).
  GaussianNoise(const Matrix& covariance, std::uint64_t seed);

  Vector sample();
  bool is_zero() const { return is_zero_; }

 private:
  Matrix factor_;  // F with F F^T = covariance
  bool is_zero_;
  StandardNormalSource normals_;
};

// A factor F with F F^T = covariance; works for semi-definite matrices (zero
// variances allowed). Throws std::invalid_argument if the
// matrix is not symmetric positive semi-definite.
Eigen::MatrixXd covariance_factor(const Eigen::MatrixXd& covariance);

template <int Dim>
GaussianNoise<Dim>::GaussianNoise(const Matrix& covariance, std::uint64_t seed)
    : factor_(covariance_factor(covariance)), is_zero_(covariance.isZero(0.0)), normals_(seed) {}

template <int Dim>
typename GaussianNoise<Dim>::Vector GaussianNoise<Dim>::sample() {
  if (is_zero_) return Vector::Zero();
  Vector standard;
  for (int i = 0; i < Dim; ++i) standard(i) = normals_.next();
  return factor_ * standard;
}

}  // namespace gnep::tracker
