// Orocos KDL on the same 22-DOF model and Section 4 path: KDL's own FK and Jacobians of both tips
// (TreeFkSolverPos_recursive, TreeJntToJacSolver), the torso feed-forward J2 thb' and the pose
// errors, then TreeIkSolverVel_wdls for the stacked 12-row velocity solve of the two tips, and an
// Euler update of the arm joints, all in the timed loop. KDL's tree holds all 22 joints (the neck
// too); the torso and neck are held out of the solve by zero joint-space weights, as eacik's
// torso is given.
#include <benchmark/benchmark.h>

#include <urdf_parser/urdf_parser.h>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treeiksolvervel_wdls.hpp>
#include <kdl/treejnttojacsolver.hpp>

#include <array>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "bench_kinematics_path.hpp"
#include "bench_paired.hpp"
#include "kdl_tree.hpp"

namespace {

using eacik_kdl::kdl_tree;

int q_nr(const KDL::Tree& tree, const std::string& joint_name) {
  const int index = eacik_kdl::q_nr(tree, joint_name);
  if (index < 0) throw std::runtime_error("bench: no KDL joint " + joint_name);
  return index;
}

// KDL's period along the path, one per call; the tree is built from urdfdom's parse of the model.
class KdlAlongPath {
 public:
  explicit KdlAlongPath(const urdf::ModelInterface& parsed)
      : s_(eacik_bench::paper_scenario()),
        tree_(kdl_tree(parsed)),
        fk_(tree_),
        jac_solver_(tree_),
        ik_(tree_, tips_),
        nj_(static_cast<int>(tree_.getNrOfJoints())),  // 22
        q_(nj_),
        qdot_(nj_),
        J_{KDL::Jacobian(nj_), KDL::Jacobian(nj_)} {
    // Column of every eacik joint in KDL's joint array; only the arms are solved for.
    const eacik::PaperKinematics kin(s_.model, s_.topo);
    for (const auto& n : kin.torso_names()) torso_col_.push_back(q_nr(tree_, n));
    for (int k = 0; k < 2; ++k) {
      for (const auto& n : kin.arm_names(k)) arm_col_[k].push_back(q_nr(tree_, n));
    }
    Eigen::MatrixXd Wq = Eigen::MatrixXd::Zero(nj_, nj_);
    for (int k = 0; k < 2; ++k) {
      for (int c : arm_col_[k]) Wq(c, c) = 1.0;
    }
    ik_.setWeightJS(Wq);
    ik_.setLambda(1e-2);  // as eacik's DLS mu_max
    // Start from eacik's static solution at t = 0 (same start as the eacik benchmarks).
    eacik_bench::PathRunner<eacik::PaperEacIk> start(s_, eacik::SolverParams::paper());
    q_.data.setZero();
    for (int k = 0; k < 2; ++k) {
      for (int i = 0; i < 8; ++i) q_(arm_col_[k][i]) = start.solver().position()[8 * k + i];
    }
    q_start_ = q_;
    for (const auto& t : tips_) twists_[t] = KDL::Twist::Zero();
  }
  int joints() const { return nj_; }

  void operator()() {
    const eacik_bench::PathSample& x = s_.path[i_];
    for (int c = 0; c < 3; ++c) q_(torso_col_[c]) = x.torso_position[c];
    for (int k = 0; k < 2; ++k) {
      KDL::Frame pose;
      fk_.JntToCart(q_, pose, tips_[k]);
      jac_solver_.JntToJac(q_, J_[k], tips_[k]);
      const auto& ref = x.reference[k];
      KDL::Rotation R_ref;
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) R_ref(a, b) = ref.rotation(a, b);
      }
      const KDL::Frame target(R_ref,
                              KDL::Vector(ref.position.x(), ref.position.y(), ref.position.z()));
      const KDL::Twist error = KDL::diff(pose, target);  // rotation vector, root frame
      Eigen::Matrix<double, 6, 1> v;
      v << ref.linear_velocity, ref.angular_velocity;
      for (int c = 0; c < 3; ++c) v -= J_[k].data.col(torso_col_[c]) * x.torso_velocity[c];
      for (int r = 0; r < 6; ++r) v[r] += gain_ * error[r];
      twists_[tips_[k]] = KDL::Twist(KDL::Vector(v[0], v[1], v[2]), KDL::Vector(v[3], v[4], v[5]));
    }
    ik_.CartToJnt(q_, twists_, qdot_);
    for (int k = 0; k < 2; ++k) {
      for (int c : arm_col_[k]) q_(c) += dt_ * qdot_(c);
    }
    benchmark::DoNotOptimize(q_.data.data());
    if (++i_ == s_.path.size()) {
      i_ = 0;
      q_ = q_start_;
    }
  }

 private:
  const eacik_bench::Scenario& s_;
  const std::vector<std::string> tips_{"left_tool", "right_tool"};
  const KDL::Tree tree_;
  KDL::TreeFkSolverPos_recursive fk_;
  KDL::TreeJntToJacSolver jac_solver_;
  KDL::TreeIkSolverVel_wdls ik_;
  const int nj_;
  std::vector<int> torso_col_, arm_col_[2];
  KDL::JntArray q_, qdot_, q_start_;
  std::array<KDL::Jacobian, 2> J_;
  KDL::Twists twists_;
  const double gain_ = eacik::SolverParams::paper().task.gain, dt_ = eacik_bench::kDt;
  std::size_t i_ = 0;
};

