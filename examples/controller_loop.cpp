// The smallest honest 1 kHz loop: load the URDF, build the solver, step it every period with the
// torso state and both hands' references, send the shaped commands on. Here the "robot" is the
// paper's Section 4 path and sending is printing a summary.
// Usage: controller_loop [--paced] [--realtime] [seconds]
//   (default)   periods back to back, as fast as the machine runs them: the step's cost;
//   --paced     one period per millisecond of CLOCK_MONOTONIC (clock_nanosleep to an absolute
//               deadline), with the wake-up latency and overruns measured too;
//   --realtime  paced, with memory locked (mlockall) and the loop under SCHED_FIFO at priority
//               80: what a controller process does on Linux (needs root, or CAP_SYS_NICE or an
//               RLIMIT_RTPRIO of 80, and CAP_IPC_LOCK or a large enough RLIMIT_MEMLOCK; without
//               them the loop says so and runs paced all the same).
// The exit status is 0 only when no period was rejected and, paced, every sleep succeeded. The
// path's time advances by 1 ms a period, not by the clock: after an overrun the references carry
// on from where they were, so the results do not depend on the pacing.
#include <eacik/eacik.hpp>
#include <eacik/paper.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#if defined(__linux__)
#include <sched.h>
#include <sys/mman.h>
#include <time.h>
#define EACIK_HAVE_PACING 1
#endif

namespace {

// Quantile q of the values by nearest rank, the ceil(q n)-th smallest (reorders them), q in
// (0, 1].
double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const auto rank = static_cast<std::size_t>(std::ceil(q * double(v.size())));
  const std::size_t k = std::min(v.size(), std::max<std::size_t>(rank, 1)) - 1;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

void print_times(const char* what, std::vector<double>& us) {
  const double p50 = quantile(us, 0.5), p99 = quantile(us, 0.99), p999 = quantile(us, 0.999);
  const double max = us.empty() ? 0 : *std::max_element(us.begin(), us.end());
  std::printf("%s: p50 %.2f us, p99 %.2f us, p99.9 %.2f us, max %.2f us\n", what, p50, p99, p999,
              max);
}

#ifdef EACIK_HAVE_PACING
// Memory locked and the scheduler set for a real-time loop; each refusal printed, none fatal.
void enter_realtime() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    std::printf("mlockall: %s; memory not locked\n", std::strerror(errno));
  } else {
    std::printf("mlockall: memory locked\n");
  }
  sched_param sp{};
  // A common choice for a control loop: above ordinary real-time work and PREEMPT_RT's interrupt
  // threads (50), below the kernel's watchdog and migration threads (99).
  sp.sched_priority = std::min(80, sched_get_priority_max(SCHED_FIFO));
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
    std::printf("sched_setscheduler(SCHED_FIFO, %d): %s; running under the default scheduler\n",
                sp.sched_priority, std::strerror(errno));
  } else {
    std::printf("scheduler: SCHED_FIFO, priority %d\n", sp.sched_priority);
  }
}

void add_ns(timespec& t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
}

