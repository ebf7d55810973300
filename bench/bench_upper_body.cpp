// The torso in the solve (UpperBodyIk) against the torso given (DualArmIk) on the 22-DOF model
// along the Section 4 path, recommended parameters, timed in alternation: what solving the
// torso's three joints costs per period, for each method. The hands follow the same references;
// with the torso solved, the torso does not follow the paper's torso path but what the hands ask.
#include <benchmark/benchmark.h>

#include <eacik/upper_body.hpp>

#include "bench_common.hpp"
#include "bench_paired.hpp"

namespace {

using eacik_bench::PathRunner;

// UpperBodyIk along the path from the static solution at its start (the torso where the path has
// it at t = 0).
class UpperBodyRunner {
 public:
  UpperBodyRunner(const eacik_bench::Scenario& s, eacik::Method method)
      : scenario_(s), ik_(s.model, s.topo, method) {
    const eacik::DynamicEacIk given(s.model, s.topo);
    Eigen::VectorXd q1 = s.start.head(8), q2 = s.start.tail(8);
    const auto& p0 = s.path.front();
    const auto res =
        given.solve_static(p0.torso_position, p0.reference[0], p0.reference[1], q1, q2);
    if (!res.converged) throw std::runtime_error("bench: static solve failed: " + res.message);
    q0_.resize(19);
    q0_ << p0.torso_position, q1, q2;
    Eigen::VectorXd posture(19);
    posture << p0.torso_position, s.posture;
    ik_.set_posture(posture);
    ik_.reset(q0_);
    in_ = ik_.make_input();
    out_ = ik_.make_output();
  }
  void step_once() {
    in_.reference = scenario_.path[index_].reference;
    benchmark::DoNotOptimize(ik_.step(in_, out_));
    benchmark::DoNotOptimize(out_.command_position.data());
    if (++index_ == scenario_.path.size()) {
      index_ = 0;
      ik_.reset(q0_);
    }
  }

 private:
  const eacik_bench::Scenario& scenario_;
  eacik::DynamicUpperBodyIk ik_;
  Eigen::VectorXd q0_;
  eacik::DynamicUpperBodyIk::Input in_;
  eacik::DynamicUpperBodyIk::Output out_;
  std::size_t index_ = 0;
};

template <typename Given>
void torso_solved_over_given(benchmark::State& state, eacik::Method method) {
  PathRunner<Given> given(eacik_bench::paper_scenario(), eacik::SolverParams::recommended());
  UpperBodyRunner solved(eacik_bench::paper_scenario(), method);
  eacik_bench::paired(
      state, [&] { eacik_bench::step_once(given); }, [&] { solved.step_once(); });
}

void BM_Paired_upper_body_eac(benchmark::State& s) {
  torso_solved_over_given<eacik::DynamicEacIk>(s, eacik::Method::EacIk);
}
void BM_Paired_upper_body_znn(benchmark::State& s) {
  torso_solved_over_given<eacik::ZnnIk<Eigen::Dynamic, Eigen::Dynamic>>(s, eacik::Method::Znn);
}
void BM_Paired_upper_body_dls(benchmark::State& s) {
  torso_solved_over_given<eacik::DlsIk<Eigen::Dynamic, Eigen::Dynamic>>(s, eacik::Method::Dls);
}
BENCHMARK(BM_Paired_upper_body_eac)
    ->Name("BM_Paired/eac_torso_solved_over_torso_given")
    ->Iterations(2000);
BENCHMARK(BM_Paired_upper_body_znn)
    ->Name("BM_Paired/znn_torso_solved_over_torso_given")
    ->Iterations(2000);
BENCHMARK(BM_Paired_upper_body_dls)
    ->Name("BM_Paired/dls_torso_solved_over_torso_given")
    ->Iterations(2000);

}  // namespace
