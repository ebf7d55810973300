// The linear solve alone: EAC-IK's reduced 3x3 system (reduced_control_law on a 3x16 N) against
// the stacked 12x16 system J^T (J J^T)^-1 r (LDLT), fixed sizes, inputs precomputed from a real
// configuration of the Section 4 path (the static solution at t = 5 s, errors from t = 5.001 s).
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>

#include "bench_common.hpp"

namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

struct SolveInputs {
  Eigen::Matrix<double, 3, 16> N;
  Eigen::Vector3d V, W;
  Eigen::Matrix<double, 16, 1> u;
  Eigen::Matrix<double, 12, 16> S;
  Eigen::Matrix<double, 12, 1> rhs;
};

const SolveInputs& solve_inputs() {
  static const SolveInputs in = [] {
    const eacik_bench::Scenario& s = eacik_bench::paper_scenario();
    const eacik::SolverParams p = eacik::SolverParams::paper();
    const eacik::PaperEacIk ik(s.model, s.topo, p);
    const int i0 = 5000, i1 = 5001;  // t = 5 s: solve there, errors one period later
    eacik::PaperKinematics::ArmVector q1 = s.start.head<8>(), q2 = s.start.tail<8>();
    const auto& ref0 = s.path[i0].reference;
    const auto res = ik.solve_static(s.path[i0].torso_position, ref0[0], ref0[1], q1, q2);
    if (!res.converged) throw std::runtime_error("bench: static solve failed");
    const auto& kin = ik.kinematics();
    auto l = kin.make_tip(0), r = kin.make_tip(1);
    const eacik_bench::PathSample& x = s.path[i1];
    kin.compute(x.torso_position, q1, q2, l, r);
    std::array<Vector6, 2> E, a;
    const std::array<const eacik::PaperKinematics::Tip*, 2> tips{&l, &r};
    SolveInputs out;
    out.S.setZero();
    for (int k = 0; k < 2; ++k) {
      const auto& ref = x.reference[k];
      E[k] = eacik::pose_error<eacik::RotationVector, double>(ref.position, ref.rotation,
                                                              tips[k]->position, tips[k]->rotation);
      a[k] << ref.linear_velocity, ref.angular_velocity;
      a[k] -= tips[k]->jacobian.leftCols<3>() * x.torso_velocity;
      out.S.block<6, 8>(6 * k, 8 * k) = tips[k]->jacobian.rightCols<8>();
      out.rhs.segment<6>(6 * k) = a[k] + p.task.gain * E[k];
    }
    const double mp = p.task.position_weight, ma = p.task.orientation_weight;
    const Eigen::Vector3d eps(eacik::weighted_norm<double>(E[0], mp, ma),
                              eacik::weighted_norm<double>(E[1], mp, ma),
                              eacik::weighted_norm<double>(E[0] - E[1], mp, ma));
    const Eigen::Vector3d lambda = eacik::softmax_weights<double>(eps, p.task.gamma);
    out.V = eacik::cost_vector<double>(lambda, eps);
    const Eigen::Matrix3d C = eacik::cost_gradient<double>(lambda, eps, p.task.gamma);
    const Vector6 n1 = eacik::normalized_gradient<double>(E[0], eps[0], mp, ma);
    const Vector6 n2 = eacik::normalized_gradient<double>(E[1], eps[1], mp, ma);
    const Vector6 n12 = eacik::normalized_gradient<double>(E[0] - E[1], eps[2], mp, ma);
    eacik::reduced_system<double>(C, n1, n2, n12, out.S.block<6, 8>(0, 0), out.S.block<6, 8>(6, 8),
                                  a[0], a[1], out.N, out.W);
    out.u.setZero();
    return out;
  }();
  return in;
}

void BM_SolveOnly_reduced3x3(benchmark::State& state) {
  SolveInputs in = solve_inputs();
  const eacik::SolverParams p = eacik::SolverParams::paper();
  Eigen::Matrix<double, 16, 1> rate;
  for (auto _ : state) {
    benchmark::DoNotOptimize(in.N);
    benchmark::DoNotOptimize(in.V);
    benchmark::DoNotOptimize(in.W);
    const auto res = eacik::reduced_control_law<double>(
        in.N, in.V, in.W, in.u, p.task.gain, p.eac.singular_threshold, p.eac.max_damping, rate);
    benchmark::DoNotOptimize(res);
    benchmark::DoNotOptimize(rate);
  }
}

void BM_SolveOnly_stacked12(benchmark::State& state) {
  SolveInputs in = solve_inputs();
  Eigen::LDLT<Eigen::Matrix<double, 12, 12>> ldlt(12);
  Eigen::Matrix<double, 12, 12> A;
  Eigen::Matrix<double, 16, 1> rate;
  for (auto _ : state) {
    benchmark::DoNotOptimize(in.S);
    benchmark::DoNotOptimize(in.rhs);
    A.noalias() = in.S * in.S.transpose();
    ldlt.compute(A);
    rate.noalias() = in.S.transpose() * ldlt.solve(in.rhs);
    benchmark::DoNotOptimize(rate);
  }
}
BENCHMARK(BM_SolveOnly_reduced3x3)->Name("BM_SolveOnly/reduced3x3");
BENCHMARK(BM_SolveOnly_stacked12)->Name("BM_SolveOnly/stacked12");

}  // namespace
