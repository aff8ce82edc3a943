// Point samples of analytic surfaces with a known distance function, for the
// reconstruction tests and benchmarks. Deterministic: the same seed gives the
// same points on every platform (own uniform generator, no <random>
// distributions, whose output is implementation-defined).
//
// Sampling: random points are projected onto the surface, then thinned so
// that no two kept points are closer than `spacing` (a blue-noise sample,
// the kind of sampling the Cocone guarantees assume), unless a sampler says
// otherwise.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

namespace crustfill::testing {

// splitmix64: tiny, portable, good enough for sampling.
class SampleRng {
 public:
  explicit SampleRng(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  uint64_t state_;
};

struct SampledSurface {
  std::vector<double> xyz;  // #P*3
  // Distance (exact or first-order) from a point to the true surface.
  std::function<double(const double*)> distance;
  bool closed = true;
  int genus = 0;
  double diagonal = 0;  // bounding-box diagonal of the true surface
  size_t numPoints() const { return xyz.size() / 3; }
};

// Keeps the points (in order) that are at least `spacing` from every point
// kept before them. Hash grid with cells of size `spacing`.
inline std::vector<double> thinPoints(const std::vector<double>& pts, double spacing) {
  struct KeyHash {
    size_t operator()(int64_t k) const { return size_t(k * 0x9e3779b97f4a7c15ull); }
  };
  std::unordered_map<int64_t, std::vector<uint32_t>, KeyHash> grid;
  auto cellKey = [](int64_t i, int64_t j, int64_t k) {
    return ((i + (1 << 20)) << 42) | ((j + (1 << 20)) << 21) | (k + (1 << 20));
  };
  std::vector<double> kept;
  const double s2 = spacing * spacing;
  for (size_t p = 0; p < pts.size() / 3; ++p) {
    const double* q = &pts[3 * p];
    int64_t c[3];
    for (int a = 0; a < 3; ++a) c[a] = int64_t(std::floor(q[a] / spacing));
    bool ok = true;
    for (int64_t di = -1; di <= 1 && ok; ++di)
      for (int64_t dj = -1; dj <= 1 && ok; ++dj)
        for (int64_t dk = -1; dk <= 1 && ok; ++dk) {
          auto it = grid.find(cellKey(c[0] + di, c[1] + dj, c[2] + dk));
          if (it == grid.end()) continue;
          for (uint32_t o : it->second) {
            const double* r = &kept[3 * size_t(o)];
            double d2 = (q[0] - r[0]) * (q[0] - r[0]) + (q[1] - r[1]) * (q[1] - r[1]) +
                        (q[2] - r[2]) * (q[2] - r[2]);
            if (d2 < s2) {
              ok = false;
              break;
            }
          }
        }
    if (!ok) continue;
    grid[cellKey(c[0], c[1], c[2])].push_back(uint32_t(kept.size() / 3));
    kept.insert(kept.end(), q, q + 3);
  }
  return kept;
}

// Central-difference gradient of f at p (step 1e-6); returns |grad f|^2.
inline double implicitGradient(const std::function<double(const double*)>& f, const double* p,
                               double* g) {
  const double h = 1e-6;
  double gg = 0;
  for (int a = 0; a < 3; ++a) {
    double q[3] = {p[0], p[1], p[2]};
    q[a] += h;
    const double fp = f(q);
    q[a] -= 2 * h;
    const double fm = f(q);
    g[a] = (fp - fm) / (2 * h);
    gg += g[a] * g[a];
  }
  return gg;
}

// Points of an implicit surface f = 0: uniform points in the box [lo, hi]^3
// pulled onto the surface by Newton steps along the gradient, then thinned.
inline std::vector<double> sampleImplicit(const std::function<double(const double*)>& f,
                                          const double* lo, const double* hi, size_t tries,
                                          double spacing, uint64_t seed) {
  SampleRng rng(seed);
  std::vector<double> pts;
  for (size_t t = 0; t < tries; ++t) {
    double p[3];
    for (int a = 0; a < 3; ++a) p[a] = rng.uniform(lo[a], hi[a]);
    bool converged = false;
    for (int it = 0; it < 40; ++it) {
      const double v = f(p);
      double g[3];
      const double gg = implicitGradient(f, p, g);
      if (!(gg > 1e-20)) break;
      for (int a = 0; a < 3; ++a) p[a] -= v * g[a] / gg;
      if (std::abs(v) / std::sqrt(gg) < 1e-12) {
        converged = true;
        break;
      }
    }
    bool inside = true;
    for (int a = 0; a < 3; ++a) inside = inside && p[a] >= lo[a] && p[a] <= hi[a];
    if (converged && inside) pts.insert(pts.end(), p, p + 3);
  }
  return thinPoints(pts, spacing);
}

// First-order distance |f| / |grad f| to an implicit surface.
inline double implicitDistance(const std::function<double(const double*)>& f, const double* p) {
  double g[3];
  return std::abs(f(p)) / std::sqrt(implicitGradient(f, p, g));
}

inline double norm3(const double* p) {
  return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
}

// Unit sphere points with z >= zMin, uniform by area, thinned to `spacing`.
inline std::vector<double> sampleSphereZone(double spacing, double zMin, uint64_t seed) {
  SampleRng rng(seed);
  const size_t tries = size_t(4 * 2 * 3.14159265358979 * (1 - zMin) / (spacing * spacing));
  std::vector<double> pts;
  for (size_t t = 0; t < tries; ++t) {
    double z = rng.uniform(zMin, 1), phi = rng.uniform(0, 2 * 3.14159265358979323846);
    double r = std::sqrt(std::max(0.0, 1 - z * z));
    pts.insert(pts.end(), {r * std::cos(phi), r * std::sin(phi), z});
  }
  return thinPoints(pts, spacing);
}

// Sphere of radius 1 at the origin, `spacing` apart.
inline SampledSurface sampleSphere(double spacing, uint64_t seed = 1) {
  SampledSurface s;
  s.xyz = sampleSphereZone(spacing, -1, seed);
  s.distance = [](const double* p) { return std::abs(norm3(p) - 1); };
  s.diagonal = 2 * std::sqrt(3.0);
  return s;
}

// Sphere with radial noise, uniform in +-noise (relative to the radius 1).
inline SampledSurface sampleNoisySphere(double spacing, double noise, uint64_t seed = 7) {
  SampledSurface s = sampleSphere(spacing, seed);
  SampleRng rng(seed ^ 0x5bd1e995u);
  for (size_t p = 0; p < s.numPoints(); ++p) {
    double f = 1 + rng.uniform(-noise, noise);
    for (int a = 0; a < 3; ++a) s.xyz[3 * p + a] *= f;
  }
  return s;
}

// Ellipsoid with semi-axes 0.25, 0.5, 1 (ratio 1:2:4).
inline SampledSurface sampleEllipsoid(double spacing, uint64_t seed = 2) {
  SampledSurface s;
  auto f = [](const double* p) {
    return p[0] * p[0] / 0.0625 + p[1] * p[1] / 0.25 + p[2] * p[2] - 1;
  };
  const double lo[3] = {-0.26, -0.51, -1.01}, hi[3] = {0.26, 0.51, 1.01};
  s.xyz = sampleImplicit(f, lo, hi, size_t(12 / (spacing * spacing)), spacing, seed);
  s.distance = [f](const double* p) { return implicitDistance(f, p); };
  s.diagonal = std::sqrt(0.25 + 1 + 4);
  return s;
}

// Torus around z, radii 1 and 0.35: genus 1.
inline SampledSurface sampleTorus(double spacing, uint64_t seed = 3) {
  SampledSurface s;
  auto f = [](const double* p) {
    double q = std::sqrt(p[0] * p[0] + p[1] * p[1]) - 1;
    return std::sqrt(q * q + p[2] * p[2]) - 0.35;
  };
  const double lo[3] = {-1.4, -1.4, -0.4}, hi[3] = {1.4, 1.4, 0.4};
  s.xyz = sampleImplicit(f, lo, hi, size_t(40 / (spacing * spacing)), spacing, seed);
  s.distance = [f](const double* p) { return std::abs(f(p)); };
  s.genus = 1;
  s.diagonal = std::sqrt(2 * 2.7 * 2.7 + 0.7 * 0.7);
  return s;
}

// Genus 2: the smooth union of two tori side by side,
// f = (t1 * t2 - 0.02) with t = torus distance, which is zero near where
// either torus is. Distance is first order.
inline SampledSurface sampleGenus2(double spacing, uint64_t seed = 4) {
  SampledSurface s;
  auto f = [](const double* p) {
    auto torus = [](double x, double y, double z) {
      double q = std::sqrt(x * x + y * y) - 0.6;
      return std::sqrt(q * q + z * z) - 0.25;
    };
    double a = torus(p[0] + 0.6, p[1], p[2]), b = torus(p[0] - 0.6, p[1], p[2]);
    return std::min(a, b) - 0.04 * std::exp(-std::abs(a - b) / 0.04);
  };
  const double lo[3] = {-1.55, -0.95, -0.4}, hi[3] = {1.55, 0.95, 0.4};
  s.xyz = sampleImplicit(f, lo, hi, size_t(60 / (spacing * spacing)), spacing, seed);
  s.distance = [f](const double* p) { return implicitDistance(f, p); };
  s.genus = 2;
  s.diagonal = std::sqrt(3.1 * 3.1 + 1.9 * 1.9 + 0.7 * 0.7);
  return s;
}

// Signed distance to the box [-h, h]^3.
inline double boxDistance(const double* p, double h) {
  double outside = 0, inside = -1e300;
  for (int a = 0; a < 3; ++a) {
    const double q = std::abs(p[a]) - h;
    outside += std::max(q, 0.0) * std::max(q, 0.0);
    inside = std::max(inside, q);
  }
  return std::sqrt(outside) + std::min(inside, 0.0);
}

// Box [-1, 1]^3 with edges rounded by `round` (exact signed distance).
inline SampledSurface sampleRoundedCube(double spacing, double round, uint64_t seed = 5) {
  SampledSurface s;
  const double b = 1 - round;
  auto f = [b, round](const double* p) { return boxDistance(p, b) - round; };
  const double lo[3] = {-1.01, -1.01, -1.01}, hi[3] = {1.01, 1.01, 1.01};
  s.xyz = sampleImplicit(f, lo, hi, size_t(60 / (spacing * spacing)), spacing, seed);
  s.distance = [f](const double* p) { return std::abs(f(p)); };
  s.diagonal = 2 * std::sqrt(3.0);
  return s;
}

// Cube [-1, 1]^3 with sharp edges: its six faces sampled uniformly.
inline SampledSurface sampleSharpCube(double spacing, uint64_t seed = 6) {
  SampledSurface s;
  SampleRng rng(seed);
  std::vector<double> pts;
  const size_t tries = size_t(6 * 4 * 4 / (spacing * spacing));
  for (size_t t = 0; t < tries; ++t) {
    int face = int(rng.next() % 6);
    double p[3];
    p[face % 3] = face < 3 ? 1 : -1;
    p[(face + 1) % 3] = rng.uniform(-1, 1);
    p[(face + 2) % 3] = rng.uniform(-1, 1);
    pts.insert(pts.end(), p, p + 3);
  }
  s.xyz = thinPoints(pts, spacing);
  s.distance = [](const double* p) { return std::abs(boxDistance(p, 1.0)); };
  s.diagonal = 2 * std::sqrt(3.0);
  return s;
}

// Upper unit hemisphere z >= 0: open, one boundary loop.
inline SampledSurface sampleHemisphere(double spacing, uint64_t seed = 8) {
  SampledSurface s;
  s.xyz = sampleSphereZone(spacing, 0, seed);
  s.distance = [](const double* p) {
    if (p[2] >= 0) return std::abs(norm3(p) - 1);
    double r = std::sqrt(p[0] * p[0] + p[1] * p[1]);
    return std::sqrt((r - 1) * (r - 1) + p[2] * p[2]);
  };
  s.closed = false;
  s.diagonal = std::sqrt(4 + 4 + 1);
  return s;
}

inline double terrainHeight(double x, double y) {
  return 0.15 * std::sin(2.1 * x + 0.3) * std::cos(1.7 * y) + 0.05 * std::sin(5 * x * y);
}

// Height field z = terrainHeight(x, y) over [-1, 1]^2, plus `offset` in z:
// open, one boundary loop. The distance is first order.
inline SampledSurface sampleTerrain(double spacing, double offset = 0, uint64_t seed = 9) {
  SampledSurface s;
  SampleRng rng(seed);
  std::vector<double> pts;
  const size_t tries = size_t(4 * 4 / (spacing * spacing));
  for (size_t t = 0; t < tries; ++t) {
    double x = rng.uniform(-1, 1), y = rng.uniform(-1, 1);
    pts.insert(pts.end(), {x, y, terrainHeight(x, y) + offset});
  }
  s.xyz = thinPoints(pts, spacing);
  s.distance = [offset](const double* p) {
    auto f = [offset](const double* q) { return q[2] - offset - terrainHeight(q[0], q[1]); };
    return implicitDistance(f, p);
  };
  s.closed = false;
  s.diagonal = std::sqrt(4 + 4 + 0.16);
  return s;
}

}  // namespace crustfill::testing
