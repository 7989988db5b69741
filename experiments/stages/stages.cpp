#include "experiments/stages/stages.h"

#include "experiments/stages/geometry_schema.h"
#include "experiments/stages/regression_schema.h"

namespace hf::stages {

void register_all() {
  static const bool done = [] {
    register_regression();
    register_geometry();
    return true;
  }();
  (void)done;
}

}  // namespace hf::stages
