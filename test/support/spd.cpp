#include "support/spd.hpp"

#include <Eigen/Eigenvalues>

namespace usv_fusion::test {

double min_eigenvalue(const Eigen::MatrixXd& P) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(P, Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff();
}

}  // namespace usv_fusion::test
