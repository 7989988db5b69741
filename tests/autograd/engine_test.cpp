#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "framework/autograd/node.h"
#include "framework/core/threads.h"
#include "framework/ops/ops.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;

// Restores the pool size when a test changes it.
struct ThreadsGuard {
  int saved = num_threads();
  ~ThreadsGuard() { set_num_threads(saved); }
};

TEST(Engine, BackwardOnScalar) {
  Tensor x = Tensor::from_values({1, 2, 3}, {3}, DType::f64).set_requires_grad();
  Tensor y = sum(x * x * 3.0);
  ASSERT_TRUE(y.requires_grad());
  ASSERT_TRUE(x.is_leaf());
  ASSERT_FALSE(y.is_leaf());
  y.backward();
  EXPECT_EQ(x.grad().to_vector<double>(), (std::vector<double>{6, 12, 18}));
}

TEST(Engine, SecondDerivativeByCallingGradTwice) {
  Tensor x = Tensor::from_values({0.5, -2, 3}, {3}, DType::f64).set_requires_grad();
  Tensor y = sum(x * x * x);
  Tensor g = grad({y}, {x}, {}, /*create_graph=*/true)[0];
  EXPECT_EQ(g.to_vector<double>(), (std::vector<double>{0.75, 12, 27}));  // 3x^2
  ASSERT_TRUE(g.requires_grad());
  Tensor g2 = grad({sum(g)}, {x})[0];
  EXPECT_EQ(g2.to_vector<double>(), (std::vector<double>{3, -12, 18}));  // 6x
  EXPECT_FALSE(x.grad().defined());  // grad() returns, it does not accumulate
}

TEST(Engine, AccumulatesAcrossBackwardCalls) {
  Tensor x = Tensor::from_values({1, -2}, {2}, DType::f64).set_requires_grad();
  sum(x * 2.0).backward();
  sum(x * x).backward();
  EXPECT_EQ(x.grad().to_vector<double>(), (std::vector<double>{4, -2}));  // 2 + 2x
  // A shared leaf used twice in one graph gets both contributions.
  Tensor z = Tensor::from_values({3}, {1}, DType::f64).set_requires_grad();
  sum(z * z + z).backward();
  EXPECT_EQ(z.grad().to_vector<double>(), (std::vector<double>{7}));
}

TEST(Engine, CreateGraphBackwardDoesNotAliasGradOutput) {
  Tensor x = Tensor::from_values({1, 2}, {2}, DType::f64).set_requires_grad();
  Tensor c = Tensor::from_values({3, 4}, {2}, DType::f64);
  Tensor go = Tensor::from_values({10, 20}, {2}, DType::f64);
  (x * x + c).backward(go, /*retain_graph=*/false, /*create_graph=*/true);
  Tensor g = x.grad();
  EXPECT_EQ(g.to_vector<double>(), (std::vector<double>{20, 80}));  // 2 x go
  EXPECT_TRUE(g.requires_grad());  // differentiable under create_graph
  EXPECT_EQ(grad({sum(g)}, {x})[0].to_vector<double>(), (std::vector<double>{20, 40}));
  // A later plain backward accumulates into .grad without touching the caller's tensors.
  Tensor y = Tensor::from_values({1}, {1}, DType::f64).set_requires_grad();
  Tensor go2 = Tensor::from_values({5}, {1}, DType::f64);
  (y + Tensor::from_values({1}, {1}, DType::f64)).backward(go2, false, true);
  sum(y * 2.0).backward();
  EXPECT_EQ(go2.to_vector<double>(), (std::vector<double>{5}));
  EXPECT_EQ(y.grad().to_vector<double>(), (std::vector<double>{7}));
  // Break the leaf -> .grad -> graph -> leaf cycle that create_graph leaves behind.
  x.set_grad(Tensor());
  y.set_grad(Tensor());
}

TEST(Engine, NoGradScopeRecordsNothing) {
  Tensor x = Tensor::ones({2}, DType::f64).set_requires_grad();
  Tensor y;
  {
    NoGradGuard guard;
    EXPECT_FALSE(GradMode::enabled());
    y = x * 2.0 + x;
  }
  EXPECT_TRUE(GradMode::enabled());
  EXPECT_FALSE(y.requires_grad());
  EXPECT_EQ(y.grad_fn(), nullptr);
  expect_error([&] { sum(y).backward(); }, {"backward", "does not require grad"});
}

TEST(Engine, DetachCutsTheGraph) {
  Tensor x = Tensor::from_values({1, 2}, {2}, DType::f64).set_requires_grad();
  Tensor d = (x * 2.0).detach();
  EXPECT_FALSE(d.requires_grad());
  sum(d * x).backward();
  EXPECT_EQ(x.grad().to_vector<double>(), (std::vector<double>{2, 4}));  // d, not 4x
}

