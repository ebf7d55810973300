// The synchronization-priority law: the relative pose of the hands (E12 = E1 - E2) kept first,
// both absolute poses tracked in what is left (docs/method.md §11). Strict: the relative task
// first, the hands' mean task in its null space, the secondary input in the null space of both;
// where the limits leave too few joints, the mean task is what gives way. Weighted: one
// least-squares solve of both hands' tasks with the relative task weighted on top (the relative
// frame tasks of weighted-QP IK), a soft priority.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

#include "eacik/decompositions.hpp"
#include "eacik/eac.hpp"
#include "eacik/errors.hpp"
#include "eacik/orientation.hpp"
#include "eacik/stages/law.hpp"

namespace eacik {

/// How the synchronization-priority law orders the relative and the absolute tasks.
enum class SyncMode {
  Strict,    ///< relative task first, absolute (the hands' mean) in its null space
  Weighted,  ///< both hands' tasks and the relative task in one weighted least-squares solve
};

/// Parameters of the synchronization-priority law.
struct SyncParams {
  SyncMode mode = SyncMode::Strict;  ///< strict or weighted priority
  /// Weight w of the relative task in the weighted mode: the solve minimizes |e1'|^2 + |e2'|^2
  /// + w |e12'|^2 of the task-rate residuals (weighted by M) [-].
  double relative_weight = 10.0;
  double singular_threshold = 1e-2;  ///< sigma_0 below which a task direction is damped [-]
  double max_damping = 1e-2;         ///< mu_max of that damping [-]

  /// Throws ParameterError naming the first bad field.
  template <typename Scalar = double>
  void validate() const {
    detail::require_enum("sync.mode", mode, 2, "SyncMode");
    detail::require_non_negative<Scalar>("sync.relative_weight", relative_weight);
    detail::require_positive<Scalar>("sync.singular_threshold", singular_threshold);
    detail::require_non_negative<Scalar>("sync.max_damping", max_damping);
  }
};

/// The relative pose first (docs/method.md §11). The relative task is the right hand's pose in the
/// left hand's frame held as in the references (geometric Jacobians); the mean task is the mean of
/// each hand's ZNN row, [J11, J12] thd / 2 = (a_1 + a_2) / 2 + k (E1 + E2) / 2. Where both hands
/// can be tracked, the law tracks both as ZNN does; where they cannot, the relative task holds and
/// the mean gives way.
struct SyncLaw {
  static constexpr const char* kName = "sync";   ///< short name
  static constexpr int kGroups = 1;              ///< the relative task couples the arms
  static constexpr int kTaskRows = 6;            ///< rows that must stay reachable: the relative
  static constexpr bool kRankSignals = false;    ///< no rank-loss sub-steps
  static constexpr bool kPoses = true;           ///< reads HandPoses (the relative pose)
  static constexpr bool kHoldStuckFirst = true;  ///< SaturatedSolve's stuck_first
  static constexpr bool kKeepsRelative = true;   ///< Impl::keep_relative corrects the retreat
  /// Both tasks carry the reference motion (the mean task a_k, the relative task the references'
  /// relative twist), so u gets no per-arm feedforward: there it would not give way where the
  /// limits make the mean task give way, and it pushed the joints out of their box at every
  /// task scale, the relative task with them.
  static constexpr bool kOwnFeedforward = true;

  template <int NA, typename Scalar>
  class Impl {
   public:
    using Terms = LawTerms<NA, Scalar>;
    using JointVector = typename Terms::JointVector;
    using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
    using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;
    using Vector12 = Eigen::Matrix<Scalar, 12, 1>;
    using Matrix12 = Eigen::Matrix<Scalar, 12, 12>;
    using TaskMatrix = Eigen::Matrix<Scalar, 6, Terms::kJoints>;
    using ArmJacobian = Eigen::Matrix<Scalar, 6, NA>;
    using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
    using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

    /// Throws ParameterError on bad `params.sync`.
    template <typename Params>
    Impl(const Params& params, int na1, int na2) : p_(params.sync) {
      p_.template validate<Scalar>();
      const int n = na1 + na2;
      Jr_.setZero(6, n);
      Jf_.setZero(6, n);
      Jm_.setZero(6, n);
      Jn_.setZero(6, n);
      if (p_.mode == SyncMode::Weighted) Q_.setZero(12, n);
      symmetric_eigen<Scalar, 6>(Matrix6::Identity(), Eigen::ComputeEigenvectors, es6_);
      symmetric_eigen<Scalar, 12>(Matrix12::Identity(), Eigen::EigenvaluesOnly, es12_);
      ldlt_factor<Scalar, 12>(Matrix12::Identity(), ldlt_);
    }
    bool needs_inverses() const { return false; }  ///< no per-arm inverse of its own

