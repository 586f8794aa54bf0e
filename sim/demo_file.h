#pragma once
// Demonstration files: HDF5 in robomimic's layout, so a robomimic user can
// open them with h5py, plus agrl's additions (the automaton run and the
// formula). CSV import for hand-made demonstrations.
//
//   /data                      attrs: total, env_args (JSON), formula,
//                                     obs_keys (JSON), agrl_format (int)
//   /data/demo_N               attrs: num_samples
//     obs/<key>, next_obs/<key>   num_samples x k   observation before / after each action
//     actions                     num_samples x action_size
//     states                      num_samples x state_size (World::SaveState before each action)
//     rewards, dones              num_samples (dones: 1 at the last sample)
//     final_state                 1 x state_size    (agrl) the state after the last action
//     features                    (num_samples + 1) x features, attr names (agrl)
//     q                           num_samples + 1   (agrl) automaton state of each visited state

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/error.h"
#include "sim/world.h"

namespace agrl::sim {

/// A demonstration file that cannot be used; the message names the file and place.
class DemoFileError : public base::Error {
 public:
  using base::Error::Error;
};

struct DemoRecord {
  Eigen::MatrixXd observations;  ///< (N + 1) x observation size
  Eigen::MatrixXd actions;       ///< N x action size
  Eigen::MatrixXd states;        ///< (N + 1) x state size
  Eigen::MatrixXd features;      ///< (N + 1) x features
  Eigen::VectorXd rewards;       ///< N
  Eigen::VectorXi q;             ///< N + 1
  int length() const { return static_cast<int>(actions.rows()); }
};

struct DemoFile {
  std::string env;                ///< "arm" or "point"
  std::string formula;            ///< the task formula
  std::string predicates = "{}";  ///< JSON {"name": "definition"} of the formula's predicates
  std::string env_args = "{}";    ///< JSON, robomimic's env_args
  /// The resolved scene as YAML (attribute agrl_scene; empty: the paper's,
  /// as files before scenes had none).
  std::string scene;
  std::vector<ObsKey> obs_keys;  ///< split of an observation into named groups
  std::vector<std::string> feature_names;
  std::vector<DemoRecord> demos;
};

/// Writes to a temporary name beside `path` and renames it into place.
void WriteDemoFile(const std::string& path, const DemoFile& file);
/// Reads and validates shapes and values (no NaN); DemoFileError otherwise.
DemoFile ReadDemoFile(const std::string& path);

}  // namespace agrl::sim
