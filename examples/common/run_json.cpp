// The viewer's run file (run_json.hpp, docs/viewer.md).
#include "run_json.hpp"

#include <eacik/paper.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace repro {
namespace {

/// A JSON string literal (the names and paths written here need only these escapes).
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// A number with 7 significant digits; JSON has no inf or NaN, so those become null.
std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7g", v);
  return buf;
}

/// Writes [a,b,...] of row[c] for the columns `cols` of every row.
void write_columns(std::ostream& f, const std::vector<std::vector<double>>& rows,
                   const std::vector<int>& cols) {
  f << '[';
  for (size_t i = 0; i < rows.size(); ++i) {
    f << (i ? ",[" : "[");
    for (size_t j = 0; j < cols.size(); ++j) f << (j ? "," : "") << number(rows[i][cols[j]]);
    f << ']';
  }
  f << ']';
}

}  // namespace

void write_run_json(const std::string& dir, const std::string& method, const eacik::Model& model,
                    const eacik::DualArmTopology& topology, const std::string& urdf) {
  const std::string csv_path = dir + "/series_" + method + ".csv";
  std::ifstream csv(csv_path);
  if (!csv) throw std::runtime_error("cannot read " + csv_path);
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string h; std::getline(ss, h, ',');) header.push_back(h);
  }
  const auto column = [&](const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    throw std::runtime_error(csv_path + " has no column " + name);
  };
  std::vector<std::vector<double>> rows;
  while (std::getline(csv, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string v; std::getline(ss, v, ',');) row.push_back(std::stod(v));
    if (row.size() != header.size()) throw std::runtime_error(csv_path + ": short row");
    rows.push_back(row);
  }

  // Joint order: torso, left arm, right arm; the series' q1..q16 are the arms' commands.
  const std::vector<std::string> torso = topology.torso_names(model);
  if (torso.size() != 3) {
    throw std::runtime_error(
        "write_run_json: the torso motion eacik::paper::torso has 3 joints, the "
        "topology's torso " +
        std::to_string(torso.size()));
  }
  std::vector<std::string> names = torso;
  std::vector<int> arm_cols;
  int j = 1;
  for (int k = 0; k < 2; ++k) {
    for (const std::string& n : topology.arm_names(model, k)) {
      names.push_back(n);
      arm_cols.push_back(column("q" + std::to_string(j++)));
    }
  }

  const std::string out_path = dir + "/run_" + method + ".json";
  std::ofstream f(out_path);
  if (!f) throw std::runtime_error("cannot write " + out_path);
  f << "{\n\"format\": \"eacik-run\",\n\"version\": 1,\n\"method\": " << quoted(method)
    << ",\n\"urdf\": " << quoted(std::filesystem::absolute(urdf).lexically_normal().string())
    << ",\n\"base_link\": " << quoted(topology.base_link)
    << ",\n\"tip_links\": {\"left\": " << quoted(topology.tip_links[0])
    << ", \"right\": " << quoted(topology.tip_links[1]) << "}"
    << ",\n\"dt\": " << number(rows.size() > 1 ? rows[1][0] - rows[0][0] : 0.0)
    << ",\n\"joint_names\": [";
  for (size_t i = 0; i < names.size(); ++i) f << (i ? ", " : "") << quoted(names[i]);
  f << "],\n\"t\": [";
  for (size_t i = 0; i < rows.size(); ++i) f << (i ? "," : "") << number(rows[i][0]);
  f << "],\n\"q\": [";
  for (size_t i = 0; i < rows.size(); ++i) {
    Eigen::Vector3d qb, qbd;
    eacik::paper::torso(rows[i][0], qb, qbd);
    f << (i ? ",\n[" : "\n[");
    for (size_t b = 0; b < torso.size(); ++b) f << (b ? "," : "") << number(qb[b]);
    for (const int c : arm_cols) f << ',' << number(rows[i][c]);
    f << ']';
  }
  f << "],\n\"hands\": {";
  const char* hand[2] = {"left", "right"};
  for (int k = 0; k < 2; ++k) {
    const std::string p = "p" + std::to_string(k + 1);
    f << (k ? ",\n" : "\n") << quoted(hand[k]) << ": {\"ref\": ";
    write_columns(f, rows, {column(p + "r_x"), column(p + "r_y"), column(p + "r_z")});
    f << ",\n\"actual\": ";
    write_columns(f, rows, {column(p + "_x"), column(p + "_y"), column(p + "_z")});
    f << '}';
  }
  f << "},\n\"errors\": {";
  const char* errors[] = {"e1p", "e1a", "e2p", "e2a", "eps3", "rel_p", "rel_a"};
  for (size_t e = 0; e < sizeof errors / sizeof errors[0]; ++e) {
    const int c = column(errors[e]);
    f << (e ? ",\n" : "\n") << quoted(errors[e]) << ": [";
    for (size_t i = 0; i < rows.size(); ++i) f << (i ? "," : "") << number(rows[i][c]);
    f << ']';
  }
  f << "}\n}\n";
  if (!f) throw std::runtime_error("cannot write " + out_path);
}

}  // namespace repro
