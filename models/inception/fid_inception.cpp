#include "models/inception/fid_inception.h"

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/nn/check_shape.h"
#include "framework/ops/arith.h"
#include "framework/ops/pool.h"
#include "framework/ops/reduce.h"
#include "framework/ops/resample.h"
#include "models/inception/random_weights.h"

namespace hf::inception {

Classifier::Classifier(DType dt) {
  weight = register_parameter("weight", Tensor::zeros({kClasses, kFeatureDim}, dt));
  bias = register_parameter("bias", Tensor::zeros({kClasses}, dt));
}

FidInception::FidInception(DType dt) {
  auto basic = [&](const char* name, int64_t in, int64_t out, int64_t k, int64_t stride, int64_t pad) {
    return register_module(name, std::make_shared<BasicConv2d>(in, out, k, stride, pad, dt));
  };
  // torchvision's registration order, so state_dict() lists the tensors as torch does.
  Conv2d_1a_3x3 = basic("Conv2d_1a_3x3", 3, 32, 3, 2, 0);
  Conv2d_2a_3x3 = basic("Conv2d_2a_3x3", 32, 32, 3, 1, 0);
  Conv2d_2b_3x3 = basic("Conv2d_2b_3x3", 32, 64, 3, 1, 1);
  Conv2d_3b_1x1 = basic("Conv2d_3b_1x1", 64, 80, 1, 1, 0);
  Conv2d_4a_3x3 = basic("Conv2d_4a_3x3", 80, 192, 3, 1, 0);
  Mixed_5b = register_module("Mixed_5b", std::make_shared<InceptionA>(192, 32, dt));
  Mixed_5c = register_module("Mixed_5c", std::make_shared<InceptionA>(256, 64, dt));
  Mixed_5d = register_module("Mixed_5d", std::make_shared<InceptionA>(288, 64, dt));
  Mixed_6a = register_module("Mixed_6a", std::make_shared<InceptionB>(288, dt));
  Mixed_6b = register_module("Mixed_6b", std::make_shared<InceptionC>(768, 128, dt));
  Mixed_6c = register_module("Mixed_6c", std::make_shared<InceptionC>(768, 160, dt));
  Mixed_6d = register_module("Mixed_6d", std::make_shared<InceptionC>(768, 160, dt));
  Mixed_6e = register_module("Mixed_6e", std::make_shared<InceptionC>(768, 192, dt));
  Mixed_7a = register_module("Mixed_7a", std::make_shared<InceptionD>(768, dt));
  Mixed_7b = register_module("Mixed_7b", std::make_shared<InceptionE>(1280, InceptionE::Pool::average, dt));
  Mixed_7c = register_module("Mixed_7c", std::make_shared<InceptionE>(2048, InceptionE::Pool::max, dt));
  fc = register_module("fc", std::make_shared<Classifier>(dt));
  eval();
  requires_grad_(false);
}

Tensor FidInception::trunk(const Tensor& input) const {
  check_shape(input, {-1, 3, -1, -1}, "FID Inception input");
  HF_CHECK(input.size(2) >= 75 && input.size(3) >= 75, "FID Inception: input ", input.describe(),
           " is smaller than the 75x75 the trunk needs");
  NoGradGuard ng;
  Tensor x = (*Conv2d_2b_3x3)((*Conv2d_2a_3x3)((*Conv2d_1a_3x3)(input)));
  x = max_pool2d(x, 3, 2);
  x = max_pool2d((*Conv2d_4a_3x3)((*Conv2d_3b_1x1)(x)), 3, 2);
  x = Mixed_6a->forward(Mixed_5d->forward(Mixed_5c->forward(Mixed_5b->forward(x))));
  x = Mixed_6e->forward(Mixed_6d->forward(Mixed_6c->forward(Mixed_6b->forward(x))));
  x = Mixed_7c->forward(Mixed_7b->forward(Mixed_7a->forward(x)));
  return mean(x, {2, 3});  // AdaptiveAvgPool2d((1, 1)), flattened
}

Tensor FidInception::features(const Tensor& images) const {
  check_shape(images, {-1, 3, -1, -1}, "FID Inception images");
  NoGradGuard ng;
  const Tensor x = resize_bilinear(images, kInputSize, kInputSize);
  return trunk(add(mul(x, 2.0), -1.0));  // [0, 1] -> [-1, 1]
}

LoadedInception load_fid_inception(const std::filesystem::path& file) {
  const io::Checkpoint ck = io::load_checkpoint(file);
  HF_CHECK(ck.model_type == kModelType, "checkpoint ", file.string(), " holds a '", ck.model_type,
           "' model, not the FID Inception (model type ", kModelType,
           "; scripts/convert_weights.py --kind fid-inception makes one from pytorch-fid's weights)");
  LoadedInception out;
  out.net = std::make_shared<FidInception>();
  io::restore_module(file, "model", ck.model, *out.net);
  out.net->eval();
  out.source = file.string();
  out.comparable = true;
  out.params_sha256 = io::tensors_sha256(ck.model.parameters);
  return out;
}

LoadedInception random_fid_inception(uint64_t seed) {
  LoadedInception out;
  out.net = std::make_shared<FidInception>();
  fill_random_weights(*out.net, seed);
  out.source = "random-inception seed " + std::to_string(seed);
  out.comparable = false;
  out.params_sha256 = io::tensors_sha256(out.net->named_parameters());
  return out;
}

}  // namespace hf::inception
