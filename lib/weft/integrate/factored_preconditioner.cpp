#include "weft/integrate/factored_preconditioner.hpp"

namespace weft::integrate {

double FactoredPreconditioner::Llt::flops() const {
  double sum = 0.0;
  for (int j = 0; j < int(m_nonZerosPerCol.size()); ++j)
    sum += double(m_nonZerosPerCol[j] + 1) * (m_nonZerosPerCol[j] + 1);
  return sum;
}

bool FactoredPreconditioner::is_affordable(const model::ClothSystem& s, const model::DampingMatrix& d, double h,
                                           int iterations) {
  if (!is_analysed_) assemble(s, d, h);
  return llt_.flops() <= double(iterations) * 4.0 * (2.0 * a_.nonZeros());
}

void FactoredPreconditioner::factor(const model::ClothSystem& s, const model::DampingMatrix& d, double h) {
  assemble(s, d, h);
  llt_.factorize(a_);
  // A = M + h D is positive definite while D is; a failure means degenerate elements, which the CG path reports.
  is_factored_ = llt_.info() == Eigen::Success;
}

void FactoredPreconditioner::assemble(const model::ClothSystem& s, const model::DampingMatrix& d, double h) {
  const int n = s.vertex_count;
  entries_.clear();
  // Lower triangle by degree of freedom 3 i + a: block (i, j) with j < i, and the diagonal block's lower part.
  const auto add_block = [&](int i, int j, const Mat3& block) {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (3 * j + b <= 3 * i + a) entries_.emplace_back(3 * i + a, 3 * j + b, block(a, b));
  };
  for (int i = 0; i < n; ++i) {
    if (s.is_pinned[i]) {
      add_block(i, i, Mat3::Identity());
      continue;
    }
    add_block(i, i, s.mass[i] * Mat3::Identity() + h * d.diagonal(i));
    d.for_each_link(i, [&](int j, const Mat3& block) {
      // Pinned columns are zero: the held rows and columns drop out of the system. Kept as explicit zeros so that the
      // sparsity stays the analysed one.
      if (j < i) add_block(i, j, s.is_pinned[j] ? Mat3::Zero() : Mat3(h * block));
    });
  }
  a_.resize(3 * n, 3 * n);
  a_.setFromTriplets(entries_.begin(), entries_.end());
  if (!is_analysed_) {
    llt_.analyzePattern(a_);
    is_analysed_ = true;
  }
}

void FactoredPreconditioner::apply(const model::ClothSystem& s, const Vec3s& r, Vec3s& z) const {
  const int n = s.vertex_count;
  rhs_.resize(3 * n);
  for (int i = 0; i < n; ++i) rhs_.segment<3>(3 * i) = s.is_pinned[i] ? Vec3::Zero() : r[i];
  solution_ = llt_.solve(rhs_);
  z.resize(n);
  for (int i = 0; i < n; ++i) z[i] = s.is_pinned[i] ? Vec3::Zero() : Vec3(solution_.segment<3>(3 * i));
}

}  // namespace weft::integrate
