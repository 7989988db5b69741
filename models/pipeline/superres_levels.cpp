// The SR chain's levels (superres_levels.h).
#include "models/pipeline/superres_levels.h"

#include <algorithm>
#include <map>

#include "framework/core/error.h"

namespace hf::pipeline {

const std::vector<std::string>& superres_map_names() {
  static const std::vector<std::string> names{"C", "S", "displacement"};
  return names;
}

size_t SuperresLevel::network_for(const std::vector<SuperresNetwork>& all, const std::string& map) const {
  for (size_t i : networks)
    if (std::find(all[i].maps.begin(), all[i].maps.end(), map) != all[i].maps.end()) return i;
  HF_FAIL("superres level ", res, ": no network takes ", map);
}

std::vector<SuperresLevel> superres_levels(int64_t res_G, int64_t base_res, const std::vector<SuperresNetwork>& networks,
                                           const std::string& where) {
  std::map<int64_t, std::vector<size_t>> by_res;  // trained resolution -> networks, ascending
  for (size_t i = 0; i < networks.size(); ++i) {
    HF_CHECK(networks[i].scale > 1 && networks[i].res > 0, where, ": superres stage ", networks[i].name, ": scale ",
             networks[i].scale, " and res ", networks[i].res, " (expected a scale > 1)");
    by_res[networks[i].res].push_back(i);
  }
  std::vector<SuperresLevel> levels;
  int64_t previous = res_G;
  for (const auto& [trained, members] : by_res) {
    SuperresLevel level;
    level.networks = members;
    int64_t scale = 0;
    for (size_t i : members) scale = std::max(scale, networks[i].scale);
    level.res = previous * scale;
    for (size_t i : members)
      HF_CHECK(level.res % networks[i].scale == 0, where, ": superres stage ", networks[i].name, " (x",
               networks[i].scale, ") cannot write the level's ", level.res, "² maps");
    for (const std::string& map : superres_map_names()) {
      std::vector<std::string> takers;
      for (size_t i : members)
        if (std::count(networks[i].maps.begin(), networks[i].maps.end(), map)) takers.push_back(networks[i].name);
      HF_CHECK(takers.size() == 1, where, ": the superres networks trained at ", trained, "² (the level writing ",
               level.res, "²) have ", takers.size(), " networks for ", map,
               takers.empty() ? "" : (" (" + takers.front() + ", " + takers.back() + ")"),
               "; each level upscales C, S and displacement, each by exactly one network");
    }
    HF_CHECK(level.res > base_res, where, ": the superres level trained at ", trained, "² writes ", level.res,
             "², not above the translators' ", base_res, "²");
    base_res = previous = level.res;
    levels.push_back(level);
  }
  return levels;
}

}  // namespace hf::pipeline
