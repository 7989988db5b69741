#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

#include "framework/core/error.h"
#include "framework/nn/module.h"
#include "framework/ops/arith.h"
#include "framework/ops/reduce.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;

class Leaf : public Module {
 public:
  Leaf() {
    weight = register_parameter("weight", Tensor::zeros({2, 3}));
    running = register_buffer("running_mean", Tensor::zeros({3}));
  }
  Tensor weight, running;
};

class Pair : public Module {
 public:
  Pair() {
    first = register_module("0", std::make_shared<Leaf>());
    second = register_module("1", std::make_shared<Leaf>());
  }
  std::shared_ptr<Leaf> first, second;
};

class Net : public Module {
 public:
  Net() {
    scale = register_parameter("scale", Tensor::ones({1}));
    block = register_module("block", std::make_shared<Pair>());
    count = register_buffer("count", Tensor::zeros({1}, DType::i64));
    head = register_module("head", std::make_shared<Leaf>());
  }
  Tensor scale, count;
  std::shared_ptr<Pair> block;
  std::shared_ptr<Leaf> head;
};

std::vector<std::string> names(const NamedTensors& nt) {
  std::vector<std::string> out;
  for (const auto& [n, _] : nt) out.push_back(n);
  return out;
}

// A full state dict of Net with every value distinct, so a load can be checked element by element.
StateDict numbered_state(const Net& net, DType dtype = DType::f32) {
  StateDict out;
  double base = 1;
  for (const auto& [n, t] : net.state_dict()) {
    Tensor shaped = Tensor::empty(t.shape(), DType::f64);
    for (int64_t i = 0; i < t.numel(); ++i) shaped.data<double>()[i] = base + i;
    Tensor v = Tensor::empty(t.shape(), dtype);
    v.copy_(shaped);
    base += 100;
    out.emplace_back(n, v);
  }
  return out;
}

TEST(Module, DottedNamesInRegistrationOrder) {
  Net net;
  EXPECT_EQ(names(net.named_parameters()),
            (std::vector<std::string>{"scale", "block.0.weight", "block.1.weight", "head.weight"}));
  EXPECT_EQ(names(net.named_buffers()),
            (std::vector<std::string>{"count", "block.0.running_mean", "block.1.running_mean", "head.running_mean"}));
  // torch's state_dict order: a module's parameters, its buffers, then its children.
  EXPECT_EQ(names(net.state_dict()),
            (std::vector<std::string>{"scale", "count", "block.0.weight", "block.0.running_mean", "block.1.weight",
                                      "block.1.running_mean", "head.weight", "head.running_mean"}));
  auto params = net.parameters();
  ASSERT_EQ(params.size(), 4u);
  EXPECT_EQ(params[1].impl_ptr(), net.block->first->weight.impl_ptr());
  for (const auto& p : params) EXPECT_TRUE(p.requires_grad());
  for (const auto& b : net.buffers()) EXPECT_FALSE(b.requires_grad());
  EXPECT_EQ(net.named_children().size(), 2u);
}

TEST(Module, TiedParameterListedOnceButNamedTwiceInStateDict) {
  struct Tied : Module {
    Tied() {
      Tensor w = register_parameter("a", Tensor::zeros({2}));
      register_parameter("b", w);
    }
  } m;
  EXPECT_EQ(names(m.named_parameters()), (std::vector<std::string>{"a"}));
  EXPECT_EQ(names(m.state_dict()), (std::vector<std::string>{"a", "b"}));
}

TEST(Module, BadNamesAndTensorsAreErrors) {
  Net net;
  expect_error([&] { net.register_parameter("a.b", Tensor::zeros({1})); }, {"register_parameter", "a.b", "'.'"});
  expect_error([&] { net.register_buffer("", Tensor::zeros({1})); }, {"register_buffer", "empty name"});
  expect_error([&] { net.register_parameter("scale", Tensor::zeros({1})); }, {"'scale'", "already registered"});
  expect_error([&] { net.register_buffer("block", Tensor::zeros({1})); }, {"'block'", "already registered"});
  expect_error([&] { net.register_module("count", std::make_shared<Leaf>()); }, {"'count'", "already registered"});
  expect_error([&] { net.register_module("x.y", std::make_shared<Leaf>()); }, {"register_module", "x.y"});
  expect_error([&] { net.register_parameter("idx", Tensor::zeros({2}, DType::i64)); }, {"floating", "int64[2]"});
  Tensor leaf = Tensor::ones({2}).set_requires_grad();
  expect_error([&] { net.register_parameter("derived", leaf * 2.0); }, {"'derived'", "leaves"});
  expect_error([&] { net.register_module("none", std::shared_ptr<Module>()); }, {"'none'", "null"});
}

