// Element types: float32 for training, float64 for gradient checks, int64 for indices, uint8 for masks.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "framework/core/error.h"

namespace hf {

enum class DType : uint8_t { f32, f64, i64, u8 };

inline size_t dtype_size(DType t) {
  switch (t) {
    case DType::f32: return 4;
    case DType::f64: return 8;
    case DType::i64: return 8;
    case DType::u8: return 1;
  }
  return 0;
}

inline const char* dtype_name(DType t) {
  switch (t) {
    case DType::f32: return "float32";
    case DType::f64: return "float64";
    case DType::i64: return "int64";
    case DType::u8: return "uint8";
  }
  return "?";
}

inline bool is_floating(DType t) { return t == DType::f32 || t == DType::f64; }

template <typename T> struct DTypeOf;
template <> struct DTypeOf<float> { static constexpr DType value = DType::f32; };
template <> struct DTypeOf<double> { static constexpr DType value = DType::f64; };
template <> struct DTypeOf<int64_t> { static constexpr DType value = DType::i64; };
template <> struct DTypeOf<uint8_t> { static constexpr DType value = DType::u8; };
template <typename T> inline constexpr DType dtype_of = DTypeOf<T>::value;

// dispatch_float(dtype, "op", [&]<typename T>() { ... }): runs the body with T = float or double.
template <typename F>
decltype(auto) dispatch_float(DType t, const char* op, F&& f) {
  switch (t) {
    case DType::f32: return f.template operator()<float>();
    case DType::f64: return f.template operator()<double>();
    default: HF_FAIL(op, ": expected a floating-point tensor (float32 or float64), got ", dtype_name(t));
  }
}

// dispatch_all: every dtype, for ops that only move data (copies, views, gathers).
template <typename F>
decltype(auto) dispatch_all(DType t, F&& f) {
  switch (t) {
    case DType::f32: return f.template operator()<float>();
    case DType::f64: return f.template operator()<double>();
    case DType::i64: return f.template operator()<int64_t>();
    case DType::u8: return f.template operator()<uint8_t>();
  }
  HF_FAIL("unknown dtype");
}

}  // namespace hf
