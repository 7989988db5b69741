// Config keys of stage `regression` and of the components it uses.
#include "experiments/stages/regression_schema.h"

#include "framework/io/config/training.h"

namespace hf::stages {

Schema mlp_schema() {
  Schema s;
  s.add(KeySpec::int_list("sizes", std::nullopt, "layer widths {in, hidden..., out}").at_least(1).items_at_least(2));
  s.add(KeySpec::one_of("activation", {"tanh", "relu"}, "tanh", "activation between the layers"));
  return s;
}

Schema adam_schema() {
  Schema s;
  s.add(KeySpec::number("lr", 1e-3, "learning rate").above(0));
  s.add(KeySpec::number("beta1", 0.9, "decay of the first moment").at_least(0).below(1));
  s.add(KeySpec::number("beta2", 0.999, "decay of the second moment").at_least(0).below(1));
  s.add(KeySpec::number("eps", 1e-8, "added to the second moment's square root").above(0));
  s.add(KeySpec::number("weight_decay", 0.0, "L2 penalty added to the gradient").at_least(0));
  return s;
}

Schema regression_schema() {
  Schema s;
  s.add(TypedSection{.key = "model", .kind = "model", .help = "the network"});
  // The data are 2-D points with one target each.
  s.add(KeyCheck{.key = "model.sizes", .test = [](const Config& c) -> std::optional<std::string> {
    if (c.type_of("model") != "mlp") return std::nullopt;
    const auto sizes = c.get_list<int64_t>("model.sizes");
    if (sizes.front() == 2 && sizes.back() == 1) return std::nullopt;
    std::string got = "[";
    for (size_t i = 0; i < sizes.size(); ++i) got += (i ? ", " : "") + std::to_string(sizes[i]);
    return "expected 2 inputs and 1 output for the regression ([2, ..., 1]), got " + got + "]";
  }});
  s.add(TypedSection{.key = "optim", .kind = "optim", .default_type = "adam", .help = "the optimiser"});
  return s;
}

void register_regression(TypeRegistry& registry) {
  registry.add("model", "mlp", mlp_schema(), "multilayer perceptron (framework/nn/mlp.h)");
  registry.add("optim", "adam", adam_schema(), "Adam, torch.optim.Adam's update (framework/optim/adam.h)");
  register_stage("regression", regression_schema(), "an MLP fitted to a fixed synthetic 2-D regression", registry);
}

}  // namespace hf::stages
