// The trainer's checkpoints: the state captured and written (ckpt-<step>.h5, latest.h5, pruning, the sample grid),
// restored for --resume, and the weights taken for --init.
#include "framework/train/trainer.h"

#include <cstdio>
#include <map>

#include "framework/core/error.h"
#include "framework/io/image/image.h"

namespace hf::train {

namespace fs = std::filesystem;

std::vector<std::string> Trainer::optimizer_param_names(const Optimizer& opt) const {
  std::map<const TensorImpl*, std::string> names;
  for (const auto& [n, t] : model().named_parameters()) names[t.impl_ptr()] = n;
  std::vector<std::string> out;
  for (const auto& p : opt.params()) {
    auto it = names.find(p.impl_ptr());
    out.push_back(it == names.end() ? std::string("?") : it->second);
  }
  return out;
}

namespace {

// A checkpoint of another model family would load only if its tensor names happened to agree; refuse it by name.
void check_model_type(const fs::path& file, const io::Checkpoint& ck, const std::string& expected) {
  HF_CHECK(expected.empty() || ck.model_type == expected, "checkpoint ", file.string(), ": holds a '", ck.model_type,
           "' model; this run's model is '", expected, "'");
}

}  // namespace

bool Trainer::restore_from(const fs::path& file) {
  io::Checkpoint ck = io::load_checkpoint(file);
  check_model_type(file, ck, opt_.model_type);
  io::restore_module(file, "model", ck.model, model());
  if (Module* ema = ema_model()) {
    HF_CHECK(!ck.ema.empty(), "checkpoint ", file.string(), ": holds no EMA weights, which this stage keeps");
    io::restore_module(file, "ema", ck.ema, *ema);
  }
  for (auto& [name, o] : optimizers()) io::restore_optimizer(file, ck, name, *o, optimizer_param_names(*o));
  for (auto& [name, g] : generators()) g->set_state(io::stored_rng(file, ck, name));
  try {
    restore_data_cursor(ck.data_cursor);
  } catch (const Error& e) {
    HF_FAIL("checkpoint ", file.string(), ": ", e.what());
  }
  step_ = ck.step;
  images_ = ck.images_seen;
  elapsed_before_ = ck.elapsed_s;
  last_checkpoint_ = file;
  last_checkpoint_step_ = ck.step;
  if (ck.config_yaml != opt_.config_yaml)
    log_.warn("the config differs from the one " + file.string() + " was written with; continuing with the new one");
  if (step_ >= opt_.steps) return false;
  log_.info(opt_.stage + ": resuming " + dir_.root().string() + " from " + file.string() + " at step " +
            std::to_string(step_) + " of " + std::to_string(opt_.steps));
  return true;
}

void Trainer::init_from(const fs::path& file) {
  io::Checkpoint ck = io::load_checkpoint(file);
  check_model_type(file, ck, opt_.model_type);
  init_weights(file, ck);
  log_.info(opt_.stage + ": new run " + dir_.root().string() + " initialised from the weights of " + file.string() +
            " (step " + std::to_string(ck.step) + " there; fresh optimiser, step 0 here)");
}

void Trainer::init_weights(const fs::path& file, const io::Checkpoint& ck) {
  io::restore_module(file, "model (--init)", ck.model, model());
  if (Module* ema = ema_model()) {
    if (!ck.ema.empty())
      io::restore_module(file, "ema (--init)", ck.ema, *ema);
    else
      ema->load_state_dict(model().state_dict());
  }
}

io::Checkpoint Trainer::capture() {
  io::Checkpoint ck;
  ck.model_type = opt_.model_type;
  ck.config_yaml = opt_.config_yaml;
  ck.git_revision = git_revision();
  ck.step = step_;
  ck.images_seen = images_;
  ck.epoch = epoch();
  ck.elapsed_s = elapsed();
  ck.model = io::module_state(model());
  if (Module* ema = ema_model()) ck.ema = io::module_state(*ema);
  for (auto& [name, o] : optimizers()) ck.optimizers.emplace_back(name, o->state());
  for (auto& [name, g] : generators()) ck.rngs.emplace_back(name, g->state());
  ck.data_cursor = data_cursor();
  return ck;
}

fs::path Trainer::write_checkpoint() {
  before_checkpoint();
  const fs::path file = dir_.checkpoint(step_);
  try {
    io::save_checkpoint(file, capture());
    dir_.update_latest(file);
  } catch (const Error& e) {
    HF_FAIL(e.what(), "; stopping (", last_checkpoint_note(), ")");
  }
  for (const auto& p : dir_.prune(opt_.keep_last)) log_.debug("removed " + p.string());
  last_checkpoint_ = file;
  last_checkpoint_step_ = step_;
  log_.debug("checkpoint " + file.string());
  if (Tensor grid = sample_grid(); grid.defined()) {
    char name[32];
    std::snprintf(name, sizeof(name), "samples-%06lld.png", static_cast<long long>(images_ / 1000));
    io::ImageWriteOptions w;
    w.tensor = w.file = io::ColorEncoding::srgb;
    io::write_image(dir_.root() / name, grid, w);
  }
  return file;
}

}  // namespace hf::train