TEST(Engine, GraphIsFreedAfterBackward) {
  Tensor a = Tensor::from_values({1, 2, 3}, {3}, DType::f64).set_requires_grad();
  Tensor b = Tensor::from_values({4, 5, 6}, {3}, DType::f64).set_requires_grad();
  Tensor y = sum(a * b);
  y.backward();
  expect_error([&] { y.backward(); }, {"mul", "float64[3]", "retain_graph"});
}

TEST(Engine, RetainGraphAllowsSecondBackward) {
  Tensor a = Tensor::from_values({1, 2, 3}, {3}, DType::f64).set_requires_grad();
  Tensor b = Tensor::from_values({4, 5, 6}, {3}, DType::f64).set_requires_grad();
  Tensor y = sum(a * b);
  y.backward(Tensor(), /*retain_graph=*/true);
  y.backward();
  EXPECT_EQ(a.grad().to_vector<double>(), (std::vector<double>{8, 10, 12}));
  EXPECT_EQ(b.grad().to_vector<double>(), (std::vector<double>{2, 4, 6}));
}

TEST(Engine, InPlaceChangeOfSavedTensorIsDetected) {
  Tensor x = Tensor::from_values({1, 2}, {2}, DType::f64).set_requires_grad();
  Tensor w = Tensor::from_values({3, 4}, {2}, DType::f64);  // a leaf not requiring grad
  Tensor y = sum(x * w);
  w.add_(Tensor::ones({2}, DType::f64));
  expect_error([&] { y.backward(); }, {"mul", "float64[2]", "modified in place"});

  Tensor x2 = Tensor::from_values({1, 2}, {2}, DType::f64).set_requires_grad();
  Tensor w2 = Tensor::from_values({3, 4}, {2}, DType::f64);
  Tensor y2 = sum(x2 * w2);
  {
    NoGradGuard guard;
    w2.fill_(0.0);
  }
  expect_error([&] { y2.backward(); }, {"mul", "modified in place"});
}

TEST(Engine, InPlaceOnTensorRequiringGradIsRefused) {
  Tensor x = Tensor::ones({2}, DType::f64).set_requires_grad();
  expect_error([&] { x.add_(Tensor::ones({2}, DType::f64)); }, {"add_", "float64[2]", "requires grad"});
  NoGradGuard guard;
  x.add_(Tensor::ones({2}, DType::f64));  // allowed without grad (optimiser step)
  EXPECT_EQ(x.to_vector<double>(), (std::vector<double>{2, 2}));
}

TEST(Engine, NonScalarBackwardNeedsGradOutput) {
  Tensor x = Tensor::ones({2, 3}, DType::f64).set_requires_grad();
  Tensor y = x * x;
  expect_error([&] { y.backward(); }, {"backward", "float64[2,3]", "mul"});
  y.backward(Tensor::full({2, 3}, 0.5, DType::f64));
  EXPECT_EQ(x.grad().to_vector<double>(), std::vector<double>(6, 1.0));
  Tensor y2 = x * 3.0;
  expect_error([&] { y2.backward(Tensor::ones({3}, DType::f64)); }, {"backward", "float64[3]", "float64[2,3]"});
  expect_error([&] { grad({x * x}, {x}); }, {"grad", "float64[2,3]", "mul"});
}

TEST(Engine, GradInputsThatDoNotRequireGradOrAreUnused) {
  Tensor x = Tensor::from_values({1, 2}, {2}, DType::f64).set_requires_grad();
  Tensor c = Tensor::from_values({3, 4}, {2}, DType::f64);
  Tensor unused = Tensor::zeros({3}, DType::f64).set_requires_grad();
  expect_error([&] { grad({sum(x * c)}, {c}); }, {"grad", "input 0", "float64[2]", "does not require grad"});
  expect_error([&] { grad({sum(x * c)}, {x, unused}); }, {"grad", "input 1", "float64[3]", "allow_unused"});
  Tensors g = grad({sum(x * c)}, {x, unused}, {}, false, std::nullopt, /*allow_unused=*/true);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0].to_vector<double>(), (std::vector<double>{3, 4}));
  EXPECT_FALSE(g[1].defined());
  // Gradient with respect to an intermediate tensor.
  Tensor h = x * x;
  Tensor gh = grad({sum(h * c)}, {h})[0];
  EXPECT_EQ(gh.to_vector<double>(), (std::vector<double>{3, 4}));
}

TEST(Engine, DeterministicSum) {
  ThreadsGuard restore;
  Generator gen(3);
  Tensor x = Tensor::rand({1000000}, gen);
  set_num_threads(2);
  const float a = sum(x).item(), b = sum(x).item();
  set_num_threads(1);
  const float c = sum(x).item();
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
  Tensor x2 = reshape(x, {1000, 1000});
  set_num_threads(2);
  std::vector<float> r2 = sum(x2, {1}).to_vector<float>();
  set_num_threads(1);
  std::vector<float> r1 = sum(x2, {1}).to_vector<float>();
  EXPECT_EQ(r1, r2);
}

