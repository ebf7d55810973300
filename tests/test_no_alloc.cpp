// The control-loop step performs no heap allocation: every operator new and every malloc-family
// call from the program and the static eacik library is counted (count_new.cpp), and where the
// build leaves assertions on (the sanitizer build), Eigen's own check (EIGEN_RUNTIME_NO_MALLOC) is
// armed during the loop as well.
#include "eacik/upper_body.hpp"
#include "no_alloc_check.hpp"

#include <cmath>
#include <optional>

// The solver code runs from the linked instances: the count must see allocations made there, or
// the tests below could not see an Eigen allocation in the step. A run-time-size solver's
// constructor sizes Eigen vectors with malloc, in the precompiled constructor.
TEST(NoAlloc, CountSeesTheLibrarysAllocations) {
  using Solver = eacik::EacIk<Eigen::Dynamic, Eigen::Dynamic>;
  const auto& robot = eacik_test::PaperRobot::get();
  const long before = eacik_test::g_allocations.load();
  {
    Solver ik(robot.model, robot.topo, eacik::SolverParams::paper());
    EXPECT_EQ(ik.num_joints(), 16);
  }
  EXPECT_GT(eacik_test::g_allocations.load() - before, 10)
      << "the allocation count does not see the library's code (is eacik a shared library here? "
         "the --wrap link options only reach static libraries)";
}

TEST(NoAlloc, EacIkFixed) {
  eacik_test::expect_no_allocation<eacik::EacIk<3, 8>>();
}
TEST(NoAlloc, EacIkEuler) {
  eacik_test::expect_no_allocation<eacik::EacIk<3, 8, eacik::EulerZYX>>();
}
TEST(NoAlloc, ZnnFixed) {
  eacik_test::expect_no_allocation<eacik::ZnnIk<3, 8>>();
}
TEST(NoAlloc, SyncFixed) {
  eacik_test::expect_no_allocation<eacik::SyncIk<3, 8>>();
}
TEST(NoAlloc, SyncDynamic) {
  eacik_test::expect_no_allocation<eacik::SyncIk<Eigen::Dynamic, Eigen::Dynamic>>();
}
TEST(NoAlloc, EacIkDynamic) {
  eacik_test::expect_no_allocation<eacik::EacIk<Eigen::Dynamic, Eigen::Dynamic>>();
}
TEST(NoAlloc, DlsDynamic) {
  eacik_test::expect_no_allocation<eacik::DlsIk<Eigen::Dynamic, Eigen::Dynamic>>();
}

// The torso in the solve (precompiled, run-time sizes): every method, along the Section 4 path
// with the hands pulled 0.5 m out of reach for a fifth of the run (the limit-aware solve and the
// sub-steps at work), and one rejected input.
TEST(NoAlloc, UpperBodyDynamic) {
  const auto& robot = eacik_test::PaperRobot::get();
  const Eigen::VectorXd posture = eacik::paper::comfort_posture();
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  const eacik::DynamicEacIk given(robot.model, robot.topo);
  Eigen::VectorXd q1 = posture.head(8), q2 = posture.tail(8);
  const auto res =
      given.solve_static(qb, eacik::paper::to_pose_reference(eacik::paper::section4(0, 0)),
                         eacik::paper::to_pose_reference(eacik::paper::section4(1, 0)), q1, q2);
  ASSERT_TRUE(res.converged) << res.message;
  Eigen::VectorXd q0(19);
  q0 << qb, q1, q2;
  std::vector<eacik::PoseReference<double>> refs(2 * eacik_test::kNoAllocSteps);
  for (int i = 0; i < eacik_test::kNoAllocSteps; ++i) {
    const bool away = i > eacik_test::kNoAllocSteps / 2 && i < 7 * eacik_test::kNoAllocSteps / 10;
    for (int k = 0; k < 2; ++k) {
      refs[2 * i + k] = eacik::paper::to_pose_reference(eacik::paper::section4(k, i * 1e-3));
      if (away) refs[2 * i + k].position.x() += 0.5;
    }
  }
  for (eacik::Method m : {eacik::Method::EacIk, eacik::Method::Znn, eacik::Method::Dls}) {
    eacik::SolverParams p;
    p.secondary.limit_avoidance_gain = 0.5;  // every secondary objective
    eacik::DynamicUpperBodyIk ik(robot.model, robot.topo, m, p);
    ik.reset(q0);
    auto in = ik.make_input();
    auto out = ik.make_output();
    in.secondary = Eigen::VectorXd::Constant(19, 0.01);
    in.use_secondary = true;
    const long before = eacik_test::g_allocations.load();
    Eigen::internal::set_is_malloc_allowed(false);
    for (int i = 0; i < eacik_test::kNoAllocSteps; ++i) {
      in.reference[0] = refs[2 * i];
      in.reference[1] = refs[2 * i + 1];
      if (i == 100) in.reference[0].position.x() = std::numeric_limits<double>::quiet_NaN();
      ik.step(in, out);
    }
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(eacik_test::g_allocations.load() - before, 0)
        << "heap allocations in " << eacik_test::kNoAllocSteps << " steps, method " << int(m);
    EXPECT_TRUE(out.command_position.allFinite());
  }
}

