#include <stride/bench/suites.hpp>

namespace stride::bench {

const std::vector<Suite>& suites() {
  static const std::vector<Suite> all = {
      {"qp", "dense QP solves of walking QPs, cold (construct + solve) and warm along the sequence", plan_qp_suite},
      {"integrators", "one stage with sensitivities: erk, cvodes, exact-lti", plan_integrators_suite},
      {"ocp", "open-loop solves of the standard problems: Ipopt, SQP, NLopt SLSQP; chain NMF sweep", plan_ocp_suite},
      {"nmpc", "closed-loop samples: RTI, SQP, Ipopt on the standard problems and the stair climb; N and NMF sweeps",
       plan_nmpc_suite},
      {"walking", "the linear walking MPCs of chapters 2, 3 and appendix C in closed loop", plan_walking_suite},
      {"codegen", "dynamics + Jacobian: generated C, JIT C, interpreter, dual numbers, finite differences",
       plan_codegen_suite},
  };
  return all;
}

}  // namespace stride::bench
