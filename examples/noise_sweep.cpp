// Fig. 6a of the paper (docs/method.md §10): the Section 4 run at SNR 15, 25, 35, 45, 55 dB.
#include "common/reproduction.hpp"

int main(int argc, char** argv) {
  repro::SweepProgram p;
  p.name = "noise_sweep";
  p.description =
      "Section 4 run at SNR 15, 25, 35, 45, 55 dB for eac_paper, eac_recommended, znn (paper\n"
      "parameters) and znn_recommended (recommended parameters); mean errors at theta_c into\n"
      "noise_sweep.csv (snr,method,e1p,e1a,e2p,e2a,eps3).\n";
  p.param = "snr";
  p.values = {15, 25, 35, 45, 55};
  p.set = [](repro::Options& o, double v) { o.snr = v; };
  p.defaults.out = "results";
  p.csv_file = "noise_sweep.csv";
  return repro::sweep_main(argc, argv, p);
}
