// The solver as a pipeline of stages: a new law and a new integrator plug in without touching
// step(), methods switch at run time behind one interface, and the limit-aware solve keeps the
// law inside the joints' bounds.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "solver_fixture.hpp"
#include "test_util.hpp"

namespace {

using eacik_test::PaperRobot;
using Dyn = Eigen::Matrix<double, Eigen::Dynamic, 1>;

// A law written outside the library: per-arm resolved rates with a plain damped pseudo-inverse,
// thd_k = u_k + J1k^T (J1k J1k^T + 1e-4 I)^-1 (a_k + k E_k - J1k u_k).
struct ResolvedRateLaw {
  static constexpr const char* kName = "resolved_rate";
  static constexpr int kGroups = 2;
  static constexpr int kTaskRows = 6;
  static constexpr bool kRankSignals = false;

  template <int NA, typename Scalar>
  class Impl {
   public:
    using Terms = eacik::LawTerms<NA, Scalar>;
    using JointVector = typename Terms::JointVector;
    template <typename Params>
    Impl(const Params& /*params*/, int na1, int na2) : ls_(na1 + na2, true) {}
    bool needs_inverses() const { return false; }
    void solve(const Terms& t, const JointVector& u, JointVector& rate,
               eacik::LawReport<Scalar>& r) {
      Eigen::Matrix<Scalar, 12, 1> rhs;
      rhs.template head<6>() = (*t.motion)[0] + t.gain * t.task->e1;
      rhs.template tail<6>() = (*t.motion)[1] + t.gain * t.task->e2;
      r.damping = ls_.solve(
          t, rhs, u, [](const auto&, int) { return Scalar(1e-4); }, rate);
    }
    void task_part(const Terms& t, JointVector& task) const { ls_.task_part(t, task); }

   private:
    eacik::ArmLeastSquares<NA, Scalar> ls_;
  };
};

// An integrator written outside the library: Heun's method (explicit trapezoid), two evaluations
// per step, with the limits stage for the step.
template <int NJ, typename Scalar>
class HeunStep {
 public:
  using JointVector = Eigen::Matrix<Scalar, NJ, 1>;
  static inline int evaluations = 0;  // second evaluations made, over the process
  HeunStep(const eacik::IntegrationParams& /*p*/, int n) {
    for (JointVector* v : {&end_, &slope_, &start_}) v->setZero(n);
  }
  void restart() {}
  template <typename Evaluate>
  void advance(JointVector& theta, Scalar tau, Scalar h, const JointVector& rate,
               Evaluate& evaluate, const eacik::JointLimits<NJ, Scalar>& limits,
               eacik::StepFlags& f) {
    end_ = theta + h * rate;
    limits.clamp_position(end_);
    evaluate(end_, tau + h, slope_);
    ++evaluations;
    slope_ = Scalar(0.5) * (rate + slope_);
    limits.clamp_rate(theta, h, slope_, f);
    limits.step(theta, h, slope_, start_);
  }

