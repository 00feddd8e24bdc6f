#pragma once
// The linear-quadratic OCP that one SQP iteration solves: the multiple-shooting QP in the
// steps (Δx_k, Δu_k) around a linearisation point, with its stage structure kept, so that
// condensing (solvers/condensing) can eliminate the states in O(N²).
//
//   min Σ_{k<N} ½ [Δx; Δu]ᵀ [Q Sᵀ; S R] [Δx; Δu] + qᵀΔx + rᵀΔu  +  ½ Δx_Nᵀ Q_N Δx_N + q_Nᵀ Δx_N
//   s.t. Δx_0 = x̄0 − x_0                       (embedded at feedback time)
//        Δx_{k+1} = A_k Δx_k + B_k Δu_k + b_k   (b_k = F(x_k, u_k) − x_{k+1}, the defect)
//        lbx_k ≤ Δx_k ≤ ubx_k (k ≥ 1),  lbu_k ≤ Δu_k ≤ ubu_k,
//        lg_k ≤ C_k Δx_k + D_k Δu_k ≤ ug_k
#include <vector>

#include <Eigen/Core>

namespace stride::ocp {

struct OcpQpStage {
  Eigen::MatrixXd A, B;         // [nx × nx], [nx × nu]
  Eigen::VectorXd b;            // [nx]
  Eigen::MatrixXd Q, S, R;      // [nx × nx], [nu × nx], [nu × nu]
  Eigen::VectorXd q, r;         // [nx], [nu]
  Eigen::MatrixXd C, D;         // [nh × nx], [nh × nu]
  Eigen::VectorXd lg, ug;       // [nh]
  Eigen::VectorXd lbx, ubx;     // [nx] (stage 0: unused, Δx_0 is fixed)
  Eigen::VectorXd lbu, ubu;     // [nu]
};

/// Stages 0..N; stage N uses only Q, q, lbx, ubx.
struct OcpQp {
  int horizon = 0, nx = 0, nu = 0, nh = 0;
  std::vector<OcpQpStage> stages;

  OcpQp() = default;
  OcpQp(int horizon_, int nx_, int nu_, int nh_) : horizon(horizon_), nx(nx_), nu(nu_), nh(nh_) {
    stages.resize(static_cast<std::size_t>(horizon + 1));
    for (int k = 0; k <= horizon; ++k) {
      OcpQpStage& s = stages[static_cast<std::size_t>(k)];
      const int u = k < horizon ? nu : 0, h = k < horizon ? nh : 0, nxn = k < horizon ? nx : 0;
      s.A.setZero(nxn, nx);
      s.B.setZero(nxn, u);
      s.b.setZero(nxn);
      s.Q.setZero(nx, nx);
      s.S.setZero(u, nx);
      s.R.setZero(u, u);
      s.q.setZero(nx);
      s.r.setZero(u);
      s.C.setZero(h, nx);
      s.D.setZero(h, u);
      s.lg.setZero(h);
      s.ug.setZero(h);
      s.lbx.setZero(nx);
      s.ubx.setZero(nx);
      s.lbu.setZero(u);
      s.ubu.setZero(u);
    }
  }
  OcpQpStage& operator[](int k) { return stages[static_cast<std::size_t>(k)]; }
  const OcpQpStage& operator[](int k) const { return stages[static_cast<std::size_t>(k)]; }
};

}  // namespace stride::ocp
