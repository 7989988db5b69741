// The super-resolution module and its checkpoint layout (paper §3.5; spec §7).
#include "models/superres/superres_model.h"

#include "framework/core/error.h"
#include "framework/core/strings.h"
#include "framework/io/checkpoint/record_tensors.h"
#include "framework/ops/shape.h"

namespace hf::superres {

GeneratorSpec GeneratorSpec::read(const std::string& type, const Config& section) {
  GeneratorSpec s;
  s.type = type;
  if (type == kSrvggType) s.srvgg = srvgg_options().read(section);
  else {
    HF_CHECK(type == kRrdbnetType, "superres: model type '", type, "' is neither rrdbnet nor srvgg");
    s.rrdbnet = rrdbnet_options().read(section);
  }
  return s;
}

std::shared_ptr<pix2pix::ImageTranslator> GeneratorSpec::build(int64_t in, int64_t out, Generator& gen,
                                                               DType dtype) const {
  if (type == kSrvggType) return std::make_shared<SrvggNetCompact>(in, out, srvgg, gen, dtype);
  return std::make_shared<Rrdbnet>(in, out, rrdbnet, gen, dtype);
}

std::vector<std::pair<std::string, Tensor>> GeneratorSpec::record() const {
  return type == kSrvggType ? srvgg_options().record(srvgg) : rrdbnet_options().record(rrdbnet);
}

bool is_superres_type(const std::string& t) { return t == kRrdbnetType || t == kSrvggType; }

SuperresModel::SuperresModel(const SuperresTask& task, const GeneratorSpec& g,
                             const std::optional<UnetDiscriminatorOptions>& d, Generator& gen, DType dtype)
    : task_(task), spec_(g) {
  HF_CHECK(task.channels > 0 && task.map_scale.size() == task.maps.size(), "superres: ", task.maps.size(),
           " maps with ", task.map_scale.size(), " scales and ", task.channels, " channels");
  g_ = register_module("G", g.build(task.channels, task.channels, gen, dtype));
  if (d) d_ = register_module("D", std::make_shared<UnetDiscriminatorSN>(task.channels, *d, gen, dtype));
  auto arch = register_module("arch", std::make_shared<Module>());
  auto ga = arch->register_module("G", std::make_shared<Module>());
  for (const auto& [k, v] : g.record()) ga->register_buffer(k, v);
  if (d) {
    auto da = arch->register_module("D", std::make_shared<Module>());
    for (const auto& [k, v] : unet_discriminator_options().record(*d)) da->register_buffer(k, v);
  }
  auto t = register_module("task", std::make_shared<Module>());
  t->register_buffer("maps", io::text_tensor(join(task.maps, "\n")));
  const auto maps = static_cast<int64_t>(task.maps.size());
  t->register_buffer("map_scale", Tensor::from_vector<double>(task.map_scale, {maps}));
  t->register_buffer("channels", io::int64_tensor({task.channels}));
  t->register_buffer("res", io::int64_tensor({task.res}));
  t->register_buffer("patch", io::int64_tensor({task.patch}));
  t->register_buffer("blur", Tensor::from_vector<double>({task.blur}, {1}));
}

namespace {

// The tensors of `all` under "G.", the prefix dropped.
NamedTensors under_g(const NamedTensors& all) {
  NamedTensors out;
  for (const auto& [n, t] : all)
    if (n.rfind("G.", 0) == 0) out.emplace_back(n.substr(2), t);
  return out;
}

}  // namespace

LoadedSuperres load_superres(const std::filesystem::path& file) {
  const io::Checkpoint ck = io::load_checkpoint(file);
  HF_CHECK(is_superres_type(ck.model_type), "checkpoint ", file.string(), ": model type '", ck.model_type,
           "', expected 'rrdbnet' or 'srvgg' (a checkpoint of stage superres, or scripts/convert_weights.py "
           "--kind real-esrgan)");
  const NamedTensors& b = ck.model.buffers;
  auto stored = [&](const std::string& n) -> const Tensor& { return io::recorded_buffer(file, b, n, "superres"); };
  auto integer = [&](const std::string& n) { return to_dtype(stored(n), DType::i64).to_vector<int64_t>()[0]; };
  LoadedSuperres out;
  out.task.maps = split_lines(io::tensor_text(stored("task.maps")));
  out.task.map_scale = to_dtype(stored("task.map_scale"), DType::f64).to_vector<double>();
  out.task.channels = integer("task.channels");
  out.task.res = integer("task.res");
  out.task.patch = integer("task.patch");
  out.task.blur = to_dtype(stored("task.blur"), DType::f64).to_vector<double>()[0];
  HF_CHECK(out.task.channels > 0 && out.task.map_scale.size() == out.task.maps.size(), "checkpoint ", file.string(),
           ": task.channels ", out.task.channels, " and task.map_scale of ", out.task.map_scale.size(),
           " values for ", out.task.maps.size(), " maps disagree");
  out.spec.type = ck.model_type;
  const std::string where = "checkpoint " + file.string() + ": buffer 'arch.G.";
  auto lookup = [&](const std::string& k) { return stored("arch.G." + k); };
  if (ck.model_type == kSrvggType) out.spec.srvgg = srvgg_options().from_record(lookup, where);
  else out.spec.rrdbnet = rrdbnet_options().from_record(lookup, where);
  Generator gen(0, 0);  // the weights are replaced by the stored ones
  out.G = out.spec.build(out.task.channels, out.task.channels, gen);
  io::ModuleState g;
  out.from_ema = !under_g(ck.ema.parameters).empty();
  g.parameters = under_g(out.from_ema ? ck.ema.parameters : ck.model.parameters);
  g.buffers = under_g(out.from_ema ? ck.ema.buffers : ck.model.buffers);
  io::restore_module(file, out.from_ema ? "ema G" : "model G", g, *out.G);
  out.G->eval();
  out.G->requires_grad_(false);
  return out;
}

}  // namespace hf::superres
