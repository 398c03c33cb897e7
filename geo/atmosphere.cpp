#include "geo/atmosphere.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tbb/parallel_for.h>

namespace macchia::geo {

namespace {
constexpr double kRg = Atmosphere::kGroundRadiusM, kRt = Atmosphere::kTopRadiusM;
constexpr double kRayleighH = 8000, kMieH = 1200, kMieG = 0.8;
constexpr double kLambdaUm[3] = {0.650, 0.550, 0.450};
// Ozone absorption (Hillaire 2020), a tent 30 km wide around 25 km.
constexpr double kOzone[3] = {0.650e-6, 1.881e-6, 0.085e-6};
constexpr double kGroundAlbedo = 0.3; // what the sky sees below: land and sea together

double rayleighPhase(double c) {
  return 3.0 / (16.0 * M_PI) * (1 + c * c);
}
double miePhase(double c) { // Cornette-Shanks
  const double g = kMieG;
  return 3.0 / (8.0 * M_PI) * (1 - g * g) * (1 + c * c) /
         ((2 + g * g) * std::pow(1 + g * g - 2 * g * c, 1.5));
}
// Distance from radius r along cosine mu to the top of the air, and to the
// ground (negative when the ray misses it).
double toTop(double r, double mu) {
  return std::max(0.0, -r * mu + std::sqrt(std::max(0.0, r * r * (mu * mu - 1) + kRt * kRt)));
}
double toGround(double r, double mu) {
  const double disc = r * r * (mu * mu - 1) + kRg * kRg;
  if (mu >= 0 || disc < 0) return -1;
  return -r * mu - std::sqrt(disc);
}
Rgb3 expNeg(const Rgb3& tau) {
  return {std::exp(-tau[0]), std::exp(-tau[1]), std::exp(-tau[2])};
}
// The transmittance table's mapping (Bruneton 2017): the distance to the top
// between its least and most at this altitude, so the horizon is resolved.
const double kH = std::sqrt(kRt * kRt - kRg * kRg); // the top's distance from the horizon
void toUv(double r, double mu, double& u, double& v) {
  const double rho = std::sqrt(std::max(0.0, r * r - kRg * kRg));
  const double d = toTop(r, mu), dMin = kRt - r, dMax = rho + kH;
  u = dMax > dMin ? (d - dMin) / (dMax - dMin) : 0.0;
  v = rho / kH;
}
void fromUv(double u, double v, double& r, double& mu) {
  const double rho = kH * v;
  r = std::sqrt(rho * rho + kRg * kRg);
  const double dMin = kRt - r, dMax = rho + kH, d = dMin + u * (dMax - dMin);
  mu = d <= 0 ? 1.0 : std::clamp((kH * kH - rho * rho - d * d) / (2 * r * d), -1.0, 1.0);
}
template <class T> T bilinear(const std::vector<T>& t, int w, int h, double u, double v) {
  const double x = std::clamp(u, 0.0, 1.0) * (w - 1), y = std::clamp(v, 0.0, 1.0) * (h - 1);
  const int x0 = std::min(int(x), w - 2), y0 = std::min(int(y), h - 2);
  const double fx = x - x0, fy = y - y0;
  T out{};
  for (std::size_t k = 0; k < out.size(); ++k)
    out[k] = (t[std::size_t(y0 * w + x0)][k] * (1 - fx) + t[std::size_t(y0 * w + x0 + 1)][k] * fx) *
                 (1 - fy) +
             (t[std::size_t((y0 + 1) * w + x0)][k] * (1 - fx) +
              t[std::size_t((y0 + 1) * w + x0 + 1)][k] * fx) *
                 fy;
  return out;
}
double dot(const Dir3& a, const Dir3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
} // namespace

Atmosphere::Atmosphere(double visibilityM)
    : visibilityM_(visibilityM) {
  if (!std::isfinite(visibilityM) || visibilityM < 1000 || visibilityM > 500000)
    throw std::invalid_argument("atmosphere: visibility " + std::to_string(visibilityM) +
                                " m: expected 1 km .. 500 km");
  for (int k = 0; k < 3; ++k)
    rayleigh0_[std::size_t(k)] = 0.0088 * std::pow(kLambdaUm[k], -4.05) / kRayleighH;
  // Koschmieder: what the molecules do not account for of 3.912 / V is aerosol
  // (Ångström exponent 1.3, single-scattering albedo 0.9).
  const double mie550 = std::max(2e-6, 3.912 / visibilityM - rayleigh0_[1]);
  for (int k = 0; k < 3; ++k) {
    mieExt0_[std::size_t(k)] = mie550 * std::pow(kLambdaUm[k] / 0.55, -1.3);
    mie0_[std::size_t(k)] = 0.9 * mieExt0_[std::size_t(k)];
  }
  transmittance_.resize(std::size_t(kTh) * kTmu);
  tbb::parallel_for(0, kTh, [&](int j) {
    for (int i = 0; i < kTmu; ++i) {
      double r, mu;
      fromUv(double(i) / (kTmu - 1), double(j) / (kTh - 1), r, mu);
      transmittance_[std::size_t(j * kTmu + i)] = computeToSpace(r - kRg, mu);
    }
  });
  bakeMultiple();
}

Atmosphere::Medium Atmosphere::at(double h) const {
  h = std::max(0.0, h);
  const double dr = std::exp(-h / kRayleighH), dm = std::exp(-h / kMieH);
  const double dz = std::max(0.0, 1 - std::abs(h - 25000) / 15000);
  Medium m;
  for (std::size_t k = 0; k < 3; ++k) {
    m.rayleigh[k] = rayleigh0_[k] * dr;
    m.mie[k] = mie0_[k] * dm;
    m.extinction[k] = m.rayleigh[k] + mieExt0_[k] * dm + kOzone[k] * dz;
  }
  return m;
}

Rgb3 Atmosphere::computeToSpace(double h, double mu) const {
  const double r = kRg + std::max(0.0, h);
  if (toGround(r, mu) >= 0) return {0, 0, 0};
  const double t = toTop(r, mu);
  constexpr int n = 64;
  Rgb3 tau{};
  for (int i = 0; i < n; ++i) {
    const double s = (i + 0.5) / n * t;
    const double rs = std::sqrt(s * s + 2 * r * mu * s + r * r);
    const Medium m = at(rs - kRg);
    for (std::size_t k = 0; k < 3; ++k)
      tau[k] += m.extinction[k] * t / n;
  }
  return expNeg(tau);
}

Rgb3 Atmosphere::toSpace(double h, double mu) const {
  const double r = kRg + std::clamp(h, 0.0, kRt - kRg);
  if (toGround(r, mu) >= 0) return {0, 0, 0};
  double u, v;
  toUv(r, mu, u, v);
  return bilinear(transmittance_, kTmu, kTh, u, v);
}

Rgb3 Atmosphere::multipleAt(double h, double muSun) const {
  return bilinear(multiple_, kMmu, kMh, 0.5 + 0.5 * muSun, std::clamp(h / (kRt - kRg), 0.0, 1.0));
}

// Hillaire (2020) 5.5: from a point, the light scattered twice reaching it
// from every direction (isotropic phase) and the share f the air scatters
// back; the higher orders are a geometric series, Psi = L2 / (1 - f).
void Atmosphere::bakeMultiple() {
  multiple_.assign(std::size_t(kMh) * kMmu, Rgb3{});
  constexpr int sqrtDirs = 8, steps = 20;
  constexpr double isotropic = 1.0 / (4 * M_PI);
  tbb::parallel_for(0, kMh, [&](int j) {
    for (int i = 0; i < kMmu; ++i) {
      const double h = double(j) / (kMh - 1) * (kRt - kRg), muS = 2.0 * i / (kMmu - 1) - 1;
      const double r = kRg + h;
      const Dir3 sun{std::sqrt(std::max(0.0, 1 - muS * muS)), 0, muS};
      Rgb3 l2{}, f{};
      for (int a = 0; a < sqrtDirs; ++a)
        for (int b = 0; b < sqrtDirs; ++b) {
          const double cz = 1 - 2 * (a + 0.5) / sqrtDirs, phi = 2 * M_PI * (b + 0.5) / sqrtDirs;
          const double sz = std::sqrt(std::max(0.0, 1 - cz * cz));
          const Dir3 dir{sz * std::cos(phi), sz * std::sin(phi), cz};
          const double tg = toGround(r, cz);
          const double tMax = tg >= 0 ? tg : toTop(r, cz);
          Rgb3 t{1, 1, 1}, lum{}, fms{};
          for (int s = 0; s < steps; ++s) {
            const double t0 = tMax * s / steps, dt = tMax / steps, tm = t0 + 0.5 * dt;
            const double rs = std::sqrt(tm * tm + 2 * r * cz * tm + r * r);
            const double muSs = (r * muS + tm * dot(dir, sun)) / rs;
            const Medium m = at(rs - kRg);
            const Rgb3 ts = toSpace(rs - kRg, muSs);
            for (std::size_t k = 0; k < 3; ++k) {
              const double se = m.extinction[k], sc = m.rayleigh[k] + m.mie[k];
              const double step = std::exp(-se * dt);
              const double part = se > 0 ? (1 - step) / se : dt;
              lum[k] += t[k] * sc * isotropic * ts[k] * part;
              fms[k] += t[k] * sc * part;
              t[k] *= step;
            }
          }
          if (tg >= 0) { // the lit ground beyond
            const double muG = (r * muS + tg * dot(dir, sun)) / kRg;
            const Rgb3 ts = toSpace(0, muG);
            for (std::size_t k = 0; k < 3; ++k)
              lum[k] += t[k] * ts[k] * std::max(0.0, muG) * kGroundAlbedo / M_PI;
          }
          for (std::size_t k = 0; k < 3; ++k) {
            l2[k] += lum[k] / (sqrtDirs * sqrtDirs);
            f[k] += fms[k] * isotropic * 4 * M_PI / (sqrtDirs * sqrtDirs);
          }
        }
      Rgb3& out = multiple_[std::size_t(j * kMmu + i)];
      for (std::size_t k = 0; k < 3; ++k)
        out[k] = l2[k] / std::max(1e-6, 1 - f[k]);
    }
  });
}

std::vector<Atmosphere::Path> Atmosphere::alongMarks(double h, const Dir3& dir, const Dir3& sun,
                                                     const std::vector<double>& marks,
                                                     int stepsPerMark) const {
  const double r = kRg + std::clamp(h, 0.0, kRt - kRg - 1);
  const double mu = dir[2], nu = dot(dir, sun), muS = sun[2];
  const double tg = toGround(r, mu);
  const double tEnd = tg >= 0 ? tg : toTop(r, mu);
  std::vector<Path> out(marks.size());
  Path p;
  double at0 = 0;
  const double pr = rayleighPhase(nu), pm = miePhase(nu);
  for (std::size_t k = 0; k < marks.size(); ++k) {
    const double to = std::min(marks[k], tEnd);
    const int n = to > at0 ? stepsPerMark : 0;
    for (int s = 0; s < n; ++s) {
      const double dt = (to - at0) / n, tm = at0 + (s + 0.5) * dt;
      const double rs = std::sqrt(tm * tm + 2 * r * mu * tm + r * r);
      const double hs = rs - kRg, muSs = (r * muS + tm * nu) / rs;
      const Medium m = at(hs);
      const Rgb3 ts = toSpace(hs, muSs), ms = multipleAt(hs, muSs);
      for (std::size_t c = 0; c < 3; ++c) {
        const double se = m.extinction[c];
        const double source =
            (m.rayleigh[c] * pr + m.mie[c] * pm) * ts[c] + (m.rayleigh[c] + m.mie[c]) * ms[c];
        const double step = std::exp(-se * dt);
        const double part = se > 0 ? (1 - step) / se : dt;
        p.inscatter[c] += p.transmittance[c] * source * part;
        p.transmittance[c] *= step;
      }
    }
    at0 = std::max(at0, to);
    out[k] = p;
  }
  return out;
}

Atmosphere::Path Atmosphere::along(double h, const Dir3& dir, const Dir3& sun, double distanceM,
                                   int steps) const {
  // Segments that grow with distance: most of the change is near the viewer.
  std::vector<double> marks(std::size_t(std::max(1, steps)));
  const double r = kRg + std::clamp(h, 0.0, kRt - kRg - 1);
  const double tg = toGround(r, dir[2]);
  const double tEnd = std::min(distanceM, tg >= 0 ? tg : toTop(r, dir[2]));
  for (std::size_t k = 0; k < marks.size(); ++k) {
    const double w = double(k + 1) / double(marks.size());
    marks[k] = tEnd * w * w;
  }
  return alongMarks(h, dir, sun, marks, 1).back();
}

SkyTables bakeSkyTables(const Atmosphere& air, double cameraAltitudeM, double sunAzimuthDeg,
                        double sunElevationDeg) {
  SkyTables t;
  const double sa = sunAzimuthDeg * M_PI / 180, se = sunElevationDeg * M_PI / 180;
  const Dir3 sun{std::sin(sa) * std::cos(se), std::cos(sa) * std::cos(se), std::sin(se)};
  const auto dirOf = [&](double u, double v) {
    const double s = 2 * v - 1, e = (s < 0 ? -1 : 1) * s * s * M_PI / 2, a = sa + u * M_PI;
    return Dir3{std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), std::sin(e)};
  };
  const double h = std::max(1.0, cameraAltitudeM);
  t.sky.resize(std::size_t(t.skyU) * t.skyV);
  tbb::parallel_for(0, t.skyV, [&](int j) {
    for (int i = 0; i < t.skyU; ++i) {
      const auto p =
          air.along(h, dirOf(double(i) / (t.skyU - 1), double(j) / (t.skyV - 1)), sun, 1e9, 40);
      t.sky[std::size_t(j * t.skyU + i)] = {float(p.inscatter[0]), float(p.inscatter[1]),
                                            float(p.inscatter[2])};
    }
  });
  std::vector<double> marks(std::size_t(t.airW));
  for (int k = 0; k < t.airW; ++k) {
    const double w = double(k) / (t.airW - 1);
    marks[std::size_t(k)] = t.maxDistanceM * w * w;
  }
  const std::size_t slice = std::size_t(t.airU) * t.airV;
  t.inscatter.resize(slice * std::size_t(t.airW));
  t.transmittance.resize(slice * std::size_t(t.airW));
  tbb::parallel_for(0, t.airV, [&](int j) {
    for (int i = 0; i < t.airU; ++i) {
      const auto path =
          air.alongMarks(h, dirOf(double(i) / (t.airU - 1), double(j) / (t.airV - 1)), sun, marks);
      for (int k = 0; k < t.airW; ++k) {
        const auto& p = path[std::size_t(k)];
        const std::size_t at = std::size_t(k) * slice + std::size_t(j * t.airU + i);
        t.inscatter[at] = {float(p.inscatter[0]), float(p.inscatter[1]), float(p.inscatter[2])};
        t.transmittance[at] = {float(p.transmittance[0]), float(p.transmittance[1]),
                               float(p.transmittance[2])};
      }
    }
  });
  return t;
}

} // namespace macchia::geo
