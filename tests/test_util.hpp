// Shared helpers for the eacik test suite.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <random>
#include <sstream>
#include <string>

#include "eacik/eacik.hpp"

namespace eacik_test {

/// Path of a model shipped in models/.
inline std::string model_path(const std::string& file) {
  return std::string(EACIK_MODEL_DIR) + "/" + file;
}

/// The paper's robot, loaded once per call.
inline const char* kPaperModel = "humanoid_upper_body_22dof.urdf";

/// Eigen-aware comparison that prints both matrices and their difference on failure.
template <typename A, typename B>
::testing::AssertionResult MatricesNear(const char* a_expr, const char* b_expr, const char*,
                                        const Eigen::MatrixBase<A>& a,
                                        const Eigen::MatrixBase<B>& b, double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << a_expr << " is " << a.rows() << "x" << a.cols() << ", "
                                         << b_expr << " is " << b.rows() << "x" << b.cols();
  }
  const double diff = (a.template cast<double>() - b.template cast<double>()).cwiseAbs().maxCoeff();
  if (diff <= tol && a.allFinite() && b.allFinite()) return ::testing::AssertionSuccess();
  Eigen::IOFormat fmt(6, 0, " ", "\n", "  [", "]");
  return ::testing::AssertionFailure()
         << "max |" << a_expr << " - " << b_expr << "| = " << diff << " > " << tol << "\n"
         << a_expr << " =\n"
         << a.format(fmt) << "\n"
         << b_expr << " =\n"
         << b.format(fmt) << "\n"
         << "difference =\n"
         << (a.template cast<double>() - b.template cast<double>()).format(fmt);
}
#define EXPECT_MAT_NEAR(a, b, tol) EXPECT_PRED_FORMAT3(::eacik_test::MatricesNear, a, b, tol)

/// A uniformly random configuration inside [lower, upper] (finite bounds; +-pi for unbounded).
template <typename Vector>
Vector random_within(const Vector& lower, const Vector& upper, std::mt19937& rng) {
  Vector q(lower.size());
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    const double lo = std::isfinite(double(lower[i])) ? double(lower[i]) : -M_PI;
    const double hi = std::isfinite(double(upper[i])) ? double(upper[i]) : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

/// What a generated random tree looks like.
struct RandomTree {
  std::string xml;   ///< URDF document
  int nb = 0;        ///< movable torso joints base -> split
  int na_left = 0;   ///< movable joints split -> tip_left
  int na_right = 0;  ///< movable joints split -> tip_right
};

/// A seeded random, valid URDF tree: a torso chain from `base_link` to `split`, two arms to
/// `tip_left` and `tip_right`, fixed joints sprinkled in, prismatic and continuous joints, odd
/// (unnormalized) axes, a head branch and mimic finger joints that the topology must ignore.
inline RandomTree random_tree(unsigned seed, int max_torso = 3, int max_arm = 8) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> coin(0, 9);
  std::ostringstream xml;
  xml.precision(17);
  RandomTree tree;
  int counter = 0;
  const auto origin = [&]() {
    std::ostringstream o;
    o.precision(17);
    o << "<origin xyz=\"" << 0.3 * u(rng) << " " << 0.3 * u(rng) << " " << 0.3 * u(rng)
      << "\" rpy=\"" << M_PI * u(rng) << " " << 0.5 * M_PI * u(rng) << " " << M_PI * u(rng)
      << "\"/>";
    return o.str();
  };
  const auto axis = [&]() {
    std::ostringstream o;
    o.precision(17);
    const int kind = coin(rng);
    if (kind < 5) {
      const int i = kind % 3;
      const double s = kind < 3 ? 1.0 : -1.0;
      o << "<axis xyz=\"" << (i == 0 ? s : 0.0) << " " << (i == 1 ? s : 0.0) << " "
        << (i == 2 ? s : 0.0) << "\"/>";
    } else {
      double a[3] = {u(rng), u(rng), u(rng)};
      if (std::abs(a[0]) + std::abs(a[1]) + std::abs(a[2]) < 0.3) a[0] = 0.8;
      o << "<axis xyz=\"" << 2.0 * a[0] << " " << 2.0 * a[1] << " " << 2.0 * a[2] << "\"/>";
    }
    return o.str();
  };
  // Adds a joint from `parent` to a new link and returns the new link's name.
  const auto add = [&](const std::string& parent, const std::string& type,
                       const std::string& child_name = "", const std::string& extra = "") {
    const std::string child = child_name.empty() ? "link" + std::to_string(counter) : child_name;
    xml << "<link name=\"" << child << "\"/>\n";
    xml << "<joint name=\"j" << counter << "_" << type << "\" type=\"" << type << "\">"
        << "<parent link=\"" << parent << "\"/><child link=\"" << child << "\"/>" << origin();
    if (type != "fixed") xml << axis();
    if (type == "revolute")
      xml << "<limit lower=\"-2.5\" upper=\"2.0\" effort=\"1\" velocity=\"3\"/>";
    if (type == "prismatic")
      xml << "<limit lower=\"-0.2\" upper=\"0.3\" effort=\"1\" velocity=\"1\"/>";
    if (type == "continuous" && coin(rng) < 5) xml << "<limit effort=\"1\" velocity=\"4\"/>";
    xml << extra << "</joint>\n";
    ++counter;
    return child;
  };
  const auto movable_type = [&]() {
    const int c = coin(rng);
    return std::string(c < 6 ? "revolute" : (c < 8 ? "continuous" : "prismatic"));
  };
  const auto maybe_fixed = [&](std::string link) {
    while (coin(rng) < 3) link = add(link, "fixed");
    return link;
  };

  xml << "<?xml version=\"1.0\"?>\n<robot name=\"random_" << seed << "\">\n";
  xml << "<link name=\"world\"/>\n";
  std::string link = add("world", "fixed", "base_link");
  tree.nb = std::uniform_int_distribution<int>(0, max_torso)(rng);
  for (int i = 0; i < tree.nb; ++i) {
    link = maybe_fixed(link);
    link = add(link, movable_type());
  }
  link = maybe_fixed(link);
  const std::string split = add(link, "fixed", "split");
  // A head branch hanging off the split link: ignored by the topology.
  std::string head = add(split, "revolute");
  head = add(head, "continuous");
  for (int k = 0; k < 2; ++k) {
    const int na = std::uniform_int_distribution<int>(1, max_arm)(rng);
    (k == 0 ? tree.na_left : tree.na_right) = na;
    std::string arm = split;
    for (int i = 0; i < na; ++i) {
      arm = maybe_fixed(arm);
      arm = add(arm, movable_type());
    }
    const std::string tip = add(arm, "fixed", k == 0 ? "tip_left" : "tip_right");
    // A gripper with a mimic finger below the tip: also ignored.
    const std::string finger = add(tip, "prismatic");
    const std::string finger_joint = "j" + std::to_string(counter - 1) + "_prismatic";
    add(tip, "prismatic", "",
        "<mimic joint=\"" + finger_joint + "\" multiplier=\"-1\" offset=\"0\"/>");
    (void)finger;
  }
  xml << "</robot>\n";
  tree.xml = xml.str();
  return tree;
}

}  // namespace eacik_test