    /// rate = u + the prioritized (or weighted) correction of both tasks.
    void solve(const Terms& t, const JointVector& u, JointVector& rate, LawReport<Scalar>& r) {
      const TaskState<Scalar>& s = *t.task;
      const Vector6 w = row_weights(s);
      Vector6 relative, rel_done;
      relative_task(t, u, w, relative, rel_done);
      // The mean task, as each hand's ZNN row: [J11, J12] thd / 2 = (r_1 + r_2) / 2.
      const auto& a = *t.motion;
      const Vector6 r1 = a[0] + t.gain * s.e1, r2 = a[1] + t.gain * s.e2;
      cols(Jm_, t, 0) = Scalar(0.5) * (w.asDiagonal() * *t.free_jacobian[0]);
      cols(Jm_, t, 1) = Scalar(0.5) * (w.asDiagonal() * *t.free_jacobian[1]);
      mean_rate_ = w.cwiseProduct(Scalar(0.5) * (r1 + r2));
      if (p_.mode == SyncMode::Weighted) {
        weighted(u, rel_done, w.cwiseProduct(mean_motion(t, u)), relative, rate, r);
        return;
      }
      // 1. The relative task with every free joint: thd1 = u + Jr^T Gr (relative - Jr u).
      Matrix6 A;
      A.noalias() = Jr_ * Jr_.transpose();
      Scalar mu_r = 0, eig_r = 0;
      damped_inverse(A, Gr_, mu_r, eig_r);
      const Vector6 xr = Gr_ * (relative - rel_done);
      // Held joints that leave the relative task damped more than with every joint free would
      // break the priority: the limit-aware solve holds fewer (short_of_rank()).
      if (!t.free) free_damping_ = mu_r;
      short_ = t.free != nullptr && mu_r > free_damping_;
      // Near rank loss of the relative task (the arms stretched out together, or too few joints
      // free), the mean task fades out: pushed on there, it would carry the arms into the
      // configuration where the relative pose can no longer be held. Full below sigma_g =
      // 5 sigma_0, linear in the smallest eigenvalue of Jr Jr^T down to 0.
      const Scalar guard = Scalar(25 * p_.singular_threshold * p_.singular_threshold);
      mean_rate_ *= std::min(Scalar(1), eig_r / guard);
      rate = u;
      rate.noalias() += Jr_.transpose() * xr;
      // 2. The mean task in the relative task's null space: Jn = Jm (I - Jr^T Gr Jr).
      Matrix6 C;
      C.noalias() = Jm_ * Jr_.transpose();
      const Matrix6 CG = C * Gr_;
      Jn_ = Jm_;
      Jn_.noalias() -= CG * Jr_;
      A.noalias() = Jn_ * Jn_.transpose();
      Scalar mu_m = 0, eig_m = 0;
      damped_inverse(A, Gm_, mu_m, eig_m);
      // What thd1 already does to the mean task (every column), and the rest of the mean task.
      const Vector6 mean_done = w.cwiseProduct(mean_motion(t, rate));
      rate.noalias() += Jn_.transpose() * (Gm_ * (mean_rate_ - mean_done));
      r.min_eigenvalue = eig_r;
      r.damping = std::max(mu_r, mu_m);
      // The relative task's damping says rank loss; the mean's is expected once limits hold
      // joints (the mean then gives way by design), and with every joint free it is rank loss
      // of the arms too.
      r.damped = r.damping > Scalar(0);
    }

    /// Whether the last solve's held joints left the relative task short of rank (damped more
    /// than with every joint free): the limit-aware solve then holds fewer.
    bool short_of_rank() const { return short_; }

    /// rate = v corrected by the relative task alone: v + Jr^T Gr (relative - Jr v), every joint
    /// free (the strict solve without the mean task). The retreat out of a limit trap moves the
    /// joints with it, so that the hands' relative pose is held on the way. `rate` may not be v.
    void keep_relative(const Terms& t, const JointVector& v, JointVector& rate) {
      const Vector6 w = row_weights(*t.task);
      Vector6 relative, rel_done;
      relative_task(t, v, w, relative, rel_done);
      Matrix6 A;
      A.noalias() = Jr_ * Jr_.transpose();
      Scalar mu = 0, eig = 0;
      damped_inverse(A, Gr_, mu, eig);
      rate = v;
      rate.noalias() += Jr_.transpose() * (Gr_ * (relative - rel_done));
    }

