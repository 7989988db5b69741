// PyTorch parity: every image op against fixtures that scripts/make_torch_fixtures.py computed with torch 1.13 in
// float64 from float32 inputs. Each case runs in float32 (tolerance ~1e-4, our rounding only) and in float64
// (tolerance ~1e-10, the semantics exactly), comparing the forward output, the input gradient and the weight
// gradients for the fixture's upstream gradient gy.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "framework/autograd/engine.h"
#include "framework/autograd/grad_mode.h"
#include "framework/ops/activation.h"
#include "framework/ops/norm.h"
#include "tests/support/fixtures.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_close;
using test::expect_parity;
using test::Fixture;
using test::ParityInputs;

// --- the fixture reader ------------------------------------------------------------------------------------------

using test::expect_error;

std::filesystem::path write_temp(const std::string& name, const std::string& bytes) {
  std::filesystem::path p = std::filesystem::temp_directory_path() / ("hf_fixture_" + name + ".hfx");
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

std::string le(uint64_t v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  return s;
}

// One float64 tensor `name` of shape [2] holding 1.5, -2.
std::string one_tensor(const std::string& name, int n_values = 2) {
  std::string s = le(name.size(), 2) + name + le(1, 1) + le(1, 1) + le(2, 8);
  for (double v : {1.5, -2.0}) {
    if (n_values-- <= 0) break;
    uint64_t bits;
    std::memcpy(&bits, &v, 8);
    s += le(bits, 8);
  }
  return s;
}

TEST(TorchParityFixtures, ReaderParsesTheFormat) {
  std::string bytes = std::string("HFFIXT01") + le(2, 4) + one_tensor("a") + le(3, 2) + "ids" + le(2, 1) + le(0, 1) +
                      le(7, 8);
  Fixture fx = Fixture::load(write_temp("ok", bytes));
  EXPECT_EQ(fx.names(), (std::vector<std::string>{"a", "ids"}));
  EXPECT_EQ(fx.get("a").describe(), "float64[2]");
  EXPECT_EQ(fx.get("a").to_double_vector(), (std::vector<double>{1.5, -2.0}));
  EXPECT_EQ(fx.get("a", DType::f32).dtype(), DType::f32);
  EXPECT_EQ(fx.integer("ids"), 7);
  // The committed fixtures load and hold what the tests expect.
  Fixture conv = Fixture::named("conv2d_basic");
  for (const char* n : {"x", "w", "b", "gy", "y", "gx", "gw", "gb", "stride", "padding", "dilation", "groups"})
    EXPECT_TRUE(conv.has(n)) << n;
}

TEST(TorchParityFixtures, ReaderErrorsNameTheFileAndTensor) {
  const std::string head = std::string("HFFIXT01") + le(1, 4);
  expect_error([&] { Fixture::load(write_temp("magic", "NOTAFIXT" + le(0, 4))); }, {"hf_fixture_magic", "magic"});
  expect_error([&] { Fixture::load(write_temp("trunc", head + one_tensor("xs", 1))); },
               {"hf_fixture_trunc", "tensor 'xs'", "truncated"});
  expect_error([&] { Fixture::load(write_temp("trail", head + one_tensor("a") + "zz")); },
               {"hf_fixture_trail", "2 unexpected bytes"});
  std::string bad_dtype = one_tensor("q");
  bad_dtype[2 + 1] = 9;
  expect_error([&] { Fixture::load(write_temp("dtype", head + bad_dtype)); },
               {"hf_fixture_dtype", "tensor 'q'", "dtype"});
  expect_error([&] { Fixture::load(write_temp("dup", std::string("HFFIXT01") + le(2, 4) + one_tensor("a") +
                                                     one_tensor("a"))); },
               {"tensor 'a'", "twice"});
  Fixture fx = Fixture::load(write_temp("ok2", head + one_tensor("a")));
  expect_error([&] { fx.get("missing"); }, {"hf_fixture_ok2", "no tensor 'missing'", "holds a"});
  expect_error([&] { fx.ints("a"); }, {"tensor 'a'", "not int64"});
  expect_error([&] { Fixture::load("/nonexistent/nothing.hfx"); }, {"/nonexistent/nothing.hfx", "cannot open"});
}

// --- normalisation -----------------------------------------------------------------------------------------------

using NormFn = std::function<Tensor(const ParityInputs&, const Tensor& x)>;

// Runs a norm case in both dtypes and, for 4-D inputs, also on a channels-last copy of x; checks the updated
// running statistics where the fixture has them.
void norm_parity(const Fixture& fx, const NormFn& f) {
  const bool four_d = fx.get("x").dim() == 4;
  test::for_each_float_dtype([&](DType dtype) {
    for (bool cl : {false, true}) {
      if (cl && !four_d) continue;
      const std::string label = cl ? ", channels-last input" : "";
      ParityInputs in = expect_parity(fx, dtype, {"x", "w", "b"}, [&](const ParityInputs& in) {
        return f(in, cl ? test::channels_last(in["x"]) : in["x"]);
      }, {"running_mean", "running_var"}, label);
      if (!fx.has("running_mean_out")) continue;
      const std::string tag = fx.path().stem().string() + " (" + dtype_name(dtype) + label + ")";
      const test::Tolerance tol = test::parity_tolerance(dtype);
      expect_close(tag + " running_mean", in["running_mean"], fx.get("running_mean_out"), tol);
      expect_close(tag + " running_var", in["running_var"], fx.get("running_var_out"), tol);
    }
  });
}

void batch_norm_parity(const std::string& name) {
  Fixture fx = Fixture::named(name);
  const bool training = fx.integer("training") != 0;
  const double momentum = fx.number("momentum"), eps = fx.number("eps");
  norm_parity(fx, [&](const ParityInputs& in, const Tensor& x) {
    return batch_norm(x, in["running_mean"], in["running_var"], in["w"], in["b"], training, momentum, eps);
  });
}

TEST(TorchParityNorm, BatchNormTrainAffine) { batch_norm_parity("batch_norm_train_affine"); }
TEST(TorchParityNorm, BatchNormTrainPlain) { batch_norm_parity("batch_norm_train_plain"); }
TEST(TorchParityNorm, BatchNormEvalAffine) { batch_norm_parity("batch_norm_eval_affine"); }
TEST(TorchParityNorm, BatchNormEvalPlain) { batch_norm_parity("batch_norm_eval_plain"); }
TEST(TorchParityNorm, BatchNormTrain2d) { batch_norm_parity("batch_norm_train_2d"); }

void instance_norm_parity(const std::string& name) {
  Fixture fx = Fixture::named(name);
  const double momentum = fx.number("momentum"), eps = fx.number("eps");
  norm_parity(fx, [&](const ParityInputs& in, const Tensor& x) {
    return instance_norm(x, in["running_mean"], in["running_var"], in["w"], in["b"], true, momentum, eps);
  });
}

TEST(TorchParityNorm, InstanceNormAffine) { instance_norm_parity("instance_norm_affine"); }
TEST(TorchParityNorm, InstanceNormPlain) { instance_norm_parity("instance_norm_plain"); }

}  // namespace
}  // namespace hf
