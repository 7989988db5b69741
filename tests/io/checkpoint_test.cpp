// Checkpoints: every part round-trips bit-exactly; mismatched names and shapes, truncated and garbage files
// fail with messages naming the file and the tensor; the parameter hash is SHA-256 over sorted raw bytes.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "framework/core/error.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/checkpoint/describe.h"
#include "framework/nn/mlp.h"
#include "framework/ops/activation.h"
#include "framework/ops/arith.h"
#include "framework/ops/reduce.h"
#include "framework/optim/adam.h"
#include "tests/support/temp_dir.h"

namespace hf {
namespace {

namespace fs = std::filesystem;

class CheckpointTest : public test::TempDirTest {};

// A module with float32 parameters, a float64 and an int64 buffer and a scalar buffer.
class Net : public Module {
 public:
  Net(int64_t hidden, Generator& gen) {
    mlp = register_module("mlp", std::make_shared<MLP>(std::vector<int64_t>{2, hidden, 1}, &hf::tanh, gen));
    stats = register_buffer("running_mean", Tensor::from_values({0.25, -1.5, 3.0}, {3}, DType::f64));
    count = register_buffer("count", Tensor::from_vector<int64_t>({7, -9}, {2}));
    scale = register_buffer("scale", Tensor::scalar(0.5));
  }
  std::shared_ptr<MLP> mlp;
  Tensor stats, count, scale;
};

void expect_same(const NamedTensors& a, const NamedTensors& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].first, b[i].first);
    EXPECT_EQ(a[i].second.dtype(), b[i].second.dtype()) << a[i].first;
    EXPECT_EQ(a[i].second.shape(), b[i].second.shape()) << a[i].first;
    EXPECT_EQ(io::tensors_sha256({a[i]}), io::tensors_sha256({b[i]})) << a[i].first;
  }
}

void expect_message(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no hf::Error thrown";
  } catch (const Error& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << "'" << p << "' not in: " << e.what();
  }
}

// A trained net, its Adam state, an EMA copy and every other part filled in.
io::Checkpoint make_checkpoint(Net& net, Adam& adam, Net& ema) {
  Tensor x = Tensor::from_values({0.1, 0.2, -0.3, 0.4}, {2, 2});
  for (int i = 0; i < 3; ++i) {
    adam.zero_grad();
    Tensor y = net.mlp->forward(x);
    mean(y * y).backward();
    adam.step();
  }
  Generator g1(3, 4), g2(5, 6);
  g1.normal();  // leaves a cached spare
  io::Checkpoint ck;
  ck.model_type = "test-net";
  ck.config_yaml = "train:\n  steps: 3\n  batch: 2\n";
  ck.git_revision = "0123456789abcdef0123456789abcdef01234567";
  ck.step = 3;
  ck.images_seen = 6;
  ck.epoch = 1;
  ck.elapsed_s = 1.25;
  ck.model = io::module_state(net);
  ck.ema = io::module_state(ema);
  ck.optimizers = {{"adam", adam.state()}};
  ck.rngs = {{"init", g1.state()}, {"data", g2.state()}};
  ck.data_cursor.tensors = {{"order", Tensor::from_vector<int64_t>({2, 0, 1}, {3})}};
  ck.data_cursor.counters = {{"position", 2}, {"epoch", 1}};
  ck.data_cursor.scalars = {{"temperature", 0.125}};
  return ck;
}

