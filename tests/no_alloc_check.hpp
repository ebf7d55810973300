// Shared by the no-allocation tests: runs 10^4 steps of a solver with allocation checks armed
// (10^3 in the sanitizer build, where a step costs some thirty times as much).
#pragma once

// Eigen allocates with malloc, not operator new: count_new.cpp counts both, in the program and in
// the static library's precompiled solver code (the linker's --wrap). Eigen's own check (an
// eigen_assert, armed by EIGEN_RUNTIME_NO_MALLOC where the build keeps assertions) stops at the
// first dynamic-size temporary with its location, a second opinion in the sanitizer build.
#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "EIGEN_RUNTIME_NO_MALLOC must come from the build, as for the instances linked"
#endif
#include <gtest/gtest.h>

#include <atomic>

#include "solver_fixture.hpp"

namespace eacik_test {

/// Counts operator new and malloc-family calls (defined in count_new.cpp).
extern std::atomic<long> g_allocations;

#ifdef EACIK_NO_ALLOC_STEPS
constexpr int kNoAllocSteps = EACIK_NO_ALLOC_STEPS;
#else
constexpr int kNoAllocSteps = 10000;
#endif

template <typename S>
void expect_no_allocation() {
  using Scalar = typename S::Vector3::Scalar;
  const auto& robot = eacik_test::PaperRobot::get();
  eacik::SolverParams task_weighted = eacik::SolverParams::recommended();
  task_weighted.eac.inverse = eacik::ReducedInverse::TaskWeighted;
  eacik::SolverParams sync_weighted = eacik::SolverParams::recommended();
  sync_weighted.sync.mode = eacik::SyncMode::Weighted;
  for (eacik::SolverParams p : {eacik::SolverParams::paper(), eacik::SolverParams::recommended(),
                                task_weighted, sync_weighted}) {
    p.secondary.limit_avoidance_gain = 0.5;  // exercise every secondary objective too
    S ik(robot.model, robot.topo, p);
    const typename S::JointVector posture = eacik::paper::comfort_posture().cast<Scalar>();
    typename S::ArmVector q1 = posture.head(8), q2 = posture.tail(8);
    Eigen::Vector3d qb, qbd;
    eacik::paper::torso(0.0, qb, qbd);
    const auto res = ik.solve_static(
        typename S::TorsoVector(qb.cast<Scalar>()),
        eacik::paper::to_pose_reference(eacik::paper::section4(0, 0)).template cast<Scalar>(),
        eacik::paper::to_pose_reference(eacik::paper::section4(1, 0)).template cast<Scalar>(), q1,
        q2);
    ASSERT_TRUE(res.converged) << res.message;
    ik.reset(q1, q2);
    auto in = ik.make_input();
    auto out = ik.make_output();
    typename S::JointVector user = S::JointVector::Constant(16, Scalar(0.01));
    in.secondary = user;
    in.use_secondary = true;
    eacik::paper::ReferenceNoise noise(eacik::paper::section4, 10.0, 1e-3, 35.0, 7);
    std::vector<eacik::PoseReference<Scalar>> refs(2 * kNoAllocSteps);
    std::vector<Eigen::Matrix<Scalar, 3, 1>> torso_q(kNoAllocSteps), torso_qd(kNoAllocSteps);
    for (int i = 0; i < kNoAllocSteps; ++i) {
      eacik::paper::torso(i * 1e-3, qb, qbd);
      torso_q[i] = qb.cast<Scalar>();
      torso_qd[i] = qbd.cast<Scalar>();
      for (int k = 0; k < 2; ++k) {
        auto r = eacik::paper::section4(k, i * 1e-3);
        noise.apply(k, r);
        refs[2 * i + k] = eacik::paper::to_pose_reference(r).template cast<Scalar>();
      }
    }
    const long before = g_allocations.load();
    Eigen::internal::set_is_malloc_allowed(false);
    for (int i = 0; i < kNoAllocSteps; ++i) {
      in.torso_position = torso_q[i];
      in.torso_velocity = torso_qd[i];
      in.reference[0] = refs[2 * i];
      in.reference[1] = refs[2 * i + 1];
      ik.step(in, out);
    }
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(g_allocations.load() - before, 0)
        << "heap allocations in " << kNoAllocSteps << " steps";
    EXPECT_TRUE(out.command_position.allFinite());
  }
}

}  // namespace eacik_test
