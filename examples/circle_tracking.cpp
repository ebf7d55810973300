// The paper's Section 5 circle (docs/method.md §10), in simulation: radius 0.1 m, 10 s period,
// Section 4 orientation profile, torso and parameters; Table 2.
#include "common/reproduction.hpp"

int main(int argc, char** argv) {
  repro::TableProgram p;
  p.name = "circle_tracking";
  p.description =
      "Section 5 circle (docs/method.md §10), simulated: both hands on 0.1 m circles (10 s "
      "period),\n"
      "Section 4 torso, orientation and noise. Writes table2.csv (theta_c), table2_theta.csv\n"
      "and series_<method>.csv.\n";
  p.path = [](int arm, double t) { return eacik::paper::circle(arm, t); };
  p.defaults.duration = 20.0;
  p.defaults.out = "results/circle_tracking";
  p.table_file = "table2.csv";
  p.theta_table_file = "table2_theta.csv";
  return repro::table_main(argc, argv, p);
}
