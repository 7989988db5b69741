// Stage `superres`: Real-ESRGAN's RRDBNet (or SRVGGNetCompact) fine-tuned on a prepared dataset's maps (paper §3.5;
// spec §7; issue 13). Its config keys; the training code is superres_train.h, the examples superres_data.h.
#pragma once
#include "framework/io/config/config.h"

namespace hf::stages {

// model types `rrdbnet` and `srvgg`, discriminator type `unet_sn`.
Schema rrdbnet_schema();
Schema srvgg_schema();
Schema unet_sn_schema();
// res, scale, maps, patch, degradation.*, model, discriminator, optim, loss.*, ema.decay, schedule.*, train.epochs.
Schema superres_schema();

}  // namespace hf::stages
