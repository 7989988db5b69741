// The FID Inception-v3 (spec §9.1; pytorch-fid's InceptionV3 with use_fid_inception, resize_input and
// normalize_input): torchvision's Inception3 trunk with the FID mixed blocks, 1,008 classes, no aux logits, the
// pool3 features (2048-D) as output. Parameter names are torchvision's ("Mixed_6e.branch7x7dbl_4.bn.running_var"),
// so pytorch-fid's weight file, converted by scripts/convert_weights.py --kind fid-inception, loads unchanged.
// Inference only.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "framework/nn/module.h"
#include "models/inception/basic_conv2d.h"
#include "models/inception/inception_blocks.h"

namespace hf::inception {

inline constexpr const char* kModelType = "fid_inception";
inline constexpr int64_t kFeatureDim = 2048;
inline constexpr int64_t kInputSize = 299;
inline constexpr int64_t kClasses = 1008;

// The classifier head of the weight file (fc.weight [1008, 2048], fc.bias): loaded with the rest, unused by FID.
class Classifier : public Module {
 public:
  explicit Classifier(DType dtype);
  Tensor weight, bias;
};

class FidInception : public Module {
 public:
  explicit FidInception(DType dtype = DType::f32);

  // images [N, 3, H, W] with values in [0, 1] -> pool3 features [N, 2048]: a bilinear resize to 299x299
  // (align_corners false, no antialias), 2x - 1, the trunk, the global average pool. No gradients are recorded.
  Tensor features(const Tensor& images) const;
  // x [N, 3, S, S] already in [-1, 1] (S >= 75) -> [N, 2048]: the trunk and the pool, no resize.
  Tensor trunk(const Tensor& x) const;

  std::shared_ptr<BasicConv2d> Conv2d_1a_3x3, Conv2d_2a_3x3, Conv2d_2b_3x3, Conv2d_3b_1x1, Conv2d_4a_3x3;
  std::shared_ptr<InceptionA> Mixed_5b, Mixed_5c, Mixed_5d;
  std::shared_ptr<InceptionB> Mixed_6a;
  std::shared_ptr<InceptionC> Mixed_6b, Mixed_6c, Mixed_6d, Mixed_6e;
  std::shared_ptr<InceptionD> Mixed_7a;
  std::shared_ptr<InceptionE> Mixed_7b, Mixed_7c;
  std::shared_ptr<Classifier> fc;
};

// A network ready for features, with what every score must record about it.
struct LoadedInception {
  std::shared_ptr<FidInception> net;
  std::string source;         // the weight file, or "random-inception seed S"
  bool comparable = false;    // false for random weights: such numbers are not comparable to published FID
  std::string params_sha256;  // of the parameters, as `info` prints it for a checkpoint
};

// The converted pytorch-fid weights (model type fid_inception); errors name the file and the tensor at fault.
LoadedInception load_fid_inception(const std::filesystem::path& file);
// Deterministic random weights (random_weights.h), for runs without the real weights.
LoadedInception random_fid_inception(uint64_t seed);

}  // namespace hf::inception
