// Self-describing HDF5 checkpoints: everything bit-exact resumption needs (model parameters and buffers by
// dotted name, optimiser state, EMA weights, counters, every RNG state, the data cursor) plus the model type,
// the resolved config and the git revision. Written to a temporary name in the same folder, fsync'd and
// renamed, so a kill mid-write never loses the previous file. The layout is documented in the README
// ("Checkpoint format").
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/rng.h"
#include "framework/nn/module.h"
#include "framework/optim/optimizer.h"

namespace hf::io {

inline constexpr int64_t kCheckpointFormatVersion = 1;
inline constexpr const char* kCheckpointFormat = "headforge-checkpoint";

// A module's parameters and buffers, by dotted name in state_dict order.
struct ModuleState {
  NamedTensors parameters;
  NamedTensors buffers;
  bool empty() const { return parameters.empty() && buffers.empty(); }
  StateDict state_dict() const;  // parameters then buffers
};

// The module's tensors (sharing storage with it: save before the next step changes them).
ModuleState module_state(const Module& m);

struct Checkpoint {
  int64_t format_version = kCheckpointFormatVersion;
  std::string model_type;    // "mlp", "stylegan2", ...: what builds the model
  std::string config_yaml;   // the resolved config (hyper-parameters included)
  std::string git_revision;  // of the source tree that wrote it, or "unknown"
  int64_t step = 0, images_seen = 0, epoch = 0;
  double elapsed_s = 0.0;  // training wall time, summed over resumptions
  ModuleState model;
  ModuleState ema;  // empty when the stage keeps no EMA
  std::vector<std::pair<std::string, SavedState>> optimizers;  // by name: optimisers and schedulers
  std::vector<std::pair<std::string, Generator::State>> rngs;  // every random stream, by name
  SavedState data_cursor;                                       // where the data sampler stands
};

// Writes `ck` to `file` atomically (temp file in the same folder, fsync, rename, fsync of the folder).
// Throws hf::Error naming the file; the previous `file`, if any, is untouched on failure.
void save_checkpoint(const std::filesystem::path& file, const Checkpoint& ck);

// Reads a whole checkpoint. A missing, truncated or garbage file, a foreign HDF5 file or a newer format
// version throws hf::Error naming the file (and the object at fault).
Checkpoint load_checkpoint(const std::filesystem::path& file);

// Whether `file` is an HDF5 file whose root says it is a headforge checkpoint (no exception).
bool is_checkpoint_file(const std::filesystem::path& file);

// Copies a stored module state into `m` after checking every name and shape (and that parameters are
// stored as parameters): hf::Error "checkpoint FILE: WHAT: ..." naming each offending tensor, and then
// nothing is loaded. with_buffers = false loads the parameters only.
void restore_module(const std::filesystem::path& file, const std::string& what, const ModuleState& stored, Module& m,
                    bool with_buffers = true);
// Loads the optimiser state stored under `name` into `opt` (names and shapes checked by Optimizer::load_state;
// its message is prefixed with the file and the optimiser's name). `param_names` (the model's dotted
// parameter names, in the optimiser's order) turn "3.exp_avg" into "3.exp_avg (layers.1.bias)" in messages.
void restore_optimizer(const std::filesystem::path& file, const Checkpoint& ck, const std::string& name, Optimizer& opt,
                       const std::vector<std::string>& param_names = {});
// The stored state of the random stream `name`; hf::Error naming the file and the stream when absent.
Generator::State stored_rng(const std::filesystem::path& file, const Checkpoint& ck, const std::string& name);

// Every stored tensor under its path in the file ("model/parameters/layers.0.weight",
// "optimizers/adam/tensors/0.exp_avg", ...), in file order.
NamedTensors stored_tensors(const Checkpoint& ck);

// SHA-256 (hex) over the tensors' raw bytes (row-major, their own dtype, little-endian), taken in byte
// order of their names; names and shapes are not hashed. params_sha256 of a checkpoint is this over
// ck.model.parameters.
std::string tensors_sha256(const NamedTensors& tensors);

}  // namespace hf::io