TEST(Engine, DeterministicMatmul) {
  Generator gen(4);
  Tensor a = Tensor::randn({256, 256}, gen), b = Tensor::randn({256, 256}, gen);
  EXPECT_EQ(matmul(a, b).to_vector<float>(), matmul(a, b).to_vector<float>());
  a.set_requires_grad();
  sum(matmul(a, b)).backward();
  std::vector<float> g1 = a.grad().to_vector<float>();
  a.set_grad(Tensor());
  sum(matmul(a, b)).backward();
  EXPECT_EQ(g1, a.grad().to_vector<float>());
  // Row blocks do not depend on the thread count, so neither do the bits.
  ThreadsGuard restore;
  Tensor c = Tensor::randn({300, 256}, gen), d = Tensor::randn({256, 200}, gen);
  set_num_threads(1);
  std::vector<float> one = matmul(c, d).to_vector<float>();
  for (int t : {2, 3, 4}) {
    set_num_threads(t);
    EXPECT_EQ(one, matmul(c, d).to_vector<float>()) << t << " threads";
  }
}

TEST(Engine, NumThreads) {
  ThreadsGuard restore;
  if (const char* env = std::getenv("HEADFORGE_THREADS"); env && std::atoi(env) > 0) {
    EXPECT_EQ(num_threads(), std::atoi(env));
  }
  EXPECT_GE(num_threads(), 1);
  set_num_threads(3);
  EXPECT_EQ(num_threads(), 3);
  set_num_threads(0);
  EXPECT_EQ(num_threads(), 1);
}

// The pool is sized from HEADFORGE_THREADS at start-up: checked in a child run of this binary.
TEST(Engine, NumThreadsFollowsEnvironment) {
  if (std::getenv("HF_ENGINE_TEST_CHILD")) {
    std::printf("child num_threads=%d\n", num_threads());
    return;
  }
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string cmd = "HF_ENGINE_TEST_CHILD=1 HEADFORGE_THREADS=3 '" + self +
                          "' --gtest_filter=Engine.NumThreadsFollowsEnvironment 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, pipe)) out += buf;
  EXPECT_EQ(pclose(pipe), 0) << out;
  EXPECT_NE(out.find("child num_threads=3"), std::string::npos) << out;
}

// D(x) = sum((x W1 + b1)^2 * v); R1 = ||dD/dx||^2 through create_graph, differentiated again in the params.
Tensor r1_penalty(const Tensor& x_in, const Tensor& W1, const Tensor& b1, const Tensor& v) {
  Tensor x = x_in.detach().set_requires_grad(true);
  Tensor h = matmul(x, W1) + b1;
  Tensor D = sum(h * h * v);
  Tensor gx = grad({D}, {x}, {}, /*create_graph=*/true)[0];
  return sum(gx * gx);
}

TEST(Engine, R1PenaltyGradient) {
  Tensor x = test::uniform64({2, 3}, 50, -1, 1, false);
  Tensor W1 = test::uniform64({3, 4}, 51), b1 = test::uniform64({4}, 52), v = test::uniform64({4}, 53);
  // Analytic check of dD/dx = 2 (h * v) W1^T.
  {
    Tensor xr = x.detach().set_requires_grad(true);
    Tensor h = matmul(xr, W1) + b1;
    Tensor gx = grad({sum(h * h * v)}, {xr})[0];
    std::vector<double> want = (matmul(h * v, transpose(W1, 0, 1)) * 2.0).to_vector<double>();
    std::vector<double> got = gx.to_vector<double>();
    for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12);
  }
  // Gradient of R1 in the params, analytic against central differences.
  auto f = [x](const Tensors& p) { return Tensors{r1_penalty(x, p[0], p[1], p[2])}; };
  GradcheckResult r = gradcheck(f, {W1, b1, v});
  EXPECT_TRUE(r.ok) << r.message;
  // The same through backward(): .grad of each param against its own central differences.
  r1_penalty(x, W1, b1, v).backward();
  const double eps = 1e-6;
  Tensors params{W1, b1, v};
  for (size_t pi = 0; pi < params.size(); ++pi) {
    std::vector<double> g = params[pi].grad().to_vector<double>();
    for (int64_t j = 0; j < params[pi].numel(); ++j) {
      auto eval = [&](double d) {
        Tensors q;
        for (const Tensor& t : params) q.push_back(t.contiguous_copy());
        q[pi].data<double>()[j] += d;
        return r1_penalty(x, q[0], q[1], q[2]).item();
      };
      const double num = (eval(eps) - eval(-eps)) / (2 * eps);
      EXPECT_NEAR(g[j], num, 1e-5 + 1e-4 * std::abs(num)) << "param " << pi << " element " << j;
    }
  }
}

}  // namespace
}  // namespace hf