// b - a [us]
double elapsed_us(const timespec& a, const timespec& b) {
  return double(b.tv_sec - a.tv_sec) * 1e6 + double(b.tv_nsec - a.tv_nsec) * 1e-3;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  bool paced = false, realtime = false;
  double seconds = 10.0;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--help") {
      std::printf(
          "usage: controller_loop [--paced] [--realtime] [seconds=10, at most 3600]\n"
          "Tracks the paper's Section 4 path with the recommended EAC-IK at 1 kHz and prints\n"
          "errors, statuses and step times.\n"
          "  --paced     one period per millisecond (clock_nanosleep): wake-up latency and\n"
          "              overruns too\n"
          "  --realtime  paced, with mlockall and SCHED_FIFO priority 80 (root, or\n"
          "              CAP_SYS_NICE / RLIMIT_RTPRIO and CAP_IPC_LOCK / RLIMIT_MEMLOCK)\n");
      return 0;
    } else if (arg == "--paced") {
      paced = true;
    } else if (arg == "--realtime") {
      paced = realtime = true;
    } else {
      std::size_t used = 0;
      try {
        seconds = std::stod(arg, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      // At least one period, at most an hour: every period's times are kept (8 bytes each) for the
      // percentiles.
      if (used != arg.size() || !(seconds >= 1e-3) || seconds > 3600) {
        std::fprintf(stderr,
                     "controller_loop: '%s' is not a duration in [0.001, 3600] s (--help)\n",
                     arg.c_str());
        return 2;
      }
    }
  }
#ifndef EACIK_HAVE_PACING
  (void)realtime;
  if (paced) {
    std::fprintf(stderr, "controller_loop: --paced and --realtime need Linux\n");
    return 2;
  }
#endif
  const eacik::Model model =
      eacik::load_urdf_file(std::string(EACIK_MODEL_DIR) + "/humanoid_upper_body_22dof.urdf");
  const auto topo = eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool");
  eacik::PaperEacIk ik(model, topo, eacik::SolverParams::recommended());
  ik.set_posture(eacik::paper::comfort_posture());

  // Start where the references start (a real robot would read its encoders instead).
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  eacik::PaperEacIk::ArmVector ql = eacik::paper::comfort_posture().head<8>();
  eacik::PaperEacIk::ArmVector qr = eacik::paper::comfort_posture().tail<8>();
  const auto start =
      ik.solve_static(qb, eacik::paper::to_pose_reference(eacik::paper::section4(0, 0)),
                      eacik::paper::to_pose_reference(eacik::paper::section4(1, 0)), ql, qr);
  if (!start.converged) {
    std::fprintf(stderr, "%s\n", start.message.c_str());
    return 1;
  }
  ik.reset(ql, qr);

  // Everything the loop touches is sized before it: the loop itself never allocates.
  auto in = ik.make_input();
  auto out = ik.make_output();
  const long periods = std::lround(seconds * 1000);
  std::vector<double> step_us, wake_us;
  step_us.reserve(static_cast<std::size_t>(periods));
  if (paced) wake_us.reserve(static_cast<std::size_t>(periods));
  int count[4] = {0, 0, 0, 0};
  long overruns = 0, sleep_failures = 0;
  double sum_eps = 0, max_eps = 0;
#ifdef EACIK_HAVE_PACING
  if (realtime) enter_realtime();
  timespec deadline{};
  clock_gettime(CLOCK_MONOTONIC, &deadline);
  add_ns(deadline, 1000000L);
#endif
  for (long i = 0; i < periods; ++i) {
#ifdef EACIK_HAVE_PACING
    if (paced) {
      // Sleep to the period's start (absolute: no drift); how late the wake-up came is measured.
      int rc = 0;
      while ((rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr)) == EINTR) {
      }
      if (rc != 0) ++sleep_failures;  // the period runs unpaced; counted, and the exit says so
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      wake_us.push_back(elapsed_us(deadline, now));
    }
#endif
    const double t = double(i) * 1e-3;
    eacik::paper::torso(t, qb, qbd);  // measured torso state
    in.torso_position = qb;
    in.torso_velocity = qbd;
    in.reference[eacik::kLeft] = eacik::paper::to_pose_reference(eacik::paper::section4(0, t));
    in.reference[eacik::kRight] = eacik::paper::to_pose_reference(eacik::paper::section4(1, t));
    const auto t0 = std::chrono::steady_clock::now();
    const eacik::StepStatus status = ik.step(in, out);
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    // send(out.command_position, out.command_velocity) to the joint controllers here.
    ++count[static_cast<int>(status)];
    step_us.push_back(us);
    sum_eps += out.diagnostics.eps.maxCoeff();
    max_eps = std::max(max_eps, out.diagnostics.eps.maxCoeff());
#ifdef EACIK_HAVE_PACING
    if (paced) {
      add_ns(deadline, 1000000L);
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      if (elapsed_us(deadline, now) > 0) {
        // This period's work (or its wake-up) ran past the next deadline. Start the grid again
        // from now rather than run the missed periods back to back to catch up.
        ++overruns;
        deadline = now;
        add_ns(deadline, 1000000L);
      }
    }
#endif
  }
  std::printf("%ld periods: ok %d, limited %d, degraded %d, rejected %d\n", periods, count[0],
              count[1], count[2], count[3]);
  std::printf("max(eps1, eps2, eps3) at the IK state: mean %.2e, max %.2e (weighted norm, m/rad)\n",
              sum_eps / double(periods), max_eps);
  print_times("step time (steady_clock, this machine)", step_us);
  if (paced) {
    print_times("wake-up latency after each 1 ms deadline", wake_us);
    std::printf("overruns (work past the next deadline; the grid then restarts): %ld\n", overruns);
  }
  if (sleep_failures > 0) {
    std::printf("clock_nanosleep failed in %ld periods\n", sleep_failures);
  }
  return count[3] == 0 && sleep_failures == 0 ? 0 : 1;
}