// KDL's kinematics pass along the joint path of BM_Kinematics (bench_kinematics_path.hpp), one per
// call: TreeFkSolverPos_recursive and TreeJntToJacSolver for both tips, the same work as one
// DualArmKinematics::compute (FK and both Jacobians). The neck joints stay at zero.
class KdlKinematicsAlongPath {
 public:
  explicit KdlKinematicsAlongPath(const urdf::ModelInterface& parsed)
      : path_(eacik_bench::paper_joint_path()),
        tree_(kdl_tree(parsed)),
        fk_(tree_),
        jac_solver_(tree_),
        q_(tree_.getNrOfJoints()),
        J_{KDL::Jacobian(tree_.getNrOfJoints()), KDL::Jacobian(tree_.getNrOfJoints())} {
    const eacik::PaperKinematics kin(eacik_bench::paper_scenario().model,
                                     eacik_bench::paper_scenario().topo);
    for (const auto& n : kin.torso_names()) torso_col_.push_back(q_nr(tree_, n));
    for (int k = 0; k < 2; ++k) {
      for (const auto& n : kin.arm_names(k)) arm_col_[k].push_back(q_nr(tree_, n));
    }
    q_.data.setZero();
  }
  void operator()() {
    const eacik_bench::JointSample& x = path_[i_];
    for (int c = 0; c < 3; ++c) q_(torso_col_[c]) = x.qb[c];
    for (int i = 0; i < 8; ++i) {
      q_(arm_col_[0][i]) = x.q1[i];
      q_(arm_col_[1][i]) = x.q2[i];
    }
    for (int k = 0; k < 2; ++k) {
      fk_.JntToCart(q_, pose_[k], tips_[k]);
      jac_solver_.JntToJac(q_, J_[k], tips_[k]);
    }
    benchmark::DoNotOptimize(pose_.data());
    benchmark::DoNotOptimize(J_[0].data.data());
    benchmark::DoNotOptimize(J_[1].data.data());
    benchmark::ClobberMemory();
    if (++i_ == path_.size()) i_ = 0;
  }

 private:
  const std::vector<eacik_bench::JointSample>& path_;
  const std::vector<std::string> tips_{"left_tool", "right_tool"};
  const KDL::Tree tree_;
  KDL::TreeFkSolverPos_recursive fk_;
  KDL::TreeJntToJacSolver jac_solver_;
  std::vector<int> torso_col_, arm_col_[2];
  KDL::JntArray q_;
  std::array<KDL::Frame, 2> pose_;
  std::array<KDL::Jacobian, 2> J_;
  std::size_t i_ = 0;
};

// urdfdom's parse of the shipped model (null when urdfdom cannot parse it).
urdf::ModelInterfaceSharedPtr parsed_model() {
  std::ifstream file(std::string(EACIK_MODEL_DIR) + "/humanoid_upper_body_22dof.urdf");
  std::stringstream xml;
  xml << file.rdbuf();
  return urdf::parseURDF(xml.str());
}

// Runs `body(kdl)` with KDL's period on urdfdom's parse of the shipped model, or skips the
// benchmark when urdfdom cannot parse it.
template <typename Body>
void with_kdl(benchmark::State& state, Body&& body) {
  const auto parsed = parsed_model();
  if (!parsed) {
    state.SkipWithError("urdfdom could not parse the model");
    return;
  }
  KdlAlongPath kdl(*parsed);
  body(kdl);
}

void BM_KdlTreeIkVelWdls_paper22(benchmark::State& state) {
  with_kdl(state, [&](KdlAlongPath& kdl) {
    for (auto _ : state) kdl();
    state.counters["joints"] = kdl.joints();
  });
}
BENCHMARK(BM_KdlTreeIkVelWdls_paper22)->Name("BM_KdlTreeIkVelWdls/paper22");

// KDL against EAC-IK, timed in alternation: ratio = KDL / EAC.
void paired_kdl(benchmark::State& state, const eacik::SolverParams& params) {
  with_kdl(state, [&](KdlAlongPath& kdl) {
    eacik_bench::PathRunner<eacik::PaperEacIk> eac(eacik_bench::paper_scenario(), params);
    // 1000 EAC-IK periods (1-4 ms) against 100 of KDL's (2-7 ms).
    eacik_bench::paired(
        state, [&] { eacik_bench::step_once(eac); }, kdl, 1000, 100);
  });
}
void BM_Paired_kdl(benchmark::State& s) {
  paired_kdl(s, eacik::SolverParams::paper());
}
void BM_Paired_kdl_euler(benchmark::State& s) {
  paired_kdl(s, eacik_bench::paper_euler_params());  // the paper's law, one evaluation
}
BENCHMARK(BM_Paired_kdl)->Name("BM_Paired/kdl_over_eac_paper")->Iterations(300);
BENCHMARK(BM_Paired_kdl_euler)->Name("BM_Paired/kdl_over_eac_paper_euler")->Iterations(300);

// KDL's FK and both Jacobians against eacik's kinematics pass, timed in alternation on the same
// joint path: ratio = KDL / eacik.
void BM_Paired_kdl_kinematics(benchmark::State& state) {
  const auto parsed = parsed_model();
  if (!parsed) {
    state.SkipWithError("urdfdom could not parse the model");
    return;
  }
  KdlKinematicsAlongPath kdl(*parsed);
  eacik_bench::KinematicsAlongPath ours;
  eacik_bench::paired(state, ours, kdl, 1000, 100);  // 0.3-0.8 ms against 0.6-1 ms
}
BENCHMARK(BM_Paired_kdl_kinematics)
    ->Name("BM_Paired/kdl_kinematics_over_kinematics")
    ->Iterations(1000);

}  // namespace
