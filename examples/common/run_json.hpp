// The run file of the 3D viewer (docs/viewer.md), written next to a reproduction program's series
// CSV. For the example programs only.
#pragma once

#include <eacik/model.hpp>
#include <eacik/topology.hpp>

#include <string>

namespace repro {

/// Writes `dir`/run_<method>.json from `dir`/series_<method>.csv (written before): the sampled
/// times, the joint positions of the torso (eacik::paper::torso(t), the Section 4 motion every
/// reproduction uses) and both arms by joint name, the hands' reference and actual positions in
/// the base frame of `topology` [m] and the error columns. `urdf` is the model's file, stored as
/// an absolute path. Throws std::runtime_error when a file cannot be read or written.
void write_run_json(const std::string& dir, const std::string& method, const eacik::Model& model,
                    const eacik::DualArmTopology& topology, const std::string& urdf);

}  // namespace repro
