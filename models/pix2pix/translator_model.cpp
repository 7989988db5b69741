// The translator module and its checkpoint layout (paper §3.3-3.4; spec §4-6).
#include "models/pix2pix/translator_model.h"

#include "framework/io/checkpoint/record_tensors.h"
#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/core/strings.h"
#include "framework/ops/arith.h"
#include "framework/ops/resample.h"
#include "framework/ops/shape.h"

namespace hf::pix2pix {

namespace {

Tensor affine(const Tensor& x, const std::vector<double>& offset, const std::vector<double>& scale, bool forward,
              const char* what) {
  const auto c = static_cast<int64_t>(offset.size());
  HF_CHECK(x.dim() == 4 && x.size(1) == c && scale.size() == offset.size(), "translator: ", what, " ", x.describe(),
           " should be [N, ", c, ", H, W]");
  const Tensor o = to_dtype(Tensor::from_vector<double>(offset, {1, c, 1, 1}), x.dtype());
  const Tensor s = to_dtype(Tensor::from_vector<double>(scale, {1, c, 1, 1}), x.dtype());
  return forward ? (x - o) / s : x * s + o;
}

Tensor f64_tensor(const std::vector<double>& v) {
  return Tensor::from_vector<double>(v, {static_cast<int64_t>(v.size())});
}

void register_task_buffers(Module& holder, const TranslatorTask& t) {
  holder.register_buffer("stage", io::text_tensor(t.stage));
  holder.register_buffer("inputs", io::text_tensor(join(t.inputs, "\n")));
  holder.register_buffer("target", io::text_tensor(t.target));
  holder.register_buffer("in_channels", io::int64_tensor({t.in_channels}));
  holder.register_buffer("out_channels", io::int64_tensor({t.out_channels}));
  holder.register_buffer("res", io::int64_tensor({t.res}));
  holder.register_buffer("patch", io::int64_tensor({t.patch}));
  holder.register_buffer("input_offset", f64_tensor(t.input_offset));
  holder.register_buffer("input_scale", f64_tensor(t.input_scale));
  holder.register_buffer("target_offset", f64_tensor(t.target_offset));
  holder.register_buffer("target_scale", f64_tensor(t.target_scale));
  holder.register_buffer("texel_cm", f64_tensor({t.texel_cm}));
}

void register_record(Module& holder, const ArchRecord& r) {
  for (const auto& [k, v] : r) holder.register_buffer(k, v);
}

}  // namespace

Tensor TranslatorTask::encode_input(const Tensor& x) const {
  return affine(x, input_offset, input_scale, true, "input");
}
Tensor TranslatorTask::encode_target(const Tensor& y) const {
  return affine(y, target_offset, target_scale, true, "target");
}
Tensor TranslatorTask::decode_target(const Tensor& y) const {
  return affine(y, target_offset, target_scale, false, "output");
}

TranslatorModel::TranslatorModel(const TranslatorTask& task, std::shared_ptr<ImageTranslator> g,
                                 const ArchRecord& g_arch, const PatchDiscriminatorOptions& d, Generator& gen,
                                 DType dtype)
    : task_(task) {
  HF_CHECK(task.in_channels > 0 && task.out_channels > 0 &&
               task.input_offset.size() == static_cast<size_t>(task.in_channels) &&
               task.target_offset.size() == static_cast<size_t>(task.out_channels),
           "translator '", task.stage, "': channel counts and codings disagree");
  HF_CHECK(g && g->in_channels() == task.in_channels && g->out_channels() == task.out_channels, "translator '",
           task.stage, "': the generator's channels do not match the task's ", task.in_channels, " -> ",
           task.out_channels);
  g_ = register_module("G", std::move(g));
  d_ = register_module("D", std::make_shared<MultiscaleDiscriminator>(task.in_channels + task.out_channels, d, gen,
                                                                      dtype));
  auto arch = register_module("arch", std::make_shared<Module>());
  register_record(*arch->register_module("G", std::make_shared<Module>()), g_arch);
  register_record(*arch->register_module("D", std::make_shared<Module>()), patch_discriminator_options().record(d));
  register_task_buffers(*register_module("task", std::make_shared<Module>()), task);
}

std::shared_ptr<TranslatorModel> TranslatorModel::unet(const TranslatorTask& task, const UnetOptions& g,
                                                       const PatchDiscriminatorOptions& d, Generator& gen,
                                                       DType dtype) {
  auto net = std::make_shared<UnetGenerator>(task.in_channels, task.out_channels, g, gen, dtype);
  return std::make_shared<TranslatorModel>(task, net, unet_options().record(g), d, gen, dtype);
}

Tensor TranslatorModel::translate(const Tensor& inputs) const { return translate_as_is(at_trained_resolution(inputs)); }

Tensor TranslatorModel::translate_as_is(const Tensor& inputs) const {
  NoGradGuard ng;
  HF_CHECK(!g_->is_training(), "translator: translate() needs G in eval mode");
  return task_.decode_target(g_->forward(task_.encode_input(inputs), nullptr));
}

Tensor TranslatorModel::at_trained_resolution(const Tensor& inputs) const {
  HF_CHECK(inputs.dim() == 4, "translator: inputs ", inputs.describe(), " should be [N, C, H, W]");
  const int64_t h = inputs.size(2), w = inputs.size(3), side = std::max(h, w);
  if (task_.res <= 0 || side >= task_.res) return inputs;
  // The paper's G_C: trained at 2x G's resolution, its inputs from G are upsampled (bilinear) to it (§3.3).
  return resize_bilinear(inputs, h * task_.res / side, w * task_.res / side);
}

namespace {

const Tensor& stored(const std::filesystem::path& file, const NamedTensors& buffers, const std::string& name) {
  return io::recorded_buffer(file, buffers, name, "translator");
}

}  // namespace

LoadedTranslator load_translator(const std::filesystem::path& file) {
  LoadedTranslator out;
  out.checkpoint = io::load_checkpoint(file);
  const io::Checkpoint& ck = out.checkpoint;
  HF_CHECK(ck.model_type == kTranslatorModelType, "checkpoint ", file.string(), ": model type '", ck.model_type,
           "', expected '", kTranslatorModelType, "' (a checkpoint of a translator stage)");
  const NamedTensors& b = ck.model.buffers;
  auto text = [&](const std::string& n) { return io::tensor_text(stored(file, b, n)); };
  auto integer = [&](const std::string& n) { return to_dtype(stored(file, b, n), DType::i64).to_vector<int64_t>()[0]; };
  auto numbers = [&](const std::string& n) { return to_dtype(stored(file, b, n), DType::f64).to_vector<double>(); };
  TranslatorTask t;
  t.stage = text("task.stage");
  t.inputs = split_lines(text("task.inputs"));
  t.target = text("task.target");
  t.in_channels = integer("task.in_channels");
  t.out_channels = integer("task.out_channels");
  t.res = integer("task.res");
  t.patch = integer("task.patch");
  t.input_offset = numbers("task.input_offset");
  t.input_scale = numbers("task.input_scale");
  t.target_offset = numbers("task.target_offset");
  t.target_scale = numbers("task.target_scale");
  t.texel_cm = numbers("task.texel_cm")[0];
  const std::string where = "checkpoint " + file.string() + ": buffer '";
  const UnetOptions g = unet_options().from_record([&](const std::string& k) { return stored(file, b, "arch.G." + k); },
                                                   where + "arch.G.");
  const PatchDiscriminatorOptions d = patch_discriminator_options().from_record(
      [&](const std::string& k) { return stored(file, b, "arch.D." + k); }, where + "arch.D.");
  Generator gen(0, 0);  // the weights are replaced by the stored ones
  out.model = TranslatorModel::unet(t, g, d, gen);
  io::restore_module(file, "model", ck.model, *out.model);
  out.model->eval();
  return out;
}

}  // namespace hf::pix2pix
