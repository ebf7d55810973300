// Fig. 6b of the paper (docs/method.md §10): the Section 4 run at SNR 15 dB with five values of
// gamma.
#include "common/reproduction.hpp"

int main(int argc, char** argv) {
  repro::SweepProgram p;
  p.name = "gamma_sweep";
  p.description =
      "Section 4 run at SNR 15 dB (--snr) with gamma = 10, 31.6, 100, 316, 1000 for eac_paper,\n"
      "eac_recommended, znn (paper parameters) and znn_recommended (recommended parameters; the\n"
      "two ZNN ignore gamma: controls); mean errors at theta_c into gamma_sweep.csv\n"
      "(gamma,method,e1p,e1a,e2p,e2a,eps3).\n";
  p.param = "gamma";
  p.values = {10, 31.6, 100, 316, 1000};
  p.set = [](repro::Options& o, double v) { o.gamma = v; };
  p.defaults.snr = 15;
  p.defaults.out = "results";
  p.csv_file = "gamma_sweep.csv";
  return repro::sweep_main(argc, argv, p);
}