TEST(Module, StateDictRoundTripSharesStorage) {
  Net a, b;
  a.load_state_dict(numbered_state(a));
  EXPECT_EQ(a.block->second->weight.to_vector<float>(), (std::vector<float>{401, 402, 403, 404, 405, 406}));
  EXPECT_EQ(a.count.to_vector<int64_t>(), (std::vector<int64_t>{101}));
  LoadReport r = b.load_state_dict(a.state_dict());
  EXPECT_TRUE(r.ok());
  for (size_t i = 0; i < a.state_dict().size(); ++i)
    EXPECT_EQ(a.state_dict()[i].second.to_double_vector(), b.state_dict()[i].second.to_double_vector());
  // state_dict tensors are the module's own.
  EXPECT_EQ(a.state_dict()[0].second.storage(), a.scale.storage());
}

TEST(Module, LoadConvertsDtypeInPlaceAndKeepsParameters) {
  Net net;
  Tensor before = net.head->weight;
  net.load_state_dict(numbered_state(net, DType::f64));
  EXPECT_EQ(net.head->weight.impl_ptr(), before.impl_ptr());
  EXPECT_EQ(net.head->weight.dtype(), DType::f32);
  EXPECT_TRUE(net.head->weight.requires_grad());
  EXPECT_EQ(net.head->weight.to_vector<float>(), (std::vector<float>{601, 602, 603, 604, 605, 606}));
}

TEST(Module, StrictLoadListsEveryProblemAndLoadsNothing) {
  Net net;
  StateDict dict = numbered_state(net);
  dict.erase(dict.begin() + 2);                             // block.0.weight missing
  dict.emplace_back("extra.bias", Tensor::zeros({5}));      // unexpected
  for (auto& [n, t] : dict)
    if (n == "head.weight") t = Tensor::zeros({3, 2});      // wrong shape
  expect_error([&] { net.load_state_dict(dict); },
               {"load_state_dict (strict)", "3 problem(s)", "missing key 'block.0.weight': expected [2,3]",
                "unexpected key 'extra.bias'", "given [5]", "shape mismatch for 'head.weight': expected [2,3], given [3,2]"});
  EXPECT_EQ(net.scale.item(), 1.0);  // nothing was loaded
  EXPECT_EQ(net.block->second->weight.to_vector<float>(), std::vector<float>(6, 0.f));
}

TEST(Module, NonStrictLoadReportsWhatItSkipped) {
  Net net;
  StateDict dict = numbered_state(net);
  dict.erase(dict.begin() + 2);
  dict.emplace_back("extra.bias", Tensor::zeros({5}));
  for (auto& [n, t] : dict)
    if (n == "head.weight") t = Tensor::zeros({3, 2});
  LoadReport r = net.load_state_dict(dict, false);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.missing, (std::vector<std::string>{"block.0.weight"}));
  EXPECT_EQ(r.unexpected, (std::vector<std::string>{"extra.bias"}));
  ASSERT_EQ(r.shape_mismatch.size(), 1u);
  EXPECT_EQ(r.shape_mismatch[0].name, "head.weight");
  EXPECT_EQ(r.shape_mismatch[0].expected, (Shape{2, 3}));
  EXPECT_EQ(r.shape_mismatch[0].given, (Shape{3, 2}));
  EXPECT_NE(r.describe().find("missing key 'block.0.weight'"), std::string::npos);
  // What matched was loaded; the rest kept its values.
  EXPECT_EQ(net.scale.item(), 1.0);
  EXPECT_EQ(net.block->second->weight.to_vector<float>(), (std::vector<float>{401, 402, 403, 404, 405, 406}));
  EXPECT_EQ(net.block->first->weight.to_vector<float>(), std::vector<float>(6, 0.f));
  EXPECT_EQ(net.head->weight.to_vector<float>(), std::vector<float>(6, 0.f));
  // A duplicate key is malformed input either way.
  dict.emplace_back("scale", Tensor::zeros({1}));
  expect_error([&] { net.load_state_dict(dict, false); }, {"'scale'", "twice"});
}

TEST(Module, TrainEvalPropagates) {
  Net net;
  EXPECT_TRUE(net.is_training());
  net.eval();
  EXPECT_FALSE(net.is_training());
  EXPECT_FALSE(net.block->is_training());
  EXPECT_FALSE(net.block->second->is_training());
  net.block->train();
  EXPECT_FALSE(net.is_training());
  EXPECT_TRUE(net.block->first->is_training());
  net.train(true);
  EXPECT_TRUE(net.head->is_training());
}

TEST(Module, ZeroGradAndRequiresGrad) {
  Net net;
  Tensor loss = sum(net.head->weight * 3.0) + sum(net.scale);
  loss.backward();
  ASSERT_TRUE(net.head->weight.grad().defined());
  EXPECT_EQ(net.head->weight.grad().to_vector<float>(), std::vector<float>(6, 3.f));
  net.zero_grad();
  for (const auto& p : net.parameters()) EXPECT_FALSE(p.grad().defined());
  net.requires_grad_(false);
  for (const auto& p : net.parameters()) EXPECT_FALSE(p.requires_grad());
}

}  // namespace
}  // namespace hf
