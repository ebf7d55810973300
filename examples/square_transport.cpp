// The paper's Section 5 transport (docs/method.md §10), in simulation: both hands go round one 0.12
// m square together with fixed orientation; the drift of the hands' relative pose is what matters.
#include "common/reproduction.hpp"

int main(int argc, char** argv) {
  repro::TableProgram p;
  p.name = "square_transport";
  p.description =
      "Section 5 transport (docs/method.md §10), simulated: grasp points (0.35, +-0.65, 0.4), one "
      "0.12 "
      "m\n"
      "square in the y-z plane (2.5 s per side), Section 4 torso and noise. Writes table.csv\n"
      "(theta_c) and table_theta.csv with the relative-pose drift columns rel_p_max, rel_p_mean\n"
      "[m], rel_a_max, rel_a_mean [rad], and series_<method>.csv.\n";
  p.path = [](int arm, double t) { return eacik::paper::square(arm, t); };
  p.defaults.duration = 10.0;
  p.defaults.out = "results/square_transport";
  p.table_file = "table.csv";
  p.theta_table_file = "table_theta.csv";
  p.drift = true;
  return repro::table_main(argc, argv, p);
}
