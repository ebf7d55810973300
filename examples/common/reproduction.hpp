// Shared machinery of the reproduction programs (docs/results.md): the paper's robot, the four
// methods, one run along a reference path with the errors measured as docs/method.md §10 says,
// option parsing, parallel cases and CSV output (reproduction.cpp). For the example programs only.
#pragma once

#include <eacik/paper.hpp>

#include <string>
#include <vector>

namespace repro {

/// A reference path: pose and rates of arm kLeft / kRight at time t [s].
using PathFn = eacik::paper::RpyReference (*)(int arm, double t);

/// The methods compared:
/// - EacPaper: EAC-IK with SolverParams::paper() (ABM, one step per period, N+, u = 0);
/// - EacPaperSubsteps: the same with 10 ABM sub-steps per period (integration.substeps = 10);
/// - EacRecommended: EAC-IK with SolverParams::recommended();
/// - Znn, Dls: the baselines with SolverParams::paper() (ABM, stacked 12-row solve, no posture);
/// - ZnnRecommended: ZNN with SolverParams::recommended(), the same secondary input (feedforward,
///   projected posture), limit handling, integrator (Euler, matched decay, adaptive sub-steps)
///   as EacRecommended, and the per-arm (block-diagonal) solve.
enum class MethodId { EacPaper, EacPaperSubsteps, EacRecommended, Znn, ZnnRecommended, Dls };

/// Command-line options shared by the programs (each program accepts a subset).
struct Options {
  double duration = 40.0;   ///< run length [s]
  double snr = 55.0;        ///< SNR of the pose-reference noise [dB]; inf = no noise
  unsigned seed = 1;        ///< noise seed
  double gamma = 100.0;     ///< competition intensity [1/w] (all methods get it; only EAC uses it)
  double gain = 150.0;      ///< k [1/s]
  std::string integrator;   ///< "" = each method's own, else euler | abm for all
  std::string eac_inverse;  ///< "" = each method's own, else min_norm | task_weighted for EAC-IK
  std::string limits = "in_solve";  ///< in_solve (the limit-aware solve) | after (clamped after)
  int repeats = 3;                  ///< runs per method for the step time
  int threads = 2;                  ///< worker threads
  std::string out;                  ///< output directory
};

/// A program that runs methods along one path and writes a Table-1-style table.
struct TableProgram {
  const char* name;         ///< program name
  const char* description;  ///< usage text after the first line
  PathFn path;
  Options defaults;
  const char* table_file;        ///< errors at theta_c
  const char* theta_table_file;  ///< errors at theta
  bool drift = false;            ///< add the relative-pose drift columns
  std::vector<MethodId> methods{MethodId::EacPaper, MethodId::EacRecommended, MethodId::Znn,
                                MethodId::Dls, MethodId::ZnnRecommended};
};

/// main() of a TableProgram: runs p.methods along p.path from a static solve at t = 0, prints the
/// tables and writes them with the time series to --out.
int table_main(int argc, char** argv, const TableProgram& p);

/// A program that sweeps one parameter and writes <param>,method,e1p,e1a,e2p,e2a,eps3.
struct SweepProgram {
  const char* name;
  const char* description;  ///< usage text after the first line
  const char* param;        ///< CSV column name of the swept value
  std::vector<double> values;
  void (*set)(Options&, double);
  Options defaults;
  const char* csv_file;  ///< in --out
  std::vector<MethodId> methods{MethodId::EacPaper, MethodId::EacRecommended, MethodId::Znn,
                                MethodId::ZnnRecommended};
};

/// main() of a SweepProgram (Section 4 path, errors at theta_c).
int sweep_main(int argc, char** argv, const SweepProgram& p);

}  // namespace repro