// The relative-first law's retreat out of a limit trap (its joint motion corrected by the relative
// task, recovery.keep_relative): both hands carried 0.6 m forward, out of reach, and held there
// still until the stall starts a retreat; no allocation through it, and the retreat happens.
TEST(NoAlloc, SyncRetreatKeepingTheRelativePose) {
  const auto& robot = eacik_test::PaperRobot::get();
  const Eigen::VectorXd posture = eacik::paper::comfort_posture();
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  eacik::SyncIk<Eigen::Dynamic, Eigen::Dynamic> ik(robot.model, robot.topo);
  ik.set_posture(posture);
  Eigen::VectorXd q1 = posture.head(8), q2 = posture.tail(8);
  auto left = ik.kinematics().make_tip(0), right = ik.kinematics().make_tip(1);
  ASSERT_TRUE(ik.kinematics().compute(qb, q1, q2, left, right));
  ik.reset(q1, q2);
  auto in = ik.make_input();
  auto out = ik.make_output();
  in.torso_position = qb;
  const long before = eacik_test::g_allocations.load();
  long retreating = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 4000; ++i) {
    for (int k = 0; k < 2; ++k) {
      const auto& tip = k == 0 ? left : right;
      in.reference[k].position = tip.position;
      in.reference[k].rotation = tip.rotation;
      if (i >= 200) in.reference[k].position.x() += 0.6;
    }
    ik.step(in, out);
    retreating += out.diagnostics.flags.retreating;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(eacik_test::g_allocations.load() - before, 0) << "heap allocations in 4000 steps";
  EXPECT_GT(retreating, 0) << "no retreat in 4 s";
  EXPECT_TRUE(out.command_position.allFinite());
}

// A farm of solvers of one robot is built by copying one: the copies share the robot's immutable
// description (DualArmKinematics), so copying a fixed-size solver allocates nothing, and each
// copy then runs on its own state.
TEST(NoAlloc, FixedSizeSolverCopiesWithoutAllocating) {
  const auto& robot = eacik_test::PaperRobot::get();
  eacik::PaperEacIk proto(robot.model, robot.topo);
  const eacik::PaperEacIk::JointVector posture = eacik::paper::comfort_posture();
  proto.reset(posture.head<8>(), posture.tail<8>());
  auto in = proto.make_input();
  auto out = proto.make_output();
  auto out_copy = proto.make_output();

  std::optional<eacik::PaperEacIk> copy;  // on the stack: only the copy's own blocks count
  long before = eacik_test::g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  copy.emplace(proto);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(eacik_test::g_allocations.load() - before, 0) << "copying the solver allocated";
  EXPECT_EQ(&copy->kinematics().topology(), &proto.kinematics().topology())
      << "the copy holds its own kinematic description";
  {
    // The same with a continuous joint, which the secondary stage treats apart.
    const eacik::Model model = eacik_test::continuous_shoulder_model();
    const auto topo = eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool");
    const eacik::PaperEacIk with_continuous(model, topo);
    ASSERT_FALSE(std::isfinite(with_continuous.upper_limit()[1]));  // the joint is continuous
    std::optional<eacik::PaperEacIk> copy2;
    before = eacik_test::g_allocations.load();
    copy2.emplace(with_continuous);
    EXPECT_EQ(eacik_test::g_allocations.load() - before, 0)
        << "copying a solver with a continuous joint allocated";
  }

  // The copy steps apart from the prototype: 200 periods of the copy leave the prototype where it
  // was, and the prototype then takes the same 200 periods to the same bits.
  Eigen::Vector3d qb, qbd;
  const auto run = [&](eacik::PaperEacIk& ik, eacik::PaperEacIk::Output& o) {
    for (int i = 0; i < 200; ++i) {
      eacik::paper::torso(i * 1e-3, qb, qbd);
      in.torso_position = qb;
      in.torso_velocity = qbd;
      for (int k = 0; k < 2; ++k) {
        in.reference[k] = eacik::paper::to_pose_reference(eacik::paper::section4(k, i * 1e-3));
      }
      ik.step(in, o);
    }
  };
  run(*copy, out_copy);
  EXPECT_EQ(proto.position(), posture);
  EXPECT_NE(copy->position(), posture);
  run(proto, out);
  EXPECT_EQ(out.command_position, out_copy.command_position);
  EXPECT_EQ(proto.position(), copy->position());
}
