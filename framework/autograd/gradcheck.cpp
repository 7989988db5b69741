#include "framework/autograd/gradcheck.h"

#include <cmath>
#include <sstream>

#include "framework/autograd/engine.h"
#include "framework/autograd/grad_mode.h"
#include "framework/core/rng.h"

namespace hf {

namespace {

Tensor leaf_copy(const Tensor& t) {
  Tensor c = t.contiguous_copy();
  if (t.requires_grad()) c.set_requires_grad(true);
  return c;
}

// All outputs of f flattened into one vector (float64).
std::vector<double> flat_outputs(const Tensors& outs) {
  std::vector<double> v;
  for (const Tensor& o : outs) {
    if (!o.defined()) continue;
    std::vector<double> d = o.to_double_vector();
    v.insert(v.end(), d.begin(), d.end());
  }
  return v;
}

}  // namespace

GradcheckResult gradcheck(const DiffFunction& f, const Tensors& inputs_in, const GradcheckOptions& opt) {
  GradcheckResult res;
  Tensors inputs;
  for (const Tensor& t : inputs_in) {
    HF_CHECK(!t.requires_grad() || t.dtype() == DType::f64, "gradcheck: input ", t.describe(),
             " requires grad but is not float64");
    inputs.push_back(t.requires_grad() ? leaf_copy(t) : t);
  }
  // Analytic Jacobian rows: one backward per output element.
  Tensors outs = f(inputs);
  std::vector<size_t> diff_inputs;
  for (size_t i = 0; i < inputs.size(); ++i)
    if (inputs[i].requires_grad()) diff_inputs.push_back(i);
  Tensors req;
  for (size_t i : diff_inputs) req.push_back(inputs[i]);
  std::vector<int64_t> out_sizes;
  int64_t n_out = 0;
  for (const Tensor& o : outs) {
    out_sizes.push_back(o.defined() ? o.numel() : 0);
    n_out += out_sizes.back();
  }
  // analytic[i][k * n_in + j] = d out_k / d in_j
  std::vector<std::vector<double>> analytic(diff_inputs.size());
  for (size_t a = 0; a < diff_inputs.size(); ++a)
    analytic[a].assign(static_cast<size_t>(n_out * inputs[diff_inputs[a]].numel()), 0.0);
  int64_t row = 0;
  for (size_t oi = 0; oi < outs.size(); ++oi) {
    const Tensor& o = outs[oi];
    for (int64_t k = 0; k < out_sizes[oi]; ++k, ++row) {
      if (!o.requires_grad()) continue;
      Tensor v = Tensor::zeros(o.shape(), o.dtype());
      v.data<double>()[k] = 1.0;
      Tensors g = grad({o}, req, {v}, /*create_graph=*/false, /*retain_graph=*/true, /*allow_unused=*/true);
      for (size_t a = 0; a < req.size(); ++a) {
        if (!g[a].defined()) continue;
        std::vector<double> gv = g[a].to_double_vector();
        for (size_t j = 0; j < gv.size(); ++j) analytic[a][row * gv.size() + j] = gv[j];
      }
    }
  }
  // Numeric Jacobian columns by central differences.
  for (size_t a = 0; a < diff_inputs.size(); ++a) {
    const size_t i = diff_inputs[a];
    const int64_t n_in = inputs[i].numel();
    for (int64_t j = 0; j < n_in; ++j) {
      auto eval = [&](double delta) {
        Tensors args = inputs;
        Tensor p = leaf_copy(inputs[i]);  // keeps requires_grad: f may differentiate internally
        p.data<double>()[j] += delta;
        args[i] = p;
        return flat_outputs(f(args));
      };
      std::vector<double> plus = eval(opt.eps), minus = eval(-opt.eps);
      for (int64_t k = 0; k < n_out; ++k) {
        double num = (plus[k] - minus[k]) / (2 * opt.eps);
        double ana = analytic[a][k * n_in + j];
        double err = std::abs(ana - num);
        res.max_abs_error = std::max(res.max_abs_error, err);
        if (res.ok && !(err <= opt.atol + opt.rtol * std::abs(num))) {
          std::ostringstream os;
          os << "d output[" << k << "] / d input " << i << " (" << inputs[i].describe() << ")[" << j
             << "]: analytic " << ana << ", numeric " << num;
          res.ok = false;
          res.message = os.str();
        }
      }
    }
  }
  return res;
}

GradcheckResult gradgradcheck(const DiffFunction& f, const Tensors& inputs, const GradcheckOptions& opt,
                              uint64_t seed) {
  Tensors probe;
  {
    Tensors copies;
    for (const Tensor& t : inputs) copies.push_back(t.requires_grad() ? leaf_copy(t) : t);
    probe = f(copies);
  }
  Generator gen(seed, 7);
  Tensors all = inputs;
  const size_t n_inputs = inputs.size();
  for (const Tensor& o : probe) all.push_back(Tensor::randn(o.shape(), gen, DType::f64).set_requires_grad(true));
  DiffFunction g = [&f, n_inputs](const Tensors& args) {
    Tensors xs(args.begin(), args.begin() + n_inputs), vs(args.begin() + n_inputs, args.end());
    Tensors outs = f(xs);
    Tensors req, used_outs, used_vs;
    for (const Tensor& x : xs)
      if (x.requires_grad()) req.push_back(x);
    for (size_t k = 0; k < outs.size(); ++k)
      if (outs[k].requires_grad()) {
        used_outs.push_back(outs[k]);
        used_vs.push_back(vs[k]);
      }
    Tensors gs = grad(used_outs, req, used_vs, /*create_graph=*/true, std::nullopt, /*allow_unused=*/true);
    for (size_t a = 0; a < gs.size(); ++a)
      if (!gs[a].defined()) gs[a] = Tensor::zeros(req[a].shape(), DType::f64);
    return gs;
  };
  return gradcheck(g, all, opt);
}

}  // namespace hf
