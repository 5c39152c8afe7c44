// Vocabulary types shared by every module: complex scalars, vectors and matrices, planar poses.
#pragma once

#include <Eigen/Core>

#include <complex>

namespace synth {

using Complex = std::complex<double>;
using VectorXc = Eigen::Matrix<Complex, Eigen::Dynamic, 1>;
using MatrixXc = Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic>;

// The imaginary unit; named so that formulas read like the documentation.
inline constexpr Complex kI{0.0, 1.0};

// A planar pose: the origin of a moving frame and its orientation (radians), in the world frame.
struct Pose2 {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double angle = 0.0;
};

}  // namespace synth
