// Generated test meshes with known topology and geometry, shared by the C++
// tests. All are consistently oriented, CCW seen from outside.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include "crustfill/crustfill.h"

namespace crustfill::testing {

constexpr double kPi = 3.14159265358979323846;

// Icosahedron subdivided `levels` times, projected on the sphere of `radius`.
// Closed, genus 0: V = 10*4^L + 2, F = 20*4^L.
inline Mesh makeIcosphere(int levels, double radius = 1.0) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh m;
  m.xyz = {-1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, 0, 0, -1, t, 0, 1, t,
           0, -1, -t, 0, 1, -t, t, 0, -1, t, 0, 1, -t, 0, -1, -t, 0, 1};
  m.tri = {0, 11, 5, 0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
           4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4,  2, 3, 2, 6, 3,
           6, 8,  3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      uint32_t id = uint32_t(m.xyz.size() / 3);
      for (int k = 0; k < 3; ++k) m.xyz.push_back(0.5 * (m.xyz[3 * a + k] + m.xyz[3 * b + k]));
      mid.emplace(key, id);
      return id;
    };
    std::vector<uint32_t> next;
    for (size_t f = 0; f < m.tri.size(); f += 3) {
      uint32_t a = m.tri[f], b = m.tri[f + 1], c = m.tri[f + 2];
      uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    m.tri.swap(next);
  }
  for (size_t v = 0; v < m.xyz.size(); v += 3) {
    double n = std::sqrt(m.xyz[v] * m.xyz[v] + m.xyz[v + 1] * m.xyz[v + 1] +
                         m.xyz[v + 2] * m.xyz[v + 2]);
    for (int k = 0; k < 3; ++k) m.xyz[v + k] *= radius / n;
  }
  return m;
}

// Regular grid (nu x nv) on a parametric surface; `wrapU`/`wrapV` glue the
// seams. `f(u, v, out)` with u, v in [0, 1].
inline Mesh makeParametric(int nu, int nv, bool wrapU, bool wrapV,
                           const std::function<void(double, double, double*)>& f) {
  Mesh m;
  const int cu = wrapU ? nu : nu + 1, cv = wrapV ? nv : nv + 1;
  for (int j = 0; j < cv; ++j)
    for (int i = 0; i < cu; ++i) {
      double p[3];
      f(double(i) / nu, double(j) / nv, p);
      m.xyz.insert(m.xyz.end(), p, p + 3);
    }
  auto id = [&](int i, int j) { return uint32_t((j % cv) * cu + (i % cu)); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      m.tri.insert(m.tri.end(), {a, b, c, a, c, d});
    }
  return m;
}

// Torus around the z axis, outward normals. Closed, genus 1.
inline Mesh makeTorus(int nu = 48, int nv = 24, double R = 1.0, double r = 0.35) {
  return makeParametric(nu, nv, true, true, [=](double u, double v, double* p) {
    double a = 2 * kPi * u, b = 2 * kPi * v;
    p[0] = (R + r * std::cos(b)) * std::cos(a);
    p[1] = (R + r * std::cos(b)) * std::sin(a);
    p[2] = r * std::sin(b);
  });
}

// Open saddle z = x^2 - y^2 over [-1, 1]^2, normals towards +z. One boundary loop.
inline Mesh makeSaddle(int n = 24) {
  return makeParametric(n, n, false, false, [](double u, double v, double* p) {
    p[0] = 2 * u - 1;
    p[1] = 2 * v - 1;
    p[2] = p[0] * p[0] - p[1] * p[1];
  });
}

// Axis-aligned cube [-1, 1]^3 with an n x n grid on each face, welded along
// the edges: closed, genus 0, sharp 90-degree edges.
inline Mesh makeCube(int n = 8) {
  Mesh m;
  std::map<std::vector<int64_t>, uint32_t> index;  // integer lattice coordinates
  auto vertex = [&](int64_t x, int64_t y, int64_t z) {
    std::vector<int64_t> key{x, y, z};
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    uint32_t id = uint32_t(m.xyz.size() / 3);
    m.xyz.insert(m.xyz.end(), {2.0 * x / n - 1, 2.0 * y / n - 1, 2.0 * z / n - 1});
    index.emplace(key, id);
    return id;
  };
  // Each face: fixed axis `a` at side s (0 or n); (u, w) span the other two
  // axes in an order that makes the normal point outward.
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s <= n; s += n) {
      int u = (a + 1) % 3, w = (a + 2) % 3;
      if (s == 0) std::swap(u, w);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          auto at = [&](int ii, int jj) {
            int64_t c[3];
            c[a] = s;
            c[u] = ii;
            c[w] = jj;
            return vertex(c[0], c[1], c[2]);
          };
          uint32_t p0 = at(i, j), p1 = at(i + 1, j), p2 = at(i + 1, j + 1), p3 = at(i, j + 1);
          m.tri.insert(m.tri.end(), {p0, p1, p2, p0, p2, p3});
        }
    }
  return m;
}

// Copy of `m` without the faces for which `remove(f)` is true (vertices kept).
inline Mesh removeFaces(const Mesh& m, const std::function<bool(size_t)>& remove) {
  Mesh out;
  out.xyz = m.xyz;
  for (size_t f = 0; f < m.numTriangles(); ++f)
    if (!remove(f)) out.tri.insert(out.tri.end(), &m.tri[3 * f], &m.tri[3 * f] + 3);
  return out;
}

// Centroid of face f.
inline void faceCentroid(const Mesh& m, size_t f, double* c) {
  for (int k = 0; k < 3; ++k)
    c[k] = (m.xyz[3 * m.tri[3 * f] + k] + m.xyz[3 * m.tri[3 * f + 1] + k] +
            m.xyz[3 * m.tri[3 * f + 2] + k]) /
           3.0;
}

}  // namespace crustfill::testing

#include <random>

namespace crustfill::testing {

// Moves every vertex by up to `amplitude` per coordinate, reproducibly (raw
// mt19937 output, which the standard fixes, mapped to [-1, 1]).
inline void jitterVertices(Mesh& m, double amplitude, uint32_t seed) {
  std::mt19937 rng(seed);
  for (double& x : m.xyz) x += amplitude * (2.0 * (double(rng()) / 4294967295.0) - 1.0);
}

}  // namespace crustfill::testing