TEST_F(CheckpointTest, RoundTripOfEveryPart) {
  Generator gen(1);
  Net net(4, gen), ema(4, gen);
  Adam adam(net.parameters());
  io::Checkpoint ck = make_checkpoint(net, adam, ema);
  const fs::path file = dir_ / "a.h5";
  io::save_checkpoint(file, ck);
  EXPECT_TRUE(io::is_checkpoint_file(file));
  io::Checkpoint back = io::load_checkpoint(file);
  EXPECT_EQ(back.format_version, io::kCheckpointFormatVersion);
  EXPECT_EQ(back.model_type, "test-net");
  EXPECT_EQ(back.config_yaml, ck.config_yaml);
  EXPECT_EQ(back.git_revision, ck.git_revision);
  EXPECT_EQ(back.step, 3);
  EXPECT_EQ(back.images_seen, 6);
  EXPECT_EQ(back.epoch, 1);
  EXPECT_EQ(back.elapsed_s, 1.25);
  expect_same(back.model.parameters, ck.model.parameters);  // state_dict order kept
  expect_same(back.model.buffers, ck.model.buffers);
  EXPECT_EQ(back.model.buffers[1].second.dtype(), DType::i64);
  EXPECT_EQ(back.model.buffers[2].second.dim(), 0);
  expect_same(back.ema.parameters, ck.ema.parameters);
  ASSERT_EQ(back.optimizers.size(), 1u);
  EXPECT_EQ(back.optimizers[0].first, "adam");
  expect_same(back.optimizers[0].second.tensors, ck.optimizers[0].second.tensors);
  EXPECT_EQ(back.optimizers[0].second.counters, ck.optimizers[0].second.counters);
  EXPECT_EQ(back.optimizers[0].second.scalars, ck.optimizers[0].second.scalars);
  ASSERT_EQ(back.rngs.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.rngs[i].first, ck.rngs[i].first);
    EXPECT_EQ(back.rngs[i].second.state, ck.rngs[i].second.state);
    EXPECT_EQ(back.rngs[i].second.inc, ck.rngs[i].second.inc);
    EXPECT_EQ(back.rngs[i].second.has_spare, ck.rngs[i].second.has_spare);
    EXPECT_EQ(back.rngs[i].second.spare, ck.rngs[i].second.spare);
  }
  EXPECT_TRUE(back.rngs[0].second.has_spare);
  expect_same(back.data_cursor.tensors, ck.data_cursor.tensors);
  EXPECT_EQ(back.data_cursor.counters, ck.data_cursor.counters);
  EXPECT_EQ(back.data_cursor.scalars, ck.data_cursor.scalars);

  // Restoring into fresh objects gives the same parameters, optimiser state and streams.
  Generator other(99);
  Net net2(4, other);
  Adam adam2(net2.parameters());
  io::restore_module(file, "model", back.model, net2);
  io::restore_optimizer(file, back, "adam", adam2);
  EXPECT_EQ(io::tensors_sha256(net2.named_parameters()), io::tensors_sha256(net.named_parameters()));
  EXPECT_EQ(io::tensors_sha256(adam2.state().tensors), io::tensors_sha256(adam.state().tensors));
  Generator g(0);
  g.set_state(io::stored_rng(file, back, "data"));
  Generator ref(5, 6);
  EXPECT_EQ(g.next_u64(), ref.next_u64());
  // No temp file is left next to it.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1);
}

TEST_F(CheckpointTest, EmptyPartsAndOverwrite) {
  io::Checkpoint ck;  // no model, no optimisers, empty strings
  const fs::path file = dir_ / "empty.h5";
  io::save_checkpoint(file, ck);
  io::Checkpoint back = io::load_checkpoint(file);
  EXPECT_TRUE(back.model.empty());
  EXPECT_TRUE(back.ema.empty());
  EXPECT_EQ(back.config_yaml, "");
  ck.step = 42;
  io::save_checkpoint(file, ck);  // replaces it
  EXPECT_EQ(io::load_checkpoint(file).step, 42);
}

TEST_F(CheckpointTest, MismatchedNamesAndShapesNameTheTensor) {
  Generator gen(1);
  Net net(4, gen), ema(4, gen);
  Adam adam(net.parameters());
  const fs::path file = dir_ / "m.h5";
  io::save_checkpoint(file, make_checkpoint(net, adam, ema));
  io::Checkpoint ck = io::load_checkpoint(file);

  Net wider(5, gen);  // every mlp tensor has another shape
  expect_message([&] { io::restore_module(file, "model", ck.model, wider); },
                 {file.string(), "model", "parameter 'mlp.layers.0.weight' is float32[4,2] in the file, float32[5,2] in the model"});
  MLP plain({2, 4, 1}, &hf::tanh, gen);  // no "mlp." prefix, no buffers
  expect_message([&] { io::restore_module(file, "model", ck.model, plain); },
                 {file.string(), "missing parameter 'layers.0.weight'", "unexpected parameter 'mlp.layers.0.weight'",
                  "unexpected buffer 'running_mean'"});
  // Nothing was loaded by the failed attempt.
  Generator g2(1);
  Net fresh(4, g2);
  const std::string before = io::tensors_sha256(fresh.named_parameters());
  io::ModuleState bad = ck.model;
  bad.buffers.pop_back();
  expect_message([&] { io::restore_module(file, "ema", bad, fresh); }, {"missing buffer 'scale'", "ema"});
  EXPECT_EQ(io::tensors_sha256(fresh.named_parameters()), before);

  Adam wrong(wider.parameters());
  expect_message([&] { io::restore_optimizer(file, ck, "adam", wrong, {"mlp.layers.0.weight"}); },
                 {file.string(), "optimiser 'adam'", "'0.exp_avg' (mlp.layers.0.weight)"});
  expect_message([&] { io::restore_optimizer(file, ck, "sgd", adam); }, {file.string(), "no optimiser state 'sgd'", "adam"});
  expect_message([&] { io::stored_rng(file, ck, "noise"); }, {file.string(), "no random stream 'noise'", "init, data"});
}

