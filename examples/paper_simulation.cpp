// The paper's Section 4 simulation (docs/method.md §10): the 22-DOF robot, 40 s at 1 kHz, SNR 55 dB
// on the pose references, four methods side by side; Table 1 and the time series of Figs. 4-5.
#include "common/reproduction.hpp"

int main(int argc, char** argv) {
  repro::TableProgram p;
  p.name = "paper_simulation";
  p.description =
      "Section 4 run of the paper (docs/method.md §10): eac_paper (SolverParams::paper()),\n"
      "eac_recommended (SolverParams::recommended()), znn and dls (paper parameters),\n"
      "znn_recommended (ZNN with SolverParams::recommended(): the same posture, limits and\n"
      "integrator as eac_recommended) and eac_paper_substeps (the paper's EAC-IK with 10 ABM\n"
      "sub-steps per period), each from a static solve at t = 0. Errors against the clean\n"
      "reference at t + dt, at theta_c (table1.csv) and at theta (table1_theta.csv);\n"
      "series_<method>.csv every 10th sample.\n";
  p.path = eacik::paper::section4;
  p.methods.push_back(repro::MethodId::EacPaperSubsteps);
  p.defaults.out = "results/paper_simulation";
  p.table_file = "table1.csv";
  p.theta_table_file = "table1_theta.csv";
  return repro::table_main(argc, argv, p);
}
