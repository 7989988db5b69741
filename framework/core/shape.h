// Shapes and strides: row-major element strides, broadcasting rules, printable shapes for error messages.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace hf {

using Shape = std::vector<int64_t>;

int64_t shape_numel(const Shape& s);
Shape contiguous_strides(const Shape& s);
std::string shape_str(const Shape& s);
// Broadcast two shapes (NumPy rules); throws naming `op` when they do not broadcast.
Shape broadcast_shapes(const Shape& a, const Shape& b, const char* op);
// Normalises a possibly negative axis against `ndim`; throws naming `op` when out of range.
int64_t wrap_axis(int64_t axis, int64_t ndim, const char* op);

}  // namespace hf
