#pragma once
// The smallest eigenvalue of a symmetric matrix, for the tests' positive-definiteness checks.
// Compiled once (spd.cpp, the test support library) for every size and scalar: a fixed-size
// eigensolver costs several seconds of compile time per size and scalar in every test that uses it.
#include <Eigen/Core>

namespace usv_fusion::test {

/// The smallest eigenvalue of the symmetric matrix P (its lower triangle is read), in double.
double min_eigenvalue(const Eigen::MatrixXd& P);

/// The same for a matrix of any size and scalar, converted to double first.
template <class Mat> double min_eigenvalue_of(const Mat& P) { return min_eigenvalue(P.template cast<double>()); }

}  // namespace usv_fusion::test
