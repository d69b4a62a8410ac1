#include "gnep/tracker/gaussian_noise.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace gnep::tracker {

StandardNormalSource::StandardNormalSource(std::uint64_t seed) : generator_(seed) {}

double StandardNormalSource::next_open_uniform() {
  // (k + 0.5) / 2^53 for k in [0, 2^53): never 0 and never 1, so log() below
  // is finite.
  const std::uint64_t k = generator_() >> 11;
  return (static_cast<double>(k) + 0.5) * 0x1.0p-53;
}

double StandardNormalSource::next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  const double radius = std::sqrt(-2.0 * std::log(next_open_uniform()));
  const double angle = kTwoPi * next_open_uniform();
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

Eigen::MatrixXd covariance_factor(const Eigen::MatrixXd& covariance) {
  if (covariance.rows() != covariance.cols()) {
    throw std::invalid_argument("noise covariance: expected a square matrix");
  }
  const double scale = std::max(1.0, covariance.cwiseAbs().maxCoeff());
  if ((covariance - covariance.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    throw std::invalid_argument("noise covariance: expected a symmetric matrix");
  }
  // LDL^T with pivoting handles zero variances (a state without noise), where
  // a plain Cholesky (LLT) would fail.
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(covariance);
  const Eigen::VectorXd d = ldlt.vectorD();
  if (ldlt.info() != Eigen::Success || d.minCoeff() < -1e-12 * scale) {
    throw std::invalid_argument("noise covariance: expected a positive semi-definite matrix");
  }
  // covariance = P^T L D L^T P  =>  factor = P^T L sqrt(D).
  const Eigen::MatrixXd lower = ldlt.matrixL();
  return ldlt.transpositionsP().transpose() * (lower * d.cwiseMax(0.0).cwiseSqrt().asDiagonal());
}

}  // namespace gnep::tracker