 private:
  JointVector end_, slope_, start_;
};

// The Section 4 torso position and references at t = 0, held (zero twists).
template <typename Input>
void held_section4_start(Input& in) {
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  in.torso_position = qb;
  for (int k = 0; k < 2; ++k) {
    in.reference[k] = eacik::paper::to_pose_reference(eacik::paper::section4(k, 0.0));
    in.reference[k].linear_velocity.setZero();
    in.reference[k].angular_velocity.setZero();
  }
}

template <typename Solver>
double hold_start_and_converge(Solver& ik, double seconds) {
  auto in = ik.make_input();
  auto out = ik.make_output();
  held_section4_start(in);
  typename Solver::ArmVector q1 = ik.position().head(ik.kinematics().na(0));
  typename Solver::ArmVector q2 = ik.position().tail(ik.kinematics().na(1));
  // Start 0.1 rad off the static solution on every joint (inside the limits).
  const auto res = ik.solve_static(in.torso_position, in.reference[0], in.reference[1], q1, q2);
  EXPECT_TRUE(res.converged) << res.message;
  for (int i = 0; i < q1.size(); ++i) {
    q1[i] = std::clamp(q1[i] + 0.1, ik.lower_limit()[i], ik.upper_limit()[i]);
    q2[i] =
        std::clamp(q2[i] - 0.1, ik.lower_limit()[q1.size() + i], ik.upper_limit()[q1.size() + i]);
  }
  ik.reset(q1, q2);
  const int n = int(seconds / ik.params().dt);
  for (int i = 0; i < n; ++i) {
    EXPECT_NE(ik.step(in, out), eacik::StepStatus::RejectedInput);
  }
  return out.diagnostics.eps.template head<2>().maxCoeff();
}

// A new law is a new class and one line where the pipeline is put together (the template
// argument): step() is not touched.
TEST(Pipeline, ALawWrittenOutsideTheLibraryDrivesTheSolver) {
  const PaperRobot& robot = PaperRobot::get();
  eacik::DualArmIk<Eigen::Dynamic, Eigen::Dynamic, ResolvedRateLaw> ik(robot.model, robot.topo);
  EXPECT_STREQ(ik.method(), "resolved_rate");
  EXPECT_LT(hold_start_and_converge(ik, 1.0), 1e-6);
}

TEST(Pipeline, AnIntegratorWrittenOutsideTheLibraryDrivesTheSolver) {
  const PaperRobot& robot = PaperRobot::get();
  eacik::SolverParams p;
  p.integration.max_substeps = 1;  // one Heun step per period
  eacik::DualArmIk<Eigen::Dynamic, Eigen::Dynamic, eacik::ZnnLaw, eacik::RotationVector, double,
                   HeunStep>
      ik(robot.model, robot.topo, p);
  using Heun = HeunStep<Eigen::Dynamic, double>;
  const int before = Heun::evaluations;
  EXPECT_LT(hold_start_and_converge(ik, 1.0), 1e-6);
  EXPECT_EQ(Heun::evaluations - before, 1000);
}

// One Input and Output type for every method of the same sizes: a controller switches methods
// at run time through the common interface, and each behaves as its own type does.
TEST(Pipeline, MethodsSwitchAtRunTimeBehindOneInterface) {
  const PaperRobot& robot = PaperRobot::get();
  using Solver = eacik::DualArmSolver<Eigen::Dynamic, Eigen::Dynamic>;
  static_assert(std::is_same_v<eacik::DynamicEacIk::Input,
                               eacik::ZnnIk<Eigen::Dynamic, Eigen::Dynamic>::Input>);
  static_assert(std::is_same_v<eacik::EacIk<3, 8>::Output, eacik::DlsIk<3, 8>::Output>);
  std::vector<std::unique_ptr<Solver>> solvers;
  for (eacik::Method m : {eacik::Method::EacIk, eacik::Method::Znn, eacik::Method::Dls}) {
    solvers.push_back(
        eacik::make_solver<Eigen::Dynamic, Eigen::Dynamic>(m, robot.model, robot.topo));
  }
  EXPECT_STREQ(solvers[0]->method(), "eac");
  EXPECT_STREQ(solvers[1]->method(), "znn");
  EXPECT_STREQ(solvers[2]->method(), "dls");
  // The same periods through the interface and through the concrete type agree to the bit.
  eacik::ZnnIk<Eigen::Dynamic, Eigen::Dynamic> direct(robot.model, robot.topo);
  for (Solver* s : {solvers[1].get(), static_cast<Solver*>(&direct)}) {
    (void)hold_start_and_converge(*s, 0.2);
  }
  EXPECT_EQ(solvers[1]->position(), direct.position());
  for (auto& s : solvers) EXPECT_LT(hold_start_and_converge(*s, 1.0), 1e-5) << s->method();
}

// The limit-aware solve on a linear task of 2 rows over 4 joints: the result stays in the box;
// where the free joints can reach the task rate they do exactly; where none can, the task is
// scaled with its direction kept.
struct LinearTask {
  Eigen::Matrix<double, 2, 4> A;
  Eigen::Vector2d x;
  Eigen::Vector4d u = Eigen::Vector4d::Zero();  // a secondary rate, in the null space of A
  Eigen::Vector4d last_task = Eigen::Vector4d::Zero();
  int solves = 0;
  void solve(const Eigen::Vector4d* free, const Eigen::Vector4d* fixed, Eigen::Vector4d& rate) {
    ++solves;
    Eigen::Matrix<double, 2, 4> Aw = A;
    Eigen::Vector4d b = u;  // the part that does not scale: u on the free joints, the held rates
    if (free) {
      Aw = A * free->asDiagonal();
      b = *fixed + u.cwiseProduct(*free);
    }
    const Eigen::Matrix2d G = Aw * Aw.transpose();
    last_task = Aw.transpose() * G.ldlt().solve(x);
    rate = b + Aw.transpose() * G.ldlt().solve(Eigen::Vector2d(x - A * b));
  }
  void task_part(Eigen::Vector4d& task) const { task = last_task; }
};

TEST(LimitAwareSolve, HeldJointsLeaveTheSolveAndTheRestReachTheTask) {
  LinearTask t;
  t.A << 1, 1, 0.5, 0, 0, 1, 1, 1;
  t.x << 1.5, 1;  // the minimum-norm rate (0.67, 0.67, 0.33, 0) has joint 0 beyond 0.2
  const Eigen::Vector4d vmax(1, 1, 1, 1);
  eacik::SaturatedSolve<4, double> sns(vmax, 1, 4, 2);
  Eigen::Vector4d lo = -vmax, hi = vmax, rate;
  hi[0] = 0.2;  // a joint near its position limit
  const auto rep = sns.solve(lo, hi, t, rate);
  EXPECT_TRUE((rate.array() <= hi.array() + 1e-15).all() &&
              (rate.array() >= lo.array() - 1e-15).all())
      << rate.transpose();
  EXPECT_GE(rep.saturated, 1);
  EXPECT_EQ(rate[0], 0.2);  // held at the bound it crossed
  EXPECT_EQ(rep.scale, 1.0);
  EXPECT_MAT_NEAR(Eigen::Vector2d(t.A * rate), t.x, 1e-12);  // the task is kept exactly
  EXPECT_LE(t.solves, 5);
}

TEST(LimitAwareSolve, AnUnreachableTaskIsScaledWithItsDirectionKept) {
  LinearTask t;
  t.A << 1, 1, 0.5, 0, 0, 1, 1, 1;
  t.x << 20, 10;  // ten times what the box allows
  const Eigen::Vector4d vmax(1, 1, 1, 1);
  eacik::SaturatedSolve<4, double> sns(vmax, 1, 4, 2);
  Eigen::Vector4d lo = -vmax, hi = vmax, rate;
  const auto rep = sns.solve(lo, hi, t, rate);
  EXPECT_TRUE((rate.array().abs() <= 1 + 1e-12).all()) << rate.transpose();
  EXPECT_LT(rep.scale, 1.0);
  EXPECT_GT(rep.scale, 0.0);
  const Eigen::Vector2d achieved = t.A * rate;
  // Same direction as the task rate, scaled down.
  EXPECT_NEAR(achieved[0] * t.x[1] - achieved[1] * t.x[0], 0.0, 1e-9);
  EXPECT_GT(achieved.dot(t.x), 0.0);
}

// A secondary rate (posture) in the task's null space with one joint over its speed limit, and a
// task rate near zero (the hands on target): the part that does not scale is outside the box at
// every task scale, and no joint bounds the scale below 1. The joint over its limit is held at
// the bound it crossed and the others make up for it; none of them is held. (The reference
// algorithm's choice, the joint of the smallest upper scale, held joint 0, inside its box, at a
// bound; with joint 3 held too no free set was left, and the solve fell back to all joints free,
// the task scaled to zero and joint 3 at -0.8. On the robots, the joints that made up for such
// holds carried the hands away, and on a 7-joint arm the holds alternated between opposite
// bounds period after period.)
TEST(LimitAwareSolve, AJointOverItsSpeedLimitInTheNullSpaceIsHeldAlone) {
  LinearTask t;
  t.A << 1, 1, 0.5, 0, 0, 1, 1, 1;
  t.x << -1e-6, 2e-6;  // the task part moves joint 3 inward: its upper scale is not the least
  t.u << -0.6, 0.4, 0.4, -0.8;  // 0.4 (-1, 1, 0, -1) + 0.4 (-0.5, 0, 1, -1)
  ASSERT_LT((t.A * t.u).norm(), 1e-15);
  const Eigen::Vector4d vmax(1, 1, 1, 0.5);
  for (const bool stuck_first : {false, true}) {
    eacik::SaturatedSolve<4, double> sns(vmax, 1, 4, 2, stuck_first);
    Eigen::Vector4d lo = -vmax, hi = vmax, rate;
    const auto rep = sns.solve(lo, hi, t, rate);
    EXPECT_EQ(rep.saturated, 1) << rate.transpose();
    EXPECT_EQ(rate[3], -0.5);
    EXPECT_EQ(sns.free(), Eigen::Vector4d(1, 1, 1, 0));
    EXPECT_EQ(rep.scale, 1.0);
    EXPECT_TRUE((rate.array() <= hi.array()).all() && (rate.array() >= lo.array()).all())
        << rate.transpose();
    EXPECT_MAT_NEAR(Eigen::Vector2d(t.A * rate), t.x, 1e-12);  // the task is kept exactly
  }
}

// The relative-first law's rules (stuck_first): a joint at its upper position limit that the
// secondary rate pushes outward, and speed limits that no free set meets at any task scale. The
// reference algorithm falls back to every joint free, joint 3 moving outward at 0.5 (the clamp
// after the solve then stops it alone, and the task with it). With stuck_first the position hold
// stays, the speed holds come back to the uniform scaling after the solve, and the task rows do
// what the task scaled to zero asks (nothing) before and after that scaling.
TEST(LimitAwareSolve, WhereNoSetFitsThePositionHoldsStay) {
  LinearTask t;
  t.A << 1, 1, 0.5, 0, 0, 1, 1, 1;
  t.x << 1e-6, 1e-6;
  t.u << 0, -0.8, 0.4, 1;
  const Eigen::Vector4d vmax(0.1, 0.4, 0.1, 0.5);
  Eigen::Vector4d lo = -vmax, hi = vmax, rate;
  hi[3] = 0;  // at its upper limit
  eacik::SaturatedSolve<4, double> reference(vmax, 1, 4, 2);
  (void)reference.solve(lo, hi, t, rate);
  EXPECT_GT(rate[3], 0.4);  // outward at a position limit
  eacik::SaturatedSolve<4, double> sns(vmax, 1, 4, 2, true);
  const auto rep = sns.solve(lo, hi, t, rate);
  EXPECT_EQ(sns.free(), Eigen::Vector4d(1, 1, 1, 0)) << rate.transpose();
  EXPECT_EQ(rate[3], 0.0);
  EXPECT_EQ(rep.scale, 0.0);
  EXPECT_TRUE(rep.position);
  EXPECT_LT((t.A * rate).norm(), 1e-12);
  // The uniform scaling after the solve (JointLimits::clamp_rate) brings it into the box.
  const eacik::JointLimits<4, double> limits(Eigen::Vector4d::Constant(-10),
                                             Eigen::Vector4d(10, 10, 10, 0), vmax);
  eacik::StepFlags flags;
  limits.clamp_rate(Eigen::Vector4d(0, 0, 0, 0), 1e-3, rate, flags);
  EXPECT_TRUE(flags.velocity_limited);
  EXPECT_FALSE(flags.position_limited);
  EXPECT_TRUE((rate.array() <= hi.array()).all() && (rate.array() >= lo.array()).all())
      << rate.transpose();
  EXPECT_LT((t.A * rate).norm(), 1e-12);
}

// A law that reports when held joints leave its task short of rank (SyncLaw's relative task).
// Here the joints 0 and 2 alone move the first row: the reference algorithm holds both at their
// speed bounds, and the first row gets 0.5 of its 0.9 at a reported scale of 1 (the direction
// lost). Told that the second hold left the task short of rank, the solve stops at the best set
// before it and scales the task instead, its direction kept.
struct RankTask {
  Eigen::Matrix<double, 2, 4> A;
  Eigen::Vector2d x;
  Eigen::Vector4d last_task = Eigen::Vector4d::Zero();
  bool report = true;  // short_of_rank() says so
  bool short_rank = false;
  void solve(const Eigen::Vector4d* free, const Eigen::Vector4d* fixed, Eigen::Vector4d& rate) {
    Eigen::Matrix<double, 2, 4> Aw = A;
    Eigen::Vector4d b = Eigen::Vector4d::Zero();
    if (free) {
      Aw = A * free->asDiagonal();
      b = *fixed;
    }
    Eigen::Matrix2d G = Aw * Aw.transpose();
    const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(G).eigenvalues()[0];
    short_rank = report && free && smallest < 1e-6;
    if (smallest < 1e-6) G.diagonal().array() += 1e-4;  // damped where short of rank
    last_task = Aw.transpose() * G.ldlt().solve(x);
    rate = b + Aw.transpose() * G.ldlt().solve(Eigen::Vector2d(x - A * b));
  }
  void task_part(Eigen::Vector4d& task) const { task = last_task; }
  bool short_of_rank() const { return short_rank; }
};

TEST(LimitAwareSolve, AHoldThatLeavesTheTaskShortOfRankEndsTheSearch) {
  RankTask t;
  t.A << 1, 0, 1, 0, 0, 1, 0, 1;
  t.x << 0.9, -0.6;
  const Eigen::Vector4d vmax(0.2, 0.5, 0.3, 0.5);
  const Eigen::Vector4d lo = -vmax, hi = vmax;
  Eigen::Vector4d rate;
  t.report = false;
  eacik::SaturatedSolve<4, double> blind(vmax, 1, 4, 2, true);
  const auto lost = blind.solve(lo, hi, t, rate);
  EXPECT_EQ(blind.free(), Eigen::Vector4d(0, 1, 0, 1));
  EXPECT_EQ(lost.scale, 1.0);
  EXPECT_GT((t.A * rate - t.x).norm(), 0.3);
  t.report = true;
  eacik::SaturatedSolve<4, double> sns(vmax, 1, 4, 2, true);
  const auto rep = sns.solve(lo, hi, t, rate);
  EXPECT_EQ(sns.free(), Eigen::Vector4d(0, 1, 1, 1));
  EXPECT_GT(rep.scale, 0.5);
  EXPECT_LT(rep.scale, 1.0);
  EXPECT_MAT_NEAR(Eigen::Vector2d(t.A * rate), Eigen::Vector2d(rep.scale * t.x), 1e-12);
  EXPECT_TRUE((rate.array() <= hi.array() + 1e-15).all() &&
              (rate.array() >= lo.array() - 1e-15).all())
      << rate.transpose();
}

// On the robot: with one arm joint at its upper limit and the target beyond it, the solve holds
// that joint (no rate outward), says so, and keeps every joint inside its limits.
TEST(LimitAwareSolve, AJointAtItsLimitIsHeldAndSaysSo) {
  const PaperRobot& robot = PaperRobot::get();
  eacik::SolverParams p = eacik::SolverParams::paper();
  p.integration.scheme = eacik::Integrator::Euler;
  eacik::PaperEacIk ik(robot.model, robot.topo, p);
  auto in = ik.make_input();
  auto out = ik.make_output();
  held_section4_start(in);
  eacik::PaperEacIk::ArmVector q1 = ik.position().head<8>(), q2 = ik.position().tail<8>();
  ASSERT_TRUE(
      ik.solve_static(in.torso_position, in.reference[0], in.reference[1], q1, q2).converged);
  // Put the left elbow-like joint with the largest effect at its upper limit, the target where
  // the solution would need it further.
  int j = -1;
  for (int i = 0; i < 8; ++i) {
    if (std::isfinite(ik.upper_limit()[i]) && ik.upper_limit()[i] - q1[i] > 0.05) {
      j = i;
      break;
    }
  }
  ASSERT_GE(j, 0);
  eacik::PaperEacIk::ArmVector q_target = q1;
  q_target[j] = ik.upper_limit()[j] + 0.2;  // beyond the limit: FK of it is the target
  eacik::PaperKinematics kin(robot.model, robot.topo);
  auto tl = kin.make_tip(0), tr = kin.make_tip(1);
  kin.forward(in.torso_position, q_target, q2, tl, tr);
  in.reference[0].position = tl.position;
  in.reference[0].rotation = tl.rotation;
  in.reference[0].linear_velocity.setZero();
  in.reference[0].angular_velocity.setZero();
  q1[j] = ik.upper_limit()[j];
  ik.reset(q1, q2);
  ik.step(in, out);
  EXPECT_EQ(out.ik_position[j], ik.upper_limit()[j]);  // held, not pushed out
  EXPECT_GE(out.diagnostics.saturated, 1);
  EXPECT_TRUE(out.diagnostics.flags.position_limited);
  for (int i = 0; i < 16; ++i) {
    EXPECT_LE(out.ik_position[i], ik.upper_limit()[i]);
    EXPECT_GE(out.ik_position[i], ik.lower_limit()[i]);
  }
}

// The limit-trap detector: a stall needs still inputs, a joint held, an error above stall_error
// and no progress for stall_time; one retreat per still target; moving inputs re-arm it.
TEST(Recovery, StallStartsOneRetreatPerStillTarget) {
  eacik::RecoveryParams p;
  p.stall_time = 0.01;
  eacik::StallRecovery<double> r(p);
  const double dt = 1e-3;
  // Moving inputs, or nothing held, or a small error: never.
  for (int i = 0; i < 100; ++i) {
    EXPECT_FALSE(r.update(false, 0.5, true, false, dt));
    EXPECT_FALSE(r.update(true, 0.5, false, false, dt));
    EXPECT_FALSE(r.update(true, 1e-5, true, false, dt));
  }
  // Progress over the window starts a new one: an error falling by 1 % a period never stalls.
  double e = 0.5;
  for (int i = 0; i < 100; ++i, e *= 0.99) EXPECT_FALSE(r.update(true, e, true, false, dt));
  // A stall (after one moving period, which ends any window): the retreat starts once the window
  // has lasted stall_time.
  EXPECT_FALSE(r.update(false, 0.5, true, false, dt));
  int started = -1;
  for (int i = 0; i < 100 && started < 0; ++i) {
    if (r.update(true, 0.5, true, false, dt)) started = i;
  }
  EXPECT_GE(started, 9);
  EXPECT_LE(started, 11);
  EXPECT_TRUE(r.retreating());
  // It ends on arrival; the same still target then starts no second one.
  EXPECT_FALSE(r.update(true, 0.5, true, true, dt));
  EXPECT_FALSE(r.retreating());
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(r.update(true, 0.5, true, false, dt));
  // The inputs move once: armed again.
  EXPECT_FALSE(r.update(false, 0.5, true, false, dt));
  bool again = false;
  for (int i = 0; i < 100 && !again; ++i) again = r.update(true, 0.5, true, false, dt);
  EXPECT_TRUE(again);
  // It also ends after retreat_time.
  for (int i = 0; i < 3100 && r.retreating(); ++i) r.update(true, 0.5, true, false, dt);
  EXPECT_FALSE(r.retreating());
  // Disabled: never.
  p.enabled = false;
  eacik::StallRecovery<double> off(p);
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(off.update(true, 0.5, true, false, dt));
}

// The retreat's target: the configuration that tracked the references now commanded while they
// held still (the hold before an excursion, not the excursion's), else the last that tracked any,
// else the fallback; untracked periods change nothing, and the oldest hold is forgotten first.
TEST(Recovery, RetreatGoesToTheConfigurationThatTrackedTheseReferences) {
  using Targets = eacik::RetreatTargets<Eigen::Dynamic, Eigen::Dynamic, double>;
  Targets t;
  t.resize(3, 1);
  const Eigen::VectorXd fallback = Eigen::VectorXd::Constant(3, -1.0);
  const Eigen::VectorXd torso = Eigen::VectorXd::Zero(1);
  auto refs = [](double x) {
    Targets::References r;
    r[0].position << x, 0.2, 0.0;
    r[1].position << x, -0.2, 0.0;
    return r;
  };
  auto q = [](double v) { return Eigen::VectorXd::Constant(3, v); };
  EXPECT_EQ(t.target(refs(0.3), torso, fallback), fallback);  // nothing tracked yet
  t.record(q(1), refs(0.3), torso, true, true);               // hold A
  t.record(q(2), refs(0.3), torso, true, true);               // A, later
  t.record(q(5), refs(0.3), torso, false, true);              // A, not tracked: ignored
  t.record(q(3), refs(0.4), torso, true, false);              // moving toward B
  t.record(q(4), refs(0.5), torso, true, true);               // hold B (another branch, say)
  EXPECT_EQ(t.target(refs(0.3), torso, fallback), q(2));      // back at A: A's configuration
  EXPECT_EQ(t.target(refs(0.5), torso, fallback), q(4));
  EXPECT_EQ(t.target(refs(0.4), torso, fallback), q(4));  // never held: the last that tracked
  EXPECT_TRUE(t.tracked(refs(0.3), torso));               // known reachable
  EXPECT_FALSE(t.tracked(refs(0.4), torso));
  // The same references with the torso elsewhere are another hold.
  EXPECT_EQ(t.target(refs(0.3), Eigen::VectorXd::Constant(1, 0.1), fallback), q(4));
  Targets::References r = refs(0.3);
  r[1].rotation = Eigen::AngleAxisd(1e-3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_EQ(t.target(r, torso, fallback), q(4));
  // kHolds more holds forget A; clear() forgets everything.
  for (int i = 0; i < Targets::kHolds; ++i) t.record(q(10 + i), refs(1.0 + i), torso, true, true);
  EXPECT_EQ(t.target(refs(0.3), torso, fallback), q(10 + Targets::kHolds - 1));
  EXPECT_EQ(t.target(refs(1.0), torso, fallback), q(10));
  t.clear();
  EXPECT_EQ(t.target(refs(1.0), torso, fallback), fallback);
}

// A solver held against a still target out of reach retreats at most once (whether it does
// depends on a joint meeting its limit on the way), inside the limits, then stretches toward the
// target again and stays there; with recovery off it never retreats.
TEST(Recovery, AnUnreachableStillTargetGivesOneRetreat) {
  const auto& robot = eacik_test::PaperRobot::get();
  for (const bool enabled : {true, false}) {
    eacik::SolverParams p;
    p.recovery.enabled = enabled;
    eacik::DynamicEacIk ik(robot.model, robot.topo, p);
    const Eigen::VectorXd posture = eacik::paper::comfort_posture();
    ik.reset(posture.head(8), posture.tail(8));
    auto in = ik.make_input();
    auto out = ik.make_output();
    Eigen::Vector3d qb, qbd;
    eacik::paper::torso(0.0, qb, qbd);
    in.torso_position = qb;
    in.torso_velocity.setZero();
    in.reference[0] = eacik::paper::to_pose_reference(eacik::paper::section4(0, 0));
    in.reference[1] = eacik::paper::to_pose_reference(eacik::paper::section4(1, 0));
    for (auto& r : in.reference) {
      r.linear_velocity.setZero();
      r.angular_velocity.setZero();
    }
    in.reference[0].position += Eigen::Vector3d(0, 3.0, 0);  // 3 m to the side: out of reach
    int retreats = 0;
    bool was = false;
    for (int i = 0; i < 8000; ++i) {
      ik.step(in, out);
      const bool now = out.diagnostics.flags.retreating;
      if (now && !was) ++retreats;
      if (now) {
        EXPECT_EQ(out.status, eacik::StepStatus::Degraded);
      }
      was = now;
      ASSERT_TRUE(out.command_position.allFinite());
      for (int j = 0; j < 16; ++j) {
        ASSERT_LE(out.ik_position[j], ik.upper_limit()[j]);
        ASSERT_GE(out.ik_position[j], ik.lower_limit()[j]);
        ASSERT_LE(std::abs(out.command_velocity[j]), ik.speed_limit()[j] * (1 + 1e-8));
      }
    }
    EXPECT_LE(retreats, enabled ? 1 : 0);
    EXPECT_FALSE(out.diagnostics.flags.retreating);
  }
}

}  // namespace
