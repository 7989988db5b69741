// Graph nodes of the define-by-run tape. An op records one FunctionNode holding its backward (written with
// differentiable ops, so create_graph gives higher derivatives) and the tensors it saved for it.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework/autograd/grad_mode.h"
#include "framework/core/tensor.h"

namespace hf {

struct Edge {
  std::shared_ptr<Node> fn;  // null: the input does not need a gradient
  uint32_t input_nr = 0;     // which output of fn the gradient belongs to
  bool valid() const { return fn != nullptr; }
};

struct OutputMeta {
  Shape shape;
  DType dtype;
};

class Node : public std::enable_shared_from_this<Node> {
 public:
  explicit Node(std::string name);
  virtual ~Node() = default;
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& name() const { return name_; }
  uint64_t sequence_nr() const { return sequence_nr_; }
  // grads: one defined tensor per output (the engine fills zeros for outputs that received none).
  // Returns one gradient per next edge (undefined where the input needs none).
  virtual Tensors apply(const Tensors& grads) = 0;
  // Frees what was saved for backward (called after a backward that does not retain the graph).
  virtual void release_saved() {}
  // "mul(float32[2,3], float32[3])": for error messages.
  std::string signature() const;

  std::vector<Edge> next_edges;
  std::vector<OutputMeta> outputs;
  std::vector<std::string> input_descriptions;

 private:
  std::string name_;
  uint64_t sequence_nr_;
};

// A tensor saved for backward: remembers its version so an in-place write before backward is an error.
// Outputs of the recording op are stored without their grad_fn (which would be a cycle) and re-attached
// to the node when unpacked.
class SavedTensor {
 public:
  SavedTensor() = default;
  SavedTensor(const Tensor& t, int output_index);
  Tensor unpack(Node& owner) const;
  void release() { data_ = Tensor(); released_ = true; }

 private:
  Tensor data_;
  uint64_t version_ = 0;
  int output_index_ = -1;  // >= 0: the recording op's own output
  bool was_defined_ = false;
  bool released_ = false;
};

class FunctionNode;

// What a backward function sees: the output gradients and the saved tensors.
class BackwardContext {
 public:
  BackwardContext(FunctionNode& node, const Tensors& grads) : node_(node), grads_(grads) {}
  const Tensor& grad(size_t i = 0) const { return grads_.at(i); }
  Tensor saved(size_t i) const;
  bool needs_input_grad(size_t i) const;

 private:
  FunctionNode& node_;
  const Tensors& grads_;
};

using BackwardFn = std::function<Tensors(const BackwardContext&)>;

class FunctionNode : public Node {
 public:
  FunctionNode(std::string name, BackwardFn fn) : Node(std::move(name)), fn_(std::move(fn)) {}
  Tensors apply(const Tensors& grads) override;
  void release_saved() override;
  std::vector<SavedTensor> saved;

 private:
  BackwardFn fn_;
};

// Writes incoming gradients into a leaf's .grad (summing with what is there).
class AccumulateGrad : public Node {
 public:
  explicit AccumulateGrad(Tensor variable);
  Tensors apply(const Tensors& grads) override;

 private:
  Tensor variable_;
};

// True when grad mode is on and some input requires grad.
bool any_requires_grad(const Tensors& inputs);

// The edge through which a gradient reaches `t` (its grad_fn, or its leaf accumulator).
Edge gradient_edge(const Tensor& t);

// Records a differentiable op. When grad mode is on and an input requires grad, attaches a node with
// `backward` to the outputs; `saves` (inputs or outputs of the op) are kept with version checks and come
// back as ctx.saved(i). Returns the outputs (aliased where an output is one of the inputs).
Tensors record(const char* name, const Tensors& inputs, Tensors outputs, const Tensors& saves, BackwardFn backward);
Tensor record(const char* name, const Tensors& inputs, Tensor output, const Tensors& saves, BackwardFn backward);

}  // namespace hf