    /// The part of the last solve's rate that scales with the task rate that may give way: the
    /// mean task's (strict), both tasks' (weighted).
    void task_part(const Terms& /*t*/, JointVector& task) const {
      if (p_.mode == SyncMode::Weighted) {
        task.noalias() = Q_.transpose() * ldlt_solved<Scalar, 12, 1>(ldlt_, q_rate_);
      } else {
        task.noalias() = Jn_.transpose() * (Gm_ * mean_rate_);
      }
    }

   private:
    // Rows weighted by M^(1/2): the least-squares metric is the weighted norm's (eq. 7).
    static Vector6 row_weights(const TaskState<Scalar>& s) {
      using std::sqrt;
      Vector6 w;
      w << Vector3::Constant(sqrt(s.position_weight)),
          Vector3::Constant(sqrt(s.orientation_weight));
      return w;
    }

    // The relative task's rate (weighted) into `relative`, its rows on the free columns into Jr_
    // (and on every column into Jf_ while joints are held), and what u does to it, with every
    // column, into `rel_done`.
    void relative_task(const Terms& t, const JointVector& u, const Vector6& w, Vector6& relative,
                       Vector6& rel_done) {
      const HandPoses<NA, Scalar>& h = *t.poses;
      // The relative task: the right hand's pose in the left hand's frame as in the references.
      // Rc takes the left reference's frame to the left hand's: the right hand is wanted at
      // p1 + c, c = Rc (p2r - p1r), rotated as Rc R2r.
      const Matrix3 Rc = h.rotation[0] * h.ref_rotation[0].transpose();
      const Vector3 d_ref = h.ref_position[1] - h.ref_position[0];
      const Vector3 c = Rc * d_ref;
      Vector6 e;
      e.template head<3>() = c - (h.position[1] - h.position[0]);
      e.template tail<3>() =
          so3_log<Scalar>(Matrix3(Rc * h.ref_rotation[1]) * h.rotation[1].transpose());
      // (v2 - v1) + c x w1 = Rc ((v2r - v1r) - w1r x d_ref) + k e_p,  w2 - w1 = Rc (w2r - w1r) +
      // k e_o, less what the torso's rate does to both.
      relative.template head<3>() =
          Rc * ((h.ref_linear[1] - h.ref_linear[0]) - h.ref_angular[0].cross(d_ref)) +
          t.gain * e.template head<3>();
      relative.template tail<3>() =
          Rc * (h.ref_angular[1] - h.ref_angular[0]) + t.gain * e.template tail<3>();
      const Vector6& t1 = h.torso_twist[0];
      const Vector6& t2 = h.torso_twist[1];
      relative.template head<3>() -=
          (t2.template head<3>() - t1.template head<3>()) + c.cross(Vector3(t1.template tail<3>()));
      relative.template tail<3>() -= t2.template tail<3>() - t1.template tail<3>();
      relative = w.cwiseProduct(relative);
      // The free columns (every column when no joint is held); what u does, with every column.
      relative_rows(t, t.free ? h.free : h.geometric, c, w, Jr_);
      if (t.free) relative_rows(t, h.geometric, c, w, Jf_);
      rel_done.noalias() = (t.free ? Jf_ : Jr_) * u;
    }

    template <typename Mat>
    static auto cols(Mat& m, const Terms& t, int k) {
      if constexpr (NA == Eigen::Dynamic) {
        return m.middleCols(k == 0 ? 0 : t.na[0], t.na[k]);
      } else {
        return m.template middleCols<NA>(k == 0 ? 0 : NA);
      }
    }

    // (J11 thd_1 + J12 thd_2) / 2 with every column.
    Vector6 mean_motion(const Terms& t, const JointVector& rate) const {
      Vector6 m;
      m.noalias() = *t.jacobian[0] * t.arm(rate, 0);
      m.noalias() += *t.jacobian[1] * t.arm(rate, 1);
      return Scalar(0.5) * m;
    }

