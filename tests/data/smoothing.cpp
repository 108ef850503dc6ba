#include "smf/data/keypoints/smoothing.hpp"

#include <doctest/doctest.h>

#include <random>

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_smoothing_test {

TEST_CASE("Savitzky-Golay weights match the classic 5-point quadratic") {
  const Eigen::MatrixXd W = smf::savitzky_golay_weights(5, 2);
  const double c[5] = {-3, 12, 17, 12, -3};
  for (int i = 0; i < 5; ++i) CHECK(W(2, i) == doctest::Approx(c[i] / 35.0));
  CHECK_THROWS_AS(smf::savitzky_golay_weights(4, 2), std::invalid_argument);
  CHECK_THROWS_AS(smf::savitzky_golay_weights(5, 5), std::invalid_argument);
}

TEST_CASE("Savitzky-Golay keeps polynomials up to its order, ends included, and reduces noise") {
  const int T = 40;
  Eigen::MatrixXd S(T, 2);
  for (int t = 0; t < T; ++t) {
    const double x = t * 0.1;
    S(t, 0) = 1 - 2 * x + 0.5 * x * x * x;
    S(t, 1) = 3 * x;
  }
  const Eigen::MatrixXd R = smf::savitzky_golay(S, 9, 3);
  CHECK((R - S).cwiseAbs().maxCoeff() < 1e-9);

  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 1);
  Eigen::MatrixXd N(200, 1);
  for (int t = 0; t < 200; ++t) N(t, 0) = noise(rng);
  const Eigen::MatrixXd M = smf::savitzky_golay(N, 11, 2);
  CHECK(M.squaredNorm() < 0.5 * N.squaredNorm());

  // Shorter than the window: the longest odd window that fits (here 3, order capped at 2).
  Eigen::MatrixXd Short(4, 1);
  Short << 0, 1, 4, 9;
  CHECK((smf::savitzky_golay(Short, 11, 2) - Short).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(smf::savitzky_golay(Short.topRows(1), 11, 2) == Short.topRows(1));
}

}  // namespace data_smoothing_test
