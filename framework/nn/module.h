// Module: a tree of named parameters, buffers and sub-modules (like torch.nn.Module), with PyTorch-style
// dotted names ("block.0.weight") so state dicts converted from PyTorch load unchanged.
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/tensor.h"

namespace hf {

using NamedTensors = std::vector<std::pair<std::string, Tensor>>;
// Ordered name -> tensor pairs, as torch's state_dict(): each module's parameters, then its buffers, then
// its children's entries.
using StateDict = NamedTensors;

// What load_state_dict did not load.
struct LoadReport {
  struct ShapeMismatch {
    std::string name;
    Shape expected, given;
  };
  std::vector<std::string> missing;     // in the module, not in the dict
  std::vector<std::string> unexpected;  // in the dict, not in the module
  std::vector<ShapeMismatch> shape_mismatch;
  bool ok() const { return missing.empty() && unexpected.empty() && shape_mismatch.empty(); }
  std::string describe() const;  // every problem, one per clause
};

class Module {
 public:
  Module() = default;
  virtual ~Module() = default;
  Module(const Module&) = delete;
  Module& operator=(const Module&) = delete;

  // Registers a leaf floating tensor as a parameter (marks it requires_grad); returns the same handle.
  Tensor register_parameter(const std::string& name, Tensor t);
  // Registers persistent non-trainable state (running statistics, constants); returns the same handle.
  Tensor register_buffer(const std::string& name, Tensor t);
  // Registers a child module; its names get the prefix "name.".
  template <typename M>
  std::shared_ptr<M> register_module(const std::string& name, std::shared_ptr<M> module) {
    add_child(name, module);
    return module;
  }

  // Recursive, in registration order: own entries first, then each child's (torch's order).
  NamedTensors named_parameters() const;
  NamedTensors named_buffers() const;
  std::vector<Tensor> parameters() const;
  std::vector<Tensor> buffers() const;
  std::vector<std::pair<std::string, std::shared_ptr<Module>>> named_children() const { return children_; }

  StateDict state_dict() const;  // dotted names, torch's order; the tensors share storage with the module
  // Copies values (converting dtype) into the module's tensors under no-grad. strict: any missing,
  // unexpected or mis-shaped entry throws hf::Error listing all of them and nothing is loaded; otherwise
  // what matches is loaded and the rest reported.
  LoadReport load_state_dict(const StateDict& dict, bool strict = true);

  void train(bool on = true);  // recursive
  void eval() { train(false); }
  bool is_training() const { return training_; }
  void zero_grad();                        // every parameter's grad becomes undefined
  void requires_grad_(bool on = true);     // recursive, on parameters (a frozen EMA copy, for one)

 private:
  void check_new_name(const std::string& name, const char* what) const;
  void add_child(const std::string& name, std::shared_ptr<Module> module);
  void collect(const std::string& prefix, bool params, NamedTensors& out) const;
  void collect_state(const std::string& prefix, StateDict& out) const;

  NamedTensors params_;
  NamedTensors buffers_;
  std::vector<std::pair<std::string, std::shared_ptr<Module>>> children_;
  bool training_ = true;
};

}  // namespace hf
