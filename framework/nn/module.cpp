#include "framework/nn/module.h"

#include <map>
#include <set>
#include <sstream>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"

namespace hf {

std::string LoadReport::describe() const {
  std::ostringstream os;
  const char* sep = "";
  for (const auto& n : missing) os << sep << "missing key '" << n << "'", sep = "; ";
  for (const auto& n : unexpected) os << sep << "unexpected key '" << n << "'", sep = "; ";
  for (const auto& m : shape_mismatch)
    os << sep << "shape mismatch for '" << m.name << "': expected " << shape_str(m.expected) << ", given "
       << shape_str(m.given),
        sep = "; ";
  return os.str();
}

void Module::check_new_name(const std::string& name, const char* what) const {
  HF_CHECK(!name.empty(), "Module::", what, ": empty name");
  HF_CHECK(name.find('.') == std::string::npos, "Module::", what, ": name '", name,
           "' contains '.', which separates nesting levels");
  auto taken = [&](const auto& list) {
    for (const auto& [n, _] : list)
      if (n == name) return true;
    return false;
  };
  HF_CHECK(!taken(params_) && !taken(buffers_) && !taken(children_), "Module::", what, ": name '", name,
           "' is already registered");
}

Tensor Module::register_parameter(const std::string& name, Tensor t) {
  check_new_name(name, "register_parameter");
  HF_CHECK(t.defined(), "Module::register_parameter: '", name, "' is undefined");
  HF_CHECK(t.is_leaf(), "Module::register_parameter: '", name, "' (", t.describe(),
           ") was produced by an op; parameters must be leaves (use detach())");
  HF_CHECK(is_floating(t.dtype()), "Module::register_parameter: '", name, "' must be floating-point, got ",
           t.describe());
  t.set_requires_grad(true);
  params_.emplace_back(name, t);
  return t;
}

Tensor Module::register_buffer(const std::string& name, Tensor t) {
  check_new_name(name, "register_buffer");
  HF_CHECK(t.defined(), "Module::register_buffer: '", name, "' is undefined");
  buffers_.emplace_back(name, t);
  return t;
}

void Module::add_child(const std::string& name, std::shared_ptr<Module> module) {
  check_new_name(name, "register_module");
  HF_CHECK(module != nullptr, "Module::register_module: '", name, "' is null");
  HF_CHECK(module.get() != this, "Module::register_module: '", name, "' is the module itself");
  children_.emplace_back(name, std::move(module));
}

void Module::collect(const std::string& prefix, bool params, NamedTensors& out) const {
  for (const auto& [n, t] : params ? params_ : buffers_) out.emplace_back(prefix + n, t);
  for (const auto& [n, m] : children_) m->collect(prefix + n + ".", params, out);
}

// A tensor registered under two names (tied weights) is listed once, as in torch.
static NamedTensors unique_tensors(NamedTensors all) {
  NamedTensors out;
  std::set<const TensorImpl*> seen;
  for (auto& nt : all)
    if (seen.insert(nt.second.impl_ptr()).second) out.push_back(std::move(nt));
  return out;
}

NamedTensors Module::named_parameters() const {
  NamedTensors out;
  collect("", true, out);
  return unique_tensors(std::move(out));
}

NamedTensors Module::named_buffers() const {
  NamedTensors out;
  collect("", false, out);
  return unique_tensors(std::move(out));
}

std::vector<Tensor> Module::parameters() const {
  std::vector<Tensor> out;
  for (auto& [_, t] : named_parameters()) out.push_back(t);
  return out;
}

std::vector<Tensor> Module::buffers() const {
  std::vector<Tensor> out;
  for (auto& [_, t] : named_buffers()) out.push_back(t);
  return out;
}

// torch's order (each module's parameters, then its buffers, then its children) and every name, tied
// ones included.
void Module::collect_state(const std::string& prefix, StateDict& out) const {
  for (const auto& [n, t] : params_) out.emplace_back(prefix + n, t);
  for (const auto& [n, t] : buffers_) out.emplace_back(prefix + n, t);
  for (const auto& [n, m] : children_) m->collect_state(prefix + n + ".", out);
}

StateDict Module::state_dict() const {
  StateDict out;
  collect_state("", out);
  return out;
}

LoadReport Module::load_state_dict(const StateDict& dict, bool strict) {
  std::map<std::string, const Tensor*> given;
  for (const auto& [n, t] : dict) {
    HF_CHECK(given.emplace(n, &t).second, "load_state_dict: key '", n, "' appears twice in the state dict");
    HF_CHECK(t.defined(), "load_state_dict: key '", n, "' holds an undefined tensor");
  }
  StateDict own = state_dict();
  LoadReport report;
  std::vector<std::pair<Tensor, const Tensor*>> loads;
  std::map<std::string, bool> known;
  for (const auto& [n, t] : own) {
    known[n] = true;
    auto it = given.find(n);
    if (it == given.end()) {
      report.missing.push_back(n);
    } else if (it->second->shape() != t.shape()) {
      report.shape_mismatch.push_back({n, t.shape(), it->second->shape()});
    } else {
      loads.emplace_back(t, it->second);
    }
  }
  for (const auto& [n, t] : dict)
    if (!known.count(n)) report.unexpected.push_back(n);
  if (strict && !report.ok()) {
    // Every problem with both shapes, so a converted checkpoint can be fixed in one pass.
    std::map<std::string, Shape> expected;
    for (const auto& [n, t] : own) expected[n] = t.shape();
    std::ostringstream os;
    os << "load_state_dict (strict): " << report.missing.size() + report.unexpected.size() + report.shape_mismatch.size()
       << " problem(s):";
    for (const auto& n : report.missing)
      os << "\n  missing key '" << n << "': expected " << shape_str(expected[n]) << ", given nothing";
    for (const auto& n : report.unexpected)
      os << "\n  unexpected key '" << n << "': expected nothing, given " << shape_str(given[n]->shape());
    for (const auto& m : report.shape_mismatch)
      os << "\n  shape mismatch for '" << m.name << "': expected " << shape_str(m.expected) << ", given "
         << shape_str(m.given);
    throw Error(os.str());
  }
  NoGradGuard no_grad;
  for (auto& [dst, src] : loads) dst.copy_(*src);
  return report;
}

void Module::train(bool on) {
  training_ = on;
  for (auto& [_, m] : children_) m->train(on);
}

void Module::zero_grad() {
  for (auto& [_, p] : named_parameters()) p.set_grad(Tensor());
}

void Module::requires_grad_(bool on) {
  for (auto& [_, p] : named_parameters()) p.set_requires_grad(on);
}

}  // namespace hf
