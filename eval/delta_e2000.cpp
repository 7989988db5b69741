// CIEDE2000 (Sharma et al. 2005, equations 1-22).
#include "eval/delta_e2000.h"

#include <cmath>

namespace hf::eval {

namespace {

constexpr double kPi = 3.14159265358979323846;
double deg(double r) { return r * 180.0 / kPi; }
double rad(double d) { return d * kPi / 180.0; }

// Hue angle in degrees [0, 360); 0 for a neutral colour.
double hue(double b, double a) {
  if (a == 0 && b == 0) return 0;
  const double h = deg(std::atan2(b, a));
  return h < 0 ? h + 360 : h;
}

}  // namespace

double delta_e2000(const data::Lab& p, const data::Lab& q) {
  const double L1 = p[0], a1 = p[1], b1 = p[2], L2 = q[0], a2 = q[1], b2 = q[2];
  const double C1 = std::hypot(a1, b1), C2 = std::hypot(a2, b2), Cm = 0.5 * (C1 + C2);
  const double Cm7 = std::pow(Cm, 7), G = 0.5 * (1 - std::sqrt(Cm7 / (Cm7 + std::pow(25.0, 7))));
  const double a1p = (1 + G) * a1, a2p = (1 + G) * a2;
  const double C1p = std::hypot(a1p, b1), C2p = std::hypot(a2p, b2);
  const double h1p = hue(b1, a1p), h2p = hue(b2, a2p);
  const double dL = L2 - L1, dC = C2p - C1p;
  double dh = 0;
  if (C1p * C2p != 0) {
    dh = h2p - h1p;
    if (dh > 180) dh -= 360;
    else if (dh < -180) dh += 360;
  }
  const double dH = 2 * std::sqrt(C1p * C2p) * std::sin(rad(dh / 2));
  const double Lm = 0.5 * (L1 + L2), Cmp = 0.5 * (C1p + C2p);
  double hm = h1p + h2p;
  if (C1p * C2p != 0) {
    if (std::abs(h1p - h2p) <= 180) hm = 0.5 * (h1p + h2p);
    else hm = h1p + h2p < 360 ? 0.5 * (h1p + h2p + 360) : 0.5 * (h1p + h2p - 360);
  }
  const double T = 1 - 0.17 * std::cos(rad(hm - 30)) + 0.24 * std::cos(rad(2 * hm)) +
                   0.32 * std::cos(rad(3 * hm + 6)) - 0.20 * std::cos(rad(4 * hm - 63));
  const double dtheta = 30 * std::exp(-std::pow((hm - 275) / 25, 2));
  const double Cmp7 = std::pow(Cmp, 7), RC = 2 * std::sqrt(Cmp7 / (Cmp7 + std::pow(25.0, 7)));
  const double SL = 1 + 0.015 * (Lm - 50) * (Lm - 50) / std::sqrt(20 + (Lm - 50) * (Lm - 50));
  const double SC = 1 + 0.045 * Cmp, SH = 1 + 0.015 * Cmp * T;
  const double RT = -std::sin(rad(2 * dtheta)) * RC;
  const double l = dL / SL, c = dC / SC, h = dH / SH;
  return std::sqrt(l * l + c * c + h * h + RT * c * h);
}

}  // namespace hf::eval
