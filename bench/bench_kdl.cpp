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

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "bench_common.hpp"
#include "kdl_tree.hpp"

namespace {

using eacik_kdl::kdl_tree;

int q_nr(const KDL::Tree& tree, const std::string& joint_name) {
  const int index = eacik_kdl::q_nr(tree, joint_name);
  if (index < 0) throw std::runtime_error("bench: no KDL joint " + joint_name);
  return index;
}

void BM_KdlTreeIkVelWdls_paper22(benchmark::State& state) {
  const eacik_bench::Scenario& s = eacik_bench::paper_scenario();
  std::ifstream file(std::string(EACIK_MODEL_DIR) + "/humanoid_upper_body_22dof.urdf");
  std::stringstream xml;
  xml << file.rdbuf();
  const auto parsed = urdf::parseURDF(xml.str());
  if (!parsed) {
    state.SkipWithError("urdfdom could not parse the model");
    return;
  }
  const KDL::Tree tree = kdl_tree(*parsed);
  const std::vector<std::string> tips{"left_tool", "right_tool"};
  KDL::TreeFkSolverPos_recursive fk(tree);
  KDL::TreeJntToJacSolver jac_solver(tree);
  KDL::TreeIkSolverVel_wdls ik(tree, tips);
  const int nj = static_cast<int>(tree.getNrOfJoints());  // 22

  // Column of every eacik joint in KDL's joint array; only the arms are solved for.
  const eacik::PaperKinematics kin(s.model, s.topo);
  std::vector<int> torso_col, arm_col[2];
  for (const auto& n : kin.torso_names()) torso_col.push_back(q_nr(tree, n));
  for (int k = 0; k < 2; ++k) {
    for (const auto& n : kin.arm_names(k)) arm_col[k].push_back(q_nr(tree, n));
  }
  Eigen::MatrixXd Wq = Eigen::MatrixXd::Zero(nj, nj);
  for (int k = 0; k < 2; ++k) {
    for (int c : arm_col[k]) Wq(c, c) = 1.0;
  }
  ik.setWeightJS(Wq);
  ik.setLambda(1e-2);  // as eacik's DLS mu_max

  // Start from eacik's static solution at t = 0 (same start as the eacik benchmarks).
  eacik_bench::PathRunner<eacik::PaperEacIk> start(s, eacik::SolverParams::paper());
  KDL::JntArray q(nj), qdot(nj);
  q.data.setZero();
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < 8; ++i) q(arm_col[k][i]) = start.solver().position()[8 * k + i];
  }
  const KDL::JntArray q_start = q;
  const double gain = eacik::SolverParams::paper().gain, dt = eacik_bench::kDt;
  std::array<KDL::Jacobian, 2> J{KDL::Jacobian(nj), KDL::Jacobian(nj)};
  KDL::Twists twists;
  for (const auto& t : tips) twists[t] = KDL::Twist::Zero();
  std::size_t i = 0;
  for (auto _ : state) {
    const eacik_bench::PathSample& x = s.path[i];
    for (int c = 0; c < 3; ++c) q(torso_col[c]) = x.torso_position[c];
    for (int k = 0; k < 2; ++k) {
      KDL::Frame pose;
      fk.JntToCart(q, pose, tips[k]);
      jac_solver.JntToJac(q, J[k], tips[k]);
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
      for (int c = 0; c < 3; ++c) v -= J[k].data.col(torso_col[c]) * x.torso_velocity[c];
      for (int r = 0; r < 6; ++r) v[r] += gain * error[r];
      twists[tips[k]] = KDL::Twist(KDL::Vector(v[0], v[1], v[2]), KDL::Vector(v[3], v[4], v[5]));
    }
    ik.CartToJnt(q, twists, qdot);
    for (int k = 0; k < 2; ++k) {
      for (int c : arm_col[k]) q(c) += dt * qdot(c);
    }
    benchmark::DoNotOptimize(q.data.data());
    if (++i == s.path.size()) {
      i = 0;
      q = q_start;
    }
  }
  state.counters["joints"] = nj;
}
BENCHMARK(BM_KdlTreeIkVelWdls_paper22)->Name("BM_KdlTreeIkVelWdls/paper22");

}  // namespace