    // G = V diag(1 / (d_i + mu_i^2)) V^T of the 6x6 A = V diag(d) V^T, each direction damped on
    // its own (mu_i from adaptive_damping(sqrt(d_i), sigma_0, mu_max)): a well-conditioned
    // direction keeps its exact inverse, so the null space of a task that keeps its rank stays
    // exact, and a direction lost to held joints (d_i = 0) gets no motion.
    void damped_inverse(const Matrix6& A, Matrix6& G, Scalar& mu2, Scalar& smallest) {
      symmetric_eigen<Scalar, 6>(A, Eigen::ComputeEigenvectors, es6_);
      const Scalar sigma_0 = Scalar(p_.singular_threshold), mu = Scalar(p_.max_damping);
      Vector6 g;
      mu2 = 0;
      for (int i = 0; i < 6; ++i) {
        using std::max;
        using std::sqrt;
        const Scalar d = max(es6_.eigenvalues()[i], Scalar(0));
        const Scalar m2 = adaptive_damping<Scalar>(sqrt(d), sigma_0, mu);
        mu2 = max(mu2, m2);
        const Scalar den = d + m2;
        g[i] = den > Scalar(0) ? Scalar(1) / den : Scalar(0);
      }
      smallest = std::max(es6_.eigenvalues()[0], Scalar(0));
      G.noalias() = es6_.eigenvectors() * g.asDiagonal() * es6_.eigenvectors().transpose();
    }

    // The weighted mode: |e1'|^2 + |e2'|^2 + w |e12'|^2 = 2 |m'|^2 + (1/2 + w) |e12'|^2 in the
    // mean and relative rates, so the stacked rows are [sqrt(2) Jm; sqrt(1/2 + w) Jr].
    void weighted(const JointVector& u, const Vector6& rel_done, const Vector6& mean_done,
                  const Vector6& relative, JointVector& rate, LawReport<Scalar>& r) {
      using std::sqrt;
      const Scalar cm = sqrt(Scalar(2)), cr = sqrt(Scalar(0.5) + Scalar(p_.relative_weight));
      Q_.template topRows<6>() = cm * Jm_;
      Q_.template bottomRows<6>() = cr * Jr_;
      q_rate_ << cm * mean_rate_, cr * relative;
      Vector12 rhs = q_rate_;
      rhs.template head<6>() -= cm * mean_done;
      rhs.template tail<6>() -= cr * rel_done;
      Matrix12 A;
      A.noalias() = Q_ * Q_.transpose();
      symmetric_eigen<Scalar, 12>(A, Eigen::EigenvaluesOnly, es12_);
      using std::max;
      const Scalar smallest = max(es12_.eigenvalues()[0], Scalar(0));
      const Scalar mu2 = adaptive_damping<Scalar>(sqrt(smallest), Scalar(p_.singular_threshold),
                                                  Scalar(p_.max_damping));
      A.diagonal().array() += mu2;
      ldlt_factor<Scalar, 12>(A, ldlt_);
      rate = u;
      rate.noalias() += Q_.transpose() * ldlt_solved<Scalar, 12, 1>(ldlt_, rhs);
      r.min_eigenvalue = smallest;
      r.damping = mu2;
      r.damped = mu2 > Scalar(0);
    }

    // The relative task's rows on the arms' columns, from their geometric Jacobians J (M^(1/2)
    // weighted): left [-Jp1 + [c]x Jo1; -Jo1], right [Jp2; Jo2].
    static void relative_rows(const Terms& t, const std::array<ArmJacobian, 2>& J, const Vector3& c,
                              const Vector6& w, TaskMatrix& out) {
      Matrix3 cx;
      cx << Scalar(0), -c.z(), c.y(), c.z(), Scalar(0), -c.x(), -c.y(), c.x(), Scalar(0);
      auto left = cols(out, t, 0);
      left.template topRows<3>() = -J[0].template topRows<3>();
      left.template topRows<3>().noalias() += cx * J[0].template bottomRows<3>();
      left.template bottomRows<3>() = -J[0].template bottomRows<3>();
      cols(out, t, 1) = J[1];
      out.array().colwise() *= w.array();
    }

    SyncParams p_;
    Scalar free_damping_ = 0;  // mu_r^2 of the relative task with every joint free
    bool short_ = false;       // the last solve's held joints left it short of rank
    // Relative (free columns; all columns, filled only while joints are held), mean, and mean in
    // the relative's null space.
    TaskMatrix Jr_, Jf_, Jm_, Jn_;
    Eigen::Matrix<Scalar, 12, Terms::kJoints> Q_;  // the weighted mode's stacked rows
    Matrix6 Gr_ = Matrix6::Identity(), Gm_ = Matrix6::Identity();
    Vector6 mean_rate_ = Vector6::Zero();
    Vector12 q_rate_ = Vector12::Zero();
    Eigen::SelfAdjointEigenSolver<Matrix6> es6_;
    Eigen::SelfAdjointEigenSolver<Matrix12> es12_;
    Eigen::LDLT<Matrix12> ldlt_;
  };
};

}  // namespace eacik
