/// Jacobian / scaled Jacobian / aspect-ratio sampling and the inverted-element check.
#include "mesh/mesh_quality.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.hpp"

namespace tumble::mesh {

namespace {

// Sample point p: 0..7 = local vertex p, 8 = centre.
HexJacobian sample_jacobian(const HexVertices& x, int p) {
  if (p == 8) return hex_jacobian(x, 0.0, 0.0, 0.0);
  return hex_jacobian(x, kHexVertexRef[p][0], kHexVertexRef[p][1], kHexVertexRef[p][2]);
}

double scaled(const HexJacobian& j) {
  const double n = core::norm(j.col[0]) * core::norm(j.col[1]) * core::norm(j.col[2]);
  return n > 0.0 ? j.det / n : 0.0;
}

// The lowest value offered and its element. Ties go to the lower element index, so the result
// does not depend on the thread count; NaN is never taken.
struct Lowest {
  double value = std::numeric_limits<double>::infinity();
  Index elem = kNone;
  void offer(double v, Index e) {
    if (v < value || (v == value && elem != kNone && e < elem)) value = v, elem = e;
  }
};

std::string fmt_point(const core::Vec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.9g, %.9g, %.9g)", p.x, p.y, p.z);
  return buf;
}

double longest_edge(const HexVertices& x) {
  double l2 = 0.0;
  for (const auto& e : kHexEdgeVertices) l2 = std::max(l2, core::norm2(x[e[1]] - x[e[0]]));
  return std::sqrt(l2);
}

// First sample point where the element is inverted or degenerate, -1 if none.
int first_bad_point(const HexVertices& x) {
  const double h = 0.5 * longest_edge(x);
  const double tol = kDegenerateRelativeJacobian * h * h * h;
  for (int p = 0; p < 9; ++p) {
    const double det = sample_jacobian(x, p).det;
    if (!(det > tol)) return p;  // also catches NaN
  }
  return -1;
}

}  // namespace

bool is_valid_element(const HexVertices& x) { return first_bad_point(x) < 0; }

ElementQuality element_quality(const HexVertices& x) {
  ElementQuality q{std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity(), 0.0, 0};
  for (int p = 0; p < 9; ++p) {
    const HexJacobian j = sample_jacobian(x, p);
    q.min_jacobian = std::min(q.min_jacobian, j.det);
    q.max_jacobian = std::max(q.max_jacobian, j.det);
    const double sj = scaled(j);
    if (sj < q.min_scaled_jacobian) {
      q.min_scaled_jacobian = sj;
      q.worst_point = p;
    }
  }
  double lmin = std::numeric_limits<double>::infinity(), lmax = 0.0;
  for (const auto& e : kHexEdgeVertices) {
    const double l = core::norm(x[e[1]] - x[e[0]]);
    lmin = std::min(lmin, l);
    lmax = std::max(lmax, l);
  }
  q.aspect_ratio = lmin > 0.0 ? lmax / lmin : std::numeric_limits<double>::infinity();
  return q;
}

MeshQuality compute_quality(const MeshLevel& m) {
  MeshQuality out;
  const Index ne = m.num_elements();
  if (ne == 0) return out;
  // min det J, -max det J, min scaled Jacobian, -max aspect ratio (maxima as minima of -value).
  std::array<Lowest, 4> ext;
#pragma omp parallel
  {
    std::array<Lowest, 4> loc;
#pragma omp for schedule(static)
    for (Index e = 0; e < ne; ++e) {
      const ElementQuality q = element_quality(gather_hex(m.vertices, m.elem_vertices[e]));
      const std::array<double, 4> v{q.min_jacobian, -q.max_jacobian, q.min_scaled_jacobian,
                                    -q.aspect_ratio};
      for (int k = 0; k < 4; ++k) loc[k].offer(v[k], e);
    }
#pragma omp critical(tumble_mesh_quality)
    for (int k = 0; k < 4; ++k)
      if (loc[k].elem != kNone) ext[k].offer(loc[k].value, loc[k].elem);
  }
  out.min_jacobian = ext[0].value;
  out.min_jacobian_elem = ext[0].elem;
  out.max_jacobian = -ext[1].value;
  out.max_jacobian_elem = ext[1].elem;
  out.min_scaled_jacobian = ext[2].value;
  out.min_scaled_jacobian_elem = ext[2].elem;
  out.max_aspect_ratio = -ext[3].value;
  out.max_aspect_ratio_elem = ext[3].elem;
  return out;
}

std::string quality_report(const MeshQuality& q) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "det J (reference [-1,1]^3): min %.6g (element %d), max %.6g (element %d)\n"
                "scaled Jacobian: min %.6g (element %d)\n"
                "aspect ratio (longest/shortest edge): max %.6g (element %d)\n",
                q.min_jacobian, q.min_jacobian_elem, q.max_jacobian, q.max_jacobian_elem,
                q.min_scaled_jacobian, q.min_scaled_jacobian_elem, q.max_aspect_ratio,
                q.max_aspect_ratio_elem);
  return buf;
}

void check_elements(const std::vector<core::Vec3>& vertices,
                    const std::vector<std::array<Index, 8>>& hexes) {
  const Index ne = static_cast<Index>(hexes.size());
  Index bad = ne;
#pragma omp parallel for schedule(static) reduction(min : bad)
  for (Index e = 0; e < ne; ++e) {
    if (e > bad) continue;
    if (first_bad_point(gather_hex(vertices, hexes[e])) >= 0) bad = std::min(bad, e);
  }
  if (bad == ne) return;
  const HexVertices x = gather_hex(vertices, hexes[bad]);
  const int point = first_bad_point(x);
  const HexJacobian j = sample_jacobian(x, point);
  const double det = j.det, sj = scaled(j);
  std::string msg = "mesh: element " + std::to_string(bad) + " is " +
                    (det < 0.0 ? "inverted" : "degenerate") + ": det J = ";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g (scaled %.3g) at ", det, sj);
  msg += buf;
  msg += point == 8 ? std::string("its centre") : "local vertex " + std::to_string(point);
  msg += "; vertices";
  for (int k = 0; k < 8; ++k)
    msg.append(" ")
        .append(std::to_string(hexes[bad][k]))
        .append(" ")
        .append(fmt_point(x[k]))
        .append(k < 7 ? "," : "");
  throw core::Error(msg);
}

void check_mesh(const MeshLevel& m) { check_elements(m.vertices, m.elem_vertices); }

}  // namespace tumble::mesh
