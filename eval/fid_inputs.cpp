#include "eval/fid_inputs.h"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/io/image/image.h"
#include "framework/io/npy/npy.h"
#include "framework/ops/concat.h"
#include "framework/ops/ops.h"

namespace hf::eval {

namespace fs = std::filesystem;

namespace {

bool has_ext(const fs::path& p, const char* ext) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e == ext;
}

// [C, H, W] in [0, 1] -> [1, 3, 299, 299] in [-1, 1].
Tensor network_input(const Tensor& img, const fs::path& file) {
  const int64_t c = img.size(0);
  Tensor rgb;
  if (c == 1 || c == 2) {
    rgb = concat({slice(img, 0, 0, 1), slice(img, 0, 0, 1), slice(img, 0, 0, 1)}, 0);
  } else {
    HF_CHECK(c == 3 || c == 4, file.string(), ": ", c, " channels, expected grey, RGB or RGBA");
    rgb = slice(img, 0, 0, 3);
  }
  const Tensor x = resize_bilinear(unsqueeze(rgb, 0).contiguous_copy(), inception::kInputSize, inception::kInputSize);
  return add(mul(x, 2.0), -1.0);
}

FeatureSource read_sidecar(const fs::path& npy) {
  FeatureSource s{"unknown (no " + npy.filename().string() + ".json beside it)", false};
  const fs::path side = npy.string() + ".json";
  std::error_code ec;
  if (!fs::is_regular_file(side, ec)) return s;
  std::ifstream in(side);
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    s.network = j.at("network").get<std::string>();
    s.comparable = j.at("comparable").get<bool>();
  } catch (const std::exception& e) {
    HF_FAIL(side.string(), ": not a features sidecar {network, comparable, ...} (", e.what(), ")");
  }
  return s;
}

}  // namespace

std::vector<fs::path> png_files(const fs::path& dir) {
  std::error_code ec;
  HF_CHECK(fs::is_directory(dir, ec), dir.string(), ": no such folder");
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && has_ext(e.path(), ".png")) out.push_back(e.path());
  HF_CHECK(!ec, dir.string(), ": cannot list (", ec.message(), ")");
  HF_CHECK(!out.empty(), dir.string(), ": no *.png images");
  std::sort(out.begin(), out.end(), [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
  return out;
}

Tensor inception_features(const inception::FidInception& net, const std::vector<fs::path>& images, int64_t batch,
                          const std::function<void(int64_t, int64_t)>& progress) {
  HF_CHECK(batch >= 1, "--batch ", batch, ": expected at least 1");
  NoGradGuard ng;
  Tensors rows;
  const int64_t n = static_cast<int64_t>(images.size());
  for (int64_t start = 0; start < n; start += batch) {
    Tensors xs;
    for (int64_t i = start; i < std::min(n, start + batch); ++i)
      xs.push_back(network_input(io::read_image(images[static_cast<size_t>(i)]), images[static_cast<size_t>(i)]));
    rows.push_back(net.trunk(concat(xs, 0)));
    if (progress) progress(std::min(n, start + batch), n);
  }
  return concat(rows, 0).contiguous_copy();
}

void write_features(const fs::path& file, const Tensor& features, const FeatureSource& source,
                    const std::string& images) {
  io::write_npy(file, features);
  nlohmann::ordered_json j = {{"network", source.network},
                              {"comparable", source.comparable},
                              {"resize", kFidResizeMode},
                              {"images", images},
                              {"count", features.size(0)}};
  if (!source.comparable) j["note"] = kNotComparable;
  const fs::path side = file.string() + ".json";
  const fs::path tmp = side.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    HF_CHECK(out, side.string(), ": cannot write");
  }
  std::error_code ec;
  fs::rename(tmp, side, ec);
  HF_CHECK(!ec, side.string(), ": cannot rename into place (", ec.message(), ")");
}

FidInput read_fid_input(const std::string& path, const inception::LoadedInception* net, int64_t batch,
                        bool need_features) {
  FidInput in;
  in.path = path;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    in.kind = "images";
    const auto files = png_files(path);
    HF_CHECK(net, path, ": an image folder needs the network: --weights W.h5 (scripts/convert_weights.py --kind "
                        "fid-inception) or --features random-inception --seed S");
    in.source = {net->comparable ? std::string("fid_inception ") + net->params_sha256 : net->source, net->comparable};
    in.features = inception_features(*net->net, files, batch);
  } else if (has_ext(path, ".npy")) {
    in.kind = "features";
    in.features = io::read_npy(path);
    in.source = read_sidecar(path);
  } else if (has_ext(path, ".npz")) {
    HF_CHECK(!need_features, path, ": a statistics file (mu, sigma) has no features; KID needs an image folder or "
                                   "an .npy feature matrix");
    in.kind = "statistics";
    in.source = {"unknown (a pytorch-fid statistics file)", true};
    const auto members = io::read_npz(path);
    const Tensor* mu = nullptr;
    const Tensor* sigma = nullptr;
    for (const auto& [name, t] : members) {
      if (name == "mu") mu = &t;
      if (name == "sigma") sigma = &t;
    }
    HF_CHECK(mu && sigma, path, ": expected arrays 'mu' and 'sigma' (pytorch-fid's statistics format)");
    HF_CHECK(mu->dim() == 1, path, ": 'mu' is ", mu->describe(), ", expected [D]");
    HF_CHECK(sigma->dim() == 2, path, ": 'sigma' is ", sigma->describe(), ", expected [D, D]");
    const std::vector<double> m = mu->to_double_vector(), s = sigma->to_double_vector();
    in.statistics.mu = Eigen::Map<const Eigen::VectorXd>(m.data(), mu->size(0));
    in.statistics.sigma = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        s.data(), sigma->size(0), sigma->size(1));
    return in;
  } else {
    HF_FAIL(path, ": expected an image folder, an .npy feature matrix or an .npz statistics file (mu, sigma)",
            fs::exists(path, ec) ? "" : " (it does not exist)");
  }
  if (!need_features) in.statistics = feature_statistics(*in.features, path);
  return in;
}

}  // namespace hf::eval
