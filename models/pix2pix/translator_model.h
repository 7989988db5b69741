// A translator as its stage trains and stores it (paper §3.3-3.4: G_A, G_C, G_Es, G_En): one Module with the
// children G (the generator) and D (SPADE's multi-scale discriminator), and what inference needs without the
// dataset as buffers (the checkpoint format holds tensors):
//   G.*, D.*                        the networks' parameters and buffers (running statistics, spectral u and v)
//   arch.G.<unet option>            the U-Net's options (OptionList record); arch.D.<option> the discriminator's
//   task.{stage,inputs,target}      UTF-8 bytes: the stage name, the input maps in channel order joined by '\n' (the
//                                   constant alpha plane is "alpha"), the target map
//   task.{in_channels,out_channels,res,patch}   int64 [1]
//   task.{input_offset,input_scale} float64 [in]; task.{target_offset,target_scale} float64 [out]: network value =
//                                   (map value - offset) / scale, per channel
//   task.texel_cm                   float64 [1]: the dataset's texel length at res (G_En's normals need it)
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "framework/io/checkpoint/checkpoint.h"
#include "framework/nn/module.h"
#include "models/pix2pix/patch_discriminator.h"
#include "models/pix2pix/unet.h"

namespace hf::pix2pix {

inline constexpr const char* kTranslatorModelType = "unet";

// What a translator maps from and to, and how map values become network values.
struct TranslatorTask {
  std::string stage;                // skin_tone, reflectance, specular, displacement
  std::vector<std::string> inputs;  // the maps concatenated in channel order ("alpha": the constant plane)
  std::string target;
  int64_t in_channels = 0, out_channels = 0;
  int64_t res = 0;    // the map resolution trained on
  int64_t patch = 0;  // the training crop (res: whole maps)
  std::vector<double> input_offset, input_scale, target_offset, target_scale;
  double texel_cm = 0;

  // (x - offset) / scale per channel of x [N, C, H, W] (C = in_channels or out_channels).
  Tensor encode_input(const Tensor& x) const;
  Tensor encode_target(const Tensor& y) const;
  // The inverse of encode_target: network output -> map values.
  Tensor decode_target(const Tensor& y) const;
};

// The architecture record of G, stored as buffers arch.G.* (an OptionList's record()).
using ArchRecord = std::vector<std::pair<std::string, Tensor>>;

class TranslatorModel : public Module {
 public:
  // Generic over the generator (the U-Net here, RRDBNet for super-resolution): G is registered as the child "G",
  // its `g_arch` as arch.G.*; D sees concat(input, output) (in + out channels).
  TranslatorModel(const TranslatorTask& task, std::shared_ptr<ImageTranslator> g, const ArchRecord& g_arch,
                  const PatchDiscriminatorOptions& d, Generator& gen, DType dtype = DType::f32);
  // The U-Net translator of `task` (model type unet).
  static std::shared_ptr<TranslatorModel> unet(const TranslatorTask& task, const UnetOptions& g,
                                               const PatchDiscriminatorOptions& d, Generator& gen,
                                               DType dtype = DType::f32);

  ImageTranslator& G() const { return *g_; }
  MultiscaleDiscriminator& D() const { return *d_; }
  const TranslatorTask& task() const { return task_; }
  // Map values in (the task's inputs, concatenated) -> map values out, G in eval mode, no graph. Inputs smaller
  // than the trained resolution are first brought to it by at_trained_resolution, so the output is at least that.
  Tensor translate(const Tensor& inputs) const;
  // Inputs [N, C, H, W] whose larger side is below task().res resized bilinearly (align_corners false) so that it
  // equals res, the aspect kept (the paper's G_C: G's 256^2 maps upsampled to its 512^2); others unchanged (a
  // fully convolutional G runs at any larger size).
  Tensor at_trained_resolution(const Tensor& inputs) const;
  // translate() without the resampling: the network on the maps as they are (tiles of a larger map, for one).
  Tensor translate_as_is(const Tensor& inputs) const;

 private:
  TranslatorTask task_;
  std::shared_ptr<ImageTranslator> g_;
  std::shared_ptr<MultiscaleDiscriminator> d_;
};

// A trained translator read back from its checkpoint: the model rebuilt from the stored task and options, every
// parameter and buffer loaded, G in eval mode. Errors name the file (another model type, a missing buffer).
struct LoadedTranslator {
  io::Checkpoint checkpoint;
  std::shared_ptr<TranslatorModel> model;
};
LoadedTranslator load_translator(const std::filesystem::path& file);

}  // namespace hf::pix2pix
