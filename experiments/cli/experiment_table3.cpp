// Table 3 (paper §5.2, spec §9.3): the lip-hue error of ours against HSV skin-tone editing. Lands with `eval
// lip-hue`, which runs the protocol; until then the table says so and exits 1.
#include "experiments/cli/experiment_tables.h"
#include "framework/core/error.h"

namespace hf::cli::tables {

void run_table3(TableRun& run) {
  HF_FAIL("experiment table3: not available yet; it needs `headforge eval lip-hue` (", run.data().string(),
          " was not read)");
}

}  // namespace hf::cli::tables
