#include "framework/train/run_summary.h"

#include <fstream>
#include <sstream>

#include "framework/core/error.h"
#include "framework/train/run_dir.h"

namespace hf::train {

namespace fs = std::filesystem;

bool is_run_dir(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  const RunDir r(dir);
  return fs::exists(r.stats(), ec) || fs::exists(r.config(), ec) || fs::is_directory(r.checkpoints(), ec);
}

nlohmann::json describe_run(const fs::path& dir) {
  HF_CHECK(is_run_dir(dir), "run directory ", dir.string(), ": not a run directory (no stats.jsonl, config.yaml or checkpoints/)");
  const RunDir r(dir);
  nlohmann::json d;
  d["kind"] = "run";
  d["path"] = dir.string();
  std::string rev = "unknown";
  {
    std::ifstream is(r.config());
    std::string line;
    const std::string key = "# git revision: ";
    while (std::getline(is, line))
      if (line.rfind(key, 0) == 0) {
        rev = line.substr(key.size());
        break;
      }
  }
  d["git_revision"] = rev;
  int64_t ticks = 0;
  nlohmann::json last = nlohmann::json::object();
  {
    std::ifstream is(r.stats(), std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(is)), std::istreambuf_iterator<char>());
    std::istringstream lines(all);
    std::string line;
    int64_t lineno = 0;
    size_t consumed = 0;
    while (std::getline(lines, line)) {
      ++lineno;
      consumed += line.size() + 1;
      if (line.empty()) continue;
      nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_discarded() || !j.is_object()) {
        // A final line without its newline was cut by a kill: not an error.
        if (consumed > all.size()) break;
        HF_FAIL("run directory ", dir.string(), ": ", r.stats().string(), " line ", lineno, " is not a JSON object");
      }
      ++ticks;
      last = j;
    }
  }
  d["ticks"] = ticks;
  auto get = [&](const char* k) { return last.contains(k) ? last[k] : nlohmann::json(nullptr); };
  d["last_step"] = get("step");
  d["images_seen"] = get("images_seen");
  d["epoch"] = get("epoch");
  d["time_s"] = get("time_s");
  d["images_per_s"] = get("images_per_s");
  d["losses"] = last.contains("losses") ? last["losses"] : nlohmann::json::object();
  nlohmann::json ck = nlohmann::json::array();
  for (const auto& [step, p] : r.list_checkpoints()) ck.push_back({{"file", p.filename().string()}, {"step", step}});
  d["checkpoints"] = ck;
  std::error_code ec;
  d["latest"] = fs::exists(r.latest(), ec) ? nlohmann::json(r.latest().string()) : nlohmann::json(nullptr);
  return d;
}

std::string format_run_description(const nlohmann::json& d) {
  std::ostringstream os;
  os << "run " << d["path"].get<std::string>() << " (git revision " << d["git_revision"].get<std::string>() << ")\n";
  os << "  " << d["ticks"] << " tick(s) in stats.jsonl";
  if (!d["last_step"].is_null())
    os << "; last: step " << d["last_step"] << ", images seen " << d["images_seen"] << ", " << d["images_per_s"]
       << " img/s, time " << d["time_s"] << " s";
  os << "\n";
  if (!d["losses"].empty()) {
    os << "  losses:";
    for (const auto& [n, v] : d["losses"].items()) os << " " << n << " " << v.dump();
    os << "\n";
  }
  os << "  checkpoints (" << d["checkpoints"].size() << "):";
  for (const auto& c : d["checkpoints"]) os << " " << c["file"].get<std::string>();
  os << "\n";
  if (!d["latest"].is_null()) os << "  latest " << d["latest"].get<std::string>() << "\n";
  return os.str();
}

}  // namespace hf::train
