// Every trainable stage: registers the stages' config schemas (and their components' types) in the global registry.
#pragma once

namespace hf::stages {

// Idempotent; the CLI and the tests call it before loading a training config.
void register_all();

}  // namespace hf::stages
