// Image files <-> float tensors, through OpenImageIO: PNG (8/16-bit), EXR (half/float), JPEG (8-bit), TIFF.
//
// Layout: a float32 tensor [C, H, W] (the engine's channels-first layout), row 0 = the top row of the file, column
// 0 = its left column; C is the file's channel count (1 grey, 2 grey+alpha, 3 RGB, 4 RGBA).
//
// Colour encoding is always explicit; the file's own colour-space metadata is ignored, because design.md §4 fixes
// it per map: colour maps (C, A) are sRGB-encoded 8-bit PNG; data maps (M, H, S, displacement, normals) are linear,
// 16-bit PNG or EXR. A normal map is data: it is never sRGB-converted.
//   - `file`: how the values in the file are encoded. `tensor`: how the caller wants them in the tensor.
//   - file == tensor: the values are copied (integer formats map to [0,1] by v / (2^bits - 1)).
//   - file srgb, tensor linear: the exact IEC 61966-2-1 decode (c <= 0.04045 ? c/12.92 : ((c+0.055)/1.055)^2.4);
//     the other way round, the exact encode (l <= 0.0031308 ? 12.92 l : 1.055 l^(1/2.4) - 0.055).
//   - The transfer applies to colour channels only; alpha (the 2nd of 2 or 4th of 4 channels) is always linear.
//   - Alpha is read and written unassociated (as stored in PNG/TIFF): OIIO's premultiplication is switched off, so a
//     data map's 4th channel comes back unchanged.
// Writing quantises integer formats with rounding, after clamping to [0,1] (a NaN or Inf is an error naming the file,
// channel and pixel); EXR stores the values as they are (half or float). Writes go to a temporary file in the target
// folder, renamed over the target when complete: a failed write never leaves a half-written image.
// Resizing uses OIIO's filtered resize (ImageBufAlgo::resize: "lanczos3", "box", "gaussian", ...) and runs in linear
// light: an sRGB-encoded tensor is decoded, resized and re-encoded.
// Reading refuses, before allocating anything, a header declaring more than kMaxImageSide pixels a side, more than
// kMaxImagePixels pixels, more than 4 channels or samples other than uint8/uint16/half/float; and it refuses a file
// whose pixels do not decode whole (a truncated JPEG or TIFF that the libraries would pad with grey or black).
// Every error is an hf::Error naming the file and what was expected.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "framework/core/tensor.h"

namespace hf::io {

enum class ColorEncoding { srgb, linear };

// The largest image read_image / probe_image accept: 16384 a side and 2^28 pixels (16384², 4 GiB as float RGBA).
inline constexpr int64_t kMaxImageSide = 16384;
inline constexpr int64_t kMaxImagePixels = int64_t{1} << 28;

// Stored sample type of a written file; automatic picks 8-bit for sRGB PNG/JPEG/TIFF, 16-bit for linear PNG/TIFF
// (data maps), half for EXR.
enum class PixelFormat { automatic, uint8, uint16, half, float32 };

struct ImageInfo {
  int64_t width = 0, height = 0, channels = 0;
  std::string format;      // OIIO's format name: "png", "openexr", "jpeg", "tiff"
  std::string pixel_type;  // "uint8", "uint16", "half", "float"
};

struct ImageReadOptions {
  ColorEncoding file = ColorEncoding::linear;    // encoding of the stored values
  ColorEncoding tensor = ColorEncoding::linear;  // encoding wanted in the returned tensor
  int64_t channels = 0;  // expected channel count; 0 accepts any
  int64_t width = 0;     // expected width in the file; 0 accepts any
  int64_t height = 0;    // expected height in the file; 0 accepts any
  double aspect = 0.0;   // expected width / height of the file (to 1e-6 relative); 0 accepts any
};

struct ImageWriteOptions {
  ColorEncoding tensor = ColorEncoding::linear;  // encoding of the tensor's values
  ColorEncoding file = ColorEncoding::linear;    // encoding to store
  PixelFormat format = PixelFormat::automatic;
  int jpeg_quality = 95;  // 1..100
};

// Size, channels and stored type of an image file, without reading its pixels.
ImageInfo probe_image(const std::filesystem::path& path);

// Reads the first subimage of `path` into a float32 [C, H, W] tensor in [0,1] for integer formats.
Tensor read_image(const std::filesystem::path& path, const ImageReadOptions& opt = {});

// Writes a [C, H, W] float tensor (C in 1..4) to `path`; the format follows the extension (.png, .exr, .jpg/.jpeg,
// .tif/.tiff).
void write_image(const std::filesystem::path& path, const Tensor& image, const ImageWriteOptions& opt = {});

// Resamples a [C, H, W] float tensor to [C, height, width] with OIIO's filter `filter` (any name OIIO knows:
// "lanczos3", "box", "gaussian", "triangle", "catmull-rom", "blackman-harris", "mitchell", ...). An sRGB-encoded
// image (`encoding` srgb, colour channels only) is resized in linear light. Returns float32.
Tensor resize_image(const Tensor& image, int64_t width, int64_t height, const std::string& filter = "lanczos3",
                    ColorEncoding encoding = ColorEncoding::linear);

// The exact sRGB transfer functions (IEC 61966-2-1), for one value.
double srgb_to_linear(double encoded);
double linear_to_srgb(double linear);

}  // namespace hf::io