TEST_F(CheckpointTest, TruncatedGarbageAndMissingFilesNameTheFile) {
  Generator gen(1);
  Net net(4, gen), ema(4, gen);
  Adam adam(net.parameters());
  const fs::path good = dir_ / "good.h5";
  io::save_checkpoint(good, make_checkpoint(net, adam, ema));
  const auto size = fs::file_size(good);
  for (double frac : {0.5, 0.9, 0.02}) {
    const fs::path cut = dir_ / ("cut-" + std::to_string(frac) + ".h5");
    fs::copy_file(good, cut);
    fs::resize_file(cut, static_cast<uintmax_t>(static_cast<double>(size) * frac));
    expect_message([&] { io::load_checkpoint(cut); }, {"checkpoint " + cut.string()});
  }
  const fs::path garbage = dir_ / "garbage.h5";
  {
    std::ofstream os(garbage, std::ios::binary);
    for (int i = 0; i < 4096; ++i) os.put(static_cast<char>((i * 7919) & 0xff));
  }
  expect_message([&] { io::load_checkpoint(garbage); }, {"checkpoint " + garbage.string(), "not an HDF5 file"});
  EXPECT_FALSE(io::is_checkpoint_file(garbage));
  expect_message([&] { io::load_checkpoint(dir_ / "absent.h5"); }, {"absent.h5", "no such file"});
  expect_message([&] { io::load_checkpoint(dir_); }, {"not a regular file"});
  // Saving into an unwritable place fails naming the file and leaves nothing behind.
  expect_message([&] { io::save_checkpoint(garbage / "x.h5", io::Checkpoint{}); }, {"x.h5"});
}

TEST_F(CheckpointTest, ATempFileLeftByAKillDoesNotTouchTheCheckpoint) {
  io::Checkpoint ck;
  ck.step = 5;
  const fs::path file = dir_ / "latest.h5";
  io::save_checkpoint(file, ck);
  // What a kill in the middle of the next save leaves: a partial hidden temp file beside it.
  {
    std::ofstream os(dir_ / ".latest.h5.tmp.12345", std::ios::binary);
    os << "\x89HDF\r\n\x1a\n partial";
  }
  EXPECT_EQ(io::load_checkpoint(file).step, 5);
  ck.step = 6;
  io::save_checkpoint(file, ck);
  EXPECT_EQ(io::load_checkpoint(file).step, 6);
}

TEST(CheckpointHash, Sha256OverSortedRawBytes) {
  EXPECT_EQ(io::tensors_sha256({}), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  Tensor a = Tensor::from_values({1.0, 2.0}, {2});                 // float32 bytes 00 00 80 3f 00 00 00 40
  Tensor b = Tensor::from_values({3.0}, {1}, DType::f64);
  const std::string expected = "389de66ca049ba4d34a093b385f487e2d4e5e23be1cd89852d8fec9eeb4f683c";
  EXPECT_EQ(io::tensors_sha256({{"a", a}, {"b", b}}), expected);
  EXPECT_EQ(io::tensors_sha256({{"b", b}, {"a", a}}), expected);  // name order, not list order
  // A strided view hashes its values, row-major.
  Tensor m = Tensor::from_values({1.0, 3.0, 2.0, 4.0}, {2, 2});
  Tensor t = Tensor::make_view(m.storage(), 0, {2, 2}, {1, 2}, DType::f32);  // the transpose: 1 2 3 4
  EXPECT_EQ(io::tensors_sha256({{"t", t}}), io::tensors_sha256({{"t", Tensor::from_values({1.0, 2.0, 3.0, 4.0}, {2, 2})}}));
}

TEST_F(CheckpointTest, DescribeListsEveryTensorAndTheHash) {
  Generator gen(1);
  Net net(4, gen), ema(4, gen);
  Adam adam(net.parameters());
  const fs::path file = dir_ / "d.h5";
  io::save_checkpoint(file, make_checkpoint(net, adam, ema));
  nlohmann::json d = io::describe_checkpoint(file);
  EXPECT_EQ(d["step"], 3);
  EXPECT_EQ(d["model_type"], "test-net");
  EXPECT_EQ(d["params_sha256"], io::tensors_sha256(net.named_parameters()));
  EXPECT_EQ(d["tensors"]["model/parameters/mlp.layers.0.weight"], nlohmann::json::array({4, 2}));
  EXPECT_EQ(d["tensors"]["model/buffers/scale"], nlohmann::json::array());
  EXPECT_EQ(d["tensors"]["optimizers/adam/tensors/0.exp_avg_sq"], nlohmann::json::array({4, 2}));
  EXPECT_EQ(d["tensors"]["ema/parameters/mlp.layers.1.bias"], nlohmann::json::array({1}));
  EXPECT_EQ(d["tensors"]["data/tensors/order"], nlohmann::json::array({3}));
  EXPECT_EQ(d["dtypes"]["model/buffers/count"], "int64");
  EXPECT_EQ(d["optimizers"]["adam"]["counters"]["0.step"], 3);
  const std::string text = io::format_checkpoint_description(d);
  EXPECT_NE(text.find("params_sha256 " + d["params_sha256"].get<std::string>()), std::string::npos);
  EXPECT_NE(text.find("model/parameters/mlp.layers.0.weight  float32[4,2]"), std::string::npos);
}

}  // namespace
}  // namespace hf
