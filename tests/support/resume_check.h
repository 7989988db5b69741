// The stage tests' resume check: N steps straight against N/2, a stop, and --resume auto to N.
#pragma once
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/config/config.h"

namespace hf::test {

// run(cfg, name, resume) trains a run folder `name` (resume "" or "auto") and returns its last checkpoint.
using StageRun = std::function<std::filesystem::path(const Config&, const std::string&, const std::string&)>;

// The resumed run's parameters, buffers and EMA must equal the straight run's bit for bit; the half run's differ.
inline void expect_resume_is_bit_exact(const StageRun& run, const Config& full, const Config& half) {
  const io::Checkpoint straight = io::load_checkpoint(run(full, "straight", ""));
  const io::Checkpoint first = io::load_checkpoint(run(half, "resumed", ""));
  EXPECT_NE(io::tensors_sha256(first.model.parameters), io::tensors_sha256(straight.model.parameters));
  const io::Checkpoint got = io::load_checkpoint(run(full, "resumed", "auto"));
  EXPECT_EQ(got.step, straight.step);
  EXPECT_EQ(io::tensors_sha256(got.model.parameters), io::tensors_sha256(straight.model.parameters));
  EXPECT_EQ(io::tensors_sha256(got.model.buffers), io::tensors_sha256(straight.model.buffers));
  EXPECT_EQ(io::tensors_sha256(got.ema.parameters), io::tensors_sha256(straight.ema.parameters));
}

}  // namespace hf::test
