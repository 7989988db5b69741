// The super-resolution network as stage `superres` trains and stores it (paper §3.5; spec §7): one Module with the
// child G (RRDBNet or SRVGGNetCompact), D (UNetDiscriminatorSN) only with the GAN term, and what inference needs
// without the dataset as buffers:
//   G.*, D.*                  the networks' parameters and buffers (spectral u and v)
//   arch.G.<option>           the generator's options (the rrdbnet or srvgg OptionList record); arch.D.<option>
//   task.maps                 UTF-8 bytes: the maps trained on, joined by '\n' (empty for imported weights)
//   task.map_scale            float64 [maps]: network value = map value / map_scale (1 for [0, 1] maps; the
//                             training split's largest |displacement| in cm for displacement)
//   task.channels, task.res, task.patch   int64 [1]: channels of every map, the high resolution and training crop
//   task.blur                 float64 [1]: the Gaussian sigma of the degradation trained with (0: none)
// The checkpoint's model type (rrdbnet or srvgg) says which G. EMA weights, when a checkpoint has them
// (/ema/parameters/G.*), are what inference uses, as Real-ESRGAN's params_ema.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/config/config.h"
#include "models/pix2pix/image_translator.h"
#include "models/superres/rrdbnet.h"
#include "models/superres/srvgg.h"
#include "models/superres/unet_discriminator.h"

namespace hf::superres {

// Which generator, with its options: from a `model:` section or from a checkpoint's arch.G record.
struct GeneratorSpec {
  std::string type = kRrdbnetType;  // rrdbnet | srvgg
  RrdbnetOptions rrdbnet;
  SrvggOptions srvgg;

  static GeneratorSpec read(const std::string& type, const Config& section);
  int64_t scale() const { return type == kSrvggType ? srvgg.scale : rrdbnet.scale; }
  std::shared_ptr<pix2pix::ImageTranslator> build(int64_t in, int64_t out, Generator& gen,
                                                  DType dtype = DType::f32) const;
  std::vector<std::pair<std::string, Tensor>> record() const;
};

struct SuperresTask {
  std::vector<std::string> maps;
  std::vector<double> map_scale;  // one a map
  int64_t channels = 0, res = 0, patch = 0;
  double blur = 0;
};

class SuperresModel : public Module {
 public:
  SuperresModel(const SuperresTask& task, const GeneratorSpec& g, const std::optional<UnetDiscriminatorOptions>& d,
                Generator& gen, DType dtype = DType::f32);

  pix2pix::ImageTranslator& G() const { return *g_; }
  const std::shared_ptr<pix2pix::ImageTranslator>& G_ptr() const { return g_; }
  UnetDiscriminatorSN* D() const { return d_.get(); }  // null without the GAN term
  const SuperresTask& task() const { return task_; }
  const GeneratorSpec& spec() const { return spec_; }

 private:
  SuperresTask task_;
  GeneratorSpec spec_;
  std::shared_ptr<pix2pix::ImageTranslator> g_;
  std::shared_ptr<UnetDiscriminatorSN> d_;
};

// The EMA copy of G as the checkpoint's /ema holds it: one child "G".
class SuperresEma : public Module {
 public:
  explicit SuperresEma(std::shared_ptr<pix2pix::ImageTranslator> g) : G(register_module("G", std::move(g))) {}
  std::shared_ptr<pix2pix::ImageTranslator> G;
};

// A stored super-resolution network read back: G rebuilt from the model type and arch.G, the EMA weights when
// the file has them (else the model's), eval mode, no grad. Errors name the file (another model type, a missing
// or mis-shaped tensor).
struct LoadedSuperres {
  std::shared_ptr<pix2pix::ImageTranslator> G;
  GeneratorSpec spec;
  SuperresTask task;
  bool from_ema = false;
};
LoadedSuperres load_superres(const std::filesystem::path& file);

// The model types a super-resolution checkpoint may have.
bool is_superres_type(const std::string& model_type);

}  // namespace hf::superres
