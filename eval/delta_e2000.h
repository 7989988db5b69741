// The CIEDE2000 colour difference (CIE 142-2001; Sharma, Wu & Dalal, Color Res. Appl. 30(1) 2005, whose test pairs
// the tests use), kL = kC = kH = 1: the skin-tone error of G_A (paper §3.3) and the edit figure of G_C.
#pragma once
#include "datasets/skin/colour.h"

namespace hf::eval {

double delta_e2000(const data::Lab& a, const data::Lab& b);

}  // namespace hf::eval
