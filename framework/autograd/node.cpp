#include "framework/autograd/node.h"

#include <atomic>

#include "framework/autograd/grad_mode.h"
#include "framework/ops/arith.h"

namespace hf {

namespace {
std::atomic<uint64_t> next_sequence_nr{0};
}

Node::Node(std::string name) : name_(std::move(name)), sequence_nr_(next_sequence_nr++) {}

std::string Node::signature() const {
  std::string s = name_ + "(";
  for (size_t i = 0; i < input_descriptions.size(); ++i) s += (i ? ", " : "") + input_descriptions[i];
  return s + ")";
}

SavedTensor::SavedTensor(const Tensor& t, int output_index)
    : output_index_(output_index), was_defined_(t.defined()) {
  if (!t.defined()) return;
  version_ = t.version();
  // An output is kept without autograd state: keeping its grad_fn would make node -> tensor -> node a cycle.
  data_ = output_index >= 0 ? t.detach() : t;
}

Tensor SavedTensor::unpack(Node& owner) const {
  HF_CHECK(!released_, "backward through ", owner.signature(),
           " a second time: its saved tensors were freed by the first backward (pass retain_graph=true "
           "to backward twice)");
  if (!was_defined_) return Tensor();
  HF_CHECK(data_.version() == version_, "backward of ", owner.signature(), ": a tensor it saved (",
           data_.describe(), ") was modified in place after the op ran (version ", data_.version(),
           ", saved at version ", version_, ")");
  if (output_index_ < 0) return data_;
  Tensor out = data_.detach();
  AutogradMeta& meta = out.autograd_meta();
  meta.requires_grad = true;
  meta.grad_fn = owner.shared_from_this();
  meta.output_nr = static_cast<uint32_t>(output_index_);
  return out;
}

Tensor BackwardContext::saved(size_t i) const { return node_.saved.at(i).unpack(node_); }

bool BackwardContext::needs_input_grad(size_t i) const { return node_.next_edges.at(i).valid(); }

Tensors FunctionNode::apply(const Tensors& grads) { return fn_(BackwardContext(*this, grads)); }

void FunctionNode::release_saved() {
  for (SavedTensor& s : saved) s.release();
}

AccumulateGrad::AccumulateGrad(Tensor variable) : Node("AccumulateGrad"), variable_(std::move(variable)) {
  outputs.push_back({variable_.shape(), variable_.dtype()});
}

Tensors AccumulateGrad::apply(const Tensors& grads) {
  const Tensor& g = grads.at(0);
  AutogradMeta& meta = variable_.autograd_meta();
  if (!meta.grad) {
    // Always own a copy, so later in-place accumulation cannot write into a tensor that something else
    // aliases (a caller's grad_output, say); under create_graph the copy is differentiable (add of 0).
    meta.grad = (GradMode::enabled() ? add(g, 0.0) : g.contiguous_copy()).impl_shared();
  } else if (GradMode::enabled()) {
    meta.grad = add(Tensor(meta.grad), g).impl_shared();
  } else {
    Tensor(meta.grad).add_(g);
  }
  return {};
}

bool any_requires_grad(const Tensors& inputs) {
  if (!GradMode::enabled()) return false;
  for (const Tensor& t : inputs)
    if (t.defined() && t.requires_grad()) return true;
  return false;
}

Edge gradient_edge(const Tensor& t) {
  if (!t.defined() || !t.requires_grad()) return {};
  AutogradMeta& meta = t.autograd_meta();
  if (meta.grad_fn) return {meta.grad_fn, meta.output_nr};
  std::shared_ptr<Node> acc = meta.grad_accumulator.lock();
  if (!acc) {
    acc = std::make_shared<AccumulateGrad>(t);
    meta.grad_accumulator = acc;
  }
  return {acc, 0};
}

Tensors record(const char* name, const Tensors& inputs, Tensors outputs, const Tensors& saves, BackwardFn backward) {
  // An output that is one of the inputs (a no-op view) must become its own tensor to carry a grad_fn.
  for (Tensor& out : outputs)
    for (const Tensor& in : inputs)
      if (out.defined() && out.impl_ptr() == in.impl_ptr()) out = out.detach();
  if (!any_requires_grad(inputs)) return outputs;
  auto node = std::make_shared<FunctionNode>(name, std::move(backward));
  for (const Tensor& in : inputs) {
    node->next_edges.push_back(gradient_edge(in));
    node->input_descriptions.push_back(in.describe());
  }
  for (size_t k = 0; k < outputs.size(); ++k) {
    Tensor& out = outputs[k];
    HF_CHECK(out.defined(), name, ": output ", k, " is undefined");
    if (out.impl_ptr()->autograd && (out.impl_ptr()->autograd->grad_fn || out.requires_grad())) out = out.detach();
    node->outputs.push_back({out.shape(), out.dtype()});
    AutogradMeta& meta = out.autograd_meta();
    meta.requires_grad = true;
    meta.grad_fn = node;
    meta.output_nr = static_cast<uint32_t>(k);
  }
  for (const Tensor& s : saves) {
    int output_index = -1;
    for (size_t k = 0; k < outputs.size(); ++k)
      if (s.defined() && s.impl_ptr() == outputs[k].impl_ptr()) output_index = static_cast<int>(k);
    node->saved.emplace_back(s, output_index);
  }
  return outputs;
}

Tensor record(const char* name, const Tensors& inputs, Tensor output, const Tensors& saves, BackwardFn backward) {
  return record(name, inputs, Tensors{std::move(output)}, saves, std::move(backward))[0];
}

}  // namespace hf
