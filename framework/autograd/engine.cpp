#include "framework/autograd/engine.h"

#include <queue>
#include <unordered_map>
#include <unordered_set>

#include "framework/autograd/grad_mode.h"
#include "framework/autograd/node.h"
#include "framework/ops/arith.h"

namespace hf {

namespace {

struct Capture {
  Node* fn;
  uint32_t input_nr;
};

// Adds `g` into slot `nr` of a node's input buffer (differentiably under create_graph).
void accumulate(Tensors& buffer, uint32_t nr, const Tensor& g) {
  if (!buffer[nr].defined()) buffer[nr] = g;
  else buffer[nr] = add(buffer[nr], g);
}

Tensor root_gradient(const Tensor& root, const Tensor& given, const char* api) {
  if (given.defined()) {
    HF_CHECK(given.shape() == root.shape(), api, ": grad_output ", given.describe(), " does not match the output ",
             root.describe());
    HF_CHECK(given.dtype() == root.dtype(), api, ": grad_output ", given.describe(), " has another dtype than ",
             root.describe());
    return given;
  }
  HF_CHECK(root.numel() == 1, api, ": a gradient can be implied only for one-element outputs; got ", root.describe(),
           root.grad_fn() ? " from op " + root.grad_fn()->name() : std::string(),
           " (pass grad_outputs of the same shape)");
  return Tensor::ones(root.shape(), root.dtype());
}

// Runs the graph from the root edges. With captures (grad()), returns the gradient arriving at each captured
// edge and runs only the nodes needed to reach them; without, runs everything (AccumulateGrad included).
Tensors execute(const std::vector<Edge>& roots, const Tensors& root_grads, bool keep_graph, bool create_graph,
                const std::vector<Capture>& captures, std::vector<bool>* captured_reached) {
  // Dependencies: how many edges of the graph point at each node.
  std::unordered_map<Node*, int> deps;
  std::unordered_map<Node*, std::shared_ptr<Node>> owner;
  std::vector<Node*> order;  // DFS post-order
  {
    std::unordered_set<Node*> seen;
    std::vector<std::pair<Node*, size_t>> stack;
    for (const Edge& e : roots) {
      if (!seen.insert(e.fn.get()).second) continue;
      owner[e.fn.get()] = e.fn;
      stack.push_back({e.fn.get(), 0});
      while (!stack.empty()) {
        auto& [n, i] = stack.back();
        if (i < n->next_edges.size()) {
          const Edge& child = n->next_edges[i++];
          if (!child.valid()) continue;
          ++deps[child.fn.get()];
          if (seen.insert(child.fn.get()).second) {
            owner[child.fn.get()] = child.fn;
            stack.push_back({child.fn.get(), 0});
          }
        } else {
          order.push_back(n);
          stack.pop_back();
        }
      }
    }
  }
  // Which nodes must run: all (backward()), or those with a path to a captured edge (grad()).
  const bool capturing = captured_reached != nullptr;
  std::unordered_set<Node*> targets;
  for (const Capture& c : captures) targets.insert(c.fn);
  std::unordered_map<Node*, bool> run;
  for (Node* n : order) {  // post-order: children first
    bool r = !capturing;
    if (capturing)
      for (const Edge& e : n->next_edges)
        if (e.valid() && (run[e.fn.get()] || targets.count(e.fn.get()))) r = true;
    run[n] = r;
  }

  std::unordered_map<Node*, Tensors> buffers;
  auto buffer_of = [&](Node* n) -> Tensors& {
    auto it = buffers.find(n);
    if (it == buffers.end()) it = buffers.emplace(n, Tensors(n->outputs.size())).first;
    return it->second;
  };
  GradModeGuard mode(create_graph);
  for (size_t i = 0; i < roots.size(); ++i) accumulate(buffer_of(roots[i].fn.get()), roots[i].input_nr, root_grads[i]);

  auto later_first = [](Node* a, Node* b) { return a->sequence_nr() < b->sequence_nr(); };
  std::priority_queue<Node*, std::vector<Node*>, decltype(later_first)> ready(later_first);
  for (const auto& [n, _] : owner)
    if (deps[n] == 0) ready.push(n);

  Tensors captured(captures.size());
  while (!ready.empty()) {
    Node* n = ready.top();
    ready.pop();
    Tensors grads = std::move(buffer_of(n));
    buffers.erase(n);
    for (size_t c = 0; c < captures.size(); ++c) {
      if (captures[c].fn != n) continue;
      (*captured_reached)[c] = true;
      const Tensor& g = grads[captures[c].input_nr];
      const OutputMeta& m = n->outputs[captures[c].input_nr];
      captured[c] = g.defined() ? g : Tensor::zeros(m.shape, m.dtype);
    }
    if (!run[n]) continue;
    for (size_t k = 0; k < grads.size(); ++k)
      if (!grads[k].defined()) grads[k] = Tensor::zeros(n->outputs[k].shape, n->outputs[k].dtype);
    Tensors in_grads = n->apply(grads);
    if (!keep_graph) n->release_saved();
    HF_CHECK(in_grads.size() == n->next_edges.size() || n->next_edges.empty(), "backward of ", n->signature(),
             " returned ", in_grads.size(), " gradients for ", n->next_edges.size(), " inputs");
    for (size_t i = 0; i < n->next_edges.size(); ++i) {
      const Edge& e = n->next_edges[i];
      if (!e.valid()) continue;
      if (in_grads[i].defined()) {
        const OutputMeta& m = e.fn->outputs[e.input_nr];
        HF_CHECK(in_grads[i].shape() == m.shape && in_grads[i].dtype() == m.dtype, "backward of ", n->signature(),
                 " gave input ", i, " a gradient ", in_grads[i].describe(), ", expected ", dtype_name(m.dtype),
                 shape_str(m.shape));
        accumulate(buffer_of(e.fn.get()), e.input_nr, in_grads[i]);
      }
      if (--deps[e.fn.get()] == 0) ready.push(e.fn.get());
    }
  }
  return captured;
}

std::vector<Edge> root_edges(const Tensors& roots, const char* api) {
  std::vector<Edge> edges;
  for (size_t i = 0; i < roots.size(); ++i) {
    HF_CHECK(roots[i].defined() && roots[i].requires_grad(), api, ": output ", i, " (", roots[i].describe(),
             ") does not require grad and has no grad_fn");
    edges.push_back(gradient_edge(roots[i]));
  }
  return edges;
}

}  // namespace

void run_backward(const Tensors& roots, const Tensors& grad_roots, bool keep_graph, bool create_graph) {
  HF_CHECK(grad_roots.size() == roots.size(), "backward: ", grad_roots.size(), " gradients for ", roots.size(),
           " outputs");
  std::vector<Edge> edges = root_edges(roots, "backward");
  Tensors gs;
  for (size_t i = 0; i < roots.size(); ++i) gs.push_back(root_gradient(roots[i], grad_roots[i], "backward"));
  execute(edges, gs, keep_graph, create_graph, {}, nullptr);
}

Tensors grad(const Tensors& outputs, const Tensors& inputs, const Tensors& grad_outputs, bool create_graph,
             std::optional<bool> retain_graph, bool allow_unused) {
  HF_CHECK(grad_outputs.empty() || grad_outputs.size() == outputs.size(), "grad: ", grad_outputs.size(),
           " grad_outputs for ", outputs.size(), " outputs");
  std::vector<Edge> edges = root_edges(outputs, "grad");
  Tensors gs;
  for (size_t i = 0; i < outputs.size(); ++i)
    gs.push_back(root_gradient(outputs[i], grad_outputs.empty() ? Tensor() : grad_outputs[i], "grad"));
  std::vector<Capture> captures;
  std::vector<std::shared_ptr<Node>> keep_alive;
  for (size_t i = 0; i < inputs.size(); ++i) {
    HF_CHECK(inputs[i].defined() && inputs[i].requires_grad(), "grad: input ", i, " (", inputs[i].describe(),
             ") does not require grad");
    Edge e = gradient_edge(inputs[i]);
    keep_alive.push_back(e.fn);
    captures.push_back({e.fn.get(), e.input_nr});
  }
  std::vector<bool> reached(captures.size(), false);
  Tensors result = execute(edges, gs, retain_graph.value_or(create_graph), create_graph, captures, &reached);
  for (size_t i = 0; i < inputs.size(); ++i)
    HF_CHECK(reached[i] || allow_unused, "grad: input ", i, " (", inputs[i].describe(),
             ") is not used by the outputs (pass allow_unused=true to get an undefined gradient)");
  return result;
}

}  // namespace hf
