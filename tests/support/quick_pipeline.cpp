#include "tests/support/quick_pipeline.h"

#include "datasets/prepare/prepare.h"
#include "experiments/stages/pipeline_run.h"
#include "framework/core/error.h"
#include "tests/support/source_root.h"
#include "tests/support/tiny_scan_set.h"

namespace hf::test {

std::vector<std::string> quick_pipeline_overrides(const std::filesystem::path& data) {
  return {"data=" + data.string(), "res=32", "train.epochs=0", "train.steps=2", "train.checkpoint_every=0",
          // F: the smallest hierarchy
          "geometry.model.cheb_k=2", "geometry.train.batch=4", "geometry.model.full_factors=[4]",
          "geometry.model.part_factors=[2]", "geometry.model.encoder_channels=[4]",
          "geometry.model.decoder_channels=[4]",
          // G
          "texture.model.z_dim=4", "texture.model.w_dim=8", "texture.model.mapping_layers=1",
          "texture.model.d_mapping_layers=1", "texture.model.channel_base=64", "texture.model.channel_max=8",
          "texture.train.batch=4",
          // the translators (model.depth is a U-Net key: only they have it); init_gain 1 so that two steps leave
          // networks that respond to their inputs beyond 16-bit rounding
          "model.depth=4", "model.ngf=4", "model.init_gain=1", "discriminator.n_layers=2", "discriminator.ndf=4",
          "displacement.patch=16",
          // a depth-2 G_C: local even untrained, so an edit's reach stays within its receptive field
          "reflectance.model.depth=2",
          // SR (x4, trained 8^2 -> 32^2, run 32^2 -> 128^2): one narrow block each
          "superres_colour.model.num_block=1", "superres_colour.model.num_feat=8",
          "superres_colour.model.num_grow_ch=4",
          "superres_data.model.num_block=1", "superres_data.model.num_feat=8", "superres_data.model.num_grow_ch=4"};
}

void make_quick_pipeline(const std::filesystem::path& dir) {
  TinyScanSetOptions so;
  so.grid = 24;
  so.subjects = 8;
  so.with_M = so.with_displacement = so.with_alpha = true;
  write_tiny_scan_set(dir / "scans", so);
  data::PrepareOptions po;
  po.resolutions = {32};
  data::prepare_dataset(dir / "scans", dir / "data.h5", po);
  const auto outcome =
      stages::run_pipeline(source_root() / "configs/small/pipeline.yaml", quick_pipeline_overrides(dir / "data.h5"),
                           {.out = dir / "pipe", .resume = "", .init = "", .log_level = "info", .quiet = true});
  HF_CHECK(outcome == stages::PipelineOutcome::finished, "the quick pipeline's training was interrupted");
}

}  // namespace hf::test
